"""Delay-time sweeps (dissertation Figs. 4.1, 4.2), locally, in chunks or on Dask.

The coupled phase before the second failure is the same for every delay: lol-core
integrates it once and branches each run off it at its delay, then runs the branches
in parallel threads. Each outcome equals that of a full ``simulate`` with that delay.
"""
from __future__ import annotations

from pathlib import Path
from typing import Sequence

import numpy as np
import xarray as xr

from .._validate import finite_scalar
from ..model.lift import TandemLift
from ..model.state import State


_OUTCOME = ("roll_max", "time_of_roll_max", "roll_at_delay", "capsized", "peak_rope_tension", "end_time")


def _sweep_chunk(lift: TandemLift, start: State, delays: np.ndarray, duration: float, dt: float, side: float,
                 capsize_angle: float, stop) -> np.ndarray:
    """Outcomes (k, 6) of one chunk of delays: one branched lol-core sweep. A top-level
    function so that it pickles for Dask workers."""
    out = lift._system.sweep_delays(start.vector, start.extra, start.time, [float(d) for d in delays],
                                    float(duration), float(dt), side, capsize_angle, stop)
    return np.array(out, dtype=float).reshape(-1, 6)


def _fingerprint(lift, start, duration, dt, side, capsize_angle, stop) -> str:
    import hashlib
    import pickle

    blob = pickle.dumps((repr(lift), start.vector.tobytes(), start.extra.tobytes(), start.time, duration, dt, side,
                         capsize_angle, stop))
    return hashlib.sha256(blob).hexdigest()


def _run_chunks(lift, start, delays, duration, dt, side, capsize_angle, stop, *, executor, chunk_size,
                results_file, progress) -> np.ndarray:
    """Chunks of delays, locally or on a Dask client; completed chunks are kept in
    ``results_file`` (an .npz) so that an interrupted sweep resumes where it stopped."""
    n = delays.size
    chunk_size = max(1, int(chunk_size))
    bounds = [(i, min(i + chunk_size, n)) for i in range(0, n, chunk_size)]
    cols = np.full((n, 6), np.nan)
    done = np.zeros(len(bounds), bool)
    key = _fingerprint(lift, start, duration, dt, side, capsize_angle, stop)
    if results_file is not None and Path(results_file).exists():
        saved = np.load(results_file, allow_pickle=False)
        if str(saved["fingerprint"]) != key or not np.array_equal(saved["delays"], delays) \
                or int(saved["chunk_size"]) != chunk_size:
            raise ValueError(f"results file {results_file} belongs to another sweep (case, delays or chunk size "
                             "differ): remove it or choose another file")
        cols, done = saved["outcomes"].copy(), saved["done"].copy()

    def save():
        if results_file is not None:
            tmp = Path(str(results_file) + ".tmp.npz")
            np.savez(tmp, fingerprint=key, delays=delays, chunk_size=chunk_size, outcomes=cols, done=done)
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
                finish(k, _sweep_chunk(lift, start, delays[i:j], duration, dt, side, capsize_angle, stop))
        else:
            from distributed import as_completed

            futures = {executor.submit(_sweep_chunk, lift, start, delays[bounds[k][0]:bounds[k][1]], duration, dt,
                                       side, capsize_angle, stop, pure=False, retries=3): k for k in todo}
            for future in as_completed(futures):
                finish(futures[future], future.result())
    finally:
        if bar is not None:
            bar.close()
    return cols


def sweep_delay(lift: TandemLift, delays: Sequence[float], duration: float, dt: float, *, initial: State | None = None,
                capsize_angle: float = np.pi / 2, early_stop: bool = True, stop_fraction: float = 0.25,
                stop_peaks: int = 2, executor=None, chunk_size: int | None = None, results_file=None,
                progress: bool = False) -> xr.Dataset:
    """Outcome of the loss of load for each delay time [s].

    Returns a Dataset on ``delay`` with ``roll_max`` (phi_max: the largest roll away
    from the load side, clipped at ``capsize_angle``), ``time_of_roll_max``,
    ``roll_at_delay`` (phi(td)), ``capsized``, ``peak_rope_tension`` and ``end_time``.

    ``early_stop``: a run stops once it has capsized, or once ``stop_peaks`` successive
    roll maxima after its running maximum stay below it by more than ``stop_fraction``
    of the roll range since the failure (damped roll has peaked). This never changes
    ``roll_max`` on the cases tested; switch it off to be sure.

    Execution: by default one lol-core call (the coupled phase once, the branches over
    threads). ``executor``: a ``dask.distributed.Client``; the delays go out in chunks
    of ``chunk_size`` (each chunk repeats the coupled phase), a chunk lost with its
    worker is run again. ``results_file`` (.npz) keeps completed chunks: an interrupted
    sweep called again with the same file resumes. ``progress`` shows a tqdm bar.
    Outcomes are the same, bit for bit, whatever the executor, chunking or threads.
    """
    if not isinstance(lift, TandemLift):
        raise ValueError(f"lift must be a TandemLift, got {type(lift).__name__}")
    delays = np.array([finite_scalar("delays", d, nonnegative=True) for d in delays], dtype=float)
    if delays.size == 0:
        raise ValueError("delays is empty")
    capsize_angle = finite_scalar("capsize_angle", capsize_angle, positive=True)
    start = lift.static_state() if initial is None else initial
    if start.phase != "coupled":
        raise ValueError("initial must be a coupled state (before the second failure)")
    side = 1.0 if np.mean(lift.crane_tips[:, 1]) >= 0 else -1.0
    stop = (float(stop_fraction), int(stop_peaks)) if early_stop else None
    duration, dt = float(duration), float(dt)
    if executor is None and results_file is None and not progress and chunk_size is None:
        cols = _sweep_chunk(lift, start, delays, duration, dt, side, capsize_angle, stop)
    else:
        chunk = chunk_size if chunk_size is not None else max(1, min(256, delays.size // 16 or 1))
        cols = _run_chunks(lift, start, delays, duration, dt, side, capsize_angle, stop, executor=executor,
                           chunk_size=chunk, results_file=results_file, progress=progress)
    d = xr.Variable("delay", delays, {"units": "s"})
    ds = xr.Dataset(
        {
            "roll_max": ("delay", cols[:, 0], {"units": "rad", "description":
                         "largest roll away from the load side (phi_max), clipped at the capsize angle"}),
            "time_of_roll_max": ("delay", cols[:, 1], {"units": "s"}),
            "roll_at_delay": ("delay", cols[:, 2], {"units": "rad", "description": "roll at the second failure, phi(td)"}),
            "capsized": ("delay", cols[:, 3].astype(bool), {"description": f"|roll| reached {np.degrees(capsize_angle):g} deg"}),
            "peak_rope_tension": ("delay", cols[:, 4], {"units": "N"}),
            "end_time": ("delay", cols[:, 5], {"units": "s", "description": "end of the run (early stop or duration)"}),
        },
        coords={"delay": d},
        attrs={"dt": dt, "duration": duration, "capsize_angle": capsize_angle,
               "early_stop": int(early_stop), "roll_sign": side, "conventions": "docs/conventions.md"},
    )
    return ds
