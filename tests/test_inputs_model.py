"""Bad input to the objects a case is built from (bodies, ropes, linear hydrostatics,
the tandem lift) and to the static start they give: each is refused with an InputError
(a ValueError) whose message names the input and, where there is one, the way out."""
import cases
import lossofload as lol
import numpy as np
import pytest
from cases import dissertation_lift as _lift
from conftest import EYES, TIPS, each_call_refused, make_lift
from lossofload.errors import InputError

BUOYANCY = (2.21e7 + 1.2e6) * 9.81  # the linear test case: ship and load at the reference heave
LOAD_INERTIA = 1.2e6 * np.diag([1.50, 4.05, 4.24]) ** 2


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


@pytest.mark.parametrize("mass", [True, False, np.True_])
def test_a_boolean_mass_is_refused(mass):
    with pytest.raises(InputError, match="^mass must be a number"):
        lol.RigidBody(mass, np.eye(3))


def test_boolean_arrays_are_not_numbers():
    with pytest.raises(InputError, match="inertia|must be numeric"):
        lol.RigidBody(1.0, np.eye(3, dtype=bool))


@pytest.mark.parametrize("name, value", [("hook_length", True), ("gravity", False)])
def test_boolean_lift_scalars_are_refused(name, value):

    kwargs = dict(hook_length=cases.HOOK_LENGTH, gravity=9.81)
    kwargs[name] = value
    with pytest.raises(InputError, match=rf"^{name} must be a number"):
        lol.TandemLift(lol.RigidBody(2.21e7, np.diag([3.4e9, 3.3e10, 3.3e10])),
                       lol.RigidBody(1.2e6, 1.2e6 * np.eye(3)), cases.CRANE_TIPS, cases.EYES,
                       kwargs["hook_length"], gravity=kwargs["gravity"])


def test_input_error_is_a_value_error_and_a_loss_of_load_error():
    assert issubclass(lol.InputError, ValueError)
    assert issubclass(lol.InputError, lol.LossOfLoadError)
    with pytest.raises(InputError):
        raise lol.InputError("x")


# ------------------------------------------------------------------ ropes
CASES = {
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
}

test_every_bad_argument_names_itself = each_call_refused(CASES)


# ------------------------------------------------------------------ static starts
def _demo_with_load(mass):
    lift = lol.demo.demo_lift()
    return lift.replace(load=lol.RigidBody(mass, mass * np.diag(lol.demo.LOAD_RADII) ** 2))


@pytest.mark.parametrize("mass, words", [(2.0e6, "heeled -172.8 deg"), (3.0e6, "heeled 43.2 deg away from the load"),
                                         (5.0e6, "heeled 41.1 deg away from the load")])
def test_an_absurd_static_start_is_refused_with_the_numbers_and_the_cause(mass, words):
    # without the check, 2000 t on the demo condition would start upside down and
    # 3000-5000 t heeled away from the load
    with pytest.raises(InputError, match=words) as err:
        lol.simulate(_demo_with_load(mass), delay=1.0, duration=1.0, dt=0.01)
    assert "too heavy" in str(err.value) and "counter-ballast" in str(err.value)


def test_the_demo_condition_and_the_unballasted_linear_test_case_still_start():
    # the linear test case heels 32.9 deg towards the load: it has no counter-ballast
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

    lift = lol.TandemLift(lol.RigidBody(cases.SHIP_MASS, cases.SHIP_INERTIA),
                          lol.RigidBody(cases.LOAD_MASS, LOAD_INERTIA), cases.CRANE_TIPS, cases.EYES,
                          cases.HOOK_LENGTH, hydrostatics=lol.LinearHydrostatics(cases.LINEAR_STIFFNESS,
                                                                                 factor * BUOYANCY))
    with pytest.raises(InputError, match=rf"buoyancy .* is {factor:.3g} times the "
                                         "weight of ship and load"):
        lift.static_state()


def _linear_lift(stiffness, **kwargs):

    return cases.dissertation_lift().replace(hydrostatics=lol.LinearHydrostatics(stiffness, BUOYANCY, **kwargs))


@pytest.mark.parametrize("stiffness, dofs", [(np.zeros((3, 3)), "heave, roll and pitch"),
                                             (np.diag([3.3e7, 0.0, 4.6e10]), "roll"),
                                             (np.diag([3.3e7, 1.03e9, 0.0]), "pitch")])
def test_a_stiffness_that_restores_nothing_is_named_as_the_cause(stiffness, dofs):
    # the stiffness is the cause named, not a load too heavy, a wrong counter-ballast or a
    # Newton solve that did not converge
    with pytest.raises(InputError, match=rf"stiffness .* restores nothing in {dofs}: .* no static start") as err:
        _linear_lift(stiffness).static_state()
    assert "counter-ballast" not in str(err.value) and "converge" not in str(err.value)


def test_a_negative_roll_stiffness_warns_with_the_gm_it_implies():
    import pickle
    import re
    import warnings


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

    with pytest.raises(InputError, match=r"gravity = 0: nothing hangs on the ropes") as err:
        lol.simulate(cases.dissertation_lift(gravity=0.0), delay=1.0, duration=1.0, dt=0.01)
    assert "inf times" not in str(err.value)
