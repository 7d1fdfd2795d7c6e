"""Run the loss of load: the first rope fails at t = first_failure (default 0), the
second ``delay`` later.

Python prepares the start state and hands it to lol-core, which runs the whole time
loop (RK4, both phases) without Python; results come back as ``xarray.Dataset``.
"""
from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np
import xarray as xr

from .. import _core
from .._validate import as_float, delay_times
from ..errors import InputError, SimulationError
from ..results import describe
from .lift import TandemLift
from .linear import LinearHydrostatics
from .sea import RunSystem, run_system
from .state import COORDINATES, TANDEM_FLAG, Phase, SeedState, State, state_slice

_CHANNELS = _core.channels()

_DIMS = {
    "ship_position": ("axis", "ship COG in E"),
    "ship_quaternion": ("quaternion_component", "unit quaternion [w, x, y, z] of R_ES"),
    "ship_attitude": ("angle", "Tait-Bryan angles of R_ES (DIN ISO 8855)"),
    "ship_velocity": ("axis", "velocity of the ship COG, E axes"),
    "ship_angular_velocity": ("axis", "angular velocity of the ship, ship axes (S_omega_ES)"),
    "load_position": ("axis", "load COG in E"),
    "load_quaternion": ("quaternion_component", "unit quaternion [w, x, y, z] of R_EL"),
    "load_attitude": ("angle", "Tait-Bryan angles of R_EL (DIN ISO 8855)"),
    "load_velocity": ("axis", "velocity of the load COG, E axes"),
    "load_angular_velocity": ("axis", "angular velocity of the load, load axes (L_omega_EL)"),
    "rope_angles": ("rope_angle", "alpha, beta of R_SR = Ry(beta) Rx(alpha) (eq. 2.9); NaN after the second failure"),
    "rope_angle_rates": ("rope_angle", "time derivatives of alpha, beta; NaN after the second failure"),
    "generalized_coordinates": ("coordinate", "the dissertation's 11 coordinates (eq. 2.16); rope and relative load "
                                              "angles NaN after the second failure"),
    "generalized_coordinate_rates": ("coordinate", "their time derivatives; singular where a Tait-Bryan middle angle "
                                                   "is +-90 deg"),
}
_COORDS = {
    "axis": ["x", "y", "z"],
    "angle": ["roll", "pitch", "yaw"],
    "quaternion_component": ["w", "x", "y", "z"],
    "rope_angle": ["alpha", "beta"],
    "coordinate": list(COORDINATES),
    "rope": ["first", "remaining"],
}
#: per-rope channels [first, remaining]: name -> description (units: lossofload.results.VARIABLES)
_PER_ROPE = {
    "rope_tensions": ("tension in each rope; the first 0 from its failure (at first_failure) on; the remaining 0 "
                      "after the second failure (rigid ropes: negative where the rod would push)"),
    "rope_stretch": ("stretch of each elastic rope, distance from the deflected tip to the eye minus the "
                     "unstretched length (negative: slack); 0 for a rigid rod; NaN for a failed rope"),
    "rope_slack": ("1 where the rope carries nothing (elastic: slack; rigid: the rod would push), 0 where it "
                   "pulls; NaN for a failed rope"),
}
_ENERGIES = ("kinetic_energy_ship", "potential_energy_ship", "kinetic_energy_load", "potential_energy_load")


def _split(records: np.ndarray, n_works: int = 0) -> dict[str, np.ndarray]:
    out, i = {}, 0
    for name, width in _CHANNELS:
        out[name] = records[..., i:i + width]
        i += width
    out["works"] = records[..., i:i + n_works]
    out["force_model_states"] = records[..., i + n_works:]
    return out


