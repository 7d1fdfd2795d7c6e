"""Monte Carlo over the timing of the second failure (and the configuration), or over
the remaining rope's breaking load (the failure time then an outcome), with
Clopper-Pearson intervals of the exceedance and capsize probabilities.
"""
from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import xarray as xr

from .._validate import as_float, finite_scalar, finite_values, whole_number
from ..errors import InputError
from ..model.lift import TandemLift
from ..model.state import State
from ..results import describe
from .configurations import configuration_tips
from .sweep import (
    OUTCOME_FIELDS,
    WAVES_STOP_OFF,
    WIND_STOP_OFF,
    early_stop_lift,
    holding_start,
    outcome_columns,
    outcome_variables,
    roll_sign,
    sweep_delay,
)

#: The outcomes of the runs that a Monte Carlo does not report per sample (every other
#: outcome variable is, by its name in the sweep).
_RUN_ONLY = ("time_of_roll_max", "peak_rope_tension", "end_time")


def _sample_configurations(lift, delays, drawn, duration, dt, *, capsize_angle: float = np.pi / 2,
                           early_stop: bool = True) -> xr.Dataset:
    """One configuration per sample, each from its own static start: one lol-core call
    over threads (the force models shared, not copied), in sample order."""
    n = len(delays)
    lengths = np.asarray(drawn.get("hook_length", np.full(n, lift.hook_length)), float)
    tips = np.stack([configuration_tips(lift, float(y)) for y in drawn["yaw"]]) if "yaw" in drawn \
        else np.broadcast_to(lift.crane_tips, (n, 2, 3))
    side = roll_sign(lift)
    lift, stop = early_stop_lift(lift, early_stop, capsize_angle, dt)
    out = lift._system.sample_configurations(np.ascontiguousarray(tips, dtype=float), lengths,
                                             np.ascontiguousarray(delays, dtype=float), float(duration), float(dt),
                                             side, float(capsize_angle), stop)
    return xr.Dataset(outcome_variables(outcome_columns(out), "delay", capsize_angle),
                      coords={"delay": ("delay", np.asarray(delays, float))})


def _sample_breaking_loads(lift, delays, loads, duration, dt, *, initial=None, capsize_angle: float = np.pi / 2,
                           early_stop: bool = True) -> xr.Dataset:
    """One run per sample from the one start, the remaining rope failing by tension at
    its sampled breaking load (or at its sampled delay, if any, when that comes first):
    one lol-core call over threads, in sample order."""
    lift, stop = early_stop_lift(lift, early_stop, capsize_angle, dt)
    start = holding_start(lift, initial)
    n = len(loads)
    prescribed = [None] * n if delays is None else [float(d) for d in delays]
    out = lift._system.sweep_breaking_loads(start.phase.value, start.vector, start.extra, start.time,
                                            [float(b) for b in loads], prescribed, float(duration), float(dt),
                                            roll_sign(lift), float(capsize_angle), stop)
    return xr.Dataset(outcome_variables(outcome_columns(out), "delay", capsize_angle))


#: Samples per lol-core call of a Monte Carlo in waves, wind or with a later first
#: failure (each chunk's forces are built in Python, then lol-core runs it over threads).
SEA_CHUNK = 64


def _checked_sea(lift, waves, wave_phase: str, inputs: dict, breaking_load_distribution):
    """The sea of a Monte Carlo: an IrregularWave (each sample its own realisation) whose
    band lies within the lift's excitation data; not with configurations nor breaking
    loads. Returns the sea with the study's first check done (the heading, the data)."""
    from ..waves.wave import IrregularWave, RegularWave

    if isinstance(waves, RegularWave):
        raise InputError("monte_carlo waves must be a lol.IrregularWave: each sample draws its own seed and so its "
                         "own realisation of the sea; a RegularWave has no randomness but its phase (sweep its "
                         "phase yourself with sweep_delay(..., waves=RegularWave(..., phase=p)))")
    if not isinstance(waves, IrregularWave):
        raise InputError(f"monte_carlo waves must be a lol.IrregularWave (a sea state), got {type(waves).__name__}")
    if inputs or breaking_load_distribution is not None:
        raise InputError("monte_carlo with waves= samples the delay and the sea: leave out inputs= and "
                         "breaking_load_distribution=")
    data = lift.excitation_at_cog
    if data is not None:
        lo, hi = waves.frequency_band
        if lo < float(data.omega[0]) or hi > float(data.omega[-1]):
            raise InputError(f"the sea's band [{lo:g}, {hi:g}] rad/s reaches beyond the excitation data's "
                             f"frequencies [{float(data.omega[0]):g}, {float(data.omega[-1]):g}] rad/s, so some "
                             f"samples' components would lie outside: give IrregularWave(..., omega_range="
                             f"({float(data.omega[0]):g}, {float(data.omega[-1]):g})) or data over a wider band")
    return waves


def _checked_wind(wind, inputs: dict, breaking_load_distribution):
    """The wind of a Monte Carlo: a lol.Wind (with gusts each sample its own realisation);
    not with configurations nor breaking loads."""
    from ..wind import Wind

    if not isinstance(wind, Wind):
        raise InputError(f"monte_carlo wind must be a lol.Wind, got {type(wind).__name__}")
    if inputs or breaking_load_distribution is not None:
        raise InputError("monte_carlo with wind= samples the delay, the sea and the gusts: leave out inputs= and "
                         "breaking_load_distribution=")
    return wind


