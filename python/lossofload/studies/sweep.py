"""Delay-time sweeps (dissertation Figs. 4.1, 4.2), locally, in chunks or on Dask.

The coupled phase before the second failure is the same for every delay: lol-core
integrates it once and branches each run off it at its delay, then runs the branches
in parallel threads. Each outcome equals that of a full ``simulate`` with that delay.
"""
from __future__ import annotations

import warnings
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np
import xarray as xr

from .. import _core
from .._validate import as_float, delay_times, whole_number, writable_file
from ..errors import InputError
from ..model.lift import TandemLift
from ..model.sea import run_system
from ..model.simulation import first_failure_time, second_failure, tandem_start
from ..model.state import Phase, State
from ..results import describe

#: The outcome of a run, as lol-core names and orders it (lol_core::sweep::Outcome::COLUMNS),
#: without the delay: the columns of the outcome arrays and of a sweep's results file.
OUTCOME_FIELDS = tuple(name for name in _core.outcome_columns() if name != "delay")
_FLAGS = ("failed", "capsized")
#: The public names of the outcomes lol-core names otherwise (core name: Dataset variable).
_PUBLIC_NAMES = {"tension_at_delay": "rope_tension_at_delay", "peak_tension": "peak_rope_tension"}


def outcome_columns(named: dict) -> np.ndarray:
    """lol-core's named outcome arrays as columns (k, len(OUTCOME_FIELDS)), flags as 0/1."""
    return np.column_stack([np.asarray(named[f], dtype=float) for f in OUTCOME_FIELDS])


def _descriptions(capsize_angle: float) -> dict[str, str]:
    return {
        "roll_max": "largest roll away from the load side (phi_max), clipped at the capsize angle",
        "failed": "the remaining rope failed within the run (false: the delay is at or beyond its end)",
        "roll_at_delay": "roll at the second failure, phi(td); NaN where the rope did not fail",
        "rope_tension_at_delay": "remaining rope's tension just before the second failure; NaN where it did not fail",
        "capsized": f"|roll| reached {np.degrees(capsize_angle):g} deg",
        "end_time": "end of the run (early stop or duration)",
        "failure_time": "time of the second failure: the delay, or earlier where the tension exceeded the breaking "
                        "load (to one time step); NaN where the rope did not fail",
    }


def outcome_variables(cols: np.ndarray, dim: str, capsize_angle: float) -> dict:
    """The outcome columns as Dataset variables on ``dim``, in lol-core's order, by their
    public names (``_PUBLIC_NAMES``); flags as booleans."""
    described = _descriptions(capsize_angle)
    out = {}
    for i, field in enumerate(OUTCOME_FIELDS):
        name = _PUBLIC_NAMES.get(field, field)
        values = cols[:, i].astype(bool) if field in _FLAGS else cols[:, i]
        out[name] = (dim, values, {"description": described[name]}) if name in described else (dim, values)
    return out


def roll_sign(lift: TandemLift) -> float:
    """+1 when heeling to starboard is away from the load (cranes to port,
    ``lift.load_arm >= 0``), else -1: the sign of roll that ``roll_max`` measures
    (docs/conventions.md)."""
    return 1.0 if lift.load_arm >= 0 else -1.0


def _sweep_chunk(lift: TandemLift, start: State, delays: np.ndarray, duration: float, dt: float, side: float,
                 capsize_angle: float, stop, sea: tuple = (None, "mean"), first_failure: float = 0.0) -> np.ndarray:
    """Outcome columns of one chunk of delays: one branched lol-core sweep (its branches
    in the trunk's sea, ``sea`` = (waves, wave_phase[, wind]); the trunk's two-rope phase to
    ``first_failure``, each second failure ``delay`` after it). A top-level function so
    that it pickles for Dask workers."""
    run = run_system(lift, *sea)
    out = run.system.sweep_delays(start.vector, run.extra(start), start.time,
                                  [first_failure + float(d) for d in delays], float(duration), float(dt), side,
                                  capsize_angle, stop, start.phase.value, first_failure=first_failure)
    return outcome_columns(out)


