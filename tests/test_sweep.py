"""Delay sweeps: branching off one coupled phase gives the outcome
of independent full runs; early stopping does not change phi_max; results do not
depend on the number of threads."""
import cases
import lossofload as lol
import numpy as np
import pytest
from conftest import output_with_threads
from lossofload.errors import InputError
from test_table_simulation import barge_lift

DELAYS = [0.0, 0.5, 1.234, 2.0, 3.3, 4.005, 5.0, 6.6]


def damped_lift():
    base = cases.dissertation_lift()
    return lol.TandemLift(base.ship, base.load, base.crane_tips, base.eyes, base.hook_length,
                          hydrostatics=base.hydrostatics, gravity=base.gravity,
                          damping=lol.RollDamping(linear=6e8, quadratic=2e9))


def outcome_of_full_run(lift, delay, duration, dt, capsize=np.pi / 2):
    res = lol.simulate(lift, delay=delay, duration=duration, dt=dt)
    roll = res.ship_attitude.sel(angle="roll").values
    away = roll  # cranes to port: away from the load is positive roll
    return min(away.max(), capsize), res.attrs["roll_at_delay"], bool(np.any(np.abs(roll) >= capsize))


def test_branching_gives_the_outcome_of_independent_runs():
    lift = damped_lift()
    sw = lol.sweep_delay(lift, DELAYS, duration=30.0, dt=0.01, early_stop=False)
    for d in DELAYS:
        roll_max, roll_td, capsized = outcome_of_full_run(lift, d, 30.0, 0.01)
        row = sw.sel(delay=d)
        assert abs(np.degrees(float(row.roll_max) - roll_max)) < 1e-9, d
        assert abs(np.degrees(float(row.roll_at_delay) - roll_td)) < 1e-9, d
        assert bool(row.capsized) == capsized
    # the outcome depends on the delay (it is not one run repeated)
    assert np.ptp(np.degrees(sw.roll_max.values)) > 0.2


@pytest.mark.slow
def test_early_stopping_never_changes_phi_max_on_a_sweep_with_capsizes():
    lift, _, _ = barge_lift(kg=8.0, load_fraction=0.08, cog_y=-0.8, z_span=14.0)
    damped = lol.TandemLift(lift.ship, lift.load, lift.crane_tips, lift.eyes, lift.hook_length,
                            hydrostatics=lift.hydrostatics, gravity=lift.gravity,
                            damping=lol.RollDamping(linear=6e7))  # capsizes for some delays only
    delays = np.arange(0.0, 12.01, 1.0)
    full = lol.sweep_delay(damped, delays, duration=90.0, dt=0.01, early_stop=False)
    fast = lol.sweep_delay(damped, delays, duration=90.0, dt=0.01, early_stop=True)
    assert full.capsized.any() and not full.capsized.all()  # both outcomes in the sweep
    np.testing.assert_array_equal(fast.roll_max.values, full.roll_max.values)
    np.testing.assert_array_equal(fast.capsized.values, full.capsized.values)
    assert (fast.end_time < full.end_time).sum() >= len(delays) // 2  # and it did stop early


@pytest.mark.slow
@pytest.mark.subprocess
def test_results_are_identical_with_one_and_two_threads():
    code = ("import numpy as np, lossofload as lol, sys; sys.path.insert(0, 'tests');"
            "from test_sweep import damped_lift, DELAYS;"
            "sw = lol.sweep_delay(damped_lift(), DELAYS, duration=20.0, dt=0.01);"
            "print(repr(sw.roll_max.values.tolist()))")
    outs = [output_with_threads(code, n) for n in ("1", "2")]
    assert outs[0] == outs[1] and outs[0].strip().startswith("[")


def test_sweep_refuses_bad_input():
    lift = damped_lift()
    with pytest.raises(InputError, match=r"^delays\[0\] must be >= 0, got -1"):
        lol.sweep_delay(lift, [-1.0], 10.0, 0.01)
    with pytest.raises(InputError, match="delays is empty"):
        lol.sweep_delay(lift, [], 10.0, 0.01)
    with pytest.raises(InputError, match="dt must be positive"):
        lol.sweep_delay(lift, [1.0], 10.0, -0.01)


def test_the_load_side_mirrors_with_the_cranes():
    # the lift mirrored in the ship's x-z plane (cranes to starboard, the counter-ballast
    # mirrored with them) rolls as the mirror image: roll_max, measured away from the
    # load's side (TandemLift.load_arm), is the same on both sides
    port = cases.dissertation_lift()
    tips = cases.CRANE_TIPS * [1.0, -1.0, 1.0]
    hydro = lol.LinearHydrostatics(cases.LINEAR_STIFFNESS, (cases.SHIP_MASS + cases.LOAD_MASS) * 9.81, z_ref=0.0,
                                   **cases.counter_ballast_refs(tips, cases.LOAD_MASS * 9.81, cases.LINEAR_STIFFNESS))
    starboard = port.replace(crane_tips=tips, hydrostatics=hydro)
    assert port.load_arm == pytest.approx(32.92) and starboard.load_arm == pytest.approx(-32.92)
    a, b = (lol.sweep_delay(lift, [0.0, 2.0], 8.0, 0.01) for lift in (port, starboard))
    assert (a.attrs["roll_sign"], b.attrs["roll_sign"]) == (1.0, -1.0)
    assert np.all(a.roll_max.values > np.radians(1.0))
    np.testing.assert_allclose(b.roll_max.values, a.roll_max.values, rtol=1e-9)


def load_side(lift) -> float:
    """+1 if the load hangs on the +y side of the ship (TandemLift.load_arm), else -1."""
    return 1.0 if lift.load_arm >= 0 else -1.0


def test_sweep_accepts_delays_beyond_the_duration(demo_lift):
    lift = demo_lift
    sw = lol.sweep_delay(lift, [2.0, 10.0], 5.0, 0.01)
    assert sw.failed.values.tolist() == [True, False]
    assert np.isfinite(sw.roll_at_delay.values[0]) and np.isnan(sw.roll_at_delay.values[1])
    assert np.isnan(sw.rope_tension_at_delay.values[1])
    # the row beyond the run is the coupled phase alone: its phi_max is that of a run
    # in which the second rope never fails, roll taken away from the load side
    coupled = lol.simulate(lift, None, 5.0, 0.01)
    roll = coupled.ship_attitude.sel(angle="roll").values
    assert np.all(coupled.phase.values == 0)
    expected = float(np.max(load_side(lift) * roll))
    assert abs(float(sw.roll_max.values[1]) - expected) <= 1e-12
    assert float(sw.end_time.values[1]) == pytest.approx(5.0)


def test_the_peak_rope_tension_includes_the_instant_of_the_failure(demo_lift):
    sw = lol.sweep_delay(demo_lift, [0.0, 0.505], 1.0, 0.01)
    assert np.all(sw.peak_rope_tension.values >= sw.rope_tension_at_delay.values)
    assert sw.rope_tension_at_delay.values[0] > 1e6  # the load's weight share, not 0