def _seeds(rng: np.random.Generator, n: int) -> np.ndarray:
    """One seed per sample (of its sea, of its gusts): the 53 high bits of the next ``n``
    raw outputs of the study's PCG64 (fixed by NumPy's stability policy, unlike the
    Generator's methods), drawn after every other input so that a calm study keeps its
    draws."""
    bits = np.asarray(rng.bit_generator.random_raw(n), dtype=np.uint64)
    return (bits >> np.uint64(11)).astype(np.int64)


def _sample_wind(wind, seed):
    """A sample's wind: the study's, its gusts from ``seed`` (a steady wind: itself)."""
    from dataclasses import replace

    return wind if wind is None or wind.gust is None else replace(wind, seed=int(seed))


def _sample_force_models(lift, waves, wind, wave_phase: str, n: int, wave_seeds, gust_seeds) -> list[list]:
    """lol-core's forces of each of ``n`` samples on ``lift``: the wave force of its realisation
    of ``waves`` (seed ``wave_seeds[i]``), then the wind force of its gusts (seed
    ``gust_seeds[i]``; a steady wind's one force model shared by all)."""
    from ..model.sea import wave_force

    steady = None if wind is None or wind.gust is not None else wind.force_model(lift)
    out = []
    for i in range(n):
        forces = [] if waves is None else [wave_force(lift, waves.with_seed(int(wave_seeds[i])), wave_phase)]
        if wind is not None:
            forces.append(steady if steady is not None else _sample_wind(wind, gust_seeds[i]).force_model(lift))
        out.append(forces)
    return out


@dataclass(frozen=True)
class _ForcedRuns:
    """What every chunk of a Monte Carlo with forces per sample shares: the lift, its
    sea and wind, the starts (on the remaining rope; on both ropes, for a later first
    failure) with the force models' states, the run's settings."""

    lift: TandemLift
    waves: object
    wind: object
    wave_phase: str
    start: State
    extra: np.ndarray
    tandem: State | None
    tandem_extra: np.ndarray | None
    duration: float
    dt: float
    side: float
    capsize_angle: float


def _forced_chunk(runs: _ForcedRuns, wave_seeds, gust_seeds, first_failures, delays, durations) -> np.ndarray:
    """Outcome columns of one chunk of samples, each with its own forces (its sea, its
    gusts), its first failure and delay (``durations``: each run's length from the start,
    or None for the study's): one lol-core call over threads. A top-level function so
    that it pickles for Dask workers."""
    forces = _sample_force_models(runs.lift, runs.waves, runs.wind, runs.wave_phase, len(delays), wave_seeds,
                                  gust_seeds)
    tandem = {} if runs.tandem is None else {"tandem_state": runs.tandem.vector, "tandem_extra": runs.tandem_extra}
    out = runs.lift._system.sample_forces(
        forces, runs.start.vector, runs.extra, runs.start.time, [float(d) for d in delays], runs.duration, runs.dt,
        runs.side, runs.capsize_angle, False, runs.start.phase.value,
        first_failures=[float(t) for t in first_failures],
        durations=None if durations is None else [float(d) for d in durations], **tandem)
    return outcome_columns(out)


def _sample_forced(lift, delays, waves, wind, wave_seeds, gust_seeds, first_failures, duration, dt, *,
                   durations=None, wave_phase: str = "mean", initial=None, capsize_angle: float = np.pi / 2,
                   early_stop: bool = True, executor=None, chunk_size: int | None = None,
                   progress: bool = False) -> xr.Dataset:
    """One run per sample, each with its delay, its first failure (from the two-rope
    start when later than 0) and its own realisation of the sea (``wave_seeds[i]``) and
    of the gusts (``gust_seeds[i]``): chunks of ``chunk_size`` samples, each built here
    and then run by one lol-core call over threads, or on a Dask ``executor``. In sample
    order, the same bits whatever the chunks, threads or executor."""
    from ..model.sea import run_system
    from ..model.simulation import tandem_start

    if not isinstance(early_stop, (bool, np.bool_)):
        raise InputError(f"early_stop must be True or False, got {early_stop!r}")
    capsize_angle = as_float("capsize_angle", capsize_angle)
    chunk = SEA_CHUNK if chunk_size is None else whole_number("chunk_size", chunk_size, minimum=1)
    later = bool(np.any(first_failures > 0))
    if later and initial is not None:
        raise InputError("monte_carlo with a first_failure_distribution starts each sample from the two-rope static "
                         "start: leave out initial")
    start = holding_start(lift, initial)
    # the inputs checked first, on the first sample's sea and gusts
    run = run_system(lift, None if waves is None else waves.with_seed(int(wave_seeds[0])), wave_phase,
                     _sample_wind(wind, 0 if gust_seeds is None else gust_seeds[0]))
    tandem = tandem_start(lift) if later else None
    runs = _ForcedRuns(lift, waves, wind, wave_phase, start, run.extra(start), tandem,
                       None if tandem is None else run.extra(tandem), float(duration), float(dt), roll_sign(lift),
                       capsize_angle)
    n = len(delays)
    bounds = [(i, min(i + chunk, n)) for i in range(0, n, chunk)]
    cols = np.full((n, len(OUTCOME_FIELDS)), np.nan)
    part = lambda a, i, j: None if a is None else a[i:j]  # noqa: E731
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=n, unit="run", desc="monte carlo")
    try:
        if executor is None:
            # lol-core runs in this thread (Ctrl-C reaches it) with the GIL released
            for i, j in bounds:
                cols[i:j] = _forced_chunk(runs, part(wave_seeds, i, j), part(gust_seeds, i, j), first_failures[i:j],
                                          delays[i:j], part(durations, i, j))
                if bar is not None:
                    bar.update(j - i)
        else:
            from distributed import as_completed

            futures = {executor.submit(_forced_chunk, runs, part(wave_seeds, i, j), part(gust_seeds, i, j),
                                       first_failures[i:j], delays[i:j], part(durations, i, j), pure=False,
                                       retries=3): (i, j) for i, j in bounds}
            for future in as_completed(futures):
                i, j = futures[future]
                cols[i:j] = future.result()
                if bar is not None:
                    bar.update(j - i)
    finally:
        if bar is not None:
            bar.close()
    return xr.Dataset(outcome_variables(cols, "delay", capsize_angle))


