"""Elastic ropes, compliant crane tips and failure by tension through the Python API.
The analytic checks (spring-mass frequency, slack drop, series stiffness,
energy and momentum, failure time) are in crates/lol-core/tests/rope.rs; here: the
inputs, the demo (convergence to the rigid model, peak tension), and the studies."""
import warnings

import lossofload as lol
import numpy as np
import pytest
import scipy.stats as st
from lossofload.errors import InputError
from lossofload.studies.sweep import roll_sign

DT = 0.01
DURATION = 60.0
DELAY = 6.6
#: an illustrative heavy-lift hoist: 16 falls of a 40 mm wire (EA about 7.5e7 N per
#: part: E about 100 GPa on 7.5e-4 m^2 of steel), and a boom tip of about 0.1 m
#: vertical deflection under the static share
REALISTIC = lol.Rope(ea=7.5e7, falls=16)
TIP = np.diag([3e7, 3e7, 6e7])


@pytest.fixture
def demo(demo_lift):
    return demo_lift


def _roll_deg(res):
    return np.degrees(res.ship_attitude.sel(angle="roll").values)


def _quiet_simulate(lift, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the rigid demo's slack-rope warning
        return lol.simulate(lift, **kw)


@pytest.mark.parametrize("kw, name", [
    (dict(ea=-1.0), "ea"), (dict(ea=float("nan")), "ea"), (dict(ea="big"), "ea"),
    (dict(ea=1e9, falls=0), "falls"), (dict(ea=1e9, falls=2.5), "falls"), (dict(ea=1e9, falls=True), "falls"),
    (dict(ea=1e9, damping=-1.0), "damping"), (dict(damping=1e5), "damping"),
    (dict(breaking_load=0.0), "breaking_load"), (dict(breaking_duration=-0.1), "breaking_duration"),
])
def test_a_bad_rope_is_an_input_error_naming_the_argument(kw, name):
    with pytest.raises(InputError, match=f"Rope {name}"):
        lol.Rope(**kw)


def test_bad_rope_combinations_are_input_errors_naming_the_argument(lift):
    rope = lol.Rope(ea=1e9)
    with pytest.raises(InputError, match="both rigid"):
        lift.replace(ropes=[lol.Rope(), rope])
    with pytest.raises(InputError, match="ropes must be two"):
        lift.replace(ropes=rope)
    with pytest.raises(InputError, match=r"tip_stiffness\[1\] needs an elastic rope"):
        lift.replace(tip_stiffness=[None, np.eye(3) * 1e8])
    with pytest.raises(InputError, match=r"tip_stiffness\[1\].*positive definite"):
        lift.replace(ropes=[rope, rope], tip_stiffness=[None, np.diag([1e8, -1e8, 1e8])])
    with pytest.raises(InputError, match=r"tip_stiffness\[0\].*symmetric"):
        lift.replace(ropes=[rope, rope], tip_stiffness=[np.array([[1e8, 1e7, 0], [0, 1e8, 0], [0, 0, 1e8]]), None])
    with pytest.raises(InputError, match="SeedState"):
        lift.replace(ropes=[rope, rope]).seed(lol.SeedState(np.zeros(11), np.zeros(11)))


def test_a_step_beyond_the_axial_limit_names_dt_and_the_limit(lift):
    stiff = lift.replace(ropes=[lol.Rope(ea=1e13)] * 2)
    with pytest.raises(InputError, match=r"dt = 0.01 s is too large for the remaining rope's axial mode.*"
                                         r"RK4 needs dt <= "):
        lol.simulate(stiff, delay=None, duration=1.0, dt=0.01)


def test_the_elastic_static_start_has_stretched_ropes_and_deflected_tips(lift):
    el = lift.replace(ropes=[REALISTIC, REALISTIC], tip_stiffness=[TIP, TIP])
    assert el.elastic and not lift.elastic
    k = 16 * 7.5e7 / lift.hook_length
    np.testing.assert_allclose(el.hook_stiffness, [k, k], rtol=1e-15)
    start = el.static_state()
    assert start.phase is lol.Phase.HANGING
    w = lift.load.mass * lift.gravity
    tensions = el.static_rope_tensions
    assert abs(tensions.sum() / w - 1) < 1e-9
    res = lol.simulate(el, delay=None, duration=0.0, dt=DT)
    stretch = float(res.rope_stretch.sel(rope="remaining")[0])
    # the remaining rope's static stretch is its share over k (to the tilt of the rope)
    assert stretch == pytest.approx(tensions[1] / k, rel=1e-3)
    deflection = res.tip_deflection.sel(rope="remaining")[0].values
    # the tip deflects by K^-1 of the pull (about vertical, ship axes: the ship heels)
    w_, x, y, z = res.ship_quaternion[0].values
    r_es = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w_ * z), 2 * (x * z + w_ * y)],
                     [2 * (x * y + w_ * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w_ * x)],
                     [2 * (x * z - w_ * y), 2 * (y * z + w_ * x), 1 - 2 * (x * x + y * y)]])
    expected = np.linalg.solve(TIP, r_es.T @ np.array([0.0, 0.0, -tensions[1]]))
    np.testing.assert_allclose(deflection, expected, rtol=1e-3, atol=1e-3 * np.abs(expected).max())
    assert float(res.strain_energy[0]) > 0
    assert res.attrs["ropes"] == "elastic"


