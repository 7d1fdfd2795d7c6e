"""The two-rope phase before a first failure at ``first_failure`` > 0 (docs/model.md,
"The two-rope phase"): the static start is its equilibrium, the rigid constraints hold
and conserve energy, the parallelogram swings with a point pendulum's period, the load
bounces on two springs in parallel, and the first failure is velocity-continuous."""
from __future__ import annotations

import warnings

import lossofload as lol
import numpy as np
import pytest
from cases import LOAD_MASS, dissertation_lift
from lossofload.model.bodies import RigidBody
from lossofload.model.linear import LinearHydrostatics
from lossofload.model.simulation import tandem_start
from lossofload.model.state import Phase, State, state_slice

ROPE = lol.Rope(ea=7.5e7, falls=16)
NEVER = 1e6  # a first failure long after the end of every run here


def _quiet(lift, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return lol.simulate(lift, *args, **kw)


def _rot(q):
    w, x, y, z = np.moveaxis(q, -1, 0)
    return np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                     np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                     np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)


def _rope_lengths(lift, res):
    """|eye_i - tip_i| of both ropes at every row, from the bodies' poses."""
    rs, rl = _rot(res.ship_quaternion.values), _rot(res.load_quaternion.values)
    out = []
    for i in range(2):
        tip = res.ship_position.values + rs @ lift.crane_tips[i]
        eye = res.load_position.values + rl @ lift.eyes[i]
        out.append(np.linalg.norm(eye - tip, axis=-1))
    return np.array(out)


def _swinging(lift, velocity, omega=(0.0, 0.0, 0.0)) -> State:
    """The static start on both ropes with the load given a velocity (E) and angular
    velocity (load axes) that keep both vertical ropes at their length."""
    s = tandem_start(lift)
    x = s.vector.copy()
    x[state_slice(Phase.TANDEM, "load_velocity")] = velocity
    x[state_slice(Phase.TANDEM, "load_angular_velocity")] = omega
    return State(Phase.TANDEM, x, 0.0, s.extra)


def _fixed_ship_lift(**kw):
    """The test case below a ship so heavy and stiffly held that it stays put."""
    mass, g = 1e13, 9.81
    hydro = LinearHydrostatics(stiffness=np.diag([1e15, 1e19, 1e19]), buoyancy=(mass + LOAD_MASS) * g, z_ref=0.0)
    return dissertation_lift(hydrostatics=False).replace(ship=RigidBody(mass=mass, inertia=np.diag([1e17] * 3)),
                                                         hydrostatics=hydro, **kw)


def _period(t, y):
    """Mean period from the upward zero crossings of y - mean(y) (linear interpolation)."""
    y = y - y.mean()
    i = np.nonzero((y[:-1] < 0) & (y[1:] >= 0))[0]
    tc = t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])
    return (tc[-1] - tc[0]) / (len(tc) - 1)


@pytest.mark.slow
@pytest.mark.parametrize("elastic", [False, True])
def test_in_calm_water_a_later_first_failure_is_the_run_shifted_and_nothing_moves_before(elastic):
    lift = dissertation_lift(**({"ropes": [ROPE, ROPE]} if elastic else {}))
    dt, t1 = 0.005, 5.0
    now = _quiet(lift, 2.0, 8.0, dt)
    later = _quiet(lift, 2.0, 8.0 + t1, dt, first_failure=t1)
    k = int(round(t1 / dt))
    assert later.attrs["first_failure_time"] == t1 and later.attrs["failure_time"] == pytest.approx(t1 + 2.0)
    assert np.all(later.phase.values[:k] == 2) and np.all(later.phase.values[k:] != 2)
    for name in ("ship_attitude", "ship_position", "load_position", "load_velocity"):
        a, b = now[name].values, later[name].values[k:]
        assert np.abs(a - b).max() <= 1e-9 * max(np.abs(a).max(), 1.0), name
    for name in ("ship_position", "load_position"):
        moved = np.abs(later[name].values[:k + 1] - later[name].values[0]).max()
        assert moved < 1e-9, f"{name} moved {moved} m before the first failure"
    # both ropes carry the load before it, the first rope's tension is the static one
    tensions = later.rope_tensions.values[:k]
    assert np.allclose(tensions.sum(axis=1), LOAD_MASS * lift.gravity, rtol=1e-9)
    assert later.attrs["first_failure_tension"] == pytest.approx(lift.static_rope_tensions[0], rel=1e-9)


