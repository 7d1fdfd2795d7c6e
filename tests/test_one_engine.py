"""The Python layer on the one engine (lol-core): delays beyond the run, the Monte Carlo
wiring (delay-only and over configurations), input errors raised before any work, and
the exception hierarchy. Fast tests on the demo ship, short runs."""
import time
import warnings

import lossofload as lol
import numpy as np
import pytest
import scipy.stats as st
from lossofload.errors import InputError

DT = 0.01


@pytest.fixture(scope="module")
def lift():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the demo data's known BEM / table warnings
        return lol.demo.demo_lift()


def load_side(lift) -> float:
    """+1 if the cranes are on the +y side (as studies/sweep.py's ``side``), else -1."""
    return 1.0 if np.mean(lift.crane_tips[:, 1]) >= 0 else -1.0


def test_sweep_accepts_delays_beyond_the_duration(lift):
    sw = lol.sweep_delay(lift, [2.0, 10.0], 5.0, DT)
    assert sw.failed.values.tolist() == [True, False]
    assert np.isfinite(sw.roll_at_delay.values[0]) and np.isnan(sw.roll_at_delay.values[1])
    assert np.isnan(sw.rope_tension_at_delay.values[1])
    # the row beyond the run is the coupled phase alone: its phi_max is that of a run
    # in which the second rope never fails, roll taken away from the load side
    coupled = lol.simulate(lift, None, 5.0, DT)
    roll = coupled.ship_attitude.sel(angle="roll").values
    assert np.all(coupled.phase.values == 0)
    expected = float(np.max(load_side(lift) * roll))
    assert abs(float(sw.roll_max.values[1]) - expected) <= 1e-12
    assert float(sw.end_time.values[1]) == pytest.approx(5.0)


def test_monte_carlo_with_delays_beyond_the_duration(lift):
    duration = 5.0
    mc = lol.monte_carlo(lift, st.expon(scale=3.0), n=20, seed=2, duration=duration, dt=DT)
    delays = mc.delay.values
    assert 0 < np.sum(delays < duration) < 20  # the seed gives both kinds of sample
    sw = lol.sweep_delay(lift, delays, duration, DT)
    # monte_carlo's Dataset has no `failed` (at this commit); the sweep of the same delays has
    failed = mc.failed.values if "failed" in mc else sw.failed.values
    assert int(np.sum(failed)) == int(np.sum(delays < duration))
    np.testing.assert_array_equal(mc.roll_max.values, sw.roll_max.values)
    assert np.all(np.isfinite(mc.roll_max.values))


def test_huge_duration_is_an_input_error_before_any_work(lift):
    t0 = time.perf_counter()
    with pytest.raises(lol.InputError, match="duration"):
        lol.simulate(lift, None, duration=1e9, dt=DT)
    assert time.perf_counter() - t0 < 1.0


def test_zero_quaternions_are_an_input_error(lift):
    extra = lift.static_state().extra
    t0 = time.perf_counter()
    with pytest.raises(lol.InputError, match="quaternion"):
        state = lol.State("coupled", np.zeros(24), extra=extra)
        lol.simulate(lift, 1.0, 2.0, DT, initial=state)
    assert time.perf_counter() - t0 < 1.0


def test_delay_equal_to_duration_has_no_free_phase(lift):
    res = lol.simulate(lift, 4.0, 4.0, DT)
    assert float(res.time.values[-1]) == pytest.approx(4.0)
    assert np.all(res.phase.values == 0)


def test_input_error_is_a_value_error_and_a_loss_of_load_error():
    assert issubclass(lol.InputError, ValueError)
    assert issubclass(lol.InputError, lol.LossOfLoadError)
    with pytest.raises(InputError):
        raise lol.InputError("x")


