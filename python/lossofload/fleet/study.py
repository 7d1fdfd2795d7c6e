"""A fleet of ships, each through the whole chain (:mod:`.chain`), as tasks on an
executor, with a store on disk that keeps every finished ship (docs/fleet.md).

A ship's entry in the store is named by the SHA-256 of its inputs (the member's
fingerprint: its mesh, BEM data, particulars and lift, or its case file and every file
that names), the settings and the package version (``_fingerprint``, with the sweep's
canonical ``_digest``): a second run finds it and runs neither BEM nor sweep; a
changed input gives another key, so that ship alone runs again. A KeyboardInterrupt
stops the study; the ships finished before it are in the store.
"""
from __future__ import annotations

import collections
import hashlib
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from ..errors import InputError
from ..results import describe
from .chain import FleetSettings, evaluate, prepare

__all__ = ["COUNTS", "fleet_table", "run_fleet", "ship_key"]

#: how many BEM tasks and sweeps this process ran (a store hit runs neither)
COUNTS: collections.Counter = collections.Counter()


def ship_key(member, settings: FleetSettings) -> str:
    """SHA-256 of everything a ship's result depends on: the member's fingerprint, the
    settings, the package version."""
    from .. import __version__
    from ..studies.sweep import _digest

    h = hashlib.sha256()
    _digest({"member": member.fingerprint(), "kind": type(member).__name__, "settings": settings,
             "version": __version__}, h)
    return h.hexdigest()


def _entry(store: Path, key: str) -> Path:
    return store / f"ship-{key}.nc"


def _load(path: Path) -> xr.Dataset | None:
    from ..io.netcdf import open_netcdf

    if not path.is_file():
        return None
    try:
        with open_netcdf(path) as ds:
            return ds.load()
    except (OSError, ValueError, KeyError) as exc:  # a damaged entry: computed again and replaced
        warnings.warn(f"fleet store entry {path} could not be read ({exc}): that ship runs again", RuntimeWarning,
                      stacklevel=3)
        return None


def _save(ds: xr.Dataset, path: Path) -> None:
    from ..io.netcdf import to_netcdf

    tmp = path.with_name(path.stem + ".tmp.nc")
    to_netcdf(ds, tmp)
    tmp.replace(path)


def _prepare_task(member, settings):
    COUNTS["bem"] += 1
    return prepare(member, settings)


def _evaluate_task(member, prepared, settings):
    COUNTS["sweep"] += 1
    return evaluate(member, prepared, settings)


def _submit(executor, fn, *args):
    if type(executor).__module__.startswith("distributed"):
        return executor.submit(fn, *args, pure=False)
    return executor.submit(fn, *args)


def _first_done(executor, futures) -> list:
    """The futures of ``futures`` that are done, waiting for the first."""
    if type(executor).__module__.startswith("distributed"):
        from distributed import wait as dask_wait

        return list(dask_wait(list(futures), return_when="FIRST_COMPLETED").done)
    from concurrent.futures import FIRST_COMPLETED, wait

    return list(wait(list(futures), return_when=FIRST_COMPLETED).done)


def _in_flight(executor, todo: int) -> int:
    """How many tasks to keep submitted: a Dask cluster takes them all; a local pool as
    many as it has workers, so that a ship's sweep goes out as soon as its BEM is done,
    beside the next ship's BEM, not after every other BEM."""
    if type(executor).__module__.startswith("distributed"):
        return 2 * todo
    return max(1, int(getattr(executor, "_max_workers", 2)))


