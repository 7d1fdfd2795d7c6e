"""Bad arguments and start states of a run (simulate, simulate_many, Simulator): each is
refused with an InputError naming it, before any work; a delay after the end of the run
is warned about."""
import time

import lossofload as lol
import numpy as np
import pytest
from cases import dissertation_lift as _lift
from conftest import make_lift
from lossofload.errors import InputError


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


def test_a_simulation_that_ends_before_its_delay_says_so():
    with pytest.warns(UserWarning, match=r"delay = 5 s is after the end of the run \(t = 1 s\)"):
        res = lol.simulate(_lift(), delay=5.0, duration=1.0, dt=0.01)
    assert np.isnan(res.attrs.get("roll_at_delay", np.nan))
    with pytest.warns(UserWarning, match=r"delays\[1\] = 5 s is after the end of the run"):
        many = lol.simulate_many(_lift(), [0.5, 5.0], duration=1.0, dt=0.01)
    assert np.isfinite(many.roll_at_delay.values[0]) and np.isnan(many.roll_at_delay.values[1])
    assert "NaN where the delay is after the end of the run" in many.roll_at_delay.attrs["description"]


@pytest.mark.parametrize("index, words", [(4, r"the ship's pitch is 90.0000 deg, where the Tait-Bryan roll and pitch "
                                              "that the linear hydrostatics act on are singular"),
                                          (6, "the rope angle alpha is 90.0000 deg, where the rope angles are "
                                              "singular")])
def test_a_start_at_singular_coordinates_names_them(index, words):
    # the coordinates are the cause named, not the time step (the time-step check alone
    # would ask for dt <= 3.4e-14 s at 90 deg of pitch)
    import cases

    lift = cases.dissertation_lift()
    y = np.zeros(11)
    y[index] = np.pi / 2
    seed = lol.SeedState(y, np.zeros(11))
    for initial in (seed, lift.seed(seed)):
        with pytest.raises(InputError, match=f"singular coordinates: {words}"):
            lol.simulate(lift, delay=None, duration=1.0, dt=0.01, initial=initial)
        with pytest.raises(InputError, match="singular coordinates"):
            lol.Simulator(lift, 0.01, initial=initial)
    y[index] = np.pi / 2 - 1e-3  # near it the run goes (the time-step check judges the step)
    sim = lol.Simulator(lift, 0.01, initial=lol.SeedState(y, np.zeros(11)))
    sim.step(10)
    assert np.all(np.isfinite(sim.state.vector))


def test_huge_duration_is_an_input_error_before_any_work(demo_lift):
    t0 = time.perf_counter()
    with pytest.raises(lol.InputError, match="duration"):
        lol.simulate(demo_lift, None, duration=1e9, dt=0.01)
    assert time.perf_counter() - t0 < 1.0


def test_zero_quaternions_are_an_input_error(demo_lift):
    extra = demo_lift.static_state().extra
    t0 = time.perf_counter()
    with pytest.raises(lol.InputError, match="quaternion"):
        state = lol.State("coupled", np.zeros(24), extra=extra)
        lol.simulate(demo_lift, 1.0, 2.0, 0.01, initial=state)
    assert time.perf_counter() - t0 < 1.0


def test_a_free_start_refuses_a_later_failure_and_a_start_time_below_the_clocks_resolution(demo_lift):
    """A start after the second failure has no rope left to fail; at a start time of 1e17 s
    a step of 0.01 s is below the resolution of the clock, so the run could not advance."""
    free = lol.State.from_result(lol.simulate(demo_lift, 0.5, 1.0, 0.01, save_states=True))
    with pytest.raises(lol.InputError, match="already failed"):
        lol.simulate(demo_lift, 5.0, 1.0, 0.01, initial=free)
    s = demo_lift.static_state()
    with pytest.raises(lol.InputError, match="resolution of the clock"):
        lol.simulate(demo_lift, None, 0.1, 0.01, initial=lol.State("coupled", s.vector, 1e17, s.extra))


def test_a_quaternion_too_small_to_normalise_gives_zero_angles_not_nan():
    q = np.array([[1e-160, 0.0, 0.0, 0.0]])  # its squared norm underflows to 0
    np.testing.assert_array_equal(lol._core.tait_bryan_angles(q), np.zeros((1, 3)))


def _cylinder_data():
    import warnings

    from lossofload.io.bem import read_capytaine

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return read_capytaine("tests/data/cylinder_excitation.nc")


def _lift_with_excitation():
    from dataclasses import replace

    lift = lol.demo.demo_lift()
    return lift.replace(excitation=replace(_cylinder_data(), reference_point=np.asarray(lift.ship.cog, float)))


def test_waves_without_excitation_data_are_refused():
    from lossofload.waves import RegularWave

    with pytest.raises(InputError, match="excitation=hydro"):
        lol.simulate(lol.demo.demo_lift(), None, 1.0, 0.01, waves=RegularWave(1.0, 1.0))


def test_a_heading_not_in_the_data_is_refused():
    from lossofload.waves import RegularWave

    with pytest.raises(InputError, match=r"none of the excitation data's headings \[0.0, 45.0, 90.0\]"):
        lol.simulate(_lift_with_excitation(), None, 1.0, 0.01, waves=RegularWave(1.0, 1.0, heading=0.3))


def test_components_outside_the_data_are_refused():
    from lossofload.waves import IrregularWave, Jonswap, RegularWave

    lift = _lift_with_excitation()
    with pytest.raises(InputError, match=r"outside the excitation data's frequencies \[0.1, 3\]"):
        lol.simulate(lift, None, 1.0, 0.01, waves=RegularWave(1.0, 3.5))
    with pytest.raises(InputError, match="omega_range"):
        lol.sweep_delay(lift, [1.0], 1.0, 0.01, waves=IrregularWave(Jonswap(2.0, 4.0), n_components=20))


def test_bad_wave_phase_and_data_without_excitation_are_refused():
    from lossofload.waves import RegularWave

    lift = _lift_with_excitation()
    with pytest.raises(InputError, match="wave_phase must be 'mean'"):
        lol.simulate(lift, None, 1.0, 0.01, waves=RegularWave(1.0, 1.0), wave_phase="ship")
    data = _cylinder_data()
    from dataclasses import replace

    with pytest.raises(InputError, match="excitation must be HydroData that hold the wave excitation"):
        lift.replace(excitation=replace(data, excitation=None, headings=None))


def test_the_attitude_of_a_quaternion_with_a_nan_is_refused_not_nan():
    from lossofload import _core

    with pytest.raises(InputError, match=r"quaternion 1 has a component NaN"):
        _core.tait_bryan_angles(np.array([[1.0, 0.0, 0.0, 0.0], [1.0, np.nan, 0.0, 0.0]]))


@pytest.mark.parametrize("bad", [-1.0, np.nan, np.inf, "soon"])
def test_a_bad_first_failure_is_an_input_error_naming_it(bad):
    with pytest.raises(lol.InputError, match="first_failure"):
        lol.simulate(_lift(), 1.0, 1.0, 0.01, first_failure=bad)


def test_a_first_failure_after_a_start_on_the_remaining_rope_names_the_way_out():
    lift = _lift()
    start = lift.static_state("remaining")
    with pytest.raises(lol.InputError, match="first_failure.*already failed.*both ropes"):
        lol.simulate(lift, 0.2, 1.0, 0.01, initial=start, first_failure=0.5)