def _dataset(records: np.ndarray, lift: TandemLift, run: RunSystem, lead_dims: tuple[str, ...] = ()) -> xr.Dataset:
    ch = _split(records, len(run.work_names))
    first: tuple[int | slice, ...] = (0,) * len(lead_dims) + (slice(None), 0)
    time = ch["time"][first] if lead_dims else ch["time"][:, 0]
    dims = lead_dims + ("time",)
    data = {}
    for name, (dim, description) in _DIMS.items():
        data[name] = xr.Variable(dims + (dim,), ch[name], {"description": description})
    data["rope_tension"] = xr.Variable(dims, ch["rope_tension"][..., 0], {
        "description": "tension in the remaining rope (rigid: an unknown of the coupled solve, negative where the rod "
                       "pushes, model invalid; elastic: >= 0); 0 after the second failure"})
    for name, description in _PER_ROPE.items():
        data[name] = xr.Variable(dims + ("rope",), ch[name], {"description": description})
    tip = ch["tip_deflection"].reshape(ch["tip_deflection"].shape[:-1] + (2, 3))
    data["tip_deflection"] = xr.Variable(dims + ("rope", "axis"), tip, {
        "description": "deflection of each crane tip under its rope, ship axes (0: rigid tip or no rope)"})
    data["strain_energy"] = xr.Variable(dims, ch["strain_energy"][..., 0], {
        "description": "strain energy of the remaining elastic rope and its crane tip (before the first failure: of "
                       "both ropes and tips)"})
    data["phase"] = xr.Variable(dims, ch["phase"][..., 0].astype(np.int32), {
        "flag_values": np.array([0, 1, TANDEM_FLAG], dtype=np.int32), "flag_meanings": "coupled free tandem",
        "description": "0: load on the remaining rope (coupled with rigid ropes, hanging with elastic ones), 1: after "
                       f"the second failure, {TANDEM_FLAG}: on both ropes, before the first failure"})
    for k, name in enumerate(_ENERGIES):
        data[name] = xr.Variable(dims, ch["energy"][..., k])
    data["kinetic_energy_ship"].attrs["description"] = "translational and rotational kinetic energy of the ship"
    data["potential_energy_ship"].attrs["description"] = "ship gravity (datum z = 0) plus hydrostatic potential"
    data["kinetic_energy_load"].attrs["description"] = "kinetic energy of the load"
    data["potential_energy_load"].attrs["description"] = "load gravity (datum z = 0)"
    # lol-core's total energy and energy budget of each record row (records::energy_totals)
    rows = np.ascontiguousarray(records.reshape(-1, records.shape[-1]), dtype=float)
    total, budget = (a.reshape(records.shape[:-1]) for a in run.system.energy_totals(rows))
    data["total_energy"] = xr.Variable(dims, total, {
        "description": "sum of the four energies and the strain energy: constant for conservative applied forces and "
                       "undamped ropes"})
    states = ch["force_model_states"]
    if states.shape[-1]:
        data["force_model_states"] = xr.Variable(dims + ("force_state",), states, {
            "description": "internal states of the ship's force models (radiation), for resuming"})
        if getattr(lift.radiation, "storage", None) is not None:
            flat = np.ascontiguousarray(states.reshape(-1, states.shape[-1]))
            data["radiation_stored_energy"] = xr.Variable(dims, run.system.stored_energy(flat).reshape(
                states.shape[:-1]), {"description": "energy held in the radiation states (the storage function of "
                                                        "the passive model, lossofload.radiation.storage): radiation "
                                                        "work taken out of the ship and not yet radiated away"})
    works = {"radiation_work": "the radiation memory force", "viscous_work": "the viscous roll damping",
             "wave_work": "the wave excitation", "drag_work": "the hull's cross-flow drag", "wind_work": "the wind"}
    for index, name in enumerate(run.work_names):
        data[name] = xr.Variable(dims, ch["works"][..., index], {
            "description": f"work done on the ship by {works[name]} since the start (negative: energy taken out)"})
    data["energy_budget"] = xr.Variable(dims, budget, {
        "description": "total_energy minus the work of the non-conservative ship forces: constant up to the "
                       "integration error (the energy audit, Fig. 4.6)"})
    data["wave_elevation"] = xr.Variable(dims, run.elevation(ch["time"][..., 0]), {
        "description": "incident wave elevation at the wave frame's origin (the ship COG's plan position at rest), "
                       "ramp included; 0 in calm water"})
    coords: dict[str, Any] = dict(_COORDS)
    coords["time"] = xr.Variable("time", time, {"description": "time since the start (the first rope fails at "
                                                               "first_failure, 0 by default)"})
    return xr.Dataset(data, coords=coords)


def first_failure_time(first_failure) -> float:
    """``first_failure`` [s] checked: a finite number >= 0."""
    t1 = as_float("first_failure", first_failure)
    if not np.isfinite(t1) or t1 < 0.0:
        raise InputError(f"first_failure must be a finite time >= 0 [s] (when the first rope fails; 0: at the start), "
                         f"got {first_failure!r}")
    return t1