def _digest(obj, h, seen: set | None = None) -> None:
    """Feeds the content of ``obj`` to the hash ``h``, canonically: arrays by dtype, shape
    and bytes; numbers by their exact repr; dataclasses and plain objects by their fields
    (sorted, without cached lol-core copies); containers element by element."""
    import dataclasses
    import functools

    seen = set() if seen is None else seen
    if isinstance(obj, np.ndarray):
        a = np.ascontiguousarray(obj)
        h.update(f"array{a.dtype.str}{a.shape}".encode())
        h.update(a.tobytes() if a.dtype != object else repr(a.tolist()).encode())
    elif obj is None or isinstance(obj, (bool, int, float, complex, str, bytes, np.generic)):
        h.update(f"{type(obj).__name__}:{obj!r}".encode())
    elif isinstance(obj, dict):
        h.update(b"dict")
        for k in sorted(obj, key=str):
            h.update(str(k).encode())
            _digest(obj[k], h, seen)
    elif isinstance(obj, (list, tuple)):
        h.update(f"{type(obj).__name__}{len(obj)}".encode())
        for v in obj:
            _digest(v, h, seen)
    else:
        if id(obj) in seen:
            h.update(b"<seen>")
            return
        seen.add(id(obj))
        h.update(f"{type(obj).__module__}.{type(obj).__qualname__}".encode())
        if dataclasses.is_dataclass(obj):
            _digest({f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)}, h, seen)
        elif hasattr(obj, "__dict__") and type(obj).__reduce__ is object.__reduce__:
            # a cached property (a lol-core copy, a derived start state) is not an input
            cached = {k for k in dir(type(obj)) if isinstance(getattr(type(obj), k, None), functools.cached_property)}
            _digest({k: v for k, v in vars(obj).items() if k not in cached and k != "_system"}, h, seen)
        else:  # what it pickles as: its constructor's arguments (a lol-core model's wrapper)
            _digest(list(obj.__reduce_ex__(4)[1:3]), h, seen)


def _fingerprint(lift, start, duration, dt, side, capsize_angle, stop, sea=(None, "mean"),
                 first_failure: float = 0.0) -> dict[str, str]:
    """SHA-256 of everything that determines a sweep's outcomes, part by part (so that a
    mismatch can say what differs): every argument of the lift with all its force models,
    the start state, the run and sweep settings, the sea (waves and wave_phase), the
    package version."""
    import hashlib

    from .. import __version__

    parts = dict(lift._arguments())
    parts.update(start=(start.vector, start.extra, start.time),
                 settings=dict(duration=duration, dt=dt, side=side, capsize_angle=capsize_angle, stop=stop,
                               **({"first_failure": first_failure} if first_failure else {})),
                 waves=dict(waves=sea[0], wave_phase=sea[1]), version=__version__,
                 **({"wind": sea[2]} if len(sea) > 2 and sea[2] is not None else {}))
    out = {}
    for name, value in parts.items():
        h = hashlib.sha256()
        _digest(value, h)
        out[name] = h.hexdigest()
    return out


def _load_results(results_file, key: dict[str, str], delays: np.ndarray, chunk_size: int):
    """The saved outcomes and done-flags of a results file of this sweep; a file of
    another sweep, a corrupt or a foreign file is refused, naming what differs."""
    import json
    import zipfile

    try:
        with np.load(results_file, allow_pickle=False) as saved:
            stored = json.loads(str(saved["fingerprint"]))
            file_delays, file_chunk = saved["delays"], int(saved["chunk_size"])
            cols, done = saved["outcomes"].copy(), saved["done"].copy()
            # the outcome columns' names (a file without them has this order)
            columns = tuple(str(c) for c in saved["columns"]) if "columns" in saved.files else OUTCOME_FIELDS
    except (OSError, ValueError, KeyError, zipfile.BadZipFile, json.JSONDecodeError, TypeError) as exc:
        raise InputError(f"results file {results_file} is not a lossofload sweep results file or is corrupt "
                         f"({type(exc).__name__}: {exc}): remove it or choose another file") from None
    if not isinstance(stored, dict):
        raise InputError(f"results file {results_file} was written by an older lossofload (no fingerprint of "
                         "its parts): remove it or choose another file")
    differ = sorted(k for k in set(stored) | set(key) if stored.get(k) != key.get(k))
    if not np.array_equal(file_delays, delays):
        differ.append("delays")
    if file_chunk != chunk_size:
        differ.append(f"chunk_size ({file_chunk} in the file)")
    if columns != OUTCOME_FIELDS:
        differ.append("the outcome columns")
    if differ:
        raise InputError(f"results file {results_file} belongs to another sweep: {', '.join(differ)} differ; "
                         "remove it or choose another file")
    if cols.shape != (delays.size, len(OUTCOME_FIELDS)):
        raise InputError(f"results file {results_file} holds outcomes of shape {cols.shape}, expected "
                         f"{(delays.size, len(OUTCOME_FIELDS))}: remove it or choose another file")
    return cols, done


