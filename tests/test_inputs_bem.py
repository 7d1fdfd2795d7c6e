"""Bad inputs where they enter (issue 14, item 5): each raises InputError whose message
names the argument. Grows with every entry point checked."""
import math
import re
from pathlib import Path

import lossofload as lol
import numpy as np
import pytest
from lossofload.errors import InputError

DATA = Path(__file__).parent / "data"
BUOYANCY = (2.21e7 + 1.2e6) * 9.81  # the seed's linear case: ship and load at the reference heave
LOAD_INERTIA = 1.2e6 * np.diag([1.50, 4.05, 4.24]) ** 2


@pytest.mark.parametrize("reader, kwargs", [
    ("read_wamit", dict(path=DATA / "cylinder_heave.1", reference_point=(0, 0, 0))),
    ("read_nemoh", dict(path=DATA / "cylinder_heave_nemoh", reference_point=(0, 0, 0))),
])
@pytest.mark.parametrize("name, value", [("rho", -1000.0), ("rho", 0.0), ("rho", math.nan), ("rho", True),
                                         ("g", -9.81), ("g", "9.81x")])
def test_readers_refuse_a_density_or_gravity_that_is_not_positive(reader, kwargs, name, value):
    args = dict(kwargs, rho=1025.0)
    args[name] = value
    path = args.pop("path")
    with pytest.raises(InputError, match=rf"^{name} must be"):
        getattr(lol, reader)(path, **args)


@pytest.mark.parametrize("point", [(0, 0), (0, 0, math.inf), "abc"])
def test_readers_refuse_a_reference_point_that_is_not_three_finite_numbers(point):
    with pytest.raises(InputError, match="reference_point"):
        lol.read_wamit(DATA / "cylinder_heave.1", rho=1000.0, reference_point=point)


def test_a_negative_wamit_length_scale_is_refused():
    with pytest.raises(InputError, match="^ulen must be positive"):
        lol.read_wamit(DATA / "cylinder_heave.1", rho=1000.0, reference_point=(0, 0, 0), ulen=-1.0)


@pytest.mark.parametrize("mass", [True, False, np.True_])
def test_a_boolean_mass_is_refused(mass):
    with pytest.raises(InputError, match="^mass must be a number"):
        lol.RigidBody(mass, np.eye(3))


def test_boolean_arrays_are_not_numbers():
    with pytest.raises(InputError, match="inertia|must be numeric"):
        lol.RigidBody(1.0, np.eye(3, dtype=bool))


@pytest.mark.parametrize("name, value", [("hook_length", True), ("gravity", False)])
def test_boolean_lift_scalars_are_refused(name, value):
    import cases

    kwargs = dict(hook_length=cases.HOOK_LENGTH, gravity=9.81)
    kwargs[name] = value
    with pytest.raises(InputError, match=rf"^{name} must be a number"):
        lol.TandemLift(lol.RigidBody(2.21e7, np.diag([3.4e9, 3.3e10, 3.3e10])),
                       lol.RigidBody(1.2e6, 1.2e6 * np.eye(3)), cases.CRANE_TIPS, cases.EYES,
                       kwargs["hook_length"], gravity=kwargs["gravity"])


# ------------------------------------------------------------------ static starts (item 4)
def _demo_with_load(mass):
    lift = lol.demo.demo_lift()
    return lift.replace(load=lol.RigidBody(mass, mass * np.diag(lol.demo.LOAD_RADII) ** 2))


@pytest.mark.parametrize("mass, words", [(2.0e6, "heeled -172.8 deg"), (3.0e6, "heeled 43.2 deg away from the load"),
                                         (5.0e6, "heeled 41.1 deg away from the load")])
def test_an_absurd_static_start_is_refused_with_the_numbers_and_the_cause(mass, words):
    # issue 14: 2000 t on the demo condition started upside down, 3000-5000 t heeled away
    with pytest.raises(InputError, match=words) as err:
        lol.simulate(_demo_with_load(mass), delay=1.0, duration=1.0, dt=0.01)
    assert "too heavy" in str(err.value) and "counter-ballast" in str(err.value)


def test_the_demo_condition_and_the_seeds_unballasted_linear_case_still_start():
    import cases  # the seed's linear test case: 32.9 deg towards the load, no counter-ballast
    from lossofload import _core

    def heel(lift):
        return np.degrees(_core.tait_bryan_angles(lift.static_state().vector[None, 3:7])[0][0])

    assert abs(heel(lol.demo.demo_lift())) < 0.01  # counter-ballasted: upright
    lift = lol.TandemLift(lol.RigidBody(cases.SHIP_MASS, cases.SHIP_INERTIA),
                          lol.RigidBody(cases.LOAD_MASS, LOAD_INERTIA), cases.CRANE_TIPS, cases.EYES,
                          cases.HOOK_LENGTH, hydrostatics=lol.LinearHydrostatics(cases.LINEAR_STIFFNESS,
                                                                                 BUOYANCY))
    assert heel(lift) == pytest.approx(-32.9, abs=0.1)  # towards the load (port up is positive)


