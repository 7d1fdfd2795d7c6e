"""Bad input to the studies (sweeps over delays and breaking loads, Monte Carlo,
configuration maps, GM thresholds) and their results files: each is refused with an
InputError naming it before any run; delays past the end of the run are counted apart."""
import re

import lossofload as lol
import numpy as np
import pytest
import scipy.stats as st
from cases import dissertation_lift as _lift
from conftest import each_call_refused
from lossofload.errors import InputError


def _stats(name, *args):
    import scipy.stats

    return getattr(scipy.stats, name)(*args)


CASES = {
    "monte_carlo seed None": (lambda: lol.monte_carlo(_lift(), _stats("uniform", 0, 5), n=4, seed=None,
                                                      duration=1.0, dt=0.01), "^seed must be a whole number"),
    "monte_carlo seed 1.5": (lambda: lol.monte_carlo(_lift(), _stats("uniform", 0, 5), n=4, seed=1.5,
                                                     duration=1.0, dt=0.01), "^seed must be a whole number"),
    "monte_carlo seed True": (lambda: lol.monte_carlo(_lift(), _stats("uniform", 0, 5), n=4, seed=True,
                                                      duration=1.0, dt=0.01), "^seed must be a whole number"),
    "monte_carlo seed -1": (lambda: lol.monte_carlo(_lift(), _stats("uniform", 0, 5), n=4, seed=-1,
                                                    duration=1.0, dt=0.01), "^seed must be >= 0"),
    "monte_carlo n 0": (lambda: lol.monte_carlo(_lift(), _stats("uniform", 0, 5), n=0, seed=1,
                                                duration=1.0, dt=0.01), "^n must be >= 1"),
    "monte_carlo n 2.5": (lambda: lol.monte_carlo(_lift(), _stats("uniform", 0, 5), n=2.5, seed=1,
                                                  duration=1.0, dt=0.01), "^n must be a whole number"),
    "monte_carlo confidence 1.5": (lambda: lol.monte_carlo(_lift(), _stats("uniform", 0, 5), n=4, seed=1,
                                                           duration=1.0, dt=0.01, confidence=1.5),
                                   "^confidence must lie strictly between 0 and 1"),
    "monte_carlo confidence 0": (lambda: lol.monte_carlo(_lift(), _stats("uniform", 0, 5), n=4, seed=1,
                                                         duration=1.0, dt=0.01, confidence=0.0),
                                 "^confidence must lie strictly between 0 and 1"),
    "monte_carlo confidence nan": (lambda: lol.monte_carlo(_lift(), _stats("uniform", 0, 5), n=4, seed=1,
                                                           duration=1.0, dt=0.01, confidence=np.nan),
                                   "^confidence must be finite"),
    "monte_carlo distribution": (lambda: lol.monte_carlo(_lift(), [1.0, 2.0], n=4, seed=1, duration=1.0, dt=0.01),
                                 "delay_distribution must be a frozen scipy.stats distribution"),
    "sweep_delay empty": (lambda: lol.sweep_delay(_lift(), [], 1.0, 0.01), "delays"),
    "sweep_delay nan delay": (lambda: lol.sweep_delay(_lift(), [1.0, np.nan], 1.0, 0.01), r"delays\[1\]"),
    "sweep_delay negative delay": (lambda: lol.sweep_delay(_lift(), [-1.0], 1.0, 0.01), r"delays\[0\]"),
    "sweep_delay capsize_angle 0": (lambda: lol.sweep_delay(_lift(), [1.0], 1.0, 0.01, capsize_angle=0.0),
                                    "capsize_angle"),
    "sweep_delay capsize_angle 4": (lambda: lol.sweep_delay(_lift(), [1.0], 1.0, 0.01, capsize_angle=4.0),
                                    "capsize_angle"),
    "sweep_delay dt 0": (lambda: lol.sweep_delay(_lift(), [1.0], 1.0, 0.0), "dt must be positive"),
}

test_every_bad_argument_names_itself = each_call_refused(CASES)


def test_one_delay_as_a_number_is_a_sweep_of_one_delay():
    lift = _lift()
    one = lol.sweep_delay(lift, 0.5, 1.0, 0.01)
    listed = lol.sweep_delay(lift, [0.5], 1.0, 0.01)
    assert one.roll_max.dims == ("delay",) and one.sizes["delay"] == 1
    np.testing.assert_array_equal(one.roll_max.values, listed.roll_max.values)
    assert bool(one.failed[0])


