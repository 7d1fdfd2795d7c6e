"""Monte Carlo over the timing of the second failure (and the configuration), or over
the remaining rope's breaking load (the failure time then an outcome), with
Clopper-Pearson intervals of the exceedance and capsize probabilities.
"""
from __future__ import annotations

import warnings
from collections.abc import Mapping

import numpy as np
import xarray as xr

from .._validate import as_float, finite_scalar, finite_values, whole_number
from ..errors import InputError
from ..model.lift import TandemLift
from ..results import describe
from .configurations import configuration_tips
from .sweep import early_stop_lift, holding_start, outcome_columns, outcome_variables, roll_sign, sweep_delay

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


def monte_carlo(lift: TandemLift, delay_distribution, n: int, seed: int, duration: float, dt: float, *,
                roll_levels=None, confidence: float = 0.95, inputs: dict | None = None,
                breaking_load_distribution=None, **sweep_kw) -> xr.Dataset:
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
    """
    n = whole_number("n", n, minimum=1)
    if seed is None:
        raise InputError("seed must be a whole number, got None: a seed makes the samples reproducible (e.g. 1)")
    seed = whole_number("seed", seed, minimum=0)
    duration, dt = as_float("duration", duration), as_float("dt", dt)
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
    # no outcome: the run ended before the sample's delay (nothing failed, nothing capsized)
    beyond = ~sw.failed.values & ~sw.capsized.values & np.isfinite(delays)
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
    extra = {name: ("sample", values) for name, values in drawn.items()}
    if loads is not None:
        extra["breaking_load"] = ("sample", loads)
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
        attrs={"seed": int(seed), "n": n, "confidence": float(confidence), "distribution": repr(delay_distribution),
               "breaking_load_distribution": repr(breaking_load_distribution),
               "dt": dt, "duration": duration})
    return describe(ds)