@pytest.mark.parametrize("factor", [10.0, 0.1])
def test_linear_buoyancy_far_from_the_weight_is_refused(factor):
    import cases

    lift = lol.TandemLift(lol.RigidBody(cases.SHIP_MASS, cases.SHIP_INERTIA),
                          lol.RigidBody(cases.LOAD_MASS, LOAD_INERTIA), cases.CRANE_TIPS, cases.EYES,
                          cases.HOOK_LENGTH, hydrostatics=lol.LinearHydrostatics(cases.LINEAR_STIFFNESS,
                                                                                 factor * BUOYANCY))
    with pytest.raises(InputError, match=rf"buoyancy .* is {factor:.3g} times the "
                                         "weight of ship and load"):
        lift.static_state()


# ------------------------------------------------------------------ every entry point (item 5)
def _lift():
    import cases

    return cases.dissertation_lift()


def _hydro():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return lol.read_capytaine(DATA / "cylinder_heave.nc")


def _stats(name, *args):
    import scipy.stats

    return getattr(scipy.stats, name)(*args)


CASES = {
    # studies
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
    # the radiation fit
    "fit order 0": (lambda: lol.fit_radiation(_hydro(), order=0), "^order must be >= 1"),
    "fit order -2": (lambda: lol.fit_radiation(_hydro(), order=-2), "^order must be >= 1"),
    "fit order 2.5": (lambda: lol.fit_radiation(_hydro(), order=2.5), "^order must be a whole number"),
    "fit order True": (lambda: lol.fit_radiation(_hydro(), order=True), "^order must be a whole number"),
    "fit order shape": (lambda: lol.fit_radiation(_hydro(), order=np.full((2, 2), 4)), "^order must be an int or"),
    "fit order all zero": (lambda: lol.fit_radiation(_hydro(), order=np.zeros((1, 1), int)), "^order must be >= 1"),
    "fit nonpassive": (lambda: lol.fit_radiation(_hydro(), nonpassive="ignore"), "nonpassive"),
    # ropes
    "Rope ea 0": (lambda: lol.Rope(ea=0.0), "Rope ea must be positive"),
    "Rope ea nan": (lambda: lol.Rope(ea=np.nan), "Rope ea must be positive and finite"),
    "Rope ea text": (lambda: lol.Rope(ea="1e8"), "Rope ea must be a number"),
    "Rope falls 0": (lambda: lol.Rope(ea=1e8, falls=0), "Rope falls must be a whole number >= 1"),
    "Rope falls 2.5": (lambda: lol.Rope(ea=1e8, falls=2.5), "Rope falls must be a whole number >= 1"),
    "Rope damping -1": (lambda: lol.Rope(ea=1e8, damping=-1.0), "Rope damping must be finite and >= 0"),
    "Rope damping rigid": (lambda: lol.Rope(damping=1.0), "Rope damping needs an elastic rope"),
    "Rope breaking_load 0": (lambda: lol.Rope(breaking_load=0.0), "Rope breaking_load must be positive"),
    "Rope breaking_duration -1": (lambda: lol.Rope(breaking_duration=-1.0), "Rope breaking_duration must be"),
    "ropes one": (lambda: _lift().replace(ropes=[lol.Rope()]), "ropes must be two Ropes"),
    "ropes mixed": (lambda: _lift().replace(ropes=[lol.Rope(), lol.Rope(ea=1e8)]), "ropes must be both rigid"),
    "tip_stiffness rigid": (lambda: _lift().replace(tip_stiffness=[np.eye(3), np.eye(3)]),
                            r"tip_stiffness\[0\] needs an elastic rope"),
    # readers
    "read_capytaine missing": (lambda: lol.read_capytaine(DATA / "nope.nc"), "nope.nc"),
    "read_capytaine body": (lambda: lol.read_capytaine(DATA / "cylinder_heave.nc", body="hull"), "body"),
    "read_wamit missing": (lambda: lol.read_wamit(DATA / "nope.1", rho=1000.0, reference_point=(0, 0, 0)),
                           "nope.1 not found"),
    "read_wamit body 0": (lambda: lol.read_wamit(DATA / "cylinder_heave.1", rho=1000.0, reference_point=(0, 0, 0),
                                                 body=0), "body"),
    "read_nemoh missing": (lambda: lol.read_nemoh(DATA / "nope.tec", rho=1000.0, reference_point=(0, 0, 0)),
                           "nope.tec"),
    "read_hams missing": (lambda: lol.read_hams(DATA / "nope", rho=1000.0, reference_point=(0, 0, 0)), "nope"),
    # hydro data
    "HydroData one frequency": (lambda: lol.HydroData(np.array([1.0]), np.ones((1, 1, 1)), np.ones((1, 1, 1)),
                                                      np.ones((1, 1)), dofs=("Heave",)), "at least two"),
    "HydroData decreasing": (lambda: lol.HydroData(np.array([2.0, 1.0]), np.ones((2, 1, 1)), np.ones((2, 1, 1)),
                                                   np.ones((1, 1)), dofs=("Heave",)), "increase strictly"),
    "HydroData shape": (lambda: lol.HydroData(np.array([1.0, 2.0]), np.ones((2, 2, 2)), np.ones((2, 1, 1)),
                                              np.ones((1, 1)), dofs=("Heave",)), "added_mass has shape"),
    "HydroData dof": (lambda: lol.HydroData(np.array([1.0, 2.0]), np.ones((2, 1, 1)), np.ones((2, 1, 1)),
                                            np.ones((1, 1)), dofs=("Bob",)), "unknown degree of freedom 'Bob'"),
    "drop_frequencies unknown": (lambda: _hydro().drop_frequencies([123.0]), "123"),
    # hulls and tables
    "Hull faces": (lambda: lol.Hull(np.eye(4, 3), np.array([[0, 1, 5], [0, 2, 1], [0, 3, 2], [1, 2, 3]])), "faces"),
    "Hull.from_file format": (lambda: lol.Hull.from_file(DATA / "cylinder_heave.nc"), "unknown hull mesh format"),
    "Hull.from_file missing": (lambda: lol.Hull.from_file(DATA / "nope.gdf"), "nope.gdf not found"),
    "table evaluate out of range": (lambda: lol.demo.ship.demo_table().evaluate(100.0, 0.0, 0.0), "heave z"),
    # the criteria
    "lift_criteria linear": (lambda: __import__("lossofload.stability.loading", fromlist=["x"]).lift_criteria(_lift()),
                             "the criteria need the lever-arm curves of a hull"),
    "lift_criteria openings": (lambda: __import__("lossofload.stability.loading", fromlist=["x"]).lift_criteria(
        lol.demo.demo_lift(), openings=[[1.0, 2.0]]), "openings must be a list of"),
    "assess nothing": (lambda: __import__("lossofload.stability.criteria", fromlist=["x"]).loss_of_load(
        lol.demo.ship.demo_table(), 2.2e7, (70.0, 0.0, 11.0), []), "hook_loads"),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_every_bad_argument_names_itself(name):
    call, match = CASES[name]
    with pytest.raises(InputError, match=match):
        call()


def test_a_simulation_that_ends_before_its_delay_says_so():
    with pytest.warns(UserWarning, match=r"delay = 5 s is after the end of the run \(t = 1 s\)"):
        res = lol.simulate(_lift(), delay=5.0, duration=1.0, dt=0.01)
    assert np.isnan(res.attrs.get("roll_at_delay", np.nan))
    with pytest.warns(UserWarning, match=r"delays\[1\] = 5 s is after the end of the run"):
        many = lol.simulate_many(_lift(), [0.5, 5.0], duration=1.0, dt=0.01)
    assert np.isfinite(many.roll_at_delay.values[0]) and np.isnan(many.roll_at_delay.values[1])
    assert "NaN where the delay is after the end of the run" in many.roll_at_delay.attrs["description"]


# ------------------------------------------------------------------ studies: delays, durations, results files, samples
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


# ------------------------------------------------------------------ linear hydrostatics and start coordinates
def _linear_lift(stiffness, **kwargs):
    import cases

    return cases.dissertation_lift().replace(hydrostatics=lol.LinearHydrostatics(stiffness, BUOYANCY, **kwargs))


@pytest.mark.parametrize("stiffness, dofs", [(np.zeros((3, 3)), "heave, roll and pitch"),
                                             (np.diag([3.3e7, 0.0, 4.6e10]), "roll"),
                                             (np.diag([3.3e7, 1.03e9, 0.0]), "pitch")])
def test_a_stiffness_that_restores_nothing_is_named_as_the_cause(stiffness, dofs):
    # it was refused as a load too heavy or a counter-ballast wrong, or its Newton solve
    # did not converge
    with pytest.raises(InputError, match=rf"stiffness .* restores nothing in {dofs}: .* no static start") as err:
        _linear_lift(stiffness).static_state()
    assert "counter-ballast" not in str(err.value) and "converge" not in str(err.value)


def test_a_negative_roll_stiffness_warns_with_the_gm_it_implies():
    import pickle
    import re
    import warnings

    import cases

    k = np.diag([3.3e7, -1.03e9, 4.6e10])
    with pytest.warns(UserWarning, match=rf"roll stiffness is -1.03e\+09 N m/rad .*GM = roll stiffness / buoyancy = "
                                         rf"{-1.03e9 / BUOYANCY:.3g} m\): the ship is statically unstable upright"):
        lift = _linear_lift(k, **cases.counter_ballast_refs(cases.CRANE_TIPS, cases.LOAD_MASS * 9.81, k))
    # the run is legal (the linear twin of an unstable hull): it rolls away and capsizes
    with pytest.warns(UserWarning, match="capsized"):
        assert lol.simulate(lift, delay=6.6, duration=30.0, dt=0.01).attrs["capsized"] == 1
    # coupled to pitch: the roll stiffness with heave and pitch free, k_rr - k_rp^2 / k_pp, decides
    coupled = np.array([[3.3e7, 0.0, 0.0], [0.0, 1.03e9, 8e9], [0.0, 8e9, 4.6e10]])
    with pytest.warns(UserWarning, match=f"roll stiffness is {re.escape(f'{1.03e9 - 8e9**2 / 4.6e10:.4g}')} N m/rad"):
        lol.LinearHydrostatics(coupled, BUOYANCY)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        lol.LinearHydrostatics(cases.LINEAR_STIFFNESS, BUOYANCY)  # stable: not a word
        pickled = pickle.loads(pickle.dumps(lift.hydrostatics))  # said where it was made, not again
    np.testing.assert_array_equal(pickled.stiffness, k)


def test_a_static_start_without_weight_names_gravity():
    import cases

    with pytest.raises(InputError, match=r"gravity = 0: nothing hangs on the ropes") as err:
        lol.simulate(cases.dissertation_lift(gravity=0.0), delay=1.0, duration=1.0, dt=0.01)
    assert "inf times" not in str(err.value)


@pytest.mark.parametrize("index, words", [(4, r"the ship's pitch is 90.0000 deg, where the Tait-Bryan roll and pitch "
                                              "that the linear hydrostatics act on are singular"),
                                          (6, "the rope angle alpha is 90.0000 deg, where the rope angles are "
                                              "singular")])
def test_a_start_at_singular_coordinates_names_them(index, words):
    # it was refused as a time step too large (dt <= 3.4e-14 s for the pitch)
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


# ---------------------------------------------------------------- hull mesh files and table files
def test_a_file_that_is_no_stl_or_obj_says_what_is_wrong_with_it(tmp_path):
    """Bytes that are no mesh, and a binary STL cut in half: the reason is the file's
    (its size against its triangle count, its bytes that are no text), not a module that
    trimesh would have wanted for guessing a text encoding."""
    trimesh = pytest.importorskip("trimesh")
    garbage = bytes(range(256)) * 8
    (tmp_path / "garbage.stl").write_bytes(garbage)
    (tmp_path / "garbage.obj").write_bytes(garbage)
    with pytest.raises(InputError, match=r"garbage.stl is not an STL file: as a binary STL its header counts "
                                         r"\d+ triangles.*nor is it an ASCII STL, text starting with 'solid'"):
        lol.Hull.from_file(tmp_path / "garbage.stl")
    with pytest.raises(InputError, match=r"garbage.obj is not a text file \(byte 128 is not UTF-8 text\)"):
        lol.Hull.from_file(tmp_path / "garbage.obj")
    sphere = lol.Hull.sphere(1.0, subdivisions=1)  # 80 triangles: 84 + 50 x 80 = 4084 bytes as binary STL
    whole = tmp_path / "sphere.stl"
    trimesh.Trimesh(sphere.vertices, sphere.faces, process=False).export(whole)
    assert whole.stat().st_size == 4084
    half = tmp_path / "half.stl"
    half.write_bytes(whole.read_bytes()[:2042])
    with pytest.raises(InputError, match=r"half.stl is not an STL file: as a binary STL its header counts 80 "
                                         r"triangles, which take 84 \+ 50 x 80 = 4084 bytes, but the file has 2042 "
                                         r"\(cut short"):
        lol.Hull.from_file(half)
    assert lol.Hull.from_file(whole).volume == pytest.approx(sphere.volume, rel=1e-6)  # float32 corners


def test_a_flat_mesh_is_no_hull(tmp_path):
    """A square with both faces twice (opposite ways): it bounds nothing."""
    trimesh = pytest.importorskip("trimesh")
    v = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]])
    f = np.array([[0, 1, 2], [1, 3, 2], [0, 2, 1], [1, 2, 3]])
    p = tmp_path / "square.stl"
    trimesh.Trimesh(v, f, process=False).export(p)
    flat = (r"the mesh is flat: all its 4 vertices lie in one plane, so it encloses no volume; a hull is a closed "
            r"surface around a solid")
    with pytest.raises(InputError, match=r"hull mesh \S*square.stl: " + flat):
        lol.Hull.from_file(p)
    with pytest.raises(InputError, match="^" + flat):
        lol.Hull(v, f)


