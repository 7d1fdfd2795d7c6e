"""Configuration maps and Monte Carlo over failure timings."""
import cases
import lossofload as lol
import numpy as np
import pytest
import scipy.stats as st
from conftest import output_with_threads
from lossofload.errors import InputError
from lossofload.studies.configurations import configuration_tips
from lossofload.studies.monte_carlo import _binomial_interval


def damped_lift():
    return cases.dissertation_lift().replace(damping=lol.RollDamping(6e8, 2e9))


def test_configuration_tips_keep_height_spacing_and_load_cog():
    lift = damped_lift()
    tips0 = lift.crane_tips
    assert np.degrees(lol.load_yaw(tips0)) == pytest.approx(180.0)
    cog0 = tips0[0, :2] + np.array([-6.32, 0.0])  # first eye 6.32 m forward of the COG, load along x
    for yaw in np.radians([0, 30, 90, 200, 270]):
        tips = configuration_tips(lift, yaw)
        assert lol.load_yaw(tips) == pytest.approx(yaw % (2 * np.pi), abs=1e-12)
        np.testing.assert_allclose(tips[:, 2], tips0[:, 2])
        assert np.linalg.norm(tips[1] - tips[0]) == pytest.approx(np.linalg.norm(tips0[1] - tips0[0]))
        np.testing.assert_allclose(tips.mean(axis=0)[:2], cog0, atol=1e-12)  # eyes symmetric about the COG
    abreast = configuration_tips(lift, np.radians(90))
    assert abreast[0, 0] == pytest.approx(abreast[1, 0]) and abreast[0, 1] < abreast[1, 1]  # inboard first


def test_configuration_map_is_the_worst_delay_of_each_configuration():
    lift = damped_lift()
    delays = np.arange(0.0, 8.1, 2.0)
    yaws = np.radians([90.0, 180.0, 270.0])
    m = lol.sweep_configurations(lift, [8.0, 20.0], yaws, delays, 30.0, 0.01)
    for length in (8.0, 20.0):
        for yaw in yaws:
            config = lift.replace(crane_tips=configuration_tips(lift, yaw), hook_length=length)
            sw = lol.sweep_delay(config, delays, 30.0, 0.01)
            assert float(m.roll_max.sel(hook_length=length, yaw=yaw)) == float(sw.roll_max.max())
    # Section 4.3: the inboard crane failing first (e0 near 90 deg) is worse than e0 in 180..360 deg
    at90 = m.roll_max.sel(yaw=yaws[0])
    assert np.all(at90 > m.roll_max.sel(yaw=yaws[1])) and np.all(at90 > m.roll_max.sel(yaw=yaws[2]))


def test_compared_configurations_are_their_own_runs_and_sweeps():
    lift = damped_lift()
    delays = [0.0, 2.5, 5.0]
    cmp = lol.compare_configurations(lift, [8.0, 14.89], np.radians([90.0, 270.0]), delays, 20.0, 0.01)
    assert cmp.coupled_roll.dims == ("configuration", "time") and cmp.roll_max.dims == ("configuration", "delay")
    for k, (length, yaw) in enumerate(((8.0, 90.0), (14.89, 270.0))):
        config = lift.replace(crane_tips=configuration_tips(lift, np.radians(yaw)), hook_length=length)
        coupled = lol.simulate(config, None, 20.0, 0.01)
        np.testing.assert_array_equal(cmp.coupled_roll.values[k], coupled.ship_attitude.sel(angle="roll").values)
        np.testing.assert_array_equal(cmp.roll_max.values[k], lol.sweep_delay(config, delays, 20.0, 0.01).roll_max)
    assert "e0 = 270 deg" in str(cmp.configuration.values[1])
    with pytest.raises(InputError, match="pairs"):
        lol.compare_configurations(lift, [8.0], np.radians([90.0, 270.0]), delays, 20.0, 0.01)


def test_clopper_pearson_interval():
    lo, hi = _binomial_interval(np.array([0, 10]), 10, 0.95)
    assert lo[0] == 0.0 and hi[0] == pytest.approx(1 - 0.025 ** (1 / 10), rel=1e-12)
    assert hi[1] == 1.0 and lo[1] == pytest.approx(0.025 ** (1 / 10), rel=1e-12)