def run_fleet(members: Sequence, settings: FleetSettings | None = None, *, store=None, executor=None,
              progress: bool | object = False) -> xr.Dataset:
    """Every member through the whole chain: a Dataset over ``ship`` (the members'
    names) with each ship's particulars, loading condition, criteria, sweep outcome,
    energy split at phi_max, verdicts and times (docs/fleet.md lists them).

    ``store``: a folder that keeps each finished ship (``ship-<sha256>.nc``), found again
    by a later run with the same inputs and settings (``from_store`` true, no BEM and no
    sweep); None keeps nothing. ``executor``: None runs the ships one after the other;
    ``"threads"`` on two threads (the BEM of one ship beside the sweep of another: the
    BEM and lol-core's sweeps run without the GIL); or a ``concurrent.futures``
    executor or a ``dask.distributed.Client``: each ship's BEM (:func:`.prepare`) and its
    sweep (:func:`.evaluate`) are tasks. ``progress``: True prints a line per finished
    ship; a callable gets ``(done, total, name, dataset)``. Ctrl-C stops the study and
    leaves the finished ships in the store."""
    settings = FleetSettings() if settings is None else settings
    if not isinstance(settings, FleetSettings):
        raise InputError(f"settings must be a FleetSettings, got {type(settings).__name__}")
    members = list(members)
    if not members:
        raise InputError("the fleet has no members")
    names = [m.name for m in members]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise InputError(f"fleet member names must differ; repeated: {', '.join(dup)}")
    if store is not None:
        store = Path(store)
        try:
            store.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"fleet store {store} cannot be created ({exc.strerror}): choose another folder") \
                from None
    report = _reporter(progress, len(members))
    results: dict[str, xr.Dataset] = {}
    keys = {m.name: ship_key(m, settings) for m in members}
    todo = []
    for m in members:
        found = _load(_entry(store, keys[m.name])) if store is not None else None
        if found is not None:
            results[m.name] = found.assign(from_store=((), True))
            report(len(results), m.name, results[m.name])
        else:
            todo.append(m)

    def finish(m, ds):
        ds = ds.assign(from_store=((), False))
        if store is not None:
            _save(ds.assign_attrs(key=keys[m.name]), _entry(store, keys[m.name]))
        results[m.name] = ds
        report(len(results), m.name, ds)

    own = None
    if executor == "threads":
        from concurrent.futures import ThreadPoolExecutor

        executor = own = ThreadPoolExecutor(max_workers=2, thread_name_prefix="lossofload-fleet")
    try:
        if executor is None:
            for m in todo:
                finish(m, _evaluate_task(m, _prepare_task(m, settings), settings))
        elif todo:
            waiting = list(todo)
            limit = _in_flight(executor, len(todo))
            pending: dict = {}
            while waiting or pending:
                while waiting and len(pending) < limit:
                    m = waiting.pop(0)
                    pending[_submit(executor, _prepare_task, m, settings)] = ("prepare", m)
                for future in _first_done(executor, pending):
                    kind, m = pending.pop(future)
                    if kind == "prepare":
                        pending[_submit(executor, _evaluate_task, m, future.result(), settings)] = ("evaluate", m)
                    else:
                        finish(m, future.result())
    except KeyboardInterrupt:
        if own is not None:
            own.shutdown(wait=False, cancel_futures=True)
            own = None
        raise
    finally:
        if own is not None:
            own.shutdown(wait=True)
    ds = xr.concat([results[n].expand_dims(ship=[n]) for n in names], dim="ship", data_vars="all",
                   coords="minimal", compat="override", combine_attrs="drop")
    ds.attrs.update(delay_step=settings.delay_step, dt=settings.dt, duration=settings.duration,
                    viscous=int(settings.viscous), target_ratio=settings.target_ratio,
                    kg=np.nan if settings.kg is None else settings.kg, conventions="docs/conventions.md")
    return describe(ds)


def _reporter(progress, total: int):
    if callable(progress):
        return lambda done, name, ds: progress(done, total, name, ds)
    if progress:
        def line(done, name, ds):
            where = "from the store" if bool(ds.from_store) else (f"BEM {float(ds.bem_time):.1f} s, sweep "
                                                                   f"{float(ds.sweep_time):.1f} s")
            print(f"fleet: {done}/{total} {name}: phi_max {np.degrees(float(ds.roll_max)):.2f} deg "
                  f"(allowed {np.degrees(float(ds.roll_allowed)):.2f} deg), {where}", flush=True)
        return line
    return lambda done, name, ds: None


def fleet_table(ds: xr.Dataset) -> list[str]:
    """The fleet as the command prints it: one line per ship (angles in degrees)."""
    cols = (("Lpp", "lpp", 7, 1), ("B", "beam", 6, 2), ("Cb", "block_coefficient", 5, 3), ("pontoon", "pontoon", 12, 0),
            ("KG", "kg", 6, 2), ("GM", "gm", 5, 2), ("A2/A1", "area_ratio", 6, 3), ("phi_x", "phi_x", 6, 2),
            ("lever", "roll_lever_arm", 6, 2), ("phi_max", "roll_max", 7, 2), ("allowed", "roll_allowed", 7, 2),
            ("t_d", "delay_of_roll_max", 5, 1), ("kin", "energy_kinetic", 5, 2), ("pot", "energy_potential", 5, 2),
            ("rad", "energy_radiation_dissipated", 5, 2), ("visc", "energy_viscous_dissipated", 5, 2),
            ("BEM s", "bem_time", 6, 1), ("sweep s", "sweep_time", 7, 1))
    angles = {"phi_x", "roll_lever_arm", "roll_max", "roll_allowed"}
    width = max(8, *(len(str(n)) for n in ds.ship.values))
    lines = [f"{'ship':<{width}}" + "".join(f" {h:>{w}}" for h, _, w, _ in cols)]
    for i, name in enumerate(ds.ship.values):
        row = f"{str(name):<{width}}"
        for _, var, w, digits in cols:
            v = ds[var].values[i]
            if var == "pontoon":
                row += f" {str(v) or '-':>{w}}"
                continue
            v = float(np.degrees(v)) if var in angles else float(v)
            row += f" {v:>{w}.{digits}f}"
        verdict = ("A2/A1 ok" if bool(ds.passed_area_ratio.values[i]) else "A2/A1 FAILS") + ", " + \
            ("roll ok" if bool(ds.passed_dynamic_roll.values[i]) else "roll FAILS")
        lines.append(f"{row}  {verdict}")
    lines.append("angles in deg (phi_x = 2 phi_c - phi1; lever: the roll by the lever-arm curve alone from phi1; "
                 "allowed: min(phi_f - 3, phi_v - 7)); energies at phi_max / the ship's energy at the second "
                 "failure; t_d: the worst delay [s]")
    return lines
