"""LinearHydrostatics.from_hull: the comparison model of Fig. 4.8 linearised from a hull."""
import lossofload as lol
import numpy as np
import pytest
from lossofload.constants import GRAVITY, RHO_SEAWATER
from test_table_simulation import barge_lift

L, B, T, KG, RHO, G = 120.0, 20.0, 5.0, 6.0, RHO_SEAWATER, GRAVITY


def test_stiffness_of_a_box_barge_is_the_textbook_one():
    hull = lol.Hull.box(L, B, 12.0, reference_point=(L / 2, 0, KG), divisions=2)
    mass = RHO * L * B * T
    lin = lol.LinearHydrostatics.from_hull(hull, mass, (L / 2, 0, KG))
    w = mass * G
    gm_t = T / 2 + B**2 / (12 * T) - KG
    gm_l = T / 2 + L**2 / (12 * T) - KG
    np.testing.assert_allclose(np.diag(lin.stiffness), [RHO * G * L * B, w * gm_t, w * gm_l], rtol=1e-7)
    assert lin.buoyancy == pytest.approx(w, rel=1e-12)
    assert lin.z_ref == pytest.approx(KG - T, abs=1e-9)


@pytest.mark.slow
def test_linear_and_table_models_agree_at_small_roll():
    lift, table, hull = barge_lift()
    lin = lol.LinearHydrostatics.from_hull(table, lift.ship.mass, lift.ship.cog)
    linear = lol.TandemLift(lift.ship, lift.load, lift.crane_tips, lift.eyes, lift.hook_length,
                            hydrostatics=lin, gravity=lift.gravity)
    a = lol.simulate(lift, delay=0.0, duration=30.0, dt=0.01).ship_attitude.sel(angle="roll").values
    b = lol.simulate(linear, delay=0.0, duration=30.0, dt=0.01).ship_attitude.sel(angle="roll").values
    # about 1.5 deg of roll: the two models agree to a few per cent of the amplitude
    assert np.abs(a - b).max() < 0.05 * np.abs(a).max()