def _sea_attrs(waves, wave_phase: str) -> dict:
    """What a Monte Carlo in waves states of its sea (attributes): the sea state in words,
    its spectrum, Hs, Tp, heading, components, and the sea's repr with the seed that
    each sample replaces by its own (``wave_seed``) shown as 0."""
    spectrum = waves.spectrum
    return {"sea": _sea_text(waves), "waves": repr(waves.with_seed(0)), "wave_phase": wave_phase,
            "sea_spectrum": type(spectrum).__name__, "sea_hs": float(spectrum.hs), "sea_tp": float(spectrum.tp),
            "sea_heading": float(waves.heading), "sea_components": int(waves.n_components)}


def _sea_text(waves) -> str:
    """The sea state in words: spectrum, Hs, Tp, heading, components, band."""
    spectrum = waves.spectrum
    name = {"Jonswap": "JONSWAP", "PiersonMoskowitz": "Pierson-Moskowitz"}.get(type(spectrum).__name__,
                                                                                type(spectrum).__name__)
    gamma = f", gamma {spectrum.gamma:g}" if hasattr(spectrum, "gamma") else ""
    heading = math.degrees(waves.heading)
    towards = {0: "forward", 90: "port", 180: "aft", 270: "starboard"}.get(round(heading) % 360)
    lo, hi = waves.frequency_band
    return (f"long-crested {name} Hs {spectrum.hs:g} m, Tp {spectrum.tp:g} s{gamma}, travelling to {heading:g} deg"
            + (f" (towards {towards})" if towards and abs(heading - round(heading)) < 1e-9 else "")
            + f", {waves.n_components} components in [{lo:.3g}, {hi:.3g}] rad/s, a realisation per sample")


def _distribution_text(distribution) -> str:
    """A distribution as the outcomes name it: a frozen scipy.stats distribution by its
    name and arguments (``scipy.stats.uniform(0.0, 10.0)``), anything else by its repr."""
    name = getattr(getattr(distribution, "dist", None), "name", None)
    if name is None or not hasattr(distribution, "args"):
        return repr(distribution)
    args = [repr(a) for a in distribution.args] + [f"{k}={v!r}" for k, v in getattr(distribution, "kwds", {}).items()]
    return f"scipy.stats.{name}({', '.join(args)})"


def _draw(name: str, distribution, n: int, rng: np.random.Generator) -> np.ndarray:
    """``n`` samples of ``distribution`` (the input ``name``), drawn from ``rng``; an
    InputError says what a distribution must be when it is not one."""
    what = (f"{name} must be a frozen scipy.stats distribution of one variable (e.g. scipy.stats.uniform(0, 10)), "
            f"or an object whose .rvs(size=n, random_state=rng) returns n numbers")
    rvs = getattr(distribution, "rvs", None)
    if not callable(rvs):
        raise InputError(f"{what}; got {type(distribution).__name__}")
    try:
        values = np.asarray(rvs(size=n, random_state=rng), dtype=float)
    except (TypeError, ValueError, IndexError, AttributeError) as exc:
        raise InputError(f"{what}; its .rvs(size={n}) failed ({type(exc).__name__}: {exc})") from None
    if values.shape != (n,):
        raise InputError(f"{what}; its .rvs(size={n}) gave shape {values.shape}")
    return values


def _binomial_interval(k: np.ndarray, n: int, confidence: float) -> tuple[np.ndarray, np.ndarray]:
    """Clopper-Pearson (exact) interval of a binomial proportion."""
    from scipy.stats import beta

    a = 1.0 - confidence
    lo = np.where(k > 0, beta.ppf(a / 2, k, n - k + 1), 0.0)
    hi = np.where(k < n, beta.ppf(1 - a / 2, k + 1, n - k), 1.0)
    return lo, hi


