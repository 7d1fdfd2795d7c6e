"""Direct assessment of required stability: GM over KG, the
capsizing threshold by bisection, the linearised model beside it."""
import lossofload as lol
import numpy as np
import pytest
from lossofload.hydrostatics.hull import Hull
from lossofload.hydrostatics.table import HydrostaticTable

pytestmark = pytest.mark.slow

L, B, D, T, RHO = 120.0, 20.0, 12.0, 5.0, 1025.0
FRACTION = 0.08  # load / displacement


@pytest.fixture(scope="module")
def make_lift():
    hull = Hull.box(L, B, D, reference_point=(L / 2, 0.0, 8.0), divisions=2)
    table = HydrostaticTable.from_hull(hull, z=(-11.0, 17.0, 113), n_heel=144, trim=(-0.1, 0.1, 9))
    m_total = RHO * L * B * T
    m_load, ms = FRACTION * m_total, (1 - FRACTION) * m_total
    y_g = -m_load * 10.0 / ms  # counter-ballast: upright with the load on tips 10 m to port of the CL

    def make(kg):
        ship = lol.RigidBody(ms, ms * np.diag([8.0, 30.0, 30.0]) ** 2, cog=(L / 2, y_g, kg))
        load = lol.RigidBody(m_load, m_load * np.eye(3))
        # crane tips fixed in hull coordinates (28 m above the base line): from the COG
        tips = np.array([[5.0, 10.0 - y_g, 28.0 - kg], [-5.0, 10.0 - y_g, 28.0 - kg]])
        return lol.TandemLift(ship, load, tips, [[5, 0, 1], [-5, 0, 1]], 5.0, hydrostatics=table,
                              gravity=table.g, damping=lol.RollDamping(6e7))
    return make


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_bisection_brackets_the_capsizing_threshold(make_lift):
    g = lol.gm_threshold(make_lift, [7.5, 8.0, 9.0], [0.0], 40.0, 0.01, tolerance=0.05)
    assert g.capsized.dims == ("gm",)
    assert not g.capsized[g.kg.values == 7.5].item() and g.capsized[g.kg.values == 9.0].item()
    lo, hi = g.attrs["kg_bracket"]
    assert hi - lo <= 0.05
    # the bracket's ends really straddle the outcome
    for kg, expected in ((lo, False), (hi, True)):
        sw = lol.sweep_delay(make_lift(kg), [0.0], 40.0, 0.01)
        assert bool(sw.capsized.any()) == expected
    # GM (with the load's weight at the tips) falls with the ship's KG at the ship's
    # share of the displacement (upright start, tips fixed in the hull)
    slope = np.polyfit(g.kg.values, g.gm.values, 1)[0]
    assert slope == pytest.approx(-(1 - FRACTION), rel=1e-6)
    assert g.attrs["gm_cap"] == pytest.approx(np.interp(g.attrs["kg_cap"], g.kg.values, g.gm.values), rel=1e-6)
    # GM falls as KG rises, so along kg the outcomes read in order
    # phi_max rises towards the threshold; the linearised model is there for comparison
    assert np.all(np.diff(g.roll_max.values) > 0)
    assert np.all(np.isfinite(g.roll_max_linear.values))