def test_a_netcdf_file_that_is_no_table_says_what_it_lacks(tmp_path):
    import xarray as xr
    from lossofload.io.netcdf import to_netcdf

    p = tmp_path / "other.nc"
    to_netcdf(xr.Dataset({"a": ("x", [1.0, 2.0])}), p)
    with pytest.raises(InputError, match=r"NetCDF file \S*other.nc is not a hydrostatic table: it has no variable "
                                         r"'z', .*no variable 'wrench', .*no attribute 'rho'.*what "
                                         r"HydrostaticTable.save writes"):
        lol.HydrostaticTable.load(p)
    with pytest.raises(InputError, match=r"table file \S*nope.nc not found"):
        lol.HydrostaticTable.load(tmp_path / "nope.nc")
    ds = lol.HydrostaticTable.from_hull(lol.Hull.box(10.0, 4.0, 2.0), n_heel=8, trim=(-0.1, 0.1, 3),
                                        n_z=5).to_dataset()
    with pytest.raises(InputError, match=r"^the dataset is not a hydrostatic table: it has no variable 'hermite'\. "):
        lol.HydrostaticTable.from_dataset(ds.drop_vars("hermite"))
    with pytest.raises(InputError, match=r"variable 'wrench' over \('z', 'heel', 'trim', 'part'\), not"):
        lol.HydrostaticTable.from_dataset(ds.rename_dims({"component": "part"}))