def monte_carlo(lift: TandemLift, delay_distribution, n: int, seed: int, duration: float | None, dt: float, *,
                roll_levels=None, confidence: float = 0.95, inputs: dict | None = None,
                breaking_load_distribution=None, waves=None, wave_phase: str = "mean", criteria=None,
                wind=None, first_failure_distribution=None, duration_after_failure: float | None = None,
                **sweep_kw) -> xr.Dataset:
    """Monte Carlo over the timing of the second failure (and other inputs).

    A distribution here is a frozen scipy.stats distribution of one variable (e.g.
    ``scipy.stats.uniform(0, 10)``), or any object whose ``.rvs(size=n,
    random_state=rng)`` returns ``n`` numbers.

    ``delay_distribution`` is a frozen scipy.stats distribution of the delay [s]; ``n``
    samples are drawn with ``numpy.random.default_rng(seed)`` (reproducible, and the
    outcomes do not depend on the number of threads). ``inputs`` optionally maps
    ``"hook_length"`` [m] and/or ``"yaw"`` (load yaw e0 [rad], :func:`load_yaw`) to
    frozen distributions, drawn after the delays in that order; each sample is then its
    own configuration (no shared coupled phase). Returns the samples on dimension
    ``sample`` and, on ``roll_level`` [rad], the exceedance probability
    P(phi_max > level) with its Clopper-Pearson ``confidence`` interval, and the capsize
    probability with its interval. ``roll_levels`` [rad]: one level or a sequence, each
    finite and >= 0 (default 0, 1, ..., 90 deg).

    A sample whose delay lies at or after the end of the run has no outcome: its
    remaining rope never failed within the run, and what the roll would have done after
    a later failure is unknown. Such samples are counted apart, ``n_no_second_failure``
    (a warning says how many), and left out of both probabilities, which are then those
    of the other ``n - n_no_second_failure`` samples: the probabilities for the delay
    distribution truncated at the end of the run (their intervals on that number of
    samples; NaN and [0, 1] when none is left). A longer ``duration`` brings them in.
    A sample that capsized before its delay keeps its outcome, and where the tension
    alone decides (no delay) a rope that held to the end of the run counts as holding.

    ``breaking_load_distribution``: a frozen distribution of the remaining rope's
    breaking load [N] (e.g. the scatter of its minimum breaking load), drawn after the
    delays: each run then fails where its tension first exceeds its sampled breaking
    load (checked at step ends) or at its delay if that comes first;
    ``delay_distribution`` may then be ``None`` (the tension alone decides). The
    failure time is an outcome (``failure_time`` on ``sample``); not combined with
    ``inputs``.

    ``waves``: the sea state, a :class:`lossofload.IrregularWave`; each sample draws its
    own seed (``wave_seed`` on ``sample``: the 53 high bits of the study's raw random
    stream, drawn after the delays, so a calm study keeps its draws) and runs in its own
    realisation, ``waves.with_seed(wave_seed)`` (the given wave's own seed is not used),
    with the first failure at t = 0 and ``wave_phase`` as in ``simulate``. A RegularWave
    is refused (it has no randomness but its phase). Not combined with ``inputs`` nor
    ``breaking_load_distribution``. The runs go to the end (the waves do work the early
    stop's bound does not cover); ``executor`` (Dask) and ``chunk_size`` (default
    ``SEA_CHUNK``) as in :func:`sweep_delay`, the same outcomes whatever they are.
    :func:`monte_carlo_sample` reruns one sample.

    ``wind``: a :class:`lossofload.Wind`; with gusts each sample draws its own gust seed
    (``gust_seed`` on ``sample``, after the first failures) and runs in ``replace(wind,
    seed=gust_seed)``; a steady wind is the same in every sample. Give the lift a
    ``drag=CrossFlowDrag(...)``: without it nothing resists the wind's sway.
    ``first_failure_distribution``: the time of the first failure [s] (values >= 0),
    drawn per sample after the sea's seeds (``first_failure`` on ``sample``; None: at
    t = 0); a sample whose first failure is after 0 starts from the two-rope static
    start, and its second failure is at ``first_failure + delay`` (``failure_time``).
    ``duration`` is then the whole run from t = 0 for every sample; or give
    ``duration=None`` and ``duration_after_failure`` [s]: each sample runs that long
    after its own first failure (rounded up to a whole step). With waves, wind or a first
    failure distribution the runs go to the end (no early stop), in chunks as with
    ``waves``; not combined with ``inputs``, ``breaking_load_distribution`` nor
    ``initial`` (with a later first failure). docs/exposed_waters.md.

    ``criteria``: the lift's :class:`CriteriaReport` (e.g. ``lift_criteria(lift,
    openings=...)``), whose dynamic-roll limit min(phi_f - 3 deg, phi_v - 7 deg) (the
    Table 1.1 row for linear hydrodynamics) is kept in the attributes (``phi_f``,
    ``phi_v``, ``dynamic_roll_limit`` [rad]): :func:`exceedance` takes it as its default
    level.
    """
    n = whole_number("n", n, minimum=1)
    duration = _checked_durations(duration, duration_after_failure, first_failure_distribution)
    if duration_after_failure is not None:
        duration_after_failure = float(duration_after_failure)
    if seed is None:
        raise InputError("seed must be a whole number, got None: a seed makes the samples reproducible (e.g. 1)")
    seed = whole_number("seed", seed, minimum=0)
    dt = as_float("dt", dt)
    confidence = finite_scalar("confidence", confidence)
    if not 0.0 < confidence < 1.0:
        raise InputError(f"confidence must lie strictly between 0 and 1 (e.g. 0.95), got {confidence}")
    levels = np.radians(np.arange(0.0, 91.0, 1.0)) if roll_levels is None \
        else finite_values("roll_levels", roll_levels, nonnegative=True)
    if delay_distribution is None and breaking_load_distribution is None:
        raise InputError("delay_distribution may be None only with a breaking_load_distribution (the tension "
                         "then decides when the remaining rope fails)")
    if inputs is not None and not isinstance(inputs, Mapping):
        raise InputError(f"inputs must be a dict of frozen distributions by name ('hook_length', 'yaw'), got "
                         f"{type(inputs).__name__}")
    inputs = dict(inputs or {})
    if inputs and breaking_load_distribution is not None:
        raise InputError("monte_carlo takes inputs= (configurations) or breaking_load_distribution=, not both")
    unknown = set(inputs) - {"hook_length", "yaw"}
    if unknown:
        raise InputError(f"inputs can be 'hook_length' and 'yaw', got {sorted(unknown)}")
    if waves is not None and sweep_kw.get("results_file") is not None:
        raise InputError("monte_carlo with waves= keeps no results file (a chunk of samples in waves takes seconds, "
                         "not a resumable sweep's hours): leave out results_file")
    if waves is not None:
        waves = _checked_sea(lift, waves, wave_phase, inputs, breaking_load_distribution)
    if wind is not None:
        wind = _checked_wind(wind, inputs, breaking_load_distribution)
    forced = waves is not None or wind is not None or first_failure_distribution is not None
    if forced and sweep_kw.get("results_file") is not None:
        raise InputError("monte_carlo with waves=, wind= or a first_failure_distribution keeps no results file (a "
                         "chunk of its samples takes seconds, not a resumable sweep's hours): leave out results_file")
    if first_failure_distribution is not None and (inputs or breaking_load_distribution is not None):
        raise InputError("monte_carlo with a first_failure_distribution samples the delay, the first failure (and "
                         "the sea and gusts): leave out inputs= and breaking_load_distribution=")
    limit = _criteria_limit(criteria)
    rng = np.random.default_rng(seed)
    delays = np.full(n, np.nan) if delay_distribution is None else _draw("delay_distribution", delay_distribution,
                                                                          n, rng)
    if delay_distribution is not None and (np.any(~np.isfinite(delays)) or np.any(delays < 0)):
        raise InputError("delay_distribution gave negative or non-finite delays: truncate it at 0 "
                         "(e.g. scipy.stats.truncnorm)")
    drawn = {}
    for name in ("hook_length", "yaw"):
        if name in inputs:
            drawn[name] = _draw(f"inputs['{name}']", inputs[name], n, rng)
    if "hook_length" in drawn and np.any(~(drawn["hook_length"] > 0)):
        raise InputError("the hook_length distribution gave non-positive lengths: truncate it")
    if "yaw" in drawn and np.any(~np.isfinite(drawn["yaw"])):
        raise InputError("the yaw distribution gave non-finite yaws")
    loads = None
    if breaking_load_distribution is not None:
        loads = _draw("breaking_load_distribution", breaking_load_distribution, n, rng)
        if np.any(~(loads > 0)) or np.any(~np.isfinite(loads)):
            raise InputError("breaking_load_distribution gave non-positive or non-finite loads: truncate it at 0")
        execution = sorted(set(sweep_kw) & {"executor", "chunk_size", "results_file", "progress"})
        if execution:
            raise InputError(f"monte_carlo with a breaking_load_distribution runs as one lol-core call: "
                             f"{', '.join(execution)} apply to the delay-only Monte Carlo; leave them out")
        sw = _sample_breaking_loads(lift, None if delay_distribution is None else delays, loads, duration, dt,
                                    **sweep_kw)
    elif forced:
        wave_seeds = None if waves is None else _seeds(rng, n)
        first_failures = np.zeros(n)
        if first_failure_distribution is not None:
            first_failures = _draw("first_failure_distribution", first_failure_distribution, n, rng)
            if np.any(~np.isfinite(first_failures)) or np.any(first_failures < 0):
                raise InputError("first_failure_distribution gave negative or non-finite times: the first failure "
                                 "is a time >= 0 [s] after the start; truncate the distribution at 0 (e.g. "
                                 "scipy.stats.uniform(30, 30))")
        gust_seeds = _seeds(rng, n) if wind is not None and wind.gust is not None else None
        durations = None
        if duration_after_failure is not None:
            # each run to a whole number of steps, the first at or after first failure + duration_after_failure
            durations = _run_length(first_failures, duration_after_failure, dt)
        elif np.any(first_failures >= duration):
            raise InputError(f"first_failure_distribution gave first failures at or after the end of the run "
                             f"(duration {duration:g} s, the largest {float(np.max(first_failures)):g} s): give a "
                             "longer duration, or duration=None and duration_after_failure= (each sample runs that "
                             "long after its own first failure)")
        sw = _sample_forced(lift, delays, waves, wind, wave_seeds, gust_seeds, first_failures,
                            duration if durations is None else float(np.max(durations)), dt, durations=durations,
                            wave_phase=wave_phase, **{k: v for k, v in sweep_kw.items() if k != "results_file"})
    elif drawn:
        execution = sorted(set(sweep_kw) & {"executor", "chunk_size", "results_file", "progress", "initial"})
        if execution:
            raise InputError(f"monte_carlo with inputs= (each sample its own configuration) runs as one lol-core "
                             f"call from each sample's own static start: {', '.join(execution)} apply to the "
                             "delay-only Monte Carlo; leave them out")
        sw = _sample_configurations(lift, delays, drawn, duration, dt, **sweep_kw)
    else:
        sw = sweep_delay(lift, delays, duration, dt, **sweep_kw)
    roll = sw.roll_max.values
    beyond = _without_outcome(sw.failed.values, sw.capsized.values, delays)
    m = n - int(beyond.sum())
    if m < n:
        end = float(np.max(sw.end_time.values[beyond]))
        warnings.warn(f"{n - m} of {n} sampled delays are at or after the end of the run (t = {end:g} s): their "
                      f"remaining rope never failed, so they have no outcome; the exceedance and capsize probabilities "
                      f"are those of the other {m} samples (n_no_second_failure counts them apart). A duration "
                      f"that reaches past the largest sampled delay ({np.max(delays[beyond]):g} s) brings them in",
                      UserWarning, stacklevel=2)
    k = (roll[None, ~beyond] > levels[:, None]).sum(axis=1)
    lo, hi = _binomial_interval(k, m, confidence)
    kc = int(sw.capsized.values[~beyond].sum())
    clo, chi = _binomial_interval(np.array(kc), m, confidence)
    exceedance, capsize_probability = (k / m, kc / m) if m else (np.full(levels.shape, np.nan), np.nan)
    extra: dict[str, tuple] = {name: ("sample", values) for name, values in drawn.items()}
    if loads is not None:
        extra["breaking_load"] = ("sample", loads)
    sea_attrs = {}
    if waves is not None:
        extra["wave_seed"] = ("sample", wave_seeds, {"description": "the seed of the sample's sea: "
                                                                      "waves.with_seed(wave_seed)"})
        sea_attrs = dict(_sea_attrs(waves, wave_phase), early_stop=WAVES_STOP_OFF)
    if forced:
        extra["first_failure"] = ("sample", first_failures, {"description": "when the sample's first rope failed "
                                                                            "[s] (its second: first_failure + delay)"})
        sea_attrs.update(first_failure_distribution=_first_failure_text(first_failure_distribution),
                         duration_after_failure=math.nan if duration_after_failure is None
                         else float(duration_after_failure))
        sea_attrs.setdefault("early_stop", WIND_STOP_OFF if wind is not None else FORCED_STOP_OFF)
    if wind is not None:
        sea_attrs.update(wind=repr(_sample_wind(wind, 0)), wind_text=_wind_text(lift, wind))
        if gust_seeds is not None:
            extra["gust_seed"] = ("sample", gust_seeds, {"description": "the seed of the sample's gusts: "
                                                                          "replace(wind, seed=gust_seed)"})
    ds = xr.Dataset(
        {"delay": ("sample", delays), **extra,
         **{name: ("sample", sw[name].values) for name in sw.data_vars if name not in _RUN_ONLY},
         "exceedance": ("roll_level", exceedance, {"description": "P(phi_max > roll_level) over the samples "
                                                                  "with an outcome (all but n_no_second_failure)"}),
         "exceedance_lower": ("roll_level", lo), "exceedance_upper": ("roll_level", hi),
         "capsize_probability": ((), capsize_probability, {"description": "over the samples with an outcome (all "
                                                                           "but n_no_second_failure)"}),
         "n_no_second_failure": ((), n - m, {"description": "samples whose delay is at or after the end of the run: "
                                                            "no second failure, no outcome; not in the probabilities"}),
         "capsize_probability_lower": ((), float(clo)), "capsize_probability_upper": ((), float(chi))},
        coords={"sample": np.arange(n), "roll_level": ("roll_level", levels)},
        attrs={"seed": int(seed), "n": n, "confidence": float(confidence),
               "distribution": _distribution_text(delay_distribution),
               "breaking_load_distribution": _distribution_text(breaking_load_distribution),
               "dt": dt, "duration": duration,
               "capsize_angle": float(sweep_kw.get("capsize_angle", np.pi / 2)), **sea_attrs, **limit})
    return describe(ds)