def test_configuration_monte_carlo_equals_per_system_sweeps(lift):
    """The one-call path (System.sample_configurations, one lol-core call over threads)
    against the per-system path (a lift per sample, its own delay sweep). Both run the
    same core, so this checks the Python wiring (drawing order, which length goes with
    which delay, the roll sign, the static start), not the integrator."""
    h0 = lift.hook_length
    mc = lol.monte_carlo(lift, st.uniform(0.0, 6.0), n=3, seed=5, duration=5.0, dt=DT,
                         inputs={"hook_length": st.uniform(h0 - 2.0, 4.0)})
    assert mc.hook_length.dims == ("sample",) and len(set(mc.hook_length.values)) == 3
    for h, d, roll in zip(mc.hook_length.values, mc.delay.values, mc.roll_max.values):
        one = lol.sweep_delay(lift.replace(hook_length=float(h)), [float(d)], 5.0, DT)
        assert abs(float(one.roll_max[0]) - float(roll)) <= 1e-12, (h, d)


def test_configuration_monte_carlo_refuses_sweep_execution_options_by_name():
    lift = lol.demo.demo_lift()
    with pytest.raises(lol.InputError, match="progress"):
        lol.monte_carlo(lift, st.uniform(0, 5), n=2, seed=1, duration=2.0, dt=0.01,
                        inputs={"hook_length": st.uniform(14, 1)}, progress=True)


def test_the_readme_own_ship_recipe_runs_with_the_defaults():
    """The README's recipe: a table from a hull and a TandemLift, both with their default
    gravity (lossofload.constants.GRAVITY), float and run; the ship floats at the box's
    draught m / (rho L B), an analytic check of the level-floating start."""
    length, beam, depth, kg = 60.0, 12.0, 8.0, 4.0
    hull = lol.Hull.box(length, beam, depth, reference_point=(length / 2, 0.0, kg))
    table = lol.HydrostaticTable.from_hull(hull, z=(-4.0, 2.0, 13), n_heel=36, trim=(-0.05, 0.05, 5))
    m_ship, m_load = 2.0e6, 5.0e4
    ship = lol.RigidBody(m_ship, m_ship * np.diag([4.0, 15.0, 15.0]) ** 2, cog=(length / 2, 0.0, kg))
    load = lol.RigidBody(m_load, m_load * np.eye(3))
    lift = lol.TandemLift(ship, load, crane_tips=[[3, 0, 12], [-3, 0, 12]], eyes=[[3, 0, 1], [-3, 0, 1]],
                          hook_length=4.0, hydrostatics=table)
    assert lift.gravity == table.g == lol.constants.GRAVITY
    draught = (m_ship + m_load) / (lol.constants.RHO_SEAWATER * length * beam)
    z_cog = lift.static_state().vector[2]
    assert z_cog == pytest.approx(kg - draught, abs=1e-6)
    res = lol.simulate(lift, delay=1.0, duration=2.0, dt=0.01)
    assert bool(res.phase[-1] == 1)


def test_review_findings_stay_fixed():
    """Regressions found in review: the peak rope tension includes the instant of the
    failure; a free start refuses a later failure; a start time at which dt is below the
    clock's resolution is refused; the convolution's own states are checked."""
    lift = lol.demo.demo_lift()
    sw = lol.sweep_delay(lift, [0.0, 0.505], 1.0, 0.01)
    assert np.all(sw.peak_rope_tension.values >= sw.rope_tension_at_delay.values)
    assert sw.rope_tension_at_delay.values[0] > 1e6  # the load's weight share, not 0
    free = lol.State.from_result(lol.simulate(lift, 0.5, 1.0, 0.01, save_states=True))
    with pytest.raises(lol.InputError, match="already failed"):
        lol.simulate(lift, 5.0, 1.0, 0.01, initial=free)
    s = lift.static_state()
    with pytest.raises(lol.InputError, match="resolution of the clock"):
        lol.simulate(lift, None, 0.1, 0.01, initial=lol.State("coupled", s.vector, 1e17, s.extra))
    q = np.array([[1e-160, 0.0, 0.0, 0.0]])
    np.testing.assert_array_equal(lol._core.tait_bryan_angles(q), np.zeros((1, 3)))
