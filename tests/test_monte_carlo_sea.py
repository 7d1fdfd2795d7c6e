"""Monte Carlo over sea states: each sample in its own realisation of the sea, rerun
alone with the same bits; the same outcomes whatever the threads and chunks; a calm
study keeps its draws."""
import warnings

import lossofload as lol
import lossofload.demo.ship
import numpy as np
import pytest
import scipy.stats as st
from conftest import output_with_threads
from lossofload.studies.sweep import roll_sign

DELAYS = st.uniform(0.0, 6.0)


def _lift():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lift = lol.demo.demo_lift()
        return lift.replace(excitation=lol.demo.ship.demo_excitation())


def _sea(lift, seed=0):
    """Beam seas (travelling to starboard) of Hs 1.5 m, Tp 8 s, within the data's band."""
    return lol.IrregularWave(lol.Jonswap(1.5, 8.0), heading=-np.pi / 2, seed=seed, n_components=60,
                             omega_range=(0.3, 3.0), gravity=lift.excitation.g)


@pytest.fixture(scope="module")
def lift():
    return _lift()


@pytest.fixture(scope="module")
def study(lift):
    return lol.monte_carlo(lift, DELAYS, 6, 5, 12.0, 0.01, waves=_sea(lift), chunk_size=4)


@pytest.mark.slow
def test_each_sample_rerun_alone_is_its_outcome_bit_for_bit(lift, study):
    side = roll_sign(lift)
    for i in (0, 3, 5):
        run = lol.monte_carlo_sample(lift, study, i, waves=_sea(lift, seed=123))  # the study's sea, any seed
        roll = side * run["ship_attitude"].sel(angle="roll").values
        assert float(np.max(roll)) == float(study.roll_max[i])
        assert run.attrs["waves"] == repr(_sea(lift).with_seed(int(study.wave_seed[i])))


@pytest.mark.slow
def test_every_sample_has_its_own_sea_and_the_sea_moves_the_ship(lift, study):
    seeds = study.wave_seed.values
    assert len(set(seeds.tolist())) == seeds.size and np.all(seeds >= 0) and np.all(seeds < 2**53)
    # one delay in two seas: the waves' realisation alone changes the outcome
    two = lol.monte_carlo(lift, st.uniform(3.0, 0.0), 2, 5, 12.0, 0.01, waves=_sea(lift))
    assert two.delay.values[0] == two.delay.values[1]
    assert two.roll_max.values[0] != two.roll_max.values[1]
    calm = lol.sweep_delay(lift, [3.0], 12.0, 0.01, early_stop=False)
    assert np.all(two.roll_max.values != calm.roll_max.values[0])
    assert "JONSWAP Hs 1.5 m, Tp 8 s" in study.attrs["sea"] and "towards starboard" in study.attrs["sea"]
    assert study.attrs["early_stop"].startswith("off")


@pytest.mark.slow
def test_a_calm_study_keeps_its_draws_and_chunks_do_not_change_the_outcomes(lift, study):
    calm = lol.monte_carlo(lift, DELAYS, 6, 5, 12.0, 0.01)
    np.testing.assert_array_equal(calm.delay.values, study.delay.values)
    assert "wave_seed" not in calm and "sea" not in calm.attrs
    swept = lol.sweep_delay(lift, calm.delay.values, 12.0, 0.01)
    np.testing.assert_array_equal(calm.roll_max.values, swept.roll_max.values)
    whole = lol.monte_carlo(lift, DELAYS, 6, 5, 12.0, 0.01, waves=_sea(lift), chunk_size=6)
    for name in study.data_vars:
        np.testing.assert_array_equal(whole[name].values, study[name].values)


