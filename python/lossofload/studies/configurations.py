"""Lifting configurations: the crane-configuration map (Section 4.3, Fig. 4.4) and
configurations side by side (Fig. 4.5), each a delay sweep (:mod:`.sweep`).
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from .._validate import as_float, delay_times, finite_values
from ..errors import InputError
from ..model.lift import TandemLift, load_cog_plan
from ..results import describe
from .sweep import part_results, sweep_delay


def _study_inputs(hook_lengths, yaws, delays, duration, dt) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float]:
    """The inputs of a study of configurations, checked before its first run."""
    return (finite_values("hook_lengths", hook_lengths, positive=True), finite_values("yaws", yaws),
            delay_times(delays), as_float("duration", duration), as_float("dt", dt))


def compare_configurations(lift: TandemLift, hook_lengths: Sequence[float] | np.ndarray,
                           yaws: Sequence[float] | np.ndarray, delays: Sequence[float] | np.ndarray, duration: float,
                           dt: float, **sweep_kw) -> xr.Dataset:
    """Lifting configurations side by side (Fig. 4.5): configuration i has suspended
    length ``hook_lengths[i]`` [m] and load yaw ``yaws[i]`` [rad] (:func:`load_yaw`),
    tip height and load COG plan position those of ``lift`` (as in
    :func:`sweep_configurations`). For each: the roll of the coupled phase (the second
    rope never fails, ``duration`` long) and the delay sweep over ``delays``.

    Returns a Dataset on ``configuration`` with ``coupled_roll`` (configuration, time), and
    ``roll_max``, ``roll_at_delay``, ``capsized`` (configuration, delay). ``sweep_kw`` go
    to :func:`~.sweep.sweep_delay`; its ``first_failure`` [s] (the load on both ropes until
    then) holds for the coupled-phase run too."""
    hook_lengths, yaws, delays, duration, dt = _study_inputs(hook_lengths, yaws, delays, duration, dt)
    if hook_lengths.size != yaws.size:
        raise InputError(f"hook_lengths and yaws are pairs: got {hook_lengths.size} lengths and {yaws.size} yaws")
    from ..model.simulation import simulate

    rolls, sweeps = [], []
    for k, (length, yaw) in enumerate(zip(hook_lengths, yaws)):
        config = lift.replace(crane_tips=configuration_tips(lift, yaw), hook_length=length)
        # the coupled phase in the sweeps' sea and wind, with their first failure
        run_kw = {k: sweep_kw[k] for k in ("first_failure", "waves", "wave_phase", "wind") if k in sweep_kw}
        coupled = simulate(config, None, duration, dt, **run_kw)
        rolls.append(coupled.ship_attitude.sel(angle="roll").values)
        sweeps.append(sweep_delay(config, delays, duration, dt, **part_results(sweep_kw, f"configuration{k}")))
    labels = [f"l = {h:g} m, e0 = {np.degrees(y):g} deg" for h, y in zip(hook_lengths, yaws)]
    sw = xr.concat(sweeps, dim="configuration")
    return describe(xr.Dataset(
        {"coupled_roll": (("configuration", "time"), np.array(rolls), {"description":
                  "roll of the coupled phase (second rope intact)"}),
         "roll_max": sw.roll_max, "roll_at_delay": sw.roll_at_delay, "capsized": sw.capsized},
        coords={"configuration": ("configuration", labels),
                "hook_length": ("configuration", hook_lengths),
                "yaw": ("configuration", yaws, {"description": "load yaw e0"}),
                "time": ("time", coupled.time.values),
                "delay": sw.delay},
        attrs={"dt": dt, "duration": duration, "conventions": "docs/conventions.md"}))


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
        raise InputError("configuration maps need both crane tips at one height and both eyes at one height")
    cog = load_cog_plan(tips, eyes)  # load COG in plan, ship axes
    turn = yaw - load_yaw(tips)
    c, s = np.cos(turn), np.sin(turn)
    rot = np.array([[c, -s], [s, c]])
    out = tips.copy()
    out[:, :2] = cog + (tips[:, :2] - cog) @ rot.T
    return out


def sweep_configurations(lift: TandemLift, hook_lengths: Sequence[float] | np.ndarray,
                         yaws: Sequence[float] | np.ndarray, delays: Sequence[float] | np.ndarray, duration: float,
                         dt: float, **sweep_kw) -> xr.Dataset:
    """The crane-configuration map of Section 4.3 (Fig. 4.4): for each suspended length
    [m] and load yaw e0 [rad] (:func:`load_yaw`), the highest phi_max over ``delays``
    (a delay sweep with branching per configuration). Tip height and the load COG's
    plan position stay those of ``lift``. ``sweep_kw`` go to :func:`~.sweep.sweep_delay`
    (e.g. ``first_failure`` [s]: the load on both ropes until then)."""
    hook_lengths, yaws, delays, duration, dt = _study_inputs(hook_lengths, yaws, delays, duration, dt)
    shape = (hook_lengths.size, yaws.size)
    roll_max, capsized, worst_delay = np.zeros(shape), np.zeros(shape, bool), np.zeros(shape)
    for i, length in enumerate(hook_lengths):
        for j, yaw in enumerate(yaws):
            config = lift.replace(crane_tips=configuration_tips(lift, yaw), hook_length=length)
            sw = sweep_delay(config, delays, duration, dt, **part_results(sweep_kw, f"map{i}-{j}"))
            k = int(np.argmax(sw.roll_max.values))
            roll_max[i, j], worst_delay[i, j] = sw.roll_max.values[k], sw.delay.values[k]
            capsized[i, j] = bool(sw.capsized.any())
    return describe(xr.Dataset(
        {"roll_max": (("hook_length", "yaw"), roll_max, {"description":
                      "highest phi_max over the delays"}),
         "delay_of_roll_max": (("hook_length", "yaw"), worst_delay),
         "capsized": (("hook_length", "yaw"), capsized, {"description": "capsized for some delay"})},
        coords={"hook_length": ("hook_length", hook_lengths),
                "yaw": ("yaw", yaws, {"description": "load yaw e0 (studies.load_yaw)"})},
        attrs={"delays": delays, "dt": dt, "duration": duration}))
