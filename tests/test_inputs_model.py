"""Bad input is refused with a ValueError that names it (issue 2)."""
import lossofload as lol
import numpy as np
import pytest
from conftest import EYES, TIPS, make_lift
from lossofload.errors import InputError


@pytest.mark.parametrize("mass, inertia, match", [
    (0.0, np.eye(3), "mass"),
    (-5.0, np.eye(3), "mass"),
    (np.nan, np.eye(3), "mass"),
    (1.0, np.diag([1.0, 1.0, np.inf]), "inertia"),
    (1.0, np.array([[1.0, 0.5, 0], [0, 1, 0], [0, 0, 1]]), "inertia must be symmetric"),
    (1.0, np.diag([1.0, -1.0, 1.0]), "inertia must be positive definite"),
    (1.0, np.diag([1.0, 1.0, 5.0]), "triangle inequality"),
    (1.0, np.eye(2), "inertia must have shape"),
])
def test_rigid_body_refuses(mass, inertia, match):
    with pytest.raises(InputError, match=match):
        lol.RigidBody(mass=mass, inertia=inertia)


def test_linear_hydrostatics_refuses():
    with pytest.raises(InputError, match="stiffness must be symmetric"):
        lol.LinearHydrostatics(np.array([[1.0, 2, 0], [0, 1, 0], [0, 0, 1]]), 1.0)
    with pytest.raises(InputError, match="stiffness contains NaN"):
        lol.LinearHydrostatics(np.diag([1.0, np.nan, 1.0]), 1.0)
    with pytest.raises(InputError, match="buoyancy"):
        lol.LinearHydrostatics(np.eye(3), np.inf)


@pytest.mark.parametrize("kw, match", [
    (dict(hook_length=0.0), "hook_length must be positive"),
    (dict(hook_length=-3.0), "hook_length must be positive"),
    (dict(hook_length=np.nan), "hook_length must be finite"),
    (dict(crane_tips=[[0, 0, np.nan], TIPS[1]]), "crane_tips contains NaN"),
    (dict(eyes=[EYES[0]]), r"eyes must have shape \(2, 3\)"),
    (dict(eyes=[[7.0, 0.0, 2.92], EYES[1]]), "crane_tips and eyes do not let both ropes hang vertically"),
    (dict(crane_tips=[TIPS[0], TIPS[0]], eyes=[EYES[0], EYES[0]]), "crane tips coincide"),
    (dict(gravity=-9.81), "gravity must be >= 0"),
])
def test_tandem_lift_refuses(kw, match):
    with pytest.raises(InputError, match=match):
        make_lift(**kw)


def test_load_cog_outside_the_ropes_is_refused():
    # Both eyes forward of the COG: one rope would have to push.
    with pytest.raises(InputError, match="eyes place the load COG outside the two ropes.*one rope would push"):
        make_lift(eyes=[[16.64, 0.0, 2.92], [4.0, 0.0, 2.92]])


@pytest.mark.parametrize("kw, match", [
    (dict(dt=0.0), "dt must be positive"),
    (dict(dt=-0.01), "dt must be positive"),
    (dict(dt=np.nan), "dt must be positive and finite"),
    (dict(delay=-1.0), "delay must be finite and >= 0"),
    (dict(delay=np.inf), "delay must be finite"),
    (dict(duration=-1.0), "duration must be finite and >= 0"),
    (dict(duration=1.005, dt=0.01), "duration must be a whole number of time steps"),
    (dict(output_every=0), "output_every"),
])
def test_simulate_refuses(lift, kw, match):
    args = dict(delay=1.0, duration=1.0, dt=0.01)
    args.update(kw)
    with pytest.raises(InputError, match=match):
        lol.simulate(lift, **args)


def test_seed_state_refuses():
    with pytest.raises(InputError, match="SeedState y must have shape"):
        lol.SeedState(np.zeros(10), np.zeros(11))
    with pytest.raises(InputError, match="SeedState ydot contains NaN"):
        lol.SeedState(np.zeros(11), np.r_[np.zeros(10), np.nan])


def test_no_static_start_without_water():
    lift = make_lift(hydrostatics=False)
    with pytest.raises(InputError, match="hydrostatics is None"):
        lol.simulate(lift, delay=1.0, duration=1.0, dt=0.01)


def test_a_time_step_too_large_for_the_fastest_mode_is_refused(lift):
    # The fastest mode of the test case (the load's pitch pendulum about its eye,
    # coupled to heave and pitch) has a period of a few seconds; dt = 2 s would diverge.
    with pytest.raises(InputError, match=r"dt = 2(\.0)? s is too large: the fastest mode .* RK4 needs dt <="):
        lol.simulate(lift, delay=None, duration=2000.0, dt=2.0)
    # just below the reported limit the run goes through and stays finite
    msg = ""
    try:
        lol.simulate(lift, delay=None, duration=2000.0, dt=2.0)
    except ValueError as e:
        msg = str(e)
    limit = float(msg.rsplit("dt <=", 1)[1].split()[0])
    dt_ok = np.floor(limit * 900) / 1000
    res = lol.simulate(lift, delay=None, duration=200 * dt_ok, dt=dt_ok)
    assert np.all(np.isfinite(res.ship_position))


def test_delay_before_a_resumed_coupled_state_is_refused(lift):
    first = lol.simulate(lift, delay=None, duration=2.0, dt=0.01)
    with pytest.raises(InputError, match="delay"):
        lol.simulate(lift, delay=1.0, duration=1.0, dt=0.01, initial=lol.State.from_result(first))
