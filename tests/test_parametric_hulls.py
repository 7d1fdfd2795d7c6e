"""Parametric heavy-lift hulls from main particulars (lossofload.hulls.parametric): the
displaced volume is the one the block coefficient asks for, the demo's particulars make
the demo hull bit for bit, and Froude scaling scales the meshes exactly (volume lam^3,
waterplane area lam^2 by the exact hydrostatics of hydrostatics/exact.py)."""
import numpy as np
import pytest
from lossofload.demo.ship import demo_hull
from lossofload.hulls.parametric import HullParticulars, Pontoon, Resolution
from lossofload.hydrostatics.exact import hydrostatics

HEAVY_LIFT = HullParticulars(120.0, 24.0, 12.0, 6.5, block_coefficient=0.70, pontoon=Pontoon(42.0, 60.0, 8.0, 3.0))


@pytest.mark.slow
def test_the_demo_particulars_make_the_demo_hull_bit_for_bit():
    """``HullParticulars.demo()``, and the demo's main particulars with the shape rules'
    proportions, give the committed demo mesh: the same vertices and faces, to the bit."""
    shipped = demo_hull()
    by_proportions = HullParticulars(149.38, 27.5, 16.7, 9.0, fullness=HullParticulars.demo().fullness,
                                     pontoon=Pontoon(47.34, 77.34, 11.5, 4.0, 16.7))
    for particulars in (HullParticulars.demo(), by_proportions):
        hull = particulars.hull()
        np.testing.assert_array_equal(hull.vertices, shipped.vertices)
        np.testing.assert_array_equal(hull.faces, shipped.faces)
        np.testing.assert_array_equal(hull.reference_point, shipped.reference_point)


@pytest.mark.slow
@pytest.mark.parametrize("particulars", [HEAVY_LIFT, HullParticulars(100.0, 20.0, 9.0, 5.0, block_coefficient=0.6)])
def test_the_displaced_volume_is_lpp_b_t_cb(particulars):
    """At the hydrostatic resolution the fullness is solved to 1e-6 in p: the volume to
    1e-6 relative; the coarser BEM mesh (stations every Lpp / 33) loses up to 1 %."""
    box = particulars.lpp * particulars.beam * particulars.draught
    z = particulars.hull().reference_point[2] - particulars.draught  # the design waterline
    volume = float(hydrostatics(particulars.hull(), z).volume)
    assert volume == pytest.approx(box * particulars.block_coefficient, rel=1e-6)
    bem = float(hydrostatics(particulars.bem_hull(), z).volume)
    assert bem == pytest.approx(box * particulars.block_coefficient, rel=0.01)


@pytest.mark.slow
@pytest.mark.parametrize("lam", [0.5, 1 / 3, 2.5])
def test_a_froude_scaled_hull_is_the_hull_times_lam(lam):
    base = HEAVY_LIFT.hull()
    scaled_particulars = HEAVY_LIFT.scaled(lam)
    scaled = scaled_particulars.hull()
    np.testing.assert_array_equal(scaled.vertices, base.vertices * lam)
    np.testing.assert_array_equal(scaled.faces, base.faces)
    np.testing.assert_array_equal(scaled.reference_point, base.reference_point * lam)
    np.testing.assert_array_equal(scaled_particulars.bem_hull().vertices, HEAVY_LIFT.bem_hull().vertices * lam)
    assert scaled_particulars.lpp == pytest.approx(HEAVY_LIFT.lpp * lam, rel=1e-15)
    assert scaled_particulars.draught == pytest.approx(HEAVY_LIFT.draught * lam, rel=1e-15)
    upright, upright_scaled = hydrostatics(base, 0.0), hydrostatics(scaled, 0.0)
    assert float(upright_scaled.volume) == pytest.approx(lam ** 3 * float(upright.volume), rel=1e-12)
    assert float(upright_scaled.waterplane_area) == pytest.approx(lam ** 2 * float(upright.waterplane_area), rel=1e-12)
    twice = scaled_particulars.scaled(1 / lam)  # a scaled copy's scaled copy: of the original
    assert twice.froude_of is not None and twice.froude_of[0] is HEAVY_LIFT


def test_the_bem_resolution_follows_the_ship_size():
    """The default BEM panels are the demo's (4.5 m at 149.38 m) scaled to Lpp, and half the
    panel size doubles the counts across a section."""
    demo = HullParticulars.demo()
    assert demo.bem_resolution() == Resolution(dx_mid=4.5, dx_end=3.0, n_bottom=4, n_bilge=4, dz_side=1.5, n_deck=2,
                                               n_pontoon_y=4)
    half = HEAVY_LIFT.bem_resolution(HEAVY_LIFT.bem_resolution().dx_mid / 2)
    assert half.n_bottom == 8 and half.dx_mid == pytest.approx(4.5 * 120.0 / 149.38 / 2)
