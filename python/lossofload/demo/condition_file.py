"""The demo loading condition as shipped data, so that ``lossofload demo`` searches and
fits nothing at run time: ``data/demo_condition.npz``, made by
``scripts/make_demo_condition.py`` from a full computation (the KG search for
A2/A1 = 1.00 with the openings, the counter-ballast, the lever-arm curves and criteria
report, GM, Ikeda's damping) and stored with the SHA-256 of its inputs
(:func:`lossofload.demo.condition_key`). The package uses the file only while that key
matches; otherwise it computes the condition again and warns (:class:`DemoDataWarning`).

Layout: one JSON document ``meta`` (the key, the scalars, the report's numbers with each
criterion as its index in ``TABLE_1_1``, the Ikeda components, the curves' dimensions
and attributes) and one array per variable of the two lever-arm curves, ``h1.<name>``
and ``h2.<name>``, float64 as computed (bit for bit)."""
from __future__ import annotations

import dataclasses
import json
from typing import Any

import numpy as np

CONDITION_FILE = "demo_condition.npz"
_REPORT_SCALARS = ("phi1", "phi2", "phi_f", "phi_v", "phi_limit", "A1", "A2", "phi_c", "phi_x", "phi_start",
                   "A1_tandem", "phi_max")


class DemoDataWarning(UserWarning):
    """Shipped demo data did not match their inputs: they were computed instead."""


def _plain(value: Any) -> Any:
    """A JSON-able copy (numpy scalars and arrays as Python numbers and lists)."""
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    return value


def _pack_curve(ds, prefix: str, arrays: dict[str, np.ndarray]) -> dict:
    out: dict[str, Any] = {"attrs": _plain(dict(ds.attrs)), "coords": {}, "data_vars": {}}
    for kind, group in (("coords", ds.coords), ("data_vars", ds.data_vars)):
        for name, var in group.items():
            arrays[f"{prefix}.{name}"] = np.asarray(var.values)
            out[kind][str(name)] = {"dims": list(var.dims), "attrs": _plain(dict(var.attrs))}
    return out


def _unpack_curve(meta: dict, prefix: str, arrays):
    import xarray as xr

    def var(name, v):
        return (tuple(v["dims"]), arrays[f"{prefix}.{name}"], v["attrs"])

    return xr.Dataset({n: var(n, v) for n, v in meta["data_vars"].items()},
                      coords={n: var(n, v) for n, v in meta["coords"].items()}, attrs=meta["attrs"])


def save(path, condition, key: str) -> None:
    """Write ``condition`` (a LoadingCondition with its ``ikeda`` and a report made with
    TABLE_1_1) to ``path`` with the input key ``key``."""
    from ..stability.criteria import TABLE_1_1

    report = condition.report
    arrays: dict[str, np.ndarray] = {}
    results = [[TABLE_1_1.index(r.criterion), r.value, r.required, r.margin, r.passed, r.tandem, r.detail]
               for r in report.results]
    meta = {"key": key, "kg": condition.kg, "cog": _plain(condition.cog), "gm": condition.gm,
            "gm_upright": condition.gm_upright, "openings": _plain(condition.openings),
            "report": {**{k: getattr(report, k) for k in _REPORT_SCALARS}, "results": results,
                       "notes": list(report.notes), "h1": _pack_curve(report.h1, "h1", arrays),
                       "h2": _pack_curve(report.h2, "h2", arrays)},
            "ikeda": _plain(dataclasses.asdict(condition.ikeda))}
    contents: dict[str, Any] = {"meta": np.array(json.dumps(meta, allow_nan=True)), **arrays}
    np.savez_compressed(path, **contents)


def load(path, key: str) -> dict | None:
    """The shipped values if the file exists and was made from inputs with SHA-256
    ``key``, else None (the caller computes them and says so)."""
    from ..stability.criteria import TABLE_1_1, CriteriaReport, CriterionResult
    from ..stability.ikeda import IkedaDamping

    try:
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            if meta.get("key") != key:
                return None
            arrays = {k: z[k] for k in z.files if k != "meta"}
    except FileNotFoundError:
        return None
    r = meta["report"]
    results = tuple(CriterionResult(TABLE_1_1[i], value, required, margin, passed, tandem, detail)
                    for i, value, required, margin, passed, tandem, detail in r["results"])
    scalars: dict[str, Any] = {k: float(r[k]) for k in _REPORT_SCALARS}
    report = CriteriaReport(**scalars, results=results,
                            h1=_unpack_curve(r["h1"], "h1", arrays), h2=_unpack_curve(r["h2"], "h2", arrays),
                            notes=tuple(r["notes"]))
    ik = meta["ikeda"]
    ikeda = IkedaDamping(**{**ik, "clipped": tuple(tuple(c) for c in ik["clipped"]), "notes": tuple(ik["notes"])})
    openings = None if meta["openings"] is None else np.array(meta["openings"], float)
    return {"kg": float(meta["kg"]), "cog": np.array(meta["cog"], float), "gm": float(meta["gm"]),
            "gm_upright": float(meta["gm_upright"]), "openings": openings, "report": report, "ikeda": ikeda}
