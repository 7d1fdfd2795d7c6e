"""The loading-condition builder on a box barge: upright and level
with the load on the tips, and the KG that makes A2/A1 = 1.00."""
import lossofload as lol
import numpy as np
import pytest
from lossofload.errors import InputError
from lossofload.stability.loading import loading_condition
from scipy.spatial.transform import Rotation

pytestmark = pytest.mark.slow

L, B, D, T = 120.0, 20.0, 12.0, 5.0


@pytest.fixture(scope="module")
def table():
    hull = lol.Hull.box(L, B, D, reference_point=(L / 2, 0.0, 6.0), divisions=2)
    return lol.HydrostaticTable.from_hull(hull, z=(-8.0, 12.0, 81), n_heel=144, trim=(-0.1, 0.1, 9))


def test_condition_floats_upright_on_even_keel_and_meets_the_area_ratio(table):
    m_total = 1025 * L * B * T
    load = lol.RigidBody(0.05 * m_total, 0.05 * m_total * np.eye(3))
    tips = [[70.0, 20.0, 16.0], [50.0, 20.0, 16.0]]  # hull coordinates, 10 m outboard of the port side
    eyes = [[10.0, 0.0, 1.0], [-10.0, 0.0, 1.0]]
    lc = loading_condition(table, 0.95 * m_total, [8.0, 30.0, 30.0], load, tips, eyes, 6.0, kg_bracket=(3.0, 9.5))
    roll, pitch, _ = _angles(lc.lift.static_state().vector[3:7])
    assert abs(np.degrees(roll)) < 0.01 and abs(np.degrees(pitch)) < 0.01
    assert lc.report.ratio == pytest.approx(1.0, abs=1e-3)
    # counter-ballast: the ship's COG lies to starboard of the centre line by the load's moment
    assert lc.cog[1] == pytest.approx(-0.05 / 0.95 * 20.0, rel=1e-6)
    assert lc.cog[0] == pytest.approx(L / 2 - 0.05 / 0.95 * (60.0 - L / 2), abs=1e-6)
    # GM with the load at the tips, against the box's closed form
    draught = T
    kg_total = (0.95 * lc.kg + 0.05 * 16.0)
    assert lc.gm == pytest.approx(draught / 2 + B**2 / (12 * draught) - kg_total, rel=2e-3)
    assert lc.gm > 0


def test_an_unstable_condition_is_refused(table):
    m_total = 1025 * L * B * T
    load = lol.RigidBody(0.05 * m_total, 0.05 * m_total * np.eye(3))
    with pytest.raises(InputError, match="unstable upright with the load"):
        loading_condition(table, 0.95 * m_total, [8.0, 30.0, 30.0], load, [[70.0, 20.0, 16.0], [50.0, 20.0, 16.0]],
                          [[10.0, 0.0, 1.0], [-10.0, 0.0, 1.0]], 6.0, kg=9.5)


def _angles(q):
    """Roll, pitch, yaw of a quaternion [w, x, y, z] (z-y'-x'', DIN ISO 8855), by scipy."""
    w, x, y, z = q
    yaw, pitch, roll = Rotation.from_quat([x, y, z, w]).as_euler("ZYX")
    return roll, pitch, yaw