def _study_calls(duration, dt):
    import scipy.stats

    def make_lift(kg):
        pytest.fail("gm_threshold built a lift before checking its inputs")

    return {
        "simulate": lambda: lol.simulate(_lift(), 0.5, duration, dt),
        "simulate_many": lambda: lol.simulate_many(_lift(), [0.5], duration, dt),
        "sweep_delay": lambda: lol.sweep_delay(_lift(), [0.5], duration, dt),
        "sweep_breaking_load": lambda: lol.sweep_breaking_load(_lift(), [1e8], duration, dt),
        "monte_carlo": lambda: lol.monte_carlo(_lift(), scipy.stats.uniform(0, 1), 2, 1, duration, dt),
        "sweep_configurations": lambda: lol.sweep_configurations(_lift(), [14.89], [np.pi], [0.5], duration, dt),
        "compare_configurations": lambda: lol.compare_configurations(_lift(), [14.89], [np.pi], [0.5], duration, dt),
        "gm_threshold": lambda: lol.gm_threshold(make_lift, [5.0], [0.5], duration, dt),
    }


@pytest.mark.parametrize("entry", sorted(_study_calls(1.0, 0.01)))
@pytest.mark.parametrize("name, duration, dt", [("duration", "ten", 0.01), ("dt", 1.0, "a hundredth")])
def test_a_duration_or_step_that_is_not_a_number_is_named_by_every_run_and_study(entry, name, duration, dt):
    with pytest.raises(InputError, match=rf"^{name} must be a number, got '"):
        _study_calls(duration, dt)[entry]()


def test_a_results_file_in_a_missing_folder_is_refused_before_any_run(tmp_path, monkeypatch):
    from lossofload.studies import sweep

    def no_run(*args, **kwargs):
        raise AssertionError("a chunk of the sweep ran before the results file was checked")

    monkeypatch.setattr(sweep, "_sweep_chunk", no_run)
    path = tmp_path / "no such folder" / "r.npz"
    with pytest.raises(InputError, match=r"^results_file .*r\.npz: the folder .*no such folder does not exist"):
        lol.sweep_delay(_lift(), [0.5, 0.6], 1.0, 0.01, chunk_size=1, results_file=path)
    with pytest.raises(InputError, match="^results_file .* is a folder: give a file name"):
        lol.sweep_delay(_lift(), [0.5, 0.6], 1.0, 0.01, chunk_size=1, results_file=tmp_path)


@pytest.mark.parametrize("levels, match", [([0.1, np.nan], r"^roll_levels\[1\] must be finite"),
                                           ([0.1, np.inf], r"^roll_levels\[1\] must be finite"),
                                           ([-0.1, 0.2], r"^roll_levels\[0\] must be >= 0"),
                                           ([], "^roll_levels is empty"),
                                           (np.zeros((2, 2)), "^roll_levels must be one number or a 1-D")])
def test_roll_levels_are_finite_angles_of_at_least_zero(levels, match):
    import scipy.stats

    with pytest.raises(InputError, match=match):
        lol.monte_carlo(_lift(), scipy.stats.uniform(0, 1), 2, 1, 1.0, 0.01, roll_levels=levels)


class _OneNumber:
    """Has .rvs, but draws one number whatever the size asked for."""

    def rvs(self, size=None, random_state=None):
        return 1.0


@pytest.mark.parametrize("what", ["delay_distribution", "breaking_load_distribution", "inputs['yaw']"])
@pytest.mark.parametrize("distribution", [
    lambda st: st.multivariate_normal([1.0, 2.0], np.eye(2)),  # two variables
    lambda st: st.uniform(0.0, [1.0, 2.0]),  # parameters that do not broadcast to the size
    lambda st: _OneNumber(),
    lambda st: [1.0, 2.0],
], ids=["two variables", "vector parameters", "one number", "a list"])
def test_what_is_not_a_distribution_of_one_number_is_refused_saying_what_one_is(what, distribution):
    import scipy.stats

    kwargs = {"delay_distribution": scipy.stats.uniform(0, 1)}
    bad = distribution(scipy.stats)
    if what == "inputs['yaw']":
        kwargs["inputs"] = {"yaw": bad}
    else:
        kwargs[what] = bad
    with pytest.raises(InputError, match=rf"^{re.escape(what)} must be a frozen scipy.stats distribution of one "
                                         r"variable \(e\.g\. scipy\.stats\.uniform\(0, 10\)\)"):
        lol.monte_carlo(_lift(), n=4, seed=1, duration=1.0, dt=0.01, **kwargs)


