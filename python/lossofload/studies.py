"""Studies over many runs: delay-time sweeps (dissertation Figs. 4.1, 4.2).

The coupled phase before the second failure is the same for every delay: lol-core
integrates it once and branches each run off it at its delay, then runs the branches
in parallel threads. Each outcome equals that of a full ``simulate`` with that delay.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Sequence

import numpy as np
import xarray as xr

from ._validate import finite_scalar
from .lift import State, TandemLift, load_cog_plan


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


def compare_configurations(lift: TandemLift, hook_lengths: Sequence[float], yaws: Sequence[float],
                           delays: Sequence[float], duration: float, dt: float, **sweep_kw) -> xr.Dataset:
    """Lifting configurations side by side (Fig. 4.5): configuration i has suspended
    length ``hook_lengths[i]`` [m] and load yaw ``yaws[i]`` [rad] (:func:`load_yaw`),
    tip height and load COG plan position those of ``lift`` (as in
    :func:`sweep_configurations`). For each: the roll of the coupled phase (the second
    rope never fails, ``duration`` long) and the delay sweep over ``delays``.

    Returns a Dataset on ``configuration`` with ``coupled_roll`` (configuration, time), and
    ``roll_max``, ``roll_at_delay``, ``capsized`` (configuration, delay)."""
    hook_lengths = np.array([finite_scalar("hook_lengths", h, positive=True) for h in hook_lengths])
    yaws = np.array([finite_scalar("yaws", y) for y in yaws])
    if hook_lengths.size != yaws.size or hook_lengths.size == 0:
        raise ValueError(f"hook_lengths and yaws are pairs: got {hook_lengths.size} lengths and {yaws.size} yaws")
    from .simulation import simulate

    rolls, sweeps = [], []
    for length, yaw in zip(hook_lengths, yaws):
        config = lift.replace(crane_tips=configuration_tips(lift, yaw), hook_length=length)
        coupled = simulate(config, None, duration, dt)
        rolls.append(coupled.ship_attitude.sel(angle="roll").values)
        sweeps.append(sweep_delay(config, delays, duration, dt, **sweep_kw))
    labels = [f"l = {h:g} m, e0 = {np.degrees(y):g} deg" for h, y in zip(hook_lengths, yaws)]
    sw = xr.concat(sweeps, dim="configuration")
    return xr.Dataset(
        {"coupled_roll": (("configuration", "time"), np.array(rolls), {"units": "rad", "description":
                  "roll of the coupled phase (second rope intact)"}),
         "roll_max": sw.roll_max, "roll_at_delay": sw.roll_at_delay, "capsized": sw.capsized},
        coords={"configuration": ("configuration", labels),
                "hook_length": ("configuration", hook_lengths, {"units": "m"}),
                "yaw": ("configuration", yaws, {"units": "rad", "description": "load yaw e0"}),
                "time": ("time", coupled.time.values, {"units": "s"}),
                "delay": sw.delay},
        attrs={"dt": dt, "duration": duration, "conventions": "docs/conventions.md"})


def load_yaw(crane_tips) -> float:
    """The lifting configuration's load yaw e0 [rad] (Section 4.3): the plan angle of the
    vector from the first-failing crane tip to the remaining one, from the ship's x axis
    towards port. With the cranes to port, e0 in (0, pi) means the inboard crane fails
    first (e0 = 90 deg: tips abreast, inboard first)."""
    d = np.asarray(crane_tips, float)[1] - np.asarray(crane_tips, float)[0]
    return float(np.arctan2(d[1], d[0]) % (2 * np.pi))


def configuration_tips(lift: TandemLift, yaw: float) -> np.ndarray:
    """Crane tips for load yaw ``yaw`` [rad] with the tip height and the load COG's plan
    position of ``lift`` kept (both ropes vertical, ship upright): the tips turn about
    the vertical through the load COG."""
    tips, eyes = lift.crane_tips, lift.eyes
    if abs(tips[0, 2] - tips[1, 2]) > 1e-9 or abs(eyes[0, 2] - eyes[1, 2]) > 1e-9:
        raise ValueError("configuration maps need both crane tips at one height and both eyes at one height")
    cog = load_cog_plan(tips, eyes)  # load COG in plan, ship axes
    turn = yaw - load_yaw(tips)
    c, s = np.cos(turn), np.sin(turn)
    rot = np.array([[c, -s], [s, c]])
    out = tips.copy()
    out[:, :2] = cog + (tips[:, :2] - cog) @ rot.T
    return out


def sweep_configurations(lift: TandemLift, hook_lengths: Sequence[float], yaws: Sequence[float],
                         delays: Sequence[float], duration: float, dt: float, **sweep_kw) -> xr.Dataset:
    """The crane-configuration map of Section 4.3 (Fig. 4.4): for each suspended length
    [m] and load yaw e0 [rad] (:func:`load_yaw`), the highest phi_max over ``delays``
    (a delay sweep with branching per configuration). Tip height and the load COG's
    plan position stay those of ``lift``."""
    hook_lengths = np.array([finite_scalar("hook_lengths", h, positive=True) for h in hook_lengths])
    yaws = np.array([finite_scalar("yaws", y) for y in yaws])
    shape = (hook_lengths.size, yaws.size)
    roll_max, capsized, worst_delay = np.zeros(shape), np.zeros(shape, bool), np.zeros(shape)
    for i, length in enumerate(hook_lengths):
        for j, yaw in enumerate(yaws):
            config = lift.replace(crane_tips=configuration_tips(lift, yaw), hook_length=length)
            sw = sweep_delay(config, delays, duration, dt, **sweep_kw)
            k = int(np.argmax(sw.roll_max.values))
            roll_max[i, j], worst_delay[i, j] = sw.roll_max.values[k], sw.delay.values[k]
            capsized[i, j] = bool(sw.capsized.any())
    return xr.Dataset(
        {"roll_max": (("hook_length", "yaw"), roll_max, {"units": "rad", "description":
                      "highest phi_max over the delays"}),
         "delay_of_roll_max": (("hook_length", "yaw"), worst_delay, {"units": "s"}),
         "capsized": (("hook_length", "yaw"), capsized, {"description": "capsized for some delay"})},
        coords={"hook_length": ("hook_length", hook_lengths, {"units": "m"}),
                "yaw": ("yaw", yaws, {"units": "rad", "description": "load yaw e0 (studies.load_yaw)"})},
        attrs={"delays": np.asarray(delays, float), "dt": float(dt), "duration": float(duration)})


def _sample_configurations(lift, delays, drawn, duration, dt, **sweep_kw) -> xr.Dataset:
    """One configuration per sample: each its own one-delay sweep, run on a thread pool
    (lol-core releases the GIL), in sample order."""
    from concurrent.futures import ThreadPoolExecutor

    def one(k):
        changes = {}
        if "hook_length" in drawn:
            changes["hook_length"] = float(drawn["hook_length"][k])
        if "yaw" in drawn:
            changes["crane_tips"] = configuration_tips(lift, float(drawn["yaw"][k]))
        return sweep_delay(lift.replace(**changes), [delays[k]], duration, dt, **sweep_kw)

    with ThreadPoolExecutor(max_workers=os.cpu_count() or 1) as pool:
        parts = list(pool.map(one, range(len(delays))))
    return xr.concat(parts, dim="delay")


def _binomial_interval(k: np.ndarray, n: int, confidence: float) -> tuple[np.ndarray, np.ndarray]:
    """Clopper-Pearson (exact) interval of a binomial proportion."""
    from scipy.stats import beta

    a = 1.0 - confidence
    lo = np.where(k > 0, beta.ppf(a / 2, k, n - k + 1), 0.0)
    hi = np.where(k < n, beta.ppf(1 - a / 2, k + 1, n - k), 1.0)
    return lo, hi


def monte_carlo(lift: TandemLift, delay_distribution, n: int, seed: int, duration: float, dt: float, *,
                roll_levels=None, confidence: float = 0.95, inputs: dict | None = None, **sweep_kw) -> xr.Dataset:
    """Monte Carlo over the timing of the second failure (and other inputs).

    ``delay_distribution`` is a frozen scipy.stats distribution of the delay [s]; ``n``
    samples are drawn with ``numpy.random.default_rng(seed)`` (reproducible, and the
    outcomes do not depend on the number of threads). ``inputs`` optionally maps
    ``"hook_length"`` [m] and/or ``"yaw"`` (load yaw e0 [rad], :func:`load_yaw`) to
    frozen distributions, drawn after the delays in that order; each sample is then its
    own configuration (no shared coupled phase). Returns the samples on dimension
    ``sample`` and, on ``roll_level`` [rad], the exceedance probability
    P(phi_max > level) with its Clopper-Pearson ``confidence`` interval, and the capsize
    probability with its interval.
    """
    n = int(n)
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    if not hasattr(delay_distribution, "rvs"):
        raise ValueError("delay_distribution must be a frozen scipy.stats distribution (with .rvs)")
    inputs = dict(inputs or {})
    unknown = set(inputs) - {"hook_length", "yaw"}
    if unknown:
        raise ValueError(f"inputs can be 'hook_length' and 'yaw', got {sorted(unknown)}")
    rng = np.random.default_rng(seed)
    delays = np.asarray(delay_distribution.rvs(size=n, random_state=rng), float)
    if np.any(~np.isfinite(delays)) or np.any(delays < 0):
        raise ValueError("delay_distribution gave negative or non-finite delays: truncate it at 0 "
                         "(e.g. scipy.stats.truncnorm)")
    drawn = {}
    for name in ("hook_length", "yaw"):
        if name in inputs:
            drawn[name] = np.asarray(inputs[name].rvs(size=n, random_state=rng), float)
    if "hook_length" in drawn and np.any(~(drawn["hook_length"] > 0)):
        raise ValueError("the hook_length distribution gave non-positive lengths: truncate it")
    if drawn:
        sw = _sample_configurations(lift, delays, drawn, duration, dt, **sweep_kw)
    else:
        sw = sweep_delay(lift, delays, duration, dt, **sweep_kw)
    roll = sw.roll_max.values
    levels = np.radians(np.arange(0.0, 91.0, 1.0)) if roll_levels is None else np.asarray(roll_levels, float)
    k = (roll[None, :] > levels[:, None]).sum(axis=1)
    lo, hi = _binomial_interval(k, n, confidence)
    kc = int(sw.capsized.values.sum())
    clo, chi = _binomial_interval(np.array(kc), n, confidence)
    extra = {name: ("sample", values, {"units": "m" if name == "hook_length" else "rad"})
             for name, values in drawn.items()}
    ds = xr.Dataset(
        {"delay": ("sample", delays, {"units": "s"}), **extra,
         "roll_max": ("sample", roll, {"units": "rad"}),
         "capsized": ("sample", sw.capsized.values),
         "exceedance": ("roll_level", k / n, {"description": "P(phi_max > roll_level)"}),
         "exceedance_lower": ("roll_level", lo), "exceedance_upper": ("roll_level", hi),
         "capsize_probability": ((), kc / n),
         "capsize_probability_lower": ((), float(clo)), "capsize_probability_upper": ((), float(chi))},
        coords={"sample": np.arange(n), "roll_level": ("roll_level", levels, {"units": "rad"})},
        attrs={"seed": int(seed), "n": n, "confidence": float(confidence), "distribution": repr(delay_distribution),
               "dt": float(dt), "duration": float(duration)})
    return ds


def _static_loads(lift: TandemLift):
    """Crane-tip loads of the static start (hull coordinates, N down) and its heel, trim."""
    from .rotations import tait_bryan_angles

    x = lift.static_state().vector
    roll, pitch, _ = tait_bryan_angles(x[3:7])
    loads = [(lift.ship.cog + tip, t) for tip, t in zip(lift.crane_tips, lift.static_rope_tensions)]
    return loads, float(roll), float(pitch)


def _gm(lift: TandemLift) -> float:
    """Transverse metacentric height [m] of ship and load at the static start, with free
    sinkage and trim (the seed's "GM, free trim"): the roll stiffness about the ship
    COG with heave and pitch free (Schur complement of the 3x3 hydrostatic stiffness),
    minus the upsetting moment of the suspended load, whose weight acts at the crane
    tips, over the total weight. For an upright ship this is KM - KG with the load's
    weight at the tip height."""
    from .hydrostatic_table import HydrostaticTable
    from .linear import LinearHydrostatics

    h = lift.hydrostatics
    weight = (lift.ship.mass + lift.load.mass) * lift.gravity
    upsetting = float(np.dot(lift.static_rope_tensions, lift.crane_tips[:, 2]))
    if isinstance(h, LinearHydrostatics):
        k = np.asarray(h.stiffness, float)
    elif isinstance(h, HydrostaticTable):
        from .equilibrium import linearize

        loads, heel, trim = _static_loads(lift)
        k = np.asarray(linearize(h, lift.ship.mass, lift.ship.cog, loads, heel=heel, trim=trim)[0], float)
    else:
        raise ValueError(f"cannot compute GM for hydrostatics {type(h).__name__}")
    free = [0, 2]  # heave and pitch
    k44 = k[1, 1] - k[1, free] @ np.linalg.solve(k[np.ix_(free, free)], k[free, 1])
    return float((k44 - upsetting) / weight)


def _linear_twin(lift: TandemLift) -> TandemLift:
    from .linear import LinearHydrostatics

    loads, heel, trim = _static_loads(lift)
    lin = LinearHydrostatics.from_hull(lift.hydrostatics, lift.ship.mass, lift.ship.cog, loads, heel=heel, trim=trim)
    return lift.replace(hydrostatics=lin)


def gm_threshold(make_lift, kgs: Sequence[float], delays: Sequence[float], duration: float, dt: float, *,
                 tolerance: float = 0.01, linear: bool = True, **sweep_kw) -> xr.Dataset:
    """Direct assessment of the required stability (Fig. 4.8).

    ``make_lift(kg)`` returns the TandemLift of the loading condition with the ship's
    COG at height ``kg`` [m] (hull coordinates) and hydrostatics from a
    :class:`~lossofload.HydrostaticTable`. For each KG of ``kgs`` the worst phi_max
    over ``delays`` is found (branched sweep), with GM from the hull's stiffness at the
    static start; then the capsizing threshold is bracketed between the highest
    non-capsizing and the lowest capsizing KG of the scan and bisected to
    ``tolerance`` [m] in KG: ``gm_cap`` is the GM there. With ``linear`` the same
    loading condition with its linearised hydrostatics (``LinearHydrostatics.from_hull``)
    is swept beside it: it shows no jump. The result is on dimension ``gm``, with
    ``kg`` as a coordinate beside it.
    """
    kgs = np.sort(np.array([finite_scalar("kgs", k) for k in kgs]))
    tolerance = finite_scalar("tolerance", tolerance, positive=True)

    def outcome(kg, lin=False):
        lift = make_lift(float(kg))
        if lin:
            lift = _linear_twin(lift)
        sw = sweep_delay(lift, delays, duration, dt, **sweep_kw)
        return float(sw.roll_max.max()), bool(sw.capsized.any()), _gm(lift), lift

    rows = [outcome(k) for k in kgs]
    roll = np.array([r[0] for r in rows])
    capsized = np.array([r[1] for r in rows])
    gm = np.array([r[2] for r in rows])
    data = {"roll_max": ("kg", roll, {"units": "rad", "description": "worst phi_max over the delays"}),
            "capsized": ("kg", capsized), "gm": ("kg", gm, {"units": "m"})}
    if linear:
        lin_rows = [outcome(k, lin=True) for k in kgs]
        data["roll_max_linear"] = ("kg", np.array([r[0] for r in lin_rows]), {
            "units": "rad", "description": "the same with linearised hydrostatics"})
        data["capsized_linear"] = ("kg", np.array([r[1] for r in lin_rows]))
    attrs = {"tolerance": tolerance, "kg_cap": np.nan, "gm_cap": np.nan, "dt": float(dt), "duration": float(duration)}
    safe = np.flatnonzero(~capsized)
    bad = np.flatnonzero(capsized)
    if safe.size and bad.size and bad.min() == safe.max() + 1:
        lo, hi = kgs[safe.max()], kgs[bad.min()]
        while hi - lo > tolerance:
            mid = 0.5 * (lo + hi)
            if outcome(mid)[1]:
                hi = mid
            else:
                lo = mid
        kg_cap = 0.5 * (lo + hi)
        attrs.update(kg_cap=kg_cap, gm_cap=_gm(make_lift(kg_cap)), kg_bracket=np.array([lo, hi]))
    elif safe.size and bad.size:
        attrs["note"] = "capsizing is not monotonic in KG over the scan: no single threshold"
    ds = xr.Dataset(data, coords={"kg": ("kg", kgs, {"units": "m", "description": "height of the ship COG"})},
                    attrs=attrs)
    # on dimension gm (GM with the load at the tips), KG beside it
    return ds.set_coords("gm").swap_dims(kg="gm")