#: The early stop's attribute of a Monte Carlo whose samples each fail first at their own time.
FORCED_STOP_OFF = "off: each sample its own first failure (no shared coupled phase to bound)"


def _checked_durations(duration, duration_after_failure, first_failure_distribution) -> float:
    """``duration`` [s] (the whole run from the start), or None with
    ``duration_after_failure`` [s] (each run that long after its own first failure;
    returned as NaN)."""
    if duration_after_failure is None:
        if duration is None:
            raise InputError("duration must be a time [s] (the whole run from the start), or None with "
                             "duration_after_failure= (each run that long after its first failure)")
        return as_float("duration", duration)
    if duration is not None:
        raise InputError("give duration (the whole run from the start) or duration_after_failure (each run that "
                         "long after its own first failure), not both: duration=None with duration_after_failure")
    if first_failure_distribution is None:
        raise InputError("duration_after_failure goes with a first_failure_distribution (without it the first "
                         "failure is at the start, and duration is the same time)")
    finite_scalar("duration_after_failure", duration_after_failure, positive=True)
    return math.nan


def _run_length(first_failure, after: float, dt: float):
    """A run's length from the start [s] that lasts ``after`` past its ``first_failure``:
    rounded up to a whole number of steps ``dt``."""
    return np.ceil((np.asarray(first_failure, float) + after) / dt * (1.0 - 1e-12)) * dt


