"""Runs from a given start state: they need no static start of their own, and the
static tension of the first rope is reported only where the run starts there."""
import cases
import lossofload as lol
import numpy as np
import pytest

WEIGHT = (cases.SHIP_MASS + cases.LOAD_MASS) * 9.81


def test_a_run_from_a_seed_state_needs_no_static_start():
    # Zero stiffness with the buoyancy at the COG: the lift has no static start (refused),
    # but a run from a given state is well defined. The buoyancy equals the weight of ship
    # and load whatever the pose, so no net external force acts: the common centre of mass
    # of ship and load stays where it started, through both failures (the load falls
    # tens of metres after the second).
    lift = cases.dissertation_lift().replace(hydrostatics=lol.LinearHydrostatics(np.zeros((3, 3)), WEIGHT))
    with pytest.raises(lol.InputError):
        lift.static_state()
    y = np.zeros(11)
    y[7], y[9] = 0.05, 0.1  # the rope out of plumb fore and aft, the load pitched on it
    res = lol.simulate(lift, delay=2.0, duration=5.0, dt=0.01, initial=lol.SeedState(y, np.zeros(11)))
    m_s, m_l = cases.SHIP_MASS, cases.LOAD_MASS
    com = ((m_s * res.ship_position + m_l * res.load_position) / (m_s + m_l)).values
    assert np.ptp(res.load_position.values, axis=0).max() > 10.0  # the bodies move far ...
    np.testing.assert_allclose(com, np.broadcast_to(com[0], com.shape), rtol=0, atol=1e-6)  # ... their COM does not
    assert np.isnan(res.attrs["first_failure_tension"])


def test_the_first_failure_tension_is_the_static_one_only_from_the_static_start():
    # counter-ballasted upright with vertical ropes and the eyes symmetric about the load
    # COG: each rope carries half the load's weight
    lift = cases.dissertation_lift()
    half = cases.LOAD_MASS * 9.81 / 2
    for initial in (None, lift.static_state()):
        res = lol.simulate(lift, delay=None, duration=0.1, dt=0.01, initial=initial)
        assert res.attrs["first_failure_tension"] == pytest.approx(half, rel=1e-9)
    y = np.zeros(11)
    y[9] = 0.1
    res = lol.simulate(lift, delay=None, duration=0.1, dt=0.01, initial=lol.SeedState(y, np.zeros(11)))
    assert np.isnan(res.attrs["first_failure_tension"])


def test_a_state_from_many_runs_is_taken_from_the_run_chosen():
    lift = cases.dissertation_lift()
    many = lol.simulate_many(lift, [0.3, 0.6], duration=1.0, dt=0.01)
    with pytest.raises(lol.InputError, match=r"2 runs on \['delay'\].*State.from_result\(result.sel\(delay=0.3\)\)"):
        lol.State.from_result(many)
    for delay in (0.3, 0.6):  # each run of simulate_many is the run of simulate with its delay
        one = lol.simulate(lift, delay=delay, duration=1.0, dt=0.01)
        np.testing.assert_array_equal(lol.State.from_result(many.sel(delay=delay)).vector,
                                      lol.State.from_result(one).vector)