def tandem_start(lift: TandemLift) -> State:
    """The static start as a state of the two-rope phase (``Phase.TANDEM``): the load at
    rest on both ropes, for a run whose first rope fails later (``first_failure > 0``)."""
    both = lift.static_state("both")
    x = lift._system.tandem_state(both.phase.value, both.vector)
    return State(Phase.TANDEM, x, 0.0, lift._system.initial_extra(Phase.TANDEM.value, x, 0.0))


def second_failure(delay, first_failure: float):
    """The time of the second failure: ``first_failure + delay`` (None: never)."""
    return None if delay is None else first_failure + delay


def _start(lift: TandemLift, initial, first_failure: float = 0.0) -> State:
    if initial is None:
        return tandem_start(lift) if first_failure > 0 else lift.static_state("both")
    if isinstance(initial, SeedState):
        start = lift.seed(initial)
    elif isinstance(initial, State):
        start = initial
    else:
        raise InputError(f"initial must be None, a SeedState or a State, got {type(initial).__name__}")
    _check_coordinates(lift, start)
    return start


#: How near [rad] to +-90 deg the angles below may start. Nearer, the rates' linearisation
#: behind the time-step check is rounding noise (it asked for dt <= 1e-12 s at 1e-6 rad
#: from a pitch of 90 deg, 1e-14 s at 1e-8 rad), so the state is refused for what it is.
SINGULAR_MARGIN = 1e-6
_ROPE_ALPHA = state_slice(Phase.COUPLED, "rope_angles").start


def _check_coordinates(lift: TandemLift, start: State) -> None:
    """A given start at a singular point of the coordinates the model works in: the
    ship's Tait-Bryan pitch of +-90 deg with linear hydrostatics (they act on roll and
    pitch; roll and yaw turn about one axis there and the moment is unbounded), or a
    rigid rope's alpha of +-90 deg (the rope lies along the ship's y axis, and beta no
    longer moves it)."""
    singular = []
    if isinstance(lift.hydrostatics, LinearHydrostatics):
        _roll, pitch, _yaw = start.ship_attitude()
        if abs(np.cos(pitch)) < SINGULAR_MARGIN:
            singular.append(f"the ship's pitch is {np.degrees(pitch):.4f} deg, where the Tait-Bryan roll and pitch "
                            "that the linear hydrostatics act on are singular (gimbal lock: roll and yaw turn about "
                            "one axis)")
    if start.phase is Phase.COUPLED and abs(np.cos(start.vector[_ROPE_ALPHA])) < SINGULAR_MARGIN:
        singular.append(f"the rope angle alpha is {np.degrees(start.vector[_ROPE_ALPHA]):.4f} deg, where the rope "
                        "angles are singular (the rope lies along the ship's y axis and beta no longer moves it)")
    if singular:
        raise InputError(f"the start state is at singular coordinates: {'; '.join(singular)}. Start at least "
                         f"{SINGULAR_MARGIN:g} rad away from +-90 deg")


def _check_run(lift, delay, duration, dt, output_every):
    if not isinstance(lift, TandemLift):
        raise InputError(f"lift must be a TandemLift, got {type(lift).__name__}")
    # conversions only: lol-core checks dt, duration, delay and output_every (validate_run)
    dt = as_float("dt", dt)
    duration = as_float("duration", duration)
    if delay is not None:
        delay = as_float("delay", delay)
    try:
        every = int(output_every)
    except (TypeError, ValueError):
        every = -1
    if every != output_every:
        raise InputError(f"output_every must be a whole number, got {output_every!r}")
    return delay, duration, dt, min(max(every, 0), 2**63)  # lol-core refuses 0 by its rule