def test_monte_carlo_inputs_must_be_a_dict():
    import scipy.stats

    with pytest.raises(InputError, match="^inputs must be a dict of frozen distributions"):
        lol.monte_carlo(_lift(), scipy.stats.uniform(0, 1), 2, 1, 1.0, 0.01, inputs=[scipy.stats.uniform(0, 1)])


def test_samples_whose_delay_is_past_the_run_are_counted_apart_from_the_probabilities():
    import scipy.stats

    n, duration, angle = 24, 8.0, np.radians(20.0)  # a low capsize angle, so that some runs reach it
    with pytest.warns(UserWarning) as record:
        mc = lol.monte_carlo(_lift(), scipy.stats.uniform(0, 20), n, 3, duration, 0.05, capsize_angle=angle,
                             roll_levels=np.radians([5.0, 15.0]))
    within = mc.delay.values < duration
    beyond = n - int(within.sum())
    assert 0 < beyond < n
    assert int(mc.n_no_second_failure) == beyond
    assert np.array_equal(mc.failed.values, within)  # no sample capsizes before its delay here
    said = [str(w.message) for w in record if "sampled delays" in str(w.message)]
    assert len(said) == 1 and said[0].startswith(f"{beyond} of {n} sampled delays are at or after the end of the run")
    assert "duration that reaches past the largest sampled delay" in said[0]
    # the probabilities are those of the samples with an outcome, intervals on their number (scipy's exact CI)
    k = int(mc.capsized.values[within].sum())
    assert 0 < k < n - beyond
    assert float(mc.capsize_probability) == k / (n - beyond)
    ci = scipy.stats.binomtest(k, n - beyond).proportion_ci(0.95, method="exact")
    assert float(mc.capsize_probability_lower) == pytest.approx(ci.low, rel=1e-9)
    assert float(mc.capsize_probability_upper) == pytest.approx(ci.high, rel=1e-9)
    for level, p in zip(mc.roll_level.values, mc.exceedance.values):
        assert p == np.mean(mc.roll_max.values[within] > level)
    # a longer run brings them in: no sample is left out, no warning
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        longer = lol.monte_carlo(_lift(), scipy.stats.uniform(0, 20), n, 3, 21.0, 0.05, capsize_angle=angle)
    assert int(longer.n_no_second_failure) == 0 and bool(longer.failed.all())


def test_a_sample_that_capsizes_before_its_delay_keeps_its_outcome():
    import scipy.stats

    # at 1.5 deg the coupled phase alone reaches the capsize angle (its roll peaks at 1.74 deg)
    mc = lol.monte_carlo(_lift(), scipy.stats.uniform(0, 20), 24, 3, 8.0, 0.05, capsize_angle=np.radians(1.5))
    assert np.any(mc.delay.values >= 8.0) and np.any(~mc.failed.values)
    assert int(mc.n_no_second_failure) == 0 and float(mc.capsize_probability) == 1.0


@pytest.mark.parametrize("run", ["sweep_delay", "simulate_many"])
def test_a_nan_or_none_delay_of_many_is_refused_without_offering_none(run):
    call = getattr(lol, run)
    with pytest.raises(InputError, match=r"^delays\[1\] must be finite, got nan") as err:
        call(_lift(), [0.5, np.nan], 1.0, 0.01)
    assert "None" not in str(err.value) and "at or after the end of the run" in str(err.value)
    with pytest.raises(InputError, match=r"^delays\[1\] must be a number, got None"):
        call(_lift(), [0.5, None], 1.0, 0.01)


def test_simulate_many_offers_no_delay_none_for_a_delay_past_the_run():
    with pytest.warns(UserWarning, match=r"delays\[1\] = 5 s is after the end of the run") as record:
        lol.simulate_many(_lift(), [0.5, 5.0], duration=1.0, dt=0.01)
    assert not any("None" in str(w.message) for w in record)
    with pytest.warns(UserWarning, match=r"or give delay=None for a run without it"):
        lol.simulate(_lift(), 5.0, duration=1.0, dt=0.01)


