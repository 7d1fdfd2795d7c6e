"""The fleet file of ``lossofload fleet FLEET.toml`` (docs/fleet.md): the settings and
the members.

    [settings]              # every key optional (FleetSettings' defaults)
    delay_step = 0.5        # s
    duration = 60.0         # s
    dt = 0.01               # s
    kg = 11.5               # m; absent: the KG of A2/A1 = target_ratio
    target_ratio = 1.0
    viscous = true          # Ikeda's damping (a case member: its [damping])
    order = 14              # radiation fit
    nonpassive = "raise"    # or "drop": BEM frequencies with non-passive damping (coarse meshes)
    bem_panels = 20         # panels along Lpp of parametric members (absent: capytaine's Lpp / 33.2)
    bem_frequencies = 30    # over capytaine's default range, Froude-scaled (absent: its 60)
    heel_nodes = 240        # the table's grid (HydrostaticTable.from_hull)
    z_nodes = 31
    z_range = [-0.3, 0.36]  # heave of the reference point / depth
    trim = [-0.07, 0.07, 11]  # rad
    store = "fleet-store"   # folder of the finished ships, relative to this file
    executor = "threads"    # or "serial"
    [settings.bem]          # keywords of lossofload.bem.capytaine (parametric members)

    [[member]]              # the demo ship with its shipped data
    name = "demo"
    demo = true

    [[member]]              # a parametric ship: the keys of lossofload.hulls.HullParticulars
    name = "wide"
    lpp = 150.0
    ...
    [member.pontoon]        # its Pontoon, if any
    ...

    [[member]]              # a user's ship: a case file (docs/own_ship.md)
    name = "barge"
    case = "crane_barge/case.toml"    # relative to this file
    keep_kg = false

A member may say ``scale = 0.25``: that member at Froude scale 1:4 (``member.scaled``).
"""
from __future__ import annotations

from pathlib import Path
from typing import Any

import tomllib

from .._validate import text_of
from ..io.case import CaseError
from .chain import FleetSettings

__all__ = ["read_fleet"]

_SETTINGS = {"delay_step": "delay_step", "duration": "duration", "dt": "dt", "kg": "kg",
             "target_ratio": "target_ratio", "viscous": "viscous", "order": "order", "heel_nodes": "n_heel",
             "z_nodes": "n_z", "z_range": "z_range", "trim": "trim", "early_stop": "early_stop",
             "capsize_angle_deg": "capsize_angle",
             "nonpassive": "nonpassive", "bem_panels": "bem_panels", "bem_frequencies": "bem_frequencies"}
_RUN = ("store", "executor", "bem")


def read_fleet(path) -> tuple[list, FleetSettings, dict[str, Any]]:
    """(members, settings, run options {"store": Path | None, "executor": "threads" | None})
    of a fleet file; every key checked, a bad one named with the way out."""
    import math

    path = Path(path)
    try:
        doc = tomllib.loads(text_of(path, "fleet file"))
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{path}: not valid TOML: {exc}") from None
    unknown = sorted(set(doc) - {"settings", "member"})
    if unknown:
        raise CaseError(f"{path}: unknown section(s) {', '.join(unknown)}: a fleet file has [settings] and "
                        "[[member]] tables")
    st = doc.get("settings", {})
    if not isinstance(st, dict):
        raise CaseError(f"{path}: settings must be a table ([settings])")
    bad = sorted(set(st) - set(_SETTINGS) - set(_RUN))
    if bad:
        raise CaseError(f"[settings] unknown key(s) {', '.join(bad)}; known: {', '.join(sorted([*_SETTINGS, *_RUN]))}")
    kw = {_SETTINGS[k]: v for k, v in st.items() if k in _SETTINGS}
    if "capsize_angle" in kw:
        kw["capsize_angle"] = math.radians(_number("[settings] capsize_angle_deg", kw["capsize_angle"]))
    if "z_range" in kw:
        zr = kw["z_range"]
        if not (isinstance(zr, list) and len(zr) == 2):
            raise CaseError(f"[settings] z_range must be [low, high] (fractions of the depth), got {zr!r}")
        kw["z_range"] = tuple(zr)
    if "trim" in kw:
        t = kw["trim"]
        if not (isinstance(t, list) and len(t) == 3):
            raise CaseError(f"[settings] trim must be [min, max, count] (rad, rad, nodes), got {t!r}")
        kw["trim"] = (float(t[0]), float(t[1]), int(t[2]))
    bem = st.get("bem", {})
    if not isinstance(bem, dict):
        raise CaseError("[settings] bem must be a table ([settings.bem]) of lossofload.bem.capytaine's keywords")
    kw["bem_options"] = tuple(sorted(bem.items()))
    try:
        settings = FleetSettings(**kw)
    except (ValueError, TypeError) as exc:
        raise CaseError(f"[settings] {exc}") from None
    executor = st.get("executor", "threads")
    if executor not in ("threads", "serial"):
        raise CaseError(f"[settings] executor must be 'threads' or 'serial', got {executor!r}")
    store = st.get("store")
    if store is not None and not isinstance(store, str):
        raise CaseError(f"[settings] store must be a folder name (a string), got {store!r}")
    run = {"store": None if store is None else path.parent / store,
           "executor": None if executor == "serial" else "threads"}
    entries = doc.get("member")
    if not isinstance(entries, list) or not entries:
        raise CaseError(f"{path}: no [[member]] tables: list the ships, each in a [[member]] table")
    members = [_member(e, i, path.parent) for i, e in enumerate(entries)]
    return members, settings, run