def _delay_within(name: str, delay, start: State, duration: float) -> None:
    """A simulation whose delay falls after its end has no second failure: legitimate
    for a run resumed later from its final state, a mistake otherwise, so it is said
    (a sweep's delays beyond the run are outcomes: the rope does not fail). The way out
    delay=None is offered where it is taken (simulate's ``delay``)."""
    end = start.time + duration
    if delay is not None and np.isfinite(delay) and np.isfinite(end) and delay > end + 1e-9 * max(1.0, abs(end)):
        without = ", or give delay=None for a run without it" if name == "delay" else ""
        warnings.warn(f"{name} = {delay:g} s is after the end of the run (t = {end:g} s): the run ends before the "
                      "second failure (roll_at_delay is NaN); resume from its final state to reach it (lol.Simulator "
                      f"steps a run in pieces){without}", UserWarning, stacklevel=3)


def _static_tension(lift: TandemLift, initial, start: State) -> float:
    """The first rope's tension when it fails at t = 0, where the run starts at the static
    start (``initial`` None, or a given state equal to it): NaN otherwise. A given state
    needs no static start: where that is refused or has no solution, it is not this one."""
    if start.time != 0.0 or start.phase is Phase.FREE or lift.hydrostatics is None:
        return np.nan
    if initial is not None:
        try:
            if not np.array_equal(start.vector, lift.static_state().vector):
                return np.nan
        except (InputError, SimulationError):
            return np.nan
    return float(lift.static_rope_tensions[0])


def _finish(ds: xr.Dataset, lift, delay, dt, at_failure, first_tension: float,
            first_failure: float = 0.0) -> xr.Dataset:
    ds.attrs.update({
        "delay": np.nan if delay is None else delay,
        "dt": dt,
        "hook_length": lift.hook_length,
        "gravity": lift.gravity,
        "hydrostatics": repr(lift.hydrostatics),
        "ropes": "elastic" if lift.elastic else "rigid",
        "conventions": "docs/conventions.md",
    })
    ds.attrs["first_failure_time"] = first_failure
    ds.attrs["first_failure_tension"] = first_tension
    ds.attrs["failure_time"] = np.nan
    if at_failure is not None:
        ch = _split(at_failure[None, :])
        ds.attrs["roll_at_delay"] = float(ch["ship_attitude"][0, 0])
        ds.attrs["rope_tension_at_delay"] = float(ch["rope_tension"][0, 0])
        ds.attrs["failure_time"] = float(ch["time"][0, 0])
    # the remaining rope's tension while it holds alone; before the first failure the lesser of both
    # on the arrays, not through xarray's where/fillna (a millisecond a run)
    phase = ds["phase"].values
    both = ds["rope_tensions"].min("rope").values
    tension = np.where(phase == 0, ds["rope_tension"].values, np.where(phase == TANDEM_FLAG, both, np.nan))
    known = ~np.isnan(tension)
    min_tension = float(tension[known].min()) if bool((phase != 1).any()) and known.any() else np.nan
    ds.attrs["min_rope_tension"] = min_tension
    ds.attrs["rope_slack"] = int(min_tension < 0)
    return ds