def test_one_breaking_load_is_one_run_and_a_bad_one_is_named():
    one = lol.sweep_breaking_load(_lift(), 4e7, duration=1.0, dt=0.01)
    many = lol.sweep_breaking_load(_lift(), [4e7], duration=1.0, dt=0.01)
    assert one.sizes == many.sizes
    for name in one.data_vars:
        np.testing.assert_array_equal(one[name].values, many[name].values)
    with pytest.raises(InputError, match=r"^breaking_loads\[1\] must be a number, got 'x'"):
        lol.sweep_breaking_load(_lift(), [4e7, "x"], duration=1.0, dt=0.01)


@pytest.mark.parametrize("chunk", [0, 2.5, "4", True])
def test_a_chunk_size_that_is_not_a_whole_number_of_at_least_one_is_refused(chunk):
    with pytest.raises(InputError, match=r"^chunk_size must be"):
        lol.sweep_delay(_lift(), [0.5, 1.0], 1.0, 0.01, chunk_size=chunk)


def test_configuration_monte_carlo_refuses_sweep_execution_options_by_name():
    lift = lol.demo.demo_lift()
    with pytest.raises(lol.InputError, match="progress"):
        lol.monte_carlo(lift, st.uniform(0, 5), n=2, seed=1, duration=2.0, dt=0.01,
                        inputs={"hook_length": st.uniform(14, 1)}, progress=True)


# ---------------------------------------------------------------- Monte Carlo in waves, exceedance, reruns


def _wavy_lift():
    import warnings


    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lift = lol.demo.demo_lift()
        return lift.replace(excitation=lol.demo.ship.demo_excitation())


def _beam_sea(**kw):
    return lol.IrregularWave(lol.Jonswap(1.5, 8.0), heading=-np.pi / 2, n_components=20, gravity=9.80665, **kw)


def _sea_mc(lift=None, **kw):
    return lol.monte_carlo(lift or _wavy_lift(), st.uniform(0, 1), n=2, seed=1, duration=1.0, dt=0.01, **kw)


def _made_up(**attrs):
    import xarray as xr

    return xr.Dataset({"roll_max": ("sample", [0.1, 0.2]), "failed": ("sample", [True, True]),
                       "capsized": ("sample", [False, False]), "delay": ("sample", [1.0, 1.0])},
                      attrs={"dynamic_roll_limit": 0.15, **attrs})


SEA_CASES = {
    "a regular wave": (lambda: _sea_mc(_lift(), waves=lol.RegularWave(1.0, 0.6)),
                       r"^monte_carlo waves must be a lol.IrregularWave: .* a RegularWave has no randomness but its "
                       r"phase"),
    "not a wave": (lambda: _sea_mc(_lift(), waves="jonswap"), r"^monte_carlo waves must be a lol.IrregularWave"),
    "waves and configurations": (lambda: _sea_mc(_lift(), waves=_beam_sea(), inputs={"yaw": st.uniform(3, 0.1)}),
                                 r"leave out inputs= and breaking_load_distribution="),
    "waves and a results file": (lambda: _sea_mc(_lift(), waves=_beam_sea(), results_file="mc.npz"),
                                 r"keeps no results file .* leave out results_file"),
    "criteria not a report": (lambda: _sea_mc(_lift(), criteria={"phi_f": 0.5}),
                              r"^criteria must be a CriteriaReport"),
    "exceedance of a level below 0": (lambda: lol.exceedance(_made_up(), level=-0.1), r"^level"),
    "exceedance at confidence 1": (lambda: lol.exceedance(_made_up(), confidence=1.0),
                                   r"^confidence must lie strictly between 0 and 1"),
    "rerun of a sample past the end": (lambda: lol.monte_carlo_sample(_lift(), _made_up(seed=1, duration=1.0,
                                                                                          dt=0.01), 2),
                                       r"^i must be a sample of the outcomes, 0 to 1, got 2"),
    "rerun of what is no Monte Carlo": (lambda: lol.monte_carlo_sample(_lift(), _made_up(), 0),
                                        r"^outcomes must be the Dataset of lol.monte_carlo"),
    "rerun in calm water with waves": (lambda: lol.monte_carlo_sample(_lift(), _made_up(seed=1), 0,
                                                                      waves=_beam_sea()),
                                       r"of a Monte Carlo in calm water: leave out waves="),
}
test_bad_monte_carlo_in_waves_input_is_refused = each_call_refused(SEA_CASES)


