"""The second failure, the free phase, static states and resuming."""
import lossofload as lol
import numpy as np
import pytest
from conftest import LOAD_MASS, SHIP_MASS, STIFFNESS, make_lift
from scipy.spatial.transform import Rotation

BODY = ["ship_position", "ship_velocity", "ship_quaternion", "ship_angular_velocity",
        "load_position", "load_velocity", "load_quaternion", "load_angular_velocity"]


def test_state_is_continuous_at_the_second_failure():
    # The row at t_d = 5.0 s of a run with the failure is the free state made by the
    # state transformation (eqs. 2.64-2.69); the same row of a run without a failure
    # is the coupled state. Every body quantity must agree.
    lift = make_lift()
    cut = lol.simulate(lift, delay=5.0, duration=6.0, dt=0.01)
    ref = lol.simulate(lift, delay=None, duration=6.0, dt=0.01)
    a, b = cut.sel(time=5.0, method="nearest"), ref.sel(time=5.0, method="nearest")
    assert int(a.phase) == 1 and int(b.phase) == 0
    for name in BODY:
        scale = max(1.0, float(np.abs(b[name]).max()))
        assert np.abs(a[name] - b[name]).max() <= 1e-12 * scale, name
    assert float(cut.attrs["roll_at_delay"]) == pytest.approx(float(b.ship_attitude.sel(angle="roll")), abs=1e-14)
    # Before the failure both runs are the same run.
    before = cut.time < 5.0 - 1e-9
    for name in BODY:
        np.testing.assert_array_equal(cut[name].where(before, drop=True), ref[name].where(before, drop=True))
    # After it, the rope carries nothing and its angles no longer exist.
    after = cut.where(cut.phase == 1, drop=True)
    assert np.all(after.rope_tension == 0.0) and np.all(np.isnan(after.rope_angles))


def test_failure_between_grid_points_keeps_velocities_continuous():
    # t_d = 5.004 splits one step. Velocities are continuous: at the grid point after
    # t_d they differ from the no-failure run by about the jump in acceleration times
    # 0.006 s, not by a jump in velocity.
    lift = make_lift()
    cut = lol.simulate(lift, delay=5.004, duration=5.02, dt=0.01)
    ref = lol.simulate(lift, delay=None, duration=5.02, dt=0.01)
    g = lift.gravity
    for name in ("ship_velocity", "load_velocity"):
        d = np.abs(cut[name].sel(time=5.01, method="nearest") - ref[name].sel(time=5.01, method="nearest")).max()
        assert float(d) < 2.0 * g * 0.006, name
    # and the grid points before t_d agree exactly
    np.testing.assert_array_equal(cut.ship_velocity.sel(time=5.0, method="nearest"),
                                  ref.ship_velocity.sel(time=5.0, method="nearest"))


@pytest.mark.filterwarnings("ignore:the rope tension")
def test_free_load_moves_at_constant_velocity_and_angular_momentum_without_gravity():
    lift = make_lift(gravity=0.0, hydrostatics=False)
    rng = np.random.default_rng(7)
    seed = lol.SeedState(np.r_[np.zeros(3), rng.uniform(-0.3, 0.3, 8)], rng.uniform(-0.3, 0.3, 11))
    res = lol.simulate(lift, delay=2.0, duration=12.0, dt=0.002, initial=seed, output_every=10)
    free = res.where(res.phase == 1, drop=True)
    v = free.load_velocity.values
    assert np.abs(v - v[0]).max() <= 1e-12 * np.abs(v).max()
    r = Rotation.from_quat(free.load_quaternion.values, scalar_first=True).as_matrix()
    h = np.einsum("tij,jk,tk->ti", r, lift.load.inertia, free.load_angular_velocity.values)
    assert np.abs(h - h[0]).max() <= 1e-10 * np.linalg.norm(h[0])
    # the load tumbles (angular velocity in load axes changes) while H stays
    assert np.ptp(free.load_angular_velocity.values, axis=0).max() > 1e-3
    # the ship keeps its own momentum after it lets go
    vs = free.ship_velocity.values
    assert np.abs(vs - vs[0]).max() <= 1e-12 * max(np.abs(vs).max(), 1e-3)


