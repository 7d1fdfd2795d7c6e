"""Bad inputs where they enter (issue 14, item 5): each raises InputError whose message
names the argument. Grows with every entry point checked."""
import math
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


# the exact passivity test of a radiation model
@pytest.mark.parametrize("eps", [0.0, -1e-9, float("nan"), float("inf")])
def test_passivity_certificate_needs_a_positive_eps(eps):
    from lossofload.demo.ship import demo_radiation

    model = demo_radiation(14)
    with pytest.raises(InputError, match=r"eps must be a positive fraction of the damping scales .*H \+ eps I"):
        model.passivity(eps)


def test_enforcement_needs_a_whole_number_of_rounds():
    from lossofload.demo.ship import demo_radiation
    from lossofload.radiation.passivity import enforce_passivity

    with pytest.raises(InputError, match="max_rounds must be >= 0, got -1"):
        enforce_passivity(demo_radiation(14), max_rounds=-1)