def _run_chunks(lift, start, delays, duration, dt, side, capsize_angle, stop, *, executor, chunk_size,
                results_file, progress, sea=(None, "mean"), first_failure: float = 0.0) -> np.ndarray:
    """Chunks of delays, locally or on a Dask client; completed chunks are kept in
    ``results_file`` (an .npz) so that an interrupted sweep resumes where it stopped."""
    n = delays.size
    chunk_size = max(1, int(chunk_size))
    bounds = [(i, min(i + chunk_size, n)) for i in range(0, n, chunk_size)]
    cols = np.full((n, len(OUTCOME_FIELDS)), np.nan)
    done = np.zeros(len(bounds), bool)
    key = _fingerprint(lift, start, duration, dt, side, capsize_angle, stop, sea, first_failure)
    if results_file is not None and Path(results_file).exists():
        cols, done = _load_results(results_file, key, delays, chunk_size)

    def save():
        if results_file is not None:
            import json

            tmp = Path(str(results_file) + ".tmp.npz")
            np.savez(tmp, fingerprint=json.dumps(key, sort_keys=True), delays=delays, chunk_size=chunk_size,
                     outcomes=cols, columns=np.array(OUTCOME_FIELDS), done=done)
            tmp.replace(results_file)

    todo = [k for k in range(len(bounds)) if not done[k]]
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=n, initial=n - sum(bounds[k][1] - bounds[k][0] for k in todo), unit="run",
                   desc="delay sweep")

    def finish(k, result):
        i, j = bounds[k]
        cols[i:j] = result
        done[k] = True
        save()
        if bar is not None:
            bar.update(j - i)

    try:
        if executor is None:
            for k in todo:
                i, j = bounds[k]
                finish(k, _sweep_chunk(lift, start, delays[i:j], duration, dt, side, capsize_angle, stop, sea,
                                       first_failure))
        else:
            from distributed import as_completed

            futures = {executor.submit(_sweep_chunk, lift, start, delays[bounds[k][0]:bounds[k][1]], duration, dt,
                                       side, capsize_angle, stop, sea, first_failure, pure=False, retries=3): k
                       for k in todo}
            for future in as_completed(futures):
                finish(futures[future], future.result())
    finally:
        if bar is not None:
            bar.close()
    return cols


def part_results(sweep_kw: dict, part: str) -> dict:
    """``sweep_kw`` for one of a study's many sweeps: its ``results_file`` (if any) becomes
    ``<stem>.<part><suffix>``, one file per sweep, so that every one resumes on its own
    (a study of many sweeps would otherwise find another sweep's file)."""
    if sweep_kw.get("results_file") is None:
        return sweep_kw
    path = Path(sweep_kw["results_file"])
    return dict(sweep_kw, results_file=path.with_name(f"{path.stem}.{part}{path.suffix or '.npz'}"))


# The two functions below are the module-internal API of lossofload.studies (the sweeps
# here and monte_carlo.py): public names so that the studies share them, not exported.