def _number(where: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise CaseError(f"{where} must be a number, got {value!r}")
    return float(value)


def _member(entry: dict, i: int, base: Path):
    from .members import CaseMember, ParametricMember, demo_member

    where = f"[[member]] {i + 1}"
    if not isinstance(entry, dict):
        raise CaseError(f"{where} must be a table")
    name = entry.get("name")
    if not isinstance(name, str) or not name:
        raise CaseError(f"{where}: name is required (a string naming the ship)")
    where = f"[[member]] {name!r}"
    e = dict(entry)
    e.pop("name")
    scale = e.pop("scale", None)
    kinds = [k for k in ("demo", "case") if k in e]
    if len(kinds) > 1:
        raise CaseError(f"{where}: give demo, case or hull particulars, not {' and '.join(kinds)}")
    if "demo" in e:
        if e.pop("demo") is not True:
            raise CaseError(f"{where}: demo must be true (or leave it out)")
        if e:
            raise CaseError(f"{where}: a demo member takes no other keys, got {', '.join(sorted(e))}")
        member: Any = demo_member(name)
    elif "case" in e:
        case = e.pop("case")
        if not isinstance(case, str):
            raise CaseError(f"{where}: case must be the path of a case file, got {case!r}")
        keep = e.pop("keep_kg", False)
        bracket = e.pop("kg_bracket", None)
        if e:
            raise CaseError(f"{where}: a case member takes case, keep_kg, kg_bracket and scale; unknown: "
                            f"{', '.join(sorted(e))}")
        try:
            member = CaseMember(name, base / case, keep_kg=keep, kg_bracket=bracket)
        except ValueError as exc:
            raise CaseError(f"{where}: {exc}") from None
    else:
        member = ParametricMember(name, _particulars(where, {"name": name, **e}))
    if scale is not None:
        member = member.scaled(_number(f"{where} scale", scale), name=name)
    return member


def _particulars(where: str, e: dict):
    """lossofload.hulls.HullParticulars of a member's keys (and its [member.pontoon])."""
    from .. import hulls

    kw = dict(e)
    pontoon = kw.pop("pontoon", None)
    try:
        if isinstance(pontoon, dict):
            kw["pontoon"] = hulls.Pontoon(**pontoon)
        elif pontoon not in (None, False):
            raise CaseError(f"{where}: pontoon must be a table ([member.pontoon]) or false, got {pontoon!r}")
        return hulls.HullParticulars(**kw)
    except TypeError as exc:
        raise CaseError(f"{where}: {exc}; the keys are those of lossofload.hulls.HullParticulars (docs/bem.md)") \
            from None
    except ValueError as exc:
        raise CaseError(f"{where}: {exc}") from None