def _first_failure_text(distribution) -> str:
    """The first failure's distribution as the outcomes name it ("at the start": none)."""
    return "at the start (t = 0)" if distribution is None else _distribution_text(distribution)


def _wind_text(lift, wind) -> str:
    """The wind in words: speed, where it blows to, its mean at the windage centre, the gusts."""
    from ..wind import mean_speed

    z = wind.height(lift)
    gusts = f", {wind.gust.upper()} gusts (a realisation per sample)" if wind.gust else ", steady"
    return (f"{wind.speed:g} m/s (1-hour mean at 10 m) blowing to {math.degrees(wind.direction):g} deg, "
            f"{float(mean_speed(wind.speed, z, wind.profile)):.3g} m/s at the windage centre {z:.3g} m above the "
            f"water{gusts}")


def _without_outcome(failed, capsized, delays) -> np.ndarray:
    """The samples without an outcome: the run ended before the sample's delay (nothing
    failed, nothing capsized)."""
    return ~np.asarray(failed, bool) & ~np.asarray(capsized, bool) & np.isfinite(np.asarray(delays, float))


def _criteria_limit(criteria) -> dict:
    """The attributes a Monte Carlo keeps of the lift's criteria report: phi_f, phi_v
    and the dynamic-roll limit [rad] (NaN without a report)."""
    from ..stability.criteria import CriteriaReport

    if criteria is None:
        return {"phi_f": math.nan, "phi_v": math.nan, "dynamic_roll_limit": math.nan}
    if not isinstance(criteria, CriteriaReport):
        raise InputError(f"criteria must be a CriteriaReport (lol.lift_criteria(lift, openings=...)), got "
                         f"{type(criteria).__name__}")
    return {"phi_f": float(criteria.phi_f), "phi_v": float(criteria.phi_v),
            "dynamic_roll_limit": float(criteria.dynamic_roll_limit)}