def simulate(lift: TandemLift, delay: float | None, duration: float, dt: float, initial=None,
             output_every: int = 1, save_states: bool = False, *, capsize_angle: float | None = np.pi / 2,
             keep_partial: bool = True, waves=None, wave_phase: str = "mean", wind=None,
             first_failure: float = 0.0) -> xr.Dataset:
    """Simulate the loss of the tandem load.

    The first rope fails at ``first_failure`` [s] (default 0: at the start); the second
    ``delay`` [s] later (``0``: both at once, ``None``: never), or earlier where its
    tension exceeds its ``breaking_load`` (for its ``breaking_duration``, from the first
    failure on; checked at the end of each step, so the failure time is known to one
    step, attribute ``failure_time``). Before ``first_failure`` the load rides on both
    ropes (the two-rope phase, ``phase`` 2; docs/model.md): in waves the ship moves with
    the load on both ropes. Both failure times are snapped to the time grid within 1e-9 dt
    of a grid point, else the step is split there; a first failure at or after the end of
    the run does not happen within it. Times (``time``, ``failure_time``) are measured from
    the start; attribute ``first_failure_time``, and ``first_failure_tension`` the first
    rope's tension just before it fails. A given ``initial`` state before the first
    failure must be a ``Phase.TANDEM`` state (from a result's row before it); a state on
    the remaining rope must not lie before ``first_failure``. With elastic ropes
    (``lift.ropes``) a slack rope is part of the model (``rope_slack``).
    The start is the static tandem lift unless ``initial`` is a
    :class:`SeedState` or a :class:`State` (e.g. from :meth:`State.from_result`).
    ``duration`` must be a whole number of steps ``dt``. Returns an
    ``xarray.Dataset`` on dimension ``time`` (every ``output_every``-th step).
    ``save_states`` also keeps the force models' internal states (radiation) at every
    output time, which :meth:`State.from_result` needs to resume a run that has them.

    The run stops where the ship capsizes, at the first step with |roll| >= ``capsize_angle``
    [rad] (default 90 deg, as the sweeps; ``None``: run through), attributes ``capsized``
    (1/0) and ``capsize_time``, and a UserWarning where that cuts the run short. A step
    that cannot be taken (the ship leaves its table, the state becomes non-finite) ends
    the run with what was computed, attribute ``ended_early`` (the reason) and a
    RuntimeWarning, unless ``keep_partial=False`` (then SimulationError). ``end_time``:
    where the run ended.

    ``waves``: the run's sea (:class:`lossofload.waves.RegularWave` or
    :class:`~lossofload.waves.IrregularWave`; None: calm water), acting on the ship
    through the lift's ``excitation`` (docs/conventions.md, "Waves and excitation"):
    linear excitation on the mean wetted surface beside the still-water hydrostatics.
    ``wave_phase``: ``"mean"`` (default) takes each component's phase at the ship's mean
    position (W's origin), ``"displaced"`` at the ship COG's current plan position (for a
    ship that drifts sideways; a direct sum at every stage, about 13x the calm step with 200 components). Results carry
    ``wave_elevation`` (0 in calm water) and, with waves, ``wave_work``.

    ``wind``: the run's wind (:class:`lossofload.Wind`; None: none), a force on the ship
    after the waves' (docs/conventions.md, "Wind and cross-flow drag"); results then
    carry ``wind_work``. A steady wind needs the hull's lateral resistance
    (``TandemLift(..., drag=CrossFlowDrag(...))``), or it drives the ship sideways for ever.
    """
    delay, duration, dt, output_every = _check_run(lift, delay, duration, dt, output_every)
    t1 = first_failure_time(first_failure)
    start = _start(lift, initial, t1)
    td = second_failure(delay, t1)
    _delay_within("delay", td, start, duration)
    angle = None if capsize_angle is None else as_float("capsize_angle", capsize_angle)
    run = run_system(lift, waves, wave_phase, wind)
    (records, at_failure, _final), capsize_time, ended, first = run.system.run(
        start.phase.value, start.vector, run.extra(start), start.time, td, duration, dt, output_every,
        bool(save_states), angle, bool(keep_partial), first_failure=t1)
    first_tension = _static_tension(lift, initial, start) if t1 == 0 else np.nan
    if first is not None:
        first_tension = first[1]
    ds = _finish(_dataset(records, lift, run), lift, delay, dt, at_failure, first_tension, t1)
    ds.attrs["waves"] = repr(waves) if waves is not None else ""
    ds.attrs["wave_phase"] = wave_phase if waves is not None else ""
    ds.attrs["wind"] = repr(wind) if wind is not None else ""
    ds.attrs.update(capsized=int(capsize_time is not None),
                    capsize_time=np.nan if capsize_time is None else float(capsize_time),
                    capsize_angle=np.nan if angle is None else angle, ended_early=ended or "",
                    end_time=float(ds.time.values[-1]) if ds.sizes["time"] else float(start.time))
    if ended:
        warnings.warn(f"the run ended early at t = {ds.attrs['end_time']:.3f} s, keeping what was computed: {ended}",
                      RuntimeWarning, stacklevel=2)
    end = start.time + duration
    if capsize_time is not None and capsize_time < end - 1e-9 * max(1.0, abs(end)):
        warnings.warn(f"the ship capsized: |roll| reached {np.degrees(ds.attrs['capsize_angle']):g} deg at "
                      f"t = {capsize_time:.3f} s, where the run stopped (it was to end at t = {end:g} s); give "
                      "capsize_angle=None to run on", UserWarning, stacklevel=2)
    if ds.attrs["rope_slack"] and not lift.elastic:
        warnings.warn(f"the rope tension fell to {ds.attrs['min_rope_tension']:.4g} N: the rope would go slack, "
                      "which the rigid-rope model cannot represent; results after that are outside its validity",
                      RuntimeWarning, stacklevel=2)
    return describe(ds)