@pytest.mark.slow
def test_the_elastic_demo_tends_to_the_rigid_one_as_ea_grows(demo):
    """phi_max and the roll history of the demo (delay 6.6 s) with elastic ropes of
    growing EA (one fall, rigid tips) against the rigid model, all at dt = 0.002 s."""
    dt = 0.002
    rigid = _quiet_simulate(demo, delay=DELAY, duration=DURATION, dt=dt)
    side = roll_sign(demo)
    phi_r = _roll_deg(rigid)
    rows = []
    for ea in (1e9, 1e10, 1e11, 1e12):
        el = lol.simulate(demo.replace(ropes=[lol.Rope(ea=ea)] * 2), delay=DELAY, duration=DURATION, dt=dt)
        phi = _roll_deg(el)
        rows.append((ea, np.max(side * phi), np.max(np.abs(phi - phi_r))))
    print("\n   EA [N]   phi_max [deg]   max |phi - phi_rigid| [deg]   (rigid phi_max "
          f"{np.max(side * phi_r):.4f} deg)")
    for ea, phi_max, dev in rows:
        print(f"  {ea:.0e}   {phi_max:10.4f}   {dev:10.4f}")
    devs = [r[2] for r in rows]
    assert devs[1] < devs[0] and devs[3] < devs[2] and devs[3] < devs[1]
    assert devs[-1] < 0.1
    assert abs(rows[-1][1] - np.max(side * phi_r)) < 0.1


def test_the_realistic_rope_on_the_demo_against_the_rigid_one(demo):
    """The demo with the realistic hoist and compliant tips: its peak rope tension and
    phi_max against the rigid rods' (the dissertation: rigid rods overestimate the
    peaks), and its energy budget (radiation and roll damping the only sinks)."""
    rigid = _quiet_simulate(demo, delay=DELAY, duration=DURATION, dt=DT)
    el = lol.simulate(demo.replace(ropes=[REALISTIC, REALISTIC], tip_stiffness=[TIP, TIP]), delay=DELAY,
                      duration=DURATION, dt=DT)
    side = roll_sign(demo)
    peak_r, peak_e = float(rigid.rope_tension.max()), float(el.rope_tension.max())
    phi_r, phi_e = np.max(side * _roll_deg(rigid)), np.max(side * _roll_deg(el))
    w = demo.load.mass * demo.gravity
    holding = el.phase == 0
    slack = float(el.rope_slack.sel(rope="remaining").where(holding).mean())
    print(f"\npeak tension: rigid {peak_r / 1e6:.2f} MN ({peak_r / w:.2f} W), elastic {peak_e / 1e6:.2f} MN "
          f"({peak_e / w:.2f} W); phi_max rigid {phi_r:.3f} deg, elastic {phi_e:.3f} deg; elastic rope slack "
          f"{100 * slack:.1f} % of the time before the second failure; min rigid tension "
          f"{float(rigid.rope_tension.where(rigid.phase == 0).min()) / 1e6:.2f} MN")
    assert peak_e < peak_r
    assert float(el.rope_tension.min()) >= 0.0
    # the energy budget holds while the rope holds and after it broke; at the break the
    # rope's strain energy leaves the system (into the rope's recoil)
    budget = el.energy_budget.values
    before, after = budget[el.phase.values == 0], budget[el.phase.values == 1]
    drifts = [np.max(np.abs(before - before[0])), np.max(np.abs(after - after[0]))]
    released = float(el.strain_energy.where(holding, drop=True)[-1])
    jump = before[-1] - after[0]
    scale = w * demo.hook_length
    print(f"energy budget drift {drifts[0]:.4g} J while holding, {drifts[1]:.4g} J after the break "
          f"({max(drifts) / scale:.1e} of W L); at the break {jump:.4g} J leave with the strain energy "
          f"{released:.4g} J")
    assert max(drifts) < 1e-3 * scale