def holding_start(lift: TandemLift, initial: State | None, first_failure: float = 0.0) -> State:
    """The start of a study's runs: ``initial``, or the lift's static start (on both
    ropes, a ``Phase.TANDEM`` state, where the first rope fails later than the start);
    a state after the second failure (free) is refused."""
    if initial is None:
        return tandem_start(lift) if first_failure > 0 else lift.static_state()
    start = initial
    if not isinstance(start, State) or start.phase is Phase.FREE:
        raise InputError("initial must be a State before the second failure (coupled, or hanging with elastic "
                         "ropes), or None for the static start")
    return start


#: The early stop's attribute of a sweep in waves: off, and why.
WAVES_STOP_OFF = "off: waves do work the bound does not cover"
#: The early stop's attribute of a sweep in wind: off, and why.
WIND_STOP_OFF = "off: wind does work the bound does not cover"

#: Above this margin the early stop says that it keeps one (its runs stop later).
MARGIN_NOTE = 0.05


def early_stop_lift(lift: TandemLift, early_stop: bool, capsize_angle: float, dt: float) -> tuple[TandemLift, bool]:
    """The lift to run and whether its runs may stop early: asked for, and the lift's
    energy can be bounded (else a warning names the force model that cannot, and the
    runs go to the end). A radiation model without its storage function gets it here
    (once per model: `RadiationModel.storage_function`), and the lift is rebuilt with it
    (the same physics, bit for bit).

    Where the runs may stop early, a warning says when the ship's early-stop margin
    (lol-core ``Barrier::margin``: 40 times the energy error of a probe run of the ship
    alone, at least ``_core.STOP_MARGIN``) exceeds MARGIN_NOTE: a table whose potential
    is interpolated apart from its wrench (a coarse grid) makes the runs stop later, or
    not at all. The outcomes stay those of full runs. The barrier it builds is kept by
    ``lift._system`` for the runs that follow."""
    from ..radiation.model import RadiationModel

    if not isinstance(early_stop, (bool, np.bool_)):
        raise InputError(f"early_stop must be True or False, got {early_stop!r}")
    if not early_stop:
        return lift, False
    model = lift.radiation
    if isinstance(model, RadiationModel) and model.storage is None:
        try:
            model.storage_function()
        except InputError as exc:
            warnings.warn(f"early_stop: {exc}; the runs go to the end of the duration", RuntimeWarning, stacklevel=3)
            return lift, False
        lift = lift.replace(radiation=model)
    blocker = lift._system.early_stop_blocker()
    if blocker is not None:
        warnings.warn(f"early_stop: {blocker}; the runs go to the end of the duration", RuntimeWarning, stacklevel=3)
        return lift, False
    margin, error = lift._system.early_stop_margin(roll_sign(lift), float(capsize_angle), float(dt))
    if margin > MARGIN_NOTE:
        what = ("no run stops early" if margin >= 1.0
                else f"the early stop keeps a margin of {margin:.0%} below the floor")
        why = (f"the ship's energy drifted by {error:.2%} in a probe run of the ship alone (the hydrostatic table's "
               "potential interpolated apart from its wrench)") if np.isfinite(error) else "its probe run could not run"
        warnings.warn(f"early_stop: {what}, as {why}; the outcomes are those of full runs, the runs only go on longer. "
                      "A finer table (HydrostaticTable.from_hull with more heel, trim and heave nodes) tightens it",
                      RuntimeWarning, stacklevel=3)
    return lift, True