@dataclass(frozen=True)
class Exceedance:
    """P(phi_max > level) of a Monte Carlo's samples at each ``level`` [rad], with its
    Clopper-Pearson ``confidence`` interval (``lower``, ``upper``), the number of
    ``exceedances`` and of samples with an outcome ``n`` (``n_no_second_failure`` left
    out); ``dynamic_roll_limit`` [rad] (NaN if unknown), ``sea`` (the sea state in words,
    "" in calm water) and ``distribution`` (of the delay) from the outcomes."""

    level: np.ndarray
    probability: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    exceedances: np.ndarray
    n: int
    n_no_second_failure: int
    confidence: float
    dynamic_roll_limit: float
    sea: str
    distribution: str
    wind: str = ""
    first_failure: str = ""

    def __str__(self) -> str:
        what = (f"in {self.sea}" if self.sea else "in calm water") + (f", wind {self.wind}" if self.wind else "")
        out = [f"P(phi_max > level) over {self.n} samples {what} ({self.confidence:.0%} Clopper-Pearson interval)",
               f"  {'level [deg]':>12}{'P':>10}{'lower':>10}{'upper':>10}{'k':>8}{'n':>8}"]
        for lv, p, lo, hi, k in zip(np.atleast_1d(self.level), np.atleast_1d(self.probability),
                                    np.atleast_1d(self.lower), np.atleast_1d(self.upper),
                                    np.atleast_1d(self.exceedances)):
            mark = "  dynamic-roll limit" if lv == self.dynamic_roll_limit else ""
            out.append(f"  {math.degrees(lv):12.2f}{p:10.4f}{lo:10.4f}{hi:10.4f}{int(k):8d}{self.n:8d}{mark}")
        if self.n_no_second_failure:
            out.append(f"  {self.n_no_second_failure} samples left out: their delay is at or after the end of the run")
        return "\n".join(out)

    def report(self):
        """The direct assessment (:class:`lossofload.stability.criteria.DirectAssessment`):
        the probability of exceeding the dynamic-roll limit in the stated sea state,
        with its bounds and the number of samples. Needs the limit among the levels."""
        from ..stability.criteria import DirectAssessment

        levels = np.atleast_1d(self.level)
        at = np.flatnonzero(levels == self.dynamic_roll_limit)
        if not math.isfinite(self.dynamic_roll_limit) or at.size == 0:
            raise InputError("the direct assessment is the exceedance of the dynamic-roll limit: compute "
                             "exceedance(outcomes) with its default level (the outcomes' dynamic_roll_limit, from "
                             "monte_carlo(..., criteria=lift_criteria(lift, openings=...)))")
        i = int(at[0])
        return DirectAssessment(limit=float(levels[i]), probability=float(np.atleast_1d(self.probability)[i]),
                                lower=float(np.atleast_1d(self.lower)[i]), upper=float(np.atleast_1d(self.upper)[i]),
                                confidence=self.confidence, n=self.n,
                                exceedances=int(np.atleast_1d(self.exceedances)[i]),
                                n_no_second_failure=self.n_no_second_failure, sea=self.sea,
                                distribution=self.distribution, wind=self.wind, first_failure=self.first_failure)