def test_failure_by_tension_is_at_the_first_step_end_above_the_breaking_load(demo):
    el = demo.replace(ropes=[REALISTIC, REALISTIC], tip_stiffness=[TIP, TIP])
    free = lol.simulate(el, delay=None, duration=20.0, dt=DT)
    tension = free.rope_tension.values
    b = 0.8 * tension.max()
    first = int(np.argmax(tension > b))
    breaking = lol.Rope(ea=7.5e7, falls=16, breaking_load=b)
    res = lol.simulate(el.replace(ropes=[REALISTIC, breaking]), delay=None, duration=20.0, dt=DT)
    assert res.attrs["failure_time"] == float(free.time[first])
    assert res.attrs["rope_tension_at_delay"] == tension[first]
    assert int(res.phase[first]) == 1 and int(res.phase[first - 1]) == 0
    # identical up to the failure
    np.testing.assert_array_equal(res.ship_attitude.values[:first], free.ship_attitude.values[:first])
    # a prescribed delay before it wins
    early = lol.simulate(el.replace(ropes=[REALISTIC, breaking]), delay=0.5, duration=20.0, dt=DT)
    assert early.attrs["failure_time"] == 0.5


def test_a_breaking_load_sweep_equals_separate_runs_bit_for_bit(demo):
    el = demo.replace(ropes=[REALISTIC, REALISTIC], tip_stiffness=[TIP, TIP])
    w = demo.load.mass * demo.gravity
    loads = [2.0 * w, 3.0 * w, None, 100.0 * w]
    sw = lol.sweep_breaking_load(el, loads, 30.0, DT, early_stop=False)
    side = roll_sign(demo)
    for i, b in enumerate(loads):
        rope = lol.Rope(ea=7.5e7, falls=16, breaking_load=b)
        one = lol.simulate(el.replace(ropes=[REALISTIC, rope]), delay=None, duration=30.0, dt=DT)
        roll = one.ship_attitude.sel(angle="roll").values
        assert float(sw.roll_max[i]) == min(np.max(side * roll), np.pi / 2)
        assert np.isnan(one.attrs["failure_time"]) == (not bool(sw.failed[i]))
        if bool(sw.failed[i]):
            assert float(sw.failure_time[i]) == one.attrs["failure_time"]
    assert bool(sw.failed[0]) and not bool(sw.failed[2]) and not bool(sw.failed[3])
    assert float(sw.failure_time[0]) <= float(sw.failure_time[1]) or not bool(sw.failed[1])


def test_monte_carlo_over_the_breaking_load_makes_the_delay_an_outcome(demo):
    el = demo.replace(ropes=[REALISTIC, REALISTIC], tip_stiffness=[TIP, TIP])
    w = demo.load.mass * demo.gravity
    mbl = st.norm(loc=2.5 * w, scale=0.3 * w)  # scatter of the minimum breaking load
    mc = lol.monte_carlo(el, None, 12, seed=3, duration=30.0, dt=DT, breaking_load_distribution=mbl,
                         early_stop=False)
    loads = mc.breaking_load.values
    np.testing.assert_array_equal(loads, mbl.rvs(size=12, random_state=np.random.default_rng(3)))
    sw = lol.sweep_breaking_load(el, loads, 30.0, DT, early_stop=False)
    np.testing.assert_array_equal(mc.failure_time.values, sw.failure_time.values)
    np.testing.assert_array_equal(mc.roll_max.values, sw.roll_max.values)
    assert np.all(np.isnan(mc.delay.values))
    failed = mc.failed.values
    assert failed.any()
    # a weaker rope fails no later than a stronger one (the first exceedance of a lower level)
    order = np.argsort(loads)
    t = np.where(failed, mc.failure_time.values, np.inf)[order]
    assert np.all(np.diff(t) >= 0)
    with pytest.raises(InputError, match="delay_distribution may be None only"):
        lol.monte_carlo(el, None, 3, seed=0, duration=1.0, dt=DT)