# -- BEM files cut short, a short frequency range, the reference point of a Capytaine file

HydroDataWarning = lol.HydroDataWarning


def test_a_cut_capytaine_netcdf3_file_is_refused_as_truncated_without_xarrays_engines(tmp_path, monkeypatch):
    """xarray's netCDF4 engine reads a cut NetCDF3 file without a word; read_capytaine reads
    NetCDF3 with lossofload's reader, which compares the file's size with its header's, so no
    engine of xarray is asked (open_dataset is made to fail here to show it)."""
    import xarray as xr

    def no_engine(*args, **kwargs):
        raise AssertionError("xarray.open_dataset called for a NetCDF3 file")

    monkeypatch.setattr(xr, "open_dataset", no_engine)
    raw = (DATA / "cylinder_heave.nc").read_bytes()
    assert len(raw) == 15032
    for keep in (len(raw) // 2, len(raw) - 1):
        cut = tmp_path / f"cut_{keep}.nc"
        cut.write_bytes(raw[:keep])
        with pytest.raises(InputError, match=rf"cut_{keep}\.nc: the NetCDF3 file is truncated \({keep} bytes, where "
                                             r"its header describes 15032: .*get the whole file again"):
            lol.read_capytaine(cut)
    head = tmp_path / "head.nc"
    head.write_bytes(raw[:100])
    with pytest.raises(InputError, match=r"head\.nc: the NetCDF3 file is truncated \(the header ends early: it goes "
                                         r"on past the file's 100 bytes\)"):
        lol.read_capytaine(head)


def test_a_cut_capytaine_netcdf4_file_is_refused_as_truncated_before_any_engine(tmp_path):
    """An HDF5 file states its own size (the end-of-file address of its superblock)."""
    pytest.importorskip("h5netcdf")
    from lossofload.io.netcdf3 import read_netcdf3

    whole = tmp_path / "whole.nc"
    read_netcdf3(DATA / "cylinder_heave.nc").to_netcdf(whole, engine="h5netcdf")
    raw = whole.read_bytes()
    cut = tmp_path / "cut.nc"
    cut.write_bytes(raw[:len(raw) // 2])
    with pytest.raises(InputError, match=rf"cut\.nc: the NetCDF4 \(HDF5\) file is truncated \({len(raw) // 2} bytes, "
                                         rf"where its superblock describes {len(raw)}\)"):
        lol.read_capytaine(cut)
    with pytest.warns(HydroDataWarning, match="dropped 4 frequencies"):  # the whole file reads
        assert lol.read_capytaine(whole).omega.size == 196


NEMOH = DATA / "cylinder_heave_nemoh" / "RadiationCoefficients.tec"
NEMOH_ARGS = dict(rho=1000.0, reference_point=(0.0, 0.0, 0.0), water_depth=3.0)


def _nemoh_cal(folder: Path, n: int, version3: bool = False) -> None:
    """The lines of a Nemoh.cal around its frequencies (the reader looks at those only)."""
    line = f"1 {n} 0.25 10.0\t! Freq type 1,2,3=[rad/s,Hz,s], Number of wave frequencies, Min, and Max" if version3 \
        else f"{n}\t0.25\t10.0\t\t! Number of wave frequencies, Min, and Max (rad/s)"
    (folder / "Nemoh.cal").write_text("--- Environment ---\n1000.\t! RHO\n9.81\t! G\n3.\t! DEPTH\n0. 0.\t! XEFF YEFF\n"
                                      "--- Load cases to be solved ---\n" + line + "\n"
                                      "1\t0.\t0.\t! Number of wave directions, Min and Max (degrees)\n")


def test_half_a_nemoh_file_is_refused_against_nemoh_cal_and_warned_about_without_it(tmp_path):
    """Capytaine's Nemoh export of the cylinder (196 frequencies, one zone, no I=), its first
    101 lines (98 frequencies): a case folder's Nemoh.cal (Nemoh 2 and 3 layouts) asks for
    196, refused; without a Nemoh.cal nothing states the count, and the warning says what
    was read. The whole file next to a Nemoh.cal of 196 gives no such warning."""
    import warnings

    lines = NEMOH.read_text().splitlines(keepends=True)
    assert len(lines) == 199
    for version3 in (False, True):
        case = tmp_path / f"case{int(version3)}"
        (case / "results").mkdir(parents=True)
        (case / "results" / "RadiationCoefficients.tec").write_text("".join(lines[:101]))
        _nemoh_cal(case, 196, version3)
        with pytest.raises(InputError, match=rf"98 frequencies in each zone, but case{int(version3)}/Nemoh.cal asks "
                                             r"for 196: the file is cut short"):
            lol.read_nemoh(case, **NEMOH_ARGS)
    alone = tmp_path / "alone.tec"
    alone.write_text("".join(lines[:101]))
    with pytest.warns(HydroDataWarning, match=r"alone\.tec: read 98 frequencies, omega = 0\.25 \.\. 5.1 rad/s, in 1 "
                                              r"zone\(s\)\. .*no Nemoh.cal beside it.*cannot be told from a whole one"):
        lol.read_nemoh(alone, **NEMOH_ARGS)
    whole = tmp_path / "whole"
    (whole / "results").mkdir(parents=True)
    (whole / "results" / "RadiationCoefficients.tec").write_text("".join(lines))
    _nemoh_cal(whole, 196)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        assert lol.read_nemoh(whole, **NEMOH_ARGS).omega.size == 196
    assert [str(w.message) for w in caught if "frequencies, omega" in str(w.message)] == []


def test_a_nemoh_file_cut_inside_a_line_or_a_zone_is_refused(tmp_path):
    lines = NEMOH.read_text().splitlines(keepends=True)
    path = tmp_path / "RadiationCoefficients.tec"
    # cut inside the last number of line 101, "8.845743e+00" to "8.845743": that still reads as a number
    # (one cut from "...e-03" so would be 1000 times off); the missing end of line tells
    path.write_text("".join(lines[:100]) + lines[100].rstrip()[:-4])
    with pytest.raises(InputError, match=r"ends inside its last line, 101 .*cut short.*end the file with a newline"):
        lol.read_nemoh(path, **NEMOH_ARGS)
    path.write_text("".join(lines[:100]) + lines[100].rstrip()[:-2] + "\n" + "".join(lines[101:]))
    with pytest.raises(InputError, match=r"line 101: '5\.1.*8\.845743e\+' is not a line of numbers; is the file"):
        lol.read_nemoh(path, **NEMOH_ARGS)
    # Nemoh's own layout: each zone line says its number of frequencies (I=)
    head = 'VARIABLES="w (rad/s)"\n"A   1   3" "B   1   3"\n"A   1   5" "B   1   5"\n'
    zone = 'Zone t="Motion of body   1 in DoF   {}",I=     4,F=POINT\n'
    rows = "".join(f" {w:.7E} {10 * w:.7E} {w:.7E} {0.1 * w:.7E} {0.01 * w:.7E}\n" for w in (0.5, 1.0, 1.5, 2.0))
    path.write_text(head + zone.format(3) + rows + zone.format(5) + "".join(rows.splitlines(keepends=True)[:2]))
    with pytest.raises(InputError, match=r"zone 2 \(DOF 5\) has 2 lines of data, but its zone line says I=4 "
                                         r"frequencies: the file is cut short"):
        lol.read_nemoh(path, **NEMOH_ARGS)
    path.write_text(head + zone.format(3) + rows + zone.format(5))
    with pytest.raises(InputError, match=r"its last zone \(2\) has no lines of data: the file is cut short"):
        lol.read_nemoh(path, **NEMOH_ARGS)
    # Capytaine's layout (no I=): zones of different lengths
    path.write_text("...\n...\n...\nHeave\n" + rows + "Pitch\n" + "".join(rows.splitlines(keepends=True)[:3]))
    with pytest.raises(InputError, match=r"its zones have different numbers of frequencies \(\[4, 3\], .*cut short"):
        lol.read_nemoh(path, **NEMOH_ARGS)


def test_a_fit_from_frequencies_that_stop_at_half_a_radian_per_second_says_so():
    """The cylinder's heave damping peaks at 2.95 rad/s: its data up to 0.5 rad/s end while
    it still rises, and the taper above makes a third of K(0). The whole range (to
    10 rad/s, B down to 1e-5 of its peak) gives no such warning."""
    import warnings

    from lossofload.radiation.retardation import RadiationWarning

    with pytest.warns(HydroDataWarning):
        cylinder = lol.read_capytaine(DATA / "cylinder_heave.nc")
    short = cylinder.drop_frequencies(cylinder.omega > 0.5 + 1e-9)
    with pytest.warns(RadiationWarning, match=r"cylinder_heave\.nc: the BEM frequencies \(0\.25 \.\. 0\.5 rad/s\) stop "
                                              r"before the damping has fallen off \(Heave: B at 0\.5 rad/s is 100% of "
                                              r"its peak in the data \(still rising\), the taper makes 3\d% of K\(0\)\)"
                                              r".*Compute the BEM data up to higher frequencies"):
        lol.fit_radiation(short, order=6)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        lol.fit_radiation(cylinder, order=6)
    assert [str(w.message) for w in caught if "stop before" in str(w.message)] == []


def test_a_capytaine_rotation_centre_that_is_only_an_attribute_is_not_taken_for_the_origin():
    """The demo ship's BEM file states its rotation centre as an attribute, in Capytaine's frame
    (hull = mesh + (0, 0, 9), its mesh_z_shift): read_capytaine used to take (0, 0, 0) then."""
    import warnings

    from lossofload.io.netcdf3 import read_netcdf3

    ds = read_netcdf3(Path(lol.__file__).parent / "demo" / "data" / "demo_ship_bem.nc")
    ds.attrs["source"] = "demo_ship_bem.nc"
    with pytest.raises(InputError, match=r"demo_ship_bem\.nc: no reference_point given, and the dataset states its "
                                         r"rotation centre only as an attribute, rotation_center = \(74\.69, 0\.0, "
                                         r"0\.0\), in the frame of the mesh .*pass reference_point= that point in "
                                         r"body axes, e\.g\. reference_point=\(74\.69, 0\.0, 9\.0\) if the dataset's "
                                         r"mesh_z_shift = 9 are the shift"):
        lol.read_capytaine(ds)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)
        h = lol.read_capytaine(ds, reference_point=(74.69, 0.0, 9.0))
    np.testing.assert_array_equal(h.reference_point, [74.69, 0.0, 9.0])
    barge = read_netcdf3(Path(__file__).parents[1] / "examples" / "crane_barge" / "barge_bem.nc")
    barge.attrs["source"] = "barge_bem.nc"
    with pytest.warns(HydroDataWarning, match=r"barge_bem\.nc: no rotation_center in the dataset; the reference point "
                                              r"is taken as \(0, 0, 0\) in the frame of the mesh\. Pass reference_point"
                                              r"= .*reference_point=\(50\.0, 0\.0, 4\.0\) if the dataset's "
                                              r"mesh_x_shift = 50, mesh_z_shift = 4"):
        lol.read_capytaine(barge)


def test_the_rotation_centre_of_one_body_of_a_capytaine_multi_body_file():
    """Capytaine writes rotation_center over (body, space_coordinate) for several bodies."""
    import xarray as xr

    names = ["float__Heave", "float__Roll", "barge__Heave", "barge__Roll"]
    omega = np.array([0.5, 1.0, 1.5])
    a = np.broadcast_to(np.diag([10.0, 20.0, 40.0, 80.0]), (3, 4, 4)) * (1.0 + 0.1 * omega)[:, None, None]
    dims = ("omega", "radiating_dof", "influenced_dof")
    ds = xr.Dataset({"added_mass": (dims, a.copy()), "radiation_damping": (dims, a * omega[:, None, None] / 10)},
                    coords={"omega": omega, "radiating_dof": names, "influenced_dof": names, "rho": 1025.0,
                            "g": 9.81, "water_depth": np.inf, "body": ["float", "barge"],
                            "rotation_center": (("body", "space_coordinate"), [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])})
    h = lol.read_capytaine(ds, body="barge", estimate_inf=False)
    np.testing.assert_array_equal(h.reference_point, [4.0, 5.0, 6.0])
    assert np.array_equal(lol.read_capytaine(ds, body="float", estimate_inf=False).reference_point, [1.0, 2.0, 3.0])


# waves
WAVE_CASES = {
    "Jonswap hs 0": (lambda: lol.Jonswap(0.0, 10.0), r"Jonswap hs \[m\] must be positive"),
    "Jonswap hs nan": (lambda: lol.Jonswap(math.nan, 10.0), r"Jonswap hs \[m\] must be finite"),
    "Jonswap tp -1": (lambda: lol.Jonswap(4.0, -1.0), r"Jonswap tp \[s\] must be positive"),
    "Jonswap tp inf": (lambda: lol.Jonswap(4.0, math.inf), r"Jonswap tp \[s\] must be finite"),
    "Jonswap gamma 0.5": (lambda: lol.Jonswap(4.0, 10.0, gamma=0.5), r"Jonswap gamma must be >= 1"),
    "Jonswap gamma text": (lambda: lol.Jonswap(4.0, 10.0, gamma="3.3x"), r"Jonswap gamma must be a number"),
    "PiersonMoskowitz hs -1": (lambda: lol.PiersonMoskowitz(-1.0, 10.0), r"PiersonMoskowitz hs \[m\] must be positive"),
    "PiersonMoskowitz tp True": (lambda: lol.PiersonMoskowitz(4.0, True),
                                 r"PiersonMoskowitz tp \[s\] must be a number"),
    "TabulatedSpectrum unsorted": (lambda: lol.TabulatedSpectrum([0.5, 0.3, 0.8], [1.0, 2.0, 0.0]),
                                   r"omega must increase strictly \(sort the table\): omega\[0\] = 0.5"),
    "TabulatedSpectrum negative": (lambda: lol.TabulatedSpectrum([0.3, 0.5, 0.8], [1.0, -2.0, 0.0]),
                                   r"TabulatedSpectrum density must be >= 0, got -2 at omega = 0.5"),
    "TabulatedSpectrum nan": (lambda: lol.TabulatedSpectrum([0.3, 0.5], [1.0, math.nan]),
                              r"TabulatedSpectrum density \[m\^2 s/rad\] contains NaN"),
    "TabulatedSpectrum inf omega": (lambda: lol.TabulatedSpectrum([0.3, math.inf], [1.0, 1.0]),
                                    r"TabulatedSpectrum omega \[rad/s\] contains NaN or infinite"),
    "TabulatedSpectrum lengths": (lambda: lol.TabulatedSpectrum([0.3, 0.5, 0.7], [1.0, 1.0]),
                                  r"TabulatedSpectrum density must have one value per frequency \(3\)"),
    "TabulatedSpectrum one point": (lambda: lol.TabulatedSpectrum([0.3], [1.0]), r"at least two frequencies"),
    "TabulatedSpectrum zero": (lambda: lol.TabulatedSpectrum([0.3, 0.5], [0.0, 0.0]), r"density is zero everywhere"),
    "TabulatedSpectrum 2-D": (lambda: lol.TabulatedSpectrum(np.ones((2, 2)), np.ones((2, 2))), r"one-dimensional"),
    "TabulatedSpectrum peak at 0": (lambda: lol.TabulatedSpectrum([0.0, 0.5], [1.0, 0.5]), r"largest at omega = 0"),
    "TabulatedSpectrum omega < 0": (lambda: lol.TabulatedSpectrum([-0.1, 0.5], [1.0, 1.0]), r"omega must be >= 0"),
    "moment order 3": (lambda: lol.Jonswap(4.0, 10.0).moment(3), r"moment's order n must be 0, 1 or 2"),
    "quantile above m0": (lambda: lol.Jonswap(4.0, 10.0).quantile(2.0),
                          r"energy must lie between 0 and the spectrum's m0"),
    "quantile nan": (lambda: lol.PiersonMoskowitz(4.0, 10.0).quantile([0.5, math.nan]), r"energy must lie between"),
    "RegularWave amplitude -1": (lambda: lol.RegularWave(-1.0, 0.5), r"RegularWave amplitude \[m\] must be >= 0"),
    "RegularWave omega 0": (lambda: lol.RegularWave(1.0, 0.0), r"RegularWave omega \[rad/s\] must be positive"),
    "RegularWave heading degrees": (lambda: lol.RegularWave(1.0, 0.5, heading=90.0),
                                    r"RegularWave heading is in radians .* math.radians\(90\)"),
    "RegularWave phase nan": (lambda: lol.RegularWave(1.0, 0.5, phase=math.nan), r"RegularWave phase \[rad\] must be"),
    "RegularWave ramp -1": (lambda: lol.RegularWave(1.0, 0.5, ramp=-1.0),
                            r"RegularWave ramp \[s\] \(0 for none\) must"),
    "RegularWave ramp_start inf": (lambda: lol.RegularWave(1.0, 0.5, ramp_start=math.inf),
                                   r"RegularWave ramp_start \[s\] must be finite"),
    "RegularWave depth 0": (lambda: lol.RegularWave(1.0, 0.5, depth=0.0), r"depth \[m\] \(None for deep water\) must"),
    "RegularWave gravity 0": (lambda: lol.RegularWave(1.0, 0.5, gravity=0.0), r"RegularWave gravity \[m/s\^2\] must"),
    "IrregularWave spectrum": (lambda: lol.IrregularWave((4.0, 10.0)), r"IrregularWave spectrum must be a Jonswap"),
    "IrregularWave seed -1": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), seed=-1),
                              r"IrregularWave seed must be >= 0"),
    "IrregularWave seed 1.5": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), seed=1.5),
                               r"IrregularWave seed must be a whole number"),
    "IrregularWave n_components 0": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), n_components=0),
                                     r"IrregularWave n_components must be >= 1"),
    "IrregularWave n_components 2.5": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), n_components=2.5),
                                       r"IrregularWave n_components must be a whole number"),
    "IrregularWave heading degrees": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), heading=-180.0),
                                      r"IrregularWave heading is in radians"),
    "IrregularWave omega_range one": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), omega_range=0.5),
                                      r"IrregularWave omega_range must be two frequencies"),
    "IrregularWave omega_range reversed": (lambda: lol.IrregularWave(lol.Jonswap(4.0, 10.0), omega_range=(2.0, 0.5)),
                                           r"omega_max must be above omega_min = 2 rad/s"),
    "IrregularWave omega_range empty": (lambda: lol.IrregularWave(lol.TabulatedSpectrum([0.3, 0.5], [1.0, 1.0]),
                                                                  omega_range=(1.0, 2.0)),
                                        r"omega_range \[1, 2\] rad/s holds none of the spectrum's energy"),
    "energy_outside negative": (lambda: lol.Jonswap(4.0, 10.0).energy_outside(-1.0, 2.0),
                                r"omega_min \[rad/s\] must be >= 0"),
    "energy_outside nan": (lambda: lol.PiersonMoskowitz(4.0, 10.0).energy_outside(0.2, math.nan),
                           r"omega_max must be above omega_min"),
    "warn_outside threshold": (lambda: lol.Jonswap(4.0, 10.0).warn_outside(0.2, 2.0, threshold=-0.1),
                               r"threshold must be >= 0"),
    "elevation t nan": (lambda: lol.RegularWave(1.0, 0.5).elevation([0.0, math.nan]), r"t \[s\] contains NaN"),
    "elevation x text": (lambda: lol.RegularWave(1.0, 0.5).elevation(0.0, x="a"), r"x \[m\] must be numeric"),
    "wave_number omega 0": (lambda: lol.wave_number([0.5, 0.0]), r"omega must be positive and finite \[rad/s\]"),
    "wave_number depth -5": (lambda: lol.wave_number(0.5, depth=-5.0), r"depth \[m\] \(None for deep water\) must"),
}


@pytest.mark.parametrize("name", sorted(WAVE_CASES))
def test_every_bad_wave_argument_names_itself(name):
    call, match = WAVE_CASES[name]
    with pytest.raises(InputError, match=match):
        call()