@pytest.mark.slow
def test_the_rigid_two_rope_phase_conserves_energy_and_holds_both_ropes_in_length():
    lift = dissertation_lift()
    start = _swinging(lift, [0.3, 0.2, 0.0], [0.0, 0.0, 0.02])
    res = _quiet(lift, None, 60.0, 0.01, initial=start, first_failure=NEVER)
    assert np.all(res.phase.values == 2)
    e = res.total_energy.values
    drift = np.abs(e - e[0]).max()
    swing = res.kinetic_energy_load.values.max()
    drift_len = np.abs(_rope_lengths(lift, res) - lift.hook_length).max()
    print(f"\nenergy drift {drift:.3e} J of {abs(e[0]):.3e} J (load kinetic up to {swing:.3e} J); "
          f"rope length drift {drift_len:.3e} m")
    assert swing > 1e4, "the load swings"
    assert drift < 1e-6 * swing
    assert drift_len < 1e-9


@pytest.mark.slow
def test_the_rigid_parallelogram_swings_with_the_period_of_a_point_pendulum():
    lift = _fixed_ship_lift()
    start = _swinging(lift, [0.05, 0.0, 0.0])
    res = _quiet(lift, None, 40.0, 0.005, initial=start, first_failure=NEVER)
    period = _period(res.time.values, res.load_position.sel(axis="x").values)
    point = 2 * np.pi * np.sqrt(lift.hook_length / lift.gravity)
    # the load translates: no rotation in this mode
    assert np.abs(res.load_angular_velocity.values).max() < 1e-6
    assert period == pytest.approx(point, rel=0.005)


@pytest.mark.slow
def test_the_elastic_load_bounces_on_two_springs_in_parallel():
    k_tip = 4e8
    # equal ropes and tips either side of the load COG: the bounce is a pure heave
    lift = _fixed_ship_lift(ropes=[ROPE, ROPE], tip_stiffness=[np.eye(3) * k_tip] * 2)
    start = _swinging(lift, [0.0, 0.0, 0.01])
    res = _quiet(lift, None, 6.0, 0.001, initial=start, first_failure=NEVER)
    period = _period(res.time.values, res.load_position.sel(axis="z").values)
    k = ROPE.falls * ROPE.ea / lift.hook_length
    k_eff = 1.0 / (1.0 / k + 1.0 / k_tip)  # each rope in series with its tip
    expected = 2 * np.pi / np.sqrt((k_eff + k_eff) / LOAD_MASS)
    assert period == pytest.approx(expected, rel=0.01)


@pytest.mark.slow
def test_the_rigid_first_failure_keeps_the_load_velocity_and_the_energy():
    lift = dissertation_lift()
    start = _swinging(lift, [0.3, 0.2, 0.0], [0.0, 0.0, 0.02])
    t1, dt = 3.0, 0.01
    # a first failure at the end of a run is not within it: one step more
    on_both = _quiet(lift, None, t1 + dt, dt, initial=start, first_failure=NEVER)
    failed = _quiet(lift, None, t1 + dt, dt, initial=start, first_failure=t1)
    k = int(round(t1 / dt))
    assert failed.phase.values[k] == 0 and on_both.phase.values[k] == 2 and failed.phase.values[k - 1] == 2
    a, b = on_both.isel(time=k), failed.isel(time=k)
    v = a.load_velocity.values
    assert np.abs(b.load_velocity.values - v).max() <= 1e-9 * np.abs(v).max()
    assert float(b.total_energy) == pytest.approx(float(a.total_energy), rel=1e-9)
    assert np.array_equal(a.ship_velocity.values, b.ship_velocity.values)