def simulate_many(lift: TandemLift, delays: Sequence[float], duration: float, dt: float, initial=None,
                  output_every: int = 1, *, waves=None, wave_phase: str = "mean", wind=None,
                  first_failure: float = 0.0) -> xr.Dataset:
    """Many runs that differ in the delay, in one call: lol-core runs them in parallel
    threads without Python in the loop. Returns a Dataset on ``(delay, time)``; each
    run is the same as ``simulate`` with that delay (and the same ``waves``, ``wind`` and
    ``first_failure``, the first failure of every run; each second failure ``delay``
    after it)."""
    delays = delay_times(delays).tolist()
    _, duration, dt, output_every = _check_run(lift, None, duration, dt, output_every)
    t1 = first_failure_time(first_failure)
    start = _start(lift, initial, t1)
    times = [second_failure(d, t1) for d in delays]
    for i, d in enumerate(times):
        _delay_within(f"delays[{i}]", d, start, duration)
    run = run_system(lift, waves, wave_phase, wind)
    outs = run.system.run_many(start.phase.value, start.vector, run.extra(start), start.time, times, duration, dt,
                               output_every, first_failure=t1)
    ds = _dataset(np.stack([o[0] for o in outs]), lift, run, ("delay",))
    ds = ds.assign_coords(delay=xr.Variable("delay", np.array(delays)))
    roll = [float(_split(o[1][None, :])["ship_attitude"][0, 0]) if o[1] is not None else np.nan for o in outs]
    ds["roll_at_delay"] = xr.Variable("delay", np.array(roll),
                                      {"description": "roll at the second failure; NaN where the "
                                                      "delay is after the end of the run (no failure)"})
    ds.attrs.update({"dt": dt, "hook_length": lift.hook_length, "gravity": lift.gravity, "first_failure_time": t1,
                     "ropes": "elastic" if lift.elastic else "rigid", "conventions": "docs/conventions.md"})
    return describe(ds)


class Simulator:
    """A run stepped from Python, for coupling lossofload to other code step by step.

    ``Simulator(lift, dt, delay=None, initial=None, first_failure=0.0)`` starts where
    :func:`simulate` starts (the static start unless ``initial``; on both ropes until
    ``first_failure``) and checks the time step once; ``step(n)`` advances n steps of
    ``dt`` on lol-core's stepper, the same steps as ``simulate`` (the first failure at
    ``first_failure``, the second ``delay`` after it, or by tension where the remaining
    rope has a breaking load). ``state`` is the :class:`State` now, ``time`` its time,
    ``failure`` ``(time, tension)`` of the second failure or None, ``first_failure``
    ``(time, first rope's tension)`` of the first failure once it has happened (None for
    a run that starts after it). After an error (the ship leaves its
    table) the run has ended: ``step`` refuses, ``state`` is where the failing call began.
    ``waves``, ``wave_phase``, ``wind``: the run's sea and wind, as in :func:`simulate`
    (the state's force-model states then end with the wave work, then the wind work).
    """

    def __init__(self, lift: TandemLift, dt: float, *, delay: float | None = None, initial=None, waves=None,
                 wave_phase: str = "mean", wind=None, first_failure: float = 0.0) -> None:
        delay, _, dt, _ = _check_run(lift, delay, 0.0, dt, 1)
        t1 = first_failure_time(first_failure)
        start = _start(lift, initial, t1)
        self.lift, self.dt = lift, dt
        run = run_system(lift, waves, wave_phase, wind)
        self._core = _core.Simulator(run.system, start.phase.value, start.vector, run.extra(start), start.time, dt,
                                     second_failure(delay, t1), t1)

    def step(self, n: int = 1) -> None:
        """Advance ``n`` steps of ``dt``."""
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
            raise InputError(f"n must be a whole number of steps >= 0, got {n!r}")
        self._core.step(int(n))

    @property
    def state(self) -> State:
        kind, vector, extra, time = self._core.state
        return State(Phase(kind), vector, time, extra)

    @property
    def time(self) -> float:
        return float(self._core.state[3])

    @property
    def failure(self) -> tuple[float, float] | None:
        return self._core.failure

    @property
    def first_failure(self) -> tuple[float, float] | None:
        return self._core.first_failure
