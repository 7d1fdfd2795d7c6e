"""Viscous roll damping in the time loop (eq. 2.115): a linear roll decay against the
damped oscillator's closed form, and the energy audit closed by its work."""
import cases
import lossofload as lol
import numpy as np
import pytest
from lossofload.errors import InputError


def released(damping):
    # Counter-ballasted test case; both ropes fail at t = 0, so the ship rolls from
    # upright towards roll_ref, the equilibrium of its linear hydrostatics without the load.
    base = cases.dissertation_lift()
    return lol.TandemLift(base.ship, base.load, base.crane_tips, base.eyes, base.hook_length,
                          hydrostatics=base.hydrostatics, gravity=base.gravity, damping=damping)


def test_linear_roll_decay_matches_the_damped_oscillator():
    i44 = cases.SHIP_INERTIA[0, 0]
    k44 = cases.LINEAR_STIFFNESS[1, 1]
    d44 = 0.1 * 2 * np.sqrt(k44 * i44)  # 10 % of critical
    lift = released(lol.RollDamping(linear=d44))
    res = lol.simulate(lift, delay=0.0, duration=60.0, dt=0.01)
    roll = res.ship_attitude.sel(angle="roll").values
    t = res.time.values
    ref = lift.hydrostatics.roll_ref
    wn = np.sqrt(k44 / i44)
    zeta = d44 / (2 * np.sqrt(k44 * i44))
    wd = wn * np.sqrt(1 - zeta**2)
    x0 = roll[0] - ref
    exact = ref + x0 * np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / np.sqrt(1 - zeta**2) * np.sin(wd * t))
    # pitch and heave move too (the load left from aft of the COG) and couple weakly
    assert np.abs(roll - exact).max() < 1e-4 * abs(x0)
    # without damping the same motion does not decay: the test sees the damping
    undamped = lol.simulate(released(None), delay=0.0, duration=60.0, dt=0.01)
    assert np.abs(undamped.ship_attitude.sel(angle="roll").values - exact).max() > 0.3 * abs(x0)


@pytest.mark.parametrize("linear, quadratic", [(3e8, 0.0), (0.0, 2e9), (1e8, 1e9)])
def test_energy_audit_closes_with_the_viscous_work(linear, quadratic):
    res = lol.simulate(released(lol.RollDamping(linear, quadratic)), delay=0.0, duration=60.0, dt=0.01)
    budget = res.energy_budget.values
    work = res.viscous_work.values
    assert work[-1] < -1e6  # it dissipates ...
    assert np.all(np.diff(work) <= 0)  # ... and never gives energy back
    assert np.abs(budget - budget[0]).max() < 1e-8 * abs(work[-1])


def test_negative_damping_is_refused():
    with pytest.raises(InputError, match="linear roll damping must be finite and >= 0"):
        lol.RollDamping(linear=-1.0)
    with pytest.raises(InputError, match="damping must be a RollDamping"):
        released(3.0)