@pytest.mark.parametrize("upright", [False, True])
def test_load_hanging_on_the_remaining_rope_stays_at_rest(upright):
    lift = make_lift(upright=upright)
    start = lift.static_state("remaining")
    res = lol.simulate(lift, delay=None, duration=10.0, dt=0.01, initial=start)
    for name in ("ship_position", "load_position"):
        assert float(np.abs(res[name] - res[name].isel(time=0)).max()) < 1e-9, name
    assert float(np.abs(res.ship_attitude - res.ship_attitude.isel(time=0)).max()) < 1e-11
    # The load hangs plumb below the remaining eye and the rope carries its weight.
    x0 = res.isel(time=0)
    np.testing.assert_allclose(res.rope_tension, LOAD_MASS * lift.gravity, rtol=1e-10)
    hook = x0.load_position.values + Rotation.from_quat(x0.load_quaternion.values, scalar_first=True).apply(
        lift.eyes[1])
    assert np.hypot(*(hook - x0.load_position.values)[:2]) < 1e-10


def test_static_start_balances_forces():
    lift = make_lift()
    t = lift.static_rope_tensions
    w = LOAD_MASS * lift.gravity
    assert t.sum() == pytest.approx(w, rel=1e-12)
    assert np.all(t > 0.4 * w)
    # heave: diagonal stiffness, so the ship rises by (buoyancy - total weight) / k_zz
    s = lift.static_state()
    excess = 2.0e6
    lift_b = lol.TandemLift(lift.ship, lift.load, lift.crane_tips, lift.eyes, lift.hook_length,
                            lol.LinearHydrostatics(STIFFNESS, (SHIP_MASS + LOAD_MASS) * lift.gravity + excess, 0.5),
                            lift.gravity)
    assert lift_b.static_state().vector[2] == pytest.approx(0.5 + excess / STIFFNESS[0, 0], rel=1e-12)
    # upright with counter-ballast: the start has no heel
    up = make_lift(upright=True).static_state()
    roll = Rotation.from_quat(up.vector[3:7], scalar_first=True).as_euler("ZYX")[2]
    assert abs(roll) < 1e-3
    assert abs(Rotation.from_quat(s.vector[3:7], scalar_first=True).as_euler("ZYX")[2]) > 0.3


def test_resume_from_a_saved_state_continues_the_run():
    lift = make_lift()
    full = lol.simulate(lift, delay=6.6, duration=10.0, dt=0.01)
    first = lol.simulate(lift, delay=6.6, duration=4.0, dt=0.01)
    rest = lol.simulate(lift, delay=6.6, duration=6.0, dt=0.01, initial=lol.State.from_result(first))
    for name in BODY:
        np.testing.assert_allclose(rest[name].values, full[name].sel(time=rest.time, method="nearest").values,
                                   rtol=0, atol=1e-9 * max(1.0, float(np.abs(full[name]).max())))


def test_simulate_many_equals_single_runs():
    lift = make_lift()
    delays = [0.0, 1.234, 3.3, 5.0]
    many = lol.simulate_many(lift, delays, duration=8.0, dt=0.01)
    for d in delays:
        one = lol.simulate(lift, delay=d, duration=8.0, dt=0.01)
        np.testing.assert_array_equal(many.ship_attitude.sel(delay=d).values, one.ship_attitude.values)
        assert float(many.roll_at_delay.sel(delay=d)) == one.attrs["roll_at_delay"]


def test_synchronous_loss_releases_the_load_at_rest():
    lift = make_lift()
    res = lol.simulate(lift, delay=0.0, duration=2.0, dt=0.01)
    assert np.all(res.phase == 1)
    # free fall of the load from rest: z(t) = z0 - g t^2 / 2 exactly (RK4 is exact)
    z = res.load_position.sel(axis="z").values
    t = res.time.values
    np.testing.assert_allclose(z, z[0] - 0.5 * lift.gravity * t**2, rtol=0, atol=1e-9)


def test_negative_tension_is_reported():
    # Ship lifted 10 m above equilibrium: it falls faster than g and the rope would push.
    lift = make_lift()
    y = np.zeros(11)
    y[2] = 10.0
    with pytest.warns(RuntimeWarning, match="slack"):
        res = lol.simulate(lift, delay=None, duration=2.0, dt=0.01, initial=lol.SeedState(y, np.zeros(11)))
    assert res.attrs["rope_slack"] == 1 and res.attrs["min_rope_tension"] < 0


def test_delay_equal_to_duration_has_no_free_phase(demo_lift):
    res = lol.simulate(demo_lift, 4.0, 4.0, 0.01)
    assert float(res.time.values[-1]) == pytest.approx(4.0)
    assert np.all(res.phase.values == 0)