@pytest.mark.slow
def test_monte_carlo_is_reproducible_and_consistent():
    lift = damped_lift()
    dist = st.uniform(0.0, 10.0)
    a = lol.monte_carlo(lift, dist, n=64, seed=7, duration=30.0, dt=0.01)
    b = lol.monte_carlo(lift, dist, n=64, seed=7, duration=30.0, dt=0.01)
    c = lol.monte_carlo(lift, dist, n=64, seed=8, duration=30.0, dt=0.01)
    np.testing.assert_array_equal(a.roll_max.values, b.roll_max.values)
    assert not np.array_equal(a.delay.values, c.delay.values)
    # each sample is the sweep's outcome for its delay
    sw = lol.sweep_delay(lift, a.delay.values[:5], 30.0, 0.01)
    np.testing.assert_array_equal(sw.roll_max.values, a.roll_max.values[:5])
    level = np.radians(31.0)
    p = float(a.exceedance.sel(roll_level=level, method="nearest"))
    assert p == pytest.approx(np.mean(a.roll_max.values > a.roll_level.sel(roll_level=level, method="nearest").item()))
    assert np.all(a.exceedance_lower <= a.exceedance) and np.all(a.exceedance <= a.exceedance_upper)
    assert np.all(np.diff(a.exceedance.values) <= 0)  # exceedance falls with the level


@pytest.mark.slow
@pytest.mark.subprocess
def test_monte_carlo_does_not_depend_on_the_thread_count():
    code = ("import numpy as np, scipy.stats as st, lossofload as lol, sys; sys.path.insert(0, 'tests');"
            "from test_studies import damped_lift;"
            "mc = lol.monte_carlo(damped_lift(), st.uniform(0, 10), n=32, seed=3, duration=20.0, dt=0.01);"
            "print(repr(mc.roll_max.values.tolist()))")
    outs = [output_with_threads(code, n) for n in ("1", "2")]
    assert outs[0] == outs[1] and outs[0].startswith("[")


def test_monte_carlo_refuses_negative_delays():
    with pytest.raises(InputError, match="negative or non-finite delays"):
        lol.monte_carlo(damped_lift(), st.norm(0.0, 1.0), n=50, seed=1, duration=5.0, dt=0.01)


def test_monte_carlo_over_suspended_length_and_load_yaw():
    lift = damped_lift()
    dists = {"hook_length": st.uniform(8.0, 12.0), "yaw": st.uniform(0.0, 2 * np.pi)}
    a = lol.monte_carlo(lift, st.uniform(0, 6), n=12, seed=4, duration=20.0, dt=0.01, inputs=dists)
    b = lol.monte_carlo(lift, st.uniform(0, 6), n=12, seed=4, duration=20.0, dt=0.01, inputs=dists)
    np.testing.assert_array_equal(a.roll_max.values, b.roll_max.values)
    assert a.hook_length.min() >= 8.0 and a.hook_length.max() <= 20.0
    # each sample is the sweep of its own configuration
    k = 5
    config = lift.replace(hook_length=float(a.hook_length[k]),
                          crane_tips=configuration_tips(lift, float(a.yaw[k])))
    one = lol.sweep_delay(config, [float(a.delay[k])], 20.0, 0.01)
    assert float(one.roll_max[0]) == float(a.roll_max[k])
    with pytest.raises(InputError, match="inputs can be"):
        lol.monte_carlo(lift, st.uniform(0, 6), n=4, seed=4, duration=5.0, dt=0.01, inputs={"gm": st.uniform()})


def test_monte_carlo_with_delays_beyond_the_duration(demo_lift):
    lift = demo_lift
    duration = 5.0
    mc = lol.monte_carlo(lift, st.expon(scale=3.0), n=20, seed=2, duration=duration, dt=0.01)
    delays = mc.delay.values
    assert 0 < np.sum(delays < duration) < 20  # seed 2 draws both kinds of sample
    sw = lol.sweep_delay(lift, delays, duration, 0.01)
    np.testing.assert_array_equal(mc.failed.values, sw.failed.values)
    assert int(np.sum(mc.failed.values)) == int(np.sum(delays < duration))
    np.testing.assert_array_equal(mc.roll_max.values, sw.roll_max.values)
    assert np.all(np.isfinite(mc.roll_max.values))


def test_configuration_monte_carlo_equals_per_system_sweeps(demo_lift):
    lift = demo_lift
    """The one-call path (System.sample_configurations, one lol-core call over threads)
    against the per-system path (a lift per sample, its own delay sweep). Both run the
    same core, so this checks the Python wiring (drawing order, which length goes with
    which delay, the roll sign, the static start), not the integrator."""
    h0 = lift.hook_length
    mc = lol.monte_carlo(lift, st.uniform(0.0, 6.0), n=3, seed=5, duration=5.0, dt=0.01,
                         inputs={"hook_length": st.uniform(h0 - 2.0, 4.0)})
    assert mc.hook_length.dims == ("sample",) and len(set(mc.hook_length.values)) == 3
    for h, d, roll in zip(mc.hook_length.values, mc.delay.values, mc.roll_max.values):
        one = lol.sweep_delay(lift.replace(hook_length=float(h)), [float(d)], 5.0, 0.01)
        assert abs(float(one.roll_max[0]) - float(roll)) <= 1e-12, (h, d)