def sweep_breaking_load(lift: TandemLift, breaking_loads, duration: float, dt: float, *, delay: float | None = None,
                        initial: State | None = None, capsize_angle: float = np.pi / 2,
                        early_stop: bool = True, wind=None, first_failure: float = 0.0) -> xr.Dataset:
    """Outcome of the loss of load for each breaking load [N] of the remaining rope.

    Each run fails where the remaining rope's tension first exceeds its breaking load
    (for the rope's ``breaking_duration``; checked at step ends, so to one step ``dt``),
    or at ``delay`` [s] if that comes first (``None``: only by tension); a breaking
    load ``None`` (or NaN) never breaks it; one number is one run. The failure time is an outcome
    (``failure_time``), with ``roll_max`` and the rest as in :func:`sweep_delay`. Runs
    are independent, in parallel threads, each the same, bit for bit, as ``simulate``
    of ``lift.replace(ropes=...)`` with that breaking load. ``wind``: the runs' wind, as
    in ``simulate``; the early stop is then off (attribute ``early_stop``: "off: wind
    does work the bound does not cover"). ``first_failure`` [s]: when the first rope
    fails (as in ``simulate``; the load on both ropes before, the breaking load applies
    from then on, ``delay`` counts from it); times are from the start.
    """
    if not isinstance(lift, TandemLift):
        raise InputError(f"lift must be a TandemLift, got {type(lift).__name__}")
    single = isinstance(breaking_loads, (str, bytes)) or not isinstance(breaking_loads, Iterable)
    items = [breaking_loads] if single else list(breaking_loads)
    if not items:
        raise InputError("breaking_loads is empty")
    # None (or NaN) is a rope that tension never breaks
    loads = np.array([np.nan if b is None else as_float("breaking_loads" if single else f"breaking_loads[{i}]", b)
                      for i, b in enumerate(items)], dtype=float)
    if delay is not None:
        delay = as_float("delay", delay)
    duration, dt = as_float("duration", duration), as_float("dt", dt)
    capsize_angle = as_float("capsize_angle", capsize_angle)
    t1 = first_failure_time(first_failure)
    start = holding_start(lift, initial, t1)
    side = roll_sign(lift)
    run = run_system(lift, wind=wind)  # its inputs checked before any run
    if wind is None:
        lift, stop = early_stop_lift(lift, early_stop, capsize_angle, dt)
        run = run_system(lift)
    else:
        if not isinstance(early_stop, (bool, np.bool_)):
            raise InputError(f"early_stop must be True or False, got {early_stop!r}")
        stop = False
    out = run.system.sweep_breaking_loads(start.phase.value, start.vector, run.extra(start), start.time,
                                            [None if np.isnan(b) else float(b) for b in loads],
                                            [second_failure(delay, t1)] * loads.size, float(duration), float(dt),
                                            side, capsize_angle, stop, first_failure=t1)
    ds = xr.Dataset(outcome_variables(outcome_columns(out), "breaking_load", capsize_angle),
                    coords={"breaking_load": ("breaking_load", loads)},
                    attrs={"dt": float(dt), "duration": float(duration), "capsize_angle": capsize_angle,
                           "delay": np.nan if delay is None else delay,
                           "early_stop": int(stop) if wind is None else WIND_STOP_OFF,
                           "first_failure_time": t1,
                           "roll_sign": side, "wind": "" if wind is None else repr(wind),
                           "conventions": "docs/conventions.md"})
    return describe(ds)