@pytest.mark.slow
def test_a_delay_sweep_with_a_later_first_failure_equals_its_runs():
    lift = dissertation_lift()
    delays = [0.0, 0.73, 2.0]
    sw = lol.sweep_delay(lift, delays, 6.0, 0.02, first_failure=1.5, early_stop=False)
    for d, roll_max, failure in zip(delays, sw.roll_max.values, sw.failure_time.values):
        res = _quiet(lift, d, 6.0, 0.02, first_failure=1.5)
        assert failure == res.attrs["failure_time"] == pytest.approx(1.5 + d)
        side = 1.0 if lift.load_arm >= 0 else -1.0
        assert roll_max == (side * res.ship_attitude.sel(angle="roll")).max()


@pytest.mark.slow
def test_in_waves_the_rigid_ropes_keep_their_length_over_a_minute():
    from dataclasses import replace

    from lossofload.io.bem import read_capytaine
    from lossofload.waves import RegularWave

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        h = read_capytaine("tests/data/cylinder_excitation.nc")
    lift = lol.demo.demo_lift()
    lift = lift.replace(excitation=replace(h, reference_point=np.asarray(lift.ship.cog, float)))
    res = _quiet(lift, None, 60.0, 0.01, waves=RegularWave(3.0, 0.8, heading=np.pi / 2), first_failure=NEVER)
    assert np.all(res.phase.values == 2)
    assert np.abs(res.load_velocity.values).max() > 1e-3, "the waves move the load"
    drift = np.abs(_rope_lengths(lift, res) - lift.hook_length).max()
    assert drift < 1e-9, f"the ropes' lengths drift by {drift} m"


@pytest.mark.slow
def test_the_early_stop_after_a_later_first_failure_keeps_the_outcomes():
    lift = dissertation_lift(damping=lol.RollDamping(2e8))
    delays = [0.0, 1.0, 3.0]
    kw = dict(first_failure=4.0)
    full = lol.sweep_delay(lift, delays, 60.0, 0.02, early_stop=False, **kw)
    stopped = lol.sweep_delay(lift, delays, 60.0, 0.02, early_stop=True, **kw)
    assert stopped.attrs["early_stop"] == 1 and np.all(stopped.end_time.values < 60.0)
    assert np.all(stopped.end_time.values > 4.0 + np.array(delays)), "no run stops before its second failure"
    for name in ("roll_max", "time_of_roll_max", "capsized", "failure_time", "roll_at_delay"):
        np.testing.assert_array_equal(stopped[name].values, full[name].values)


def test_the_simulator_and_a_sampled_configuration_take_the_first_failure_as_simulate_does():
    lift = dissertation_lift()
    t1, delay, dt = 1.0, 0.5, 0.02
    res = _quiet(lift, delay, 3.0, dt, first_failure=t1)
    sim = lol.Simulator(lift, dt, delay=delay, first_failure=t1)
    sim.step(150)
    assert sim.first_failure == (t1, pytest.approx(lift.static_rope_tensions[0], rel=1e-9))
    assert sim.failure[0] == t1 + delay
    np.testing.assert_array_equal(sim.state.vector, State.from_result(res).vector)
    # one sample per first failure (the Monte Carlo's entry): the outcome of a sweep of that lift
    side = 1.0 if lift.load_arm >= 0 else -1.0
    out = lift._system.sample_configurations(np.array([lift.crane_tips] * 2), np.array([lift.hook_length] * 2),
                                             np.array([delay, delay]), 3.0, dt, side, np.pi / 2, False,
                                             first_failures=np.array([0.0, t1]))
    for i, first in enumerate([0.0, t1]):
        sw = lol.sweep_delay(lift, [delay], 3.0, dt, first_failure=first, early_stop=False)
        assert out["roll_max"][i] == sw.roll_max.values[0]
        assert out["failure_time"][i] == first + delay


def test_a_run_resumed_before_its_first_failure_is_the_run():
    lift = dissertation_lift()
    t1, dt = 1.0, 0.02
    res = _quiet(lift, 0.5, 2.0, dt, first_failure=t1)
    mid = State.from_result(res, time=0.6)
    assert mid.phase is Phase.TANDEM
    rest = _quiet(lift, 0.5, 1.4, dt, initial=mid, first_failure=t1)
    np.testing.assert_allclose(rest.ship_attitude.values[-1], res.ship_attitude.values[-1], rtol=0, atol=1e-14)
    np.testing.assert_array_equal(State.from_result(rest).vector, State.from_result(res).vector)