@pytest.mark.slow
def test_a_sea_beyond_the_data_is_refused_and_a_sample_is_rerun_only_in_its_study_s_sea():
    lift = _wavy_lift()
    sea = _beam_sea(omega_range=(0.3, 3.0))
    with pytest.raises(InputError, match=r"the sea's band \[.*\] rad/s reaches beyond the excitation data's "
                                         r"frequencies \[0.05, 3\] rad/s, .* omega_range=\(0.05, 3\)"):
        _sea_mc(lift, waves=_beam_sea())
    mc = _sea_mc(lift, waves=sea)
    with pytest.raises(InputError, match=r"of a Monte Carlo in waves: give waves= its sea state, IrregularWave\("):
        lol.monte_carlo_sample(lift, mc, 0)
    other = lol.IrregularWave(lol.Jonswap(2.5, 8.0), heading=-np.pi / 2, n_components=20, gravity=9.80665,
                              omega_range=(0.3, 3.0))
    with pytest.raises(InputError, match="give waves= its sea state"):
        lol.monte_carlo_sample(lift, mc, 0, waves=other)


def _gusty(lift=None):
    return lol.Wind(15.0, -np.pi / 2, 5000.0, (70.0, 0.0, 25.0), gust="npd", seed=0)


EXPOSED_CASES = {
    "first failures below 0": (lambda: _sea_mc(_lift(), first_failure_distribution=st.norm(0.0, 1.0)),
                               r"^first_failure_distribution gave negative or non-finite times"),
    "first failure not a distribution": (lambda: _sea_mc(_lift(), first_failure_distribution=[1.0, 2.0]),
                                         r"^first_failure_distribution must be a frozen scipy.stats distribution"),
    "first failures after the run": (lambda: _sea_mc(_lift(), first_failure_distribution=st.uniform(2.0, 1.0)),
                                     r"first failures at or after the end of the run .* duration_after_failure"),
    "both durations": (lambda: _sea_mc(_lift(), first_failure_distribution=st.uniform(0.1, 0.1),
                                       duration_after_failure=1.0),
                       r"^give duration .* or duration_after_failure .*, not both"),
    "duration after a failure at the start": (
        lambda: lol.monte_carlo(_lift(), st.uniform(0, 1), 2, 1, None, 0.01, duration_after_failure=1.0),
        r"^duration_after_failure goes with a first_failure_distribution"),
    "no duration": (lambda: lol.monte_carlo(_lift(), st.uniform(0, 1), 2, 1, None, 0.01),
                    r"^duration must be a time \[s\] .* or None with duration_after_failure"),
    "wind not a Wind": (lambda: _sea_mc(_lift(), wind={"speed": 15.0}), r"^monte_carlo wind must be a lol.Wind"),
    "wind with configurations": (lambda: _sea_mc(_lift(), wind=_gusty(), inputs={"yaw": st.uniform(3, 0.1)}),
                                 r"with wind= .* leave out inputs= and breaking_load_distribution="),
    "first failure with configurations": (
        lambda: _sea_mc(_lift(), first_failure_distribution=st.uniform(0.1, 0.1), inputs={"yaw": st.uniform(3, 0.1)}),
        r"with a first_failure_distribution .* leave out inputs="),
    "first failure from an initial state": (
        lambda: _sea_mc(_lift(), first_failure_distribution=st.uniform(0.1, 0.1), initial=_lift().static_state()),
        r"starts each sample from the two-rope static start: leave out initial"),
    "rerun without wind of a study in wind": (
        lambda: lol.monte_carlo_sample(_lift(), _made_up(seed=1, wind=repr(_gusty())), 0),
        r"of a Monte Carlo in wind: give wind= its wind"),
    "rerun with wind of a study without": (lambda: lol.monte_carlo_sample(_lift(), _made_up(seed=1), 0, wind=_gusty()),
                                           r"without wind: leave out wind="),
}
test_bad_monte_carlo_in_exposed_waters_input_is_refused = each_call_refused(EXPOSED_CASES)