def sweep_delay(lift: TandemLift, delays: float | Sequence[float] | np.ndarray, duration: float, dt: float, *,
                initial: State | None = None, capsize_angle: float = np.pi / 2, early_stop: bool = True,
                executor=None, chunk_size: int | None = None,
                results_file=None, progress: bool = False, waves=None, wave_phase: str = "mean",
                wind=None, first_failure: float = 0.0) -> xr.Dataset:
    """Outcome of the loss of load for each delay time [s].

    ``delays``: a sequence of delays, or one number (one delay: the Dataset is then on a
    ``delay`` of length 1). Returns a Dataset on ``delay`` with ``roll_max`` (phi_max: the largest roll away
    from the load side, clipped at ``capsize_angle``), ``time_of_roll_max``, ``failed``
    (a delay at or beyond the end of the run means the rope does not fail within it),
    ``roll_at_delay`` (phi(td)), ``rope_tension_at_delay``, ``capsized``,
    ``peak_rope_tension`` and ``end_time``.

    ``early_stop``: after the second failure a run stops once it has capsized, or once
    its energy proves that no later roll reaches its running maximum nor capsizes: the
    ship's kinetic and potential energy plus the energy held in the radiation states
    (the model's storage function, `RadiationModel.storage_function`) can only
    decrease, and once it is below the least potential energy at the running maximum
    roll (heave and pitch free), less a margin, the roll stays below it (lol-core
    ``early_stop.rs``). The margin covers the table's potential being interpolated apart
    from its wrench: 40 times the energy error of a probe run of the ship alone, at
    least 1.3 % (a warning says when a coarse table makes it large). So the
    outcomes are those of full runs (``end_time`` aside). A lift whose energy cannot be
    bounded (convolution radiation, a radiation model without its storage function, a
    table without its potential) runs to the end, with a warning. A radiation model
    without its storage function gets it at the first such sweep (a Riccati solve,
    about 15 s for the demo's 518 real states; then kept with the model).

    Execution: by default one lol-core call (the coupled phase once, the branches over
    threads). ``executor``: a ``dask.distributed.Client``; the delays go out in chunks
    of ``chunk_size`` (each chunk repeats the coupled phase), a chunk lost with its
    worker is run again. ``results_file`` (.npz) keeps completed chunks: an interrupted
    sweep called again with the same file resumes. Its folder must exist and be writable
    (checked before any run). ``progress`` shows a tqdm bar.
    Outcomes are the same, bit for bit, whatever the executor, chunking or threads.

    ``waves``, ``wave_phase``: the runs' sea, as in ``simulate`` (every branch in the
    trunk's sea: one clock, the first failure at t = 0). The waves do work on the ship
    that the early stop's energy bound does not cover, so with waves the runs go to the
    end (attribute ``early_stop``: "off: waves do work the bound does not cover").
    ``wind``: the runs' wind (:class:`lossofload.Wind`), as in ``simulate``; it does work
    the bound does not cover either (``early_stop``: "off: wind does work the bound does
    not cover").

    ``first_failure`` [s]: when the first rope fails (default 0, at the start); before it
    the load rides on both ropes (as in ``simulate``). The trunk runs the two-rope phase
    to it, fails the first rope, and every delay branches off ``delay`` after it. Times
    of the outcomes (``time_of_roll_max``, ``failure_time``, ``end_time``) are from the
    start; ``roll_max`` is over the whole run, the two-rope phase included.
    """
    if not isinstance(lift, TandemLift):
        raise InputError(f"lift must be a TandemLift, got {type(lift).__name__}")
    delay_values = delay_times(delays)
    duration, dt = as_float("duration", duration), as_float("dt", dt)
    capsize_angle = as_float("capsize_angle", capsize_angle)
    if results_file is not None:
        results_file = writable_file("results_file", results_file)
    if chunk_size is not None:
        chunk_size = whole_number("chunk_size", chunk_size, minimum=1)
    t1 = first_failure_time(first_failure)
    start = holding_start(lift, initial, t1)
    side = roll_sign(lift)
    sea = (waves, wave_phase) if wind is None else (waves, wave_phase, wind)
    run_system(lift, *sea)  # its inputs checked before any run
    if waves is None and wind is None:
        lift, stop = early_stop_lift(lift, early_stop, capsize_angle, dt)
    else:
        if not isinstance(early_stop, (bool, np.bool_)):
            raise InputError(f"early_stop must be True or False, got {early_stop!r}")
        stop = False
    if executor is None and results_file is None and not progress and chunk_size is None:
        cols = _sweep_chunk(lift, start, delay_values, duration, dt, side, capsize_angle, stop, sea, t1)
    else:
        chunk = chunk_size if chunk_size is not None else max(1, min(256, delay_values.size // 16 or 1))
        cols = _run_chunks(lift, start, delay_values, duration, dt, side, capsize_angle, stop, executor=executor,
                           chunk_size=chunk, results_file=results_file, progress=progress, sea=sea,
                           first_failure=t1)
    d = xr.Variable("delay", delay_values)
    ds = xr.Dataset(
        outcome_variables(cols, "delay", capsize_angle),
        coords={"delay": d},
        attrs={"dt": dt, "duration": duration, "capsize_angle": capsize_angle,
               "early_stop": int(stop) if waves is None and wind is None else (
                   WAVES_STOP_OFF if waves is not None else WIND_STOP_OFF), "roll_sign": side,
               "waves": "" if waves is None else repr(waves), "wave_phase": "" if waves is None else wave_phase,
               "wind": "" if wind is None else repr(wind),
               "first_failure_time": t1, "conventions": "docs/conventions.md"},
    )
    return describe(ds)