def test_a_hanging_state_resumes_from_a_result(demo):
    el = demo.replace(ropes=[REALISTIC, REALISTIC], tip_stiffness=[TIP, TIP])
    full = lol.simulate(el, delay=15.0, duration=20.0, dt=DT, save_states=True)
    state = lol.State.from_result(full, 10.0)
    assert state.phase is lol.Phase.HANGING
    rest = lol.simulate(el, delay=15.0, duration=10.0, dt=DT, initial=state)
    for name in ("ship_attitude", "load_position", "rope_tension"):
        np.testing.assert_allclose(rest[name].values[-1], full[name].values[-1], rtol=1e-9, atol=1e-9)


def test_the_axial_mode_gives_the_step_limit_simulate_checks(lift):
    assert lift.axial_mode() == (0.0, float("inf"))
    el = lift.replace(ropes=[lol.Rope(ea=2e11)] * 2)
    omega, limit = el.axial_mode()
    k = 2e11 / lift.hook_length
    # the load's eye is off its COG and the ship moves too: faster than sqrt(k / m_load)
    assert omega > np.sqrt(k / lift.load.mass)
    assert limit == pytest.approx(2.0 / omega, rel=1e-15)
    with pytest.raises(InputError, match="axial mode"):
        lol.simulate(el, delay=None, duration=100 * 1.01 * limit, dt=1.01 * limit)
    res = lol.simulate(el, delay=None, duration=10 * 0.99 * limit, dt=0.99 * limit)
    assert np.isfinite(res.ship_attitude.values).all()


def test_simulate_many_with_elastic_ropes_resumes_as_hanging(lift):
    el = lift.replace(ropes=[REALISTIC, REALISTIC])
    many = lol.simulate_many(el, [1.0, 50.0], duration=2.0, dt=DT)
    one = lol.simulate(el, delay=1.0, duration=2.0, dt=DT)
    np.testing.assert_array_equal(many.ship_attitude.sel(delay=1.0).values, one.ship_attitude.values)
    state = lol.State.from_result(many.sel(delay=50.0))
    assert state.phase is lol.Phase.HANGING


def test_a_delay_sweep_with_a_breaking_load_equals_separate_runs(demo):
    """The trunk of the delay sweep may break by tension before some delays: those
    branches are the trunk's own run, as a separate simulate of that delay is."""
    w = demo.load.mass * demo.gravity
    breaking = lol.Rope(ea=7.5e7, falls=16, breaking_load=3.5 * w)
    el = demo.replace(ropes=[REALISTIC, breaking], tip_stiffness=[TIP, TIP])
    delays = [0.0, 1.0, 2.5, 4.0, 6.6, 25.0]
    sw = lol.sweep_delay(el, delays, 25.0, DT, early_stop=False)
    side = roll_sign(demo)
    times = []
    for i, d in enumerate(delays):
        one = lol.simulate(el, delay=d, duration=25.0, dt=DT)
        roll = one.ship_attitude.sel(angle="roll").values
        assert float(sw.roll_max[i]) == min(np.max(side * roll), np.pi / 2)
        assert float(sw.failure_time[i]) == one.attrs["failure_time"]
        times.append(one.attrs["failure_time"])
    # the tension broke the rope before the later delays: their failure time is the same
    assert times[-1] < 25.0 and times[-1] == times[-2] and times[0] == 0.0
    print(f"\nfailure times for delays {delays}: {times}")


def test_an_elastic_lift_pickles_with_its_ropes_and_tips(lift):
    import pickle

    w = lift.load.mass * lift.gravity
    el = lift.replace(ropes=[REALISTIC, lol.Rope(ea=7.5e7, falls=16, breaking_load=1.5 * w)],
                      tip_stiffness=[None, TIP])
    back = pickle.loads(pickle.dumps(el))
    assert back.ropes == el.ropes and back.tip_stiffness[0] is None
    np.testing.assert_array_equal(back.tip_stiffness[1], TIP)
    a = lol.simulate(el, delay=None, duration=5.0, dt=DT)
    b = lol.simulate(back, delay=None, duration=5.0, dt=DT)
    np.testing.assert_array_equal(a.ship_attitude.values, b.ship_attitude.values)
    assert a.attrs["failure_time"] == b.attrs["failure_time"]
