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