def exceedance(outcomes: xr.Dataset, level=None, confidence: float = 0.95) -> Exceedance:
    """P(phi_max > level) over a :func:`monte_carlo`'s samples with an outcome, with
    its Clopper-Pearson (exact) ``confidence`` interval, the number of samples and of
    exceedances. ``level`` [rad]: one level or a sequence, each finite and >= 0;
    default the outcomes' dynamic-roll limit min(phi_f - 3 deg, phi_v - 7 deg) (kept by
    ``monte_carlo(..., criteria=)``). Samples whose delay is at or after the end of the
    run have no outcome and are left out (``n_no_second_failure``), as in ``monte_carlo``.
    ``.report()`` is the criteria's direct assessment at the limit."""
    if not isinstance(outcomes, xr.Dataset) or not {"roll_max", "failed", "capsized", "delay"} <= set(outcomes):
        raise InputError("outcomes must be the Dataset of lol.monte_carlo (with roll_max, failed, capsized and delay "
                         f"on sample), got {type(outcomes).__name__}")
    confidence = finite_scalar("confidence", confidence)
    if not 0.0 < confidence < 1.0:
        raise InputError(f"confidence must lie strictly between 0 and 1 (e.g. 0.95), got {confidence}")
    limit = float(outcomes.attrs.get("dynamic_roll_limit", math.nan))
    if level is None:
        if not math.isfinite(limit):
            raise InputError("these outcomes hold no dynamic-roll limit: give level= [rad], or run "
                             "monte_carlo(..., criteria=lol.lift_criteria(lift, openings=...))")
        levels = np.array(limit)
    else:
        levels = finite_values("level", level, nonnegative=True)
        levels = levels.reshape(()) if np.ndim(level) == 0 else levels
    beyond = _without_outcome(outcomes.failed.values, outcomes.capsized.values, outcomes.delay.values)
    roll = outcomes.roll_max.values[~beyond]
    m = int(roll.size)
    k = (roll[None, :] > np.atleast_1d(levels)[:, None]).sum(axis=1).reshape(levels.shape)
    lo, hi = _binomial_interval(k, m, confidence)
    p = k / m if m else np.full(levels.shape, np.nan)
    return Exceedance(level=levels, probability=p, lower=lo, upper=hi, exceedances=k, n=m,
                      n_no_second_failure=int(beyond.sum()), confidence=float(confidence), dynamic_roll_limit=limit,
                      sea=str(outcomes.attrs.get("sea", "")), distribution=str(outcomes.attrs.get("distribution", "")),
                      wind=str(outcomes.attrs.get("wind_text", "")),
                      first_failure=str(outcomes.attrs.get("first_failure_distribution", "")))


def monte_carlo_sample(lift: TandemLift, outcomes: xr.Dataset, i: int, *, waves=None, wind=None,
                       initial=None) -> xr.Dataset:
    """Sample ``i`` of a :func:`monte_carlo` of ``lift`` rerun alone: the ``simulate``
    result of its delay (and configuration), with its first failure (``first_failure``
    on ``sample``), in its own sea when the study was in waves (``waves``: the study's
    sea state, checked against the outcomes; the sample's sea is
    ``waves.with_seed(outcomes.wave_seed[i])``) and in its own gusts when the study was
    in a gusty wind (``wind``: the study's, checked; the sample's is ``replace(wind,
    seed=outcomes.gust_seed[i])``), with the study's duration (or its first failure plus
    ``duration_after_failure``), dt, capsize angle, wave phase and ``initial``. Its
    largest roll away from the load is the sample's ``roll_max``, bit for bit. A sample
    of breaking loads is not rerun here: ``simulate(lift.replace(ropes=...), ...)`` with
    its ``breaking_load``."""
    from ..model.simulation import simulate
    from .configurations import configuration_tips

    if not isinstance(outcomes, xr.Dataset) or "delay" not in outcomes or "seed" not in outcomes.attrs:
        raise InputError(f"outcomes must be the Dataset of lol.monte_carlo, got {type(outcomes).__name__}")
    n = outcomes.sizes["sample"]
    i = whole_number("i", i, minimum=0)
    if i >= n:
        raise InputError(f"i must be a sample of the outcomes, 0 to {n - 1}, got {i}")
    if "breaking_load" in outcomes:
        raise InputError("monte_carlo_sample reruns delay, configuration and sea samples; a breaking-load sample is "
                         "simulate(lift.replace(ropes=...), delay, ...) with its breaking_load")
    sea = None
    if "wave_seed" in outcomes:
        from ..waves.wave import IrregularWave

        if not isinstance(waves, IrregularWave) or repr(waves.with_seed(0)) != outcomes.attrs["waves"]:
            raise InputError(f"these outcomes are of a Monte Carlo in waves: give waves= its sea state, "
                             f"{outcomes.attrs['waves']} (any seed), got {waves!r}")
        sea = waves.with_seed(int(outcomes.wave_seed.values[i]))
    elif waves is not None:
        raise InputError("these outcomes are of a Monte Carlo in calm water: leave out waves=")
    if "wind" in outcomes.attrs:
        from ..wind import Wind

        if not isinstance(wind, Wind) or repr(_sample_wind(wind, 0)) != outcomes.attrs["wind"]:
            raise InputError(f"these outcomes are of a Monte Carlo in wind: give wind= its wind, "
                             f"{outcomes.attrs['wind']} (any seed), got {wind!r}")
        if "gust_seed" in outcomes:
            wind = _sample_wind(wind, outcomes.gust_seed.values[i])
    elif wind is not None:
        raise InputError("these outcomes are of a Monte Carlo without wind: leave out wind=")
    if "hook_length" in outcomes or "yaw" in outcomes:
        length = float(outcomes.hook_length.values[i]) if "hook_length" in outcomes else lift.hook_length
        tips = configuration_tips(lift, float(outcomes.yaw.values[i])) if "yaw" in outcomes else lift.crane_tips
        lift = lift.replace(hook_length=length, crane_tips=tips)
    kw: dict = {} if sea is None else {"waves": sea, "wave_phase": outcomes.attrs["wave_phase"]}
    if wind is not None:
        kw["wind"] = wind
    t1 = float(outcomes.first_failure.values[i]) if "first_failure" in outcomes else 0.0
    after = float(outcomes.attrs.get("duration_after_failure", math.nan))
    dt = float(outcomes.attrs["dt"])
    duration = _run_length(t1, after, dt) if math.isfinite(after) else float(outcomes.attrs["duration"])
    return simulate(lift, float(outcomes.delay.values[i]), duration, dt, initial=initial,
                    capsize_angle=float(outcomes.attrs.get("capsize_angle", np.pi / 2)), first_failure=t1, **kw)