_THREADS = """
import warnings, numpy as np, scipy.stats as st, lossofload as lol, lossofload.demo.ship
warnings.simplefilter("ignore")
lift = lol.demo.demo_lift().replace(excitation=lol.demo.ship.demo_excitation())
sea = lol.IrregularWave(lol.Jonswap(1.5, 8.0), heading=-np.pi / 2, n_components=40, omega_range=(0.3, 3.0),
                        gravity=lift.excitation.g)
mc = lol.monte_carlo(lift, st.uniform(0, 6), 8, 2, 8.0, 0.01, waves=sea, chunk_size=3)
windy = lift.replace(drag=lol.demo.demo_drag())
ex = lol.monte_carlo(windy, st.uniform(0, 3), 5, 2, None, 0.01, waves=sea, wind=lol.demo.demo_wind(windy, 15.0),
                     first_failure_distribution=st.uniform(0.5, 2.0), duration_after_failure=3.0, chunk_size=2)
for out in (mc, ex):
    print(np.concatenate([np.ravel(out[n].values).astype(float) for n in out.data_vars]).tobytes().hex())
"""


@pytest.mark.slow
@pytest.mark.subprocess
def test_one_and_two_threads_give_the_same_outcomes():
    one, two = (output_with_threads(_THREADS, t) for t in ("1", "2"))
    assert one and one == two


# --- exposed waters: the first failure drawn per sample, gusts, drag -------------------

FIRSTS = st.uniform(1.0, 3.0)


def _exposed_lift(lift):
    return lift.replace(drag=lol.demo.demo_drag())


def _gusts(lift, seed=0):
    return lol.demo.demo_wind(lift, 15.0, gust="npd", seed=seed)


@pytest.fixture(scope="module")
def exposed(lift):
    report = lol.demo.demo_condition().report
    wavy = _exposed_lift(lift)
    return lol.monte_carlo(wavy, DELAYS, 5, 7, None, 0.01, waves=_sea(wavy), wind=_gusts(wavy),
                           first_failure_distribution=FIRSTS, duration_after_failure=6.0, chunk_size=2,
                           criteria=report)


@pytest.mark.slow
def test_a_sample_with_its_first_failure_and_gusts_rerun_alone_is_its_outcome_bit_for_bit(lift, exposed):
    wavy = _exposed_lift(lift)
    side = roll_sign(wavy)
    for i in (0, 3):
        run = lol.monte_carlo_sample(wavy, exposed, i, waves=_sea(wavy, seed=9), wind=_gusts(wavy, seed=4))
        roll = side * run["ship_attitude"].sel(angle="roll").values
        assert float(np.max(roll)) == float(exposed.roll_max[i])
        assert run.attrs["first_failure_time"] == float(exposed.first_failure[i])
        assert run.attrs["failure_time"] == pytest.approx(float(exposed.failure_time[i]), abs=0.01)


@pytest.mark.slow
def test_the_first_failure_drawn_per_sample_moves_the_second(lift, exposed):
    t1 = exposed.first_failure.values
    assert np.all((t1 >= 1.0) & (t1 <= 4.0)) and len(set(t1.tolist())) == t1.size
    # the second failure at the first plus the delay (to rounding of the sum)
    np.testing.assert_allclose(exposed.failure_time.values, t1 + exposed.delay.values, rtol=0, atol=1e-12)
    assert np.all(exposed.failed.values)
    # the delays and the sea seeds are those of the same study without the first failure and the gusts:
    # the new draws come after them
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # delays beyond this short run: only the draws are compared
        sea_only = lol.monte_carlo(lift, DELAYS, 5, 7, 0.5, 0.01, waves=_sea(lift))
    np.testing.assert_array_equal(sea_only.delay.values, exposed.delay.values)
    np.testing.assert_array_equal(sea_only.wave_seed.values, exposed.wave_seed.values)
    gusts = exposed.gust_seed.values
    assert len(set(gusts.tolist())) == gusts.size and not set(gusts.tolist()) & set(exposed.wave_seed.values.tolist())


@pytest.mark.slow
def test_the_direct_assessment_in_exposed_waters_states_sea_wind_first_failure_and_n(exposed):
    text = str(lol.exceedance(exposed).report())
    assert "JONSWAP Hs 1.5 m, Tp 8 s" in text
    assert "wind: 15 m/s (1-hour mean at 10 m) blowing to -90 deg" in text and "NPD gusts" in text
    assert "first failure: scipy.stats.uniform(1.0, 3.0)" in text
    assert "of 5 samples" in text
    assert exposed.attrs["duration_after_failure"] == 6.0 and exposed.attrs["early_stop"].startswith("off")
