"""Equilibrium, lever-arm curves and linearisation: box barge against the
wall-sided formula and an independent 2-D polygon reference (tests/polygon_reference.py)."""
import numpy as np
import pytest
from lossofload.constants import GRAVITY, RHO_SEAWATER
from lossofload.errors import InputError
from lossofload.hydrostatics.equilibrium import equilibrium, linearize, righting_lever
from lossofload.hydrostatics.hull import Hull
from lossofload.hydrostatics.table import HydrostaticTable
from polygon_reference import rect_clip_reference
from scipy.optimize import brentq

L, B, D = 120.0, 20.0, 12.0
RHO, G = RHO_SEAWATER, GRAVITY


def barge(divisions=2):
    return Hull.box(L, B, D, divisions=divisions)  # reference point: AP, CL, BL


def mass_for(t):
    return RHO * L * B * t


def wall_sided_gz(phi, t, kg):
    bm = B ** 2 / (12 * t)
    gm = t / 2 + bm - kg
    return np.sin(phi) * (gm + bm * np.tan(phi) ** 2 / 2)


def reference_gz(phi, t, kg):
    """Independent 2-D GZ of the box at heel phi: sinkage by bisection on the clipped
    rectangle's area, lever y_G - y_B in the heeled frame."""
    target = B * t

    def excess(depth):
        return rect_clip_reference(B, D, phi, depth)[0] - target

    lo, hi = -40.0, 40.0  # depth of the keel point below water: dry .. submerged
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if excess(mid) > 0:
            hi = mid
        else:
            lo = mid
    _, y_b, _ = rect_clip_reference(B, D, phi, 0.5 * (lo + hi))
    y_g = -np.sin(phi) * kg  # G at (y = 0, z = kg) rotated by Rx(phi)
    return y_g - y_b


def test_symmetric_barge_floats_upright_at_its_draught():
    t, kg = 5.0, 7.0
    eq = equilibrium(barge(), mass_for(t), (L / 2, 0, kg), heel=0.05, trim=-0.02)
    assert eq.z == pytest.approx(-t, rel=1e-12)
    assert abs(eq.heel) < 1e-12 and abs(eq.trim) < 1e-12
    assert eq.z_cog == pytest.approx(kg - t, rel=1e-12)
    assert eq.relative_residual < 1e-9
    assert np.abs(eq.residual[0]) < 1e-9 * eq.total_weight


@pytest.mark.parametrize("e", [0.3, -1.1])
def test_transverse_cog_offset_lists_by_the_wall_sided_angle(e):
    """G moved e to port: tan(phi) (GM + BM tan^2(phi) / 2) = -e (list to port is negative heel)."""
    t, kg = 5.0, 7.0
    eq = equilibrium(barge(), mass_for(t), (L / 2, e, kg))
    bm = B ** 2 / (12 * t)
    gm = t / 2 + bm - kg
    tan_phi = brentq(lambda x: x * (gm + bm * x * x / 2) + e, -1, 1, xtol=1e-15)
    assert eq.heel == pytest.approx(np.arctan(tan_phi), abs=1e-11)
    assert np.sign(eq.heel) == -np.sign(e)
    assert abs(eq.trim) < 1e-11
    assert eq.relative_residual < 1e-9


def test_longitudinal_cog_offset_trims_by_the_wall_sided_angle():
    """G moved e forward: bow down, positive trim: tan(theta) (GM_L + BM_L tan^2 / 2) = e."""
    t, kg, e = 5.0, 7.0, 0.8
    eq = equilibrium(barge(), mass_for(t), (L / 2 + e, 0, kg))
    bml = L ** 2 / (12 * t)
    gml = t / 2 + bml - kg
    tan_theta = brentq(lambda x: x * (gml + bml * x * x / 2) - e, -1, 1, xtol=1e-15)
    assert eq.trim == pytest.approx(np.arctan(tan_theta), rel=1e-9)
    assert eq.trim > 0
    assert abs(eq.heel) < 1e-11


def test_point_loads_equal_a_heavier_ship_with_the_combined_cog():
    t, kg = 4.0, 6.0
    m = mass_for(t)
    loads = [((30.0, 8.0, 40.0), 0.02 * m * G), ((80.0, -2.0, 20.0), 0.01 * m * G)]
    eq = equilibrium(barge(), m, (L / 2, -0.5, kg), loads, heel=0.0)
    masses = np.array([m, 0.02 * m, 0.01 * m])
    pts = np.array([(L / 2, -0.5, kg), (30.0, 8.0, 40.0), (80.0, -2.0, 20.0)])
    combined = equilibrium(barge(), masses.sum(), masses @ pts / masses.sum())
    assert eq.z == pytest.approx(combined.z, rel=1e-9)
    assert eq.heel == pytest.approx(combined.heel, abs=1e-10)
    assert eq.trim == pytest.approx(combined.trim, abs=1e-10)
    assert eq.relative_residual < 1e-9
    assert eq.total_weight == pytest.approx(masses.sum() * G, rel=1e-14)


def test_upside_down_barge_floats_at_its_draught():
    t, kg = 5.0, 6.0
    eq = equilibrium(barge(), mass_for(t), (L / 2, 0, kg), heel=np.pi - 0.1)
    assert abs(abs(eq.heel) - np.pi) < 1e-11
    assert eq.z == pytest.approx(D - t, rel=1e-11)  # the keel (reference point) is up
    assert abs(eq.trim) < 1e-11


def test_sinking_and_bad_input_are_refused():
    with pytest.raises(InputError, match="sinks"):
        equilibrium(barge(), RHO * L * B * D * 1.01, (L / 2, 0, 6))
    with pytest.raises(InputError, match="mass"):
        equilibrium(barge(), -1.0, (L / 2, 0, 6))
    with pytest.raises(InputError, match="point load"):
        equilibrium(barge(), mass_for(5), (L / 2, 0, 6), [((1, 2), 3.0)])
    with pytest.raises(TypeError):
        equilibrium("hull.stl", mass_for(5), (L / 2, 0, 6))


def test_gz_wall_sided_then_polygon_reference():
    t, kg = 5.0, 7.0
    heel = np.radians(np.arange(0.0, 181.0, 5.0))
    ds = righting_lever(barge(), mass_for(t), (L / 2, 0, kg), heel=heel)
    gz = ds["righting_lever"].values
    # wall-sided until the bilge emerges (T < D - T here): tan(phi) <= T / (B/2)
    wall = heel <= np.arctan(t / (B / 2))
    np.testing.assert_allclose(gz[wall], wall_sided_gz(heel[wall], t, kg), rtol=1e-9, atol=1e-12)
    ref = np.array([reference_gz(p, t, kg) for p in heel])
    np.testing.assert_allclose(gz, ref, atol=1e-9)
    # beyond the bilge the wall-sided formula is wrong: the test would see it
    assert np.max(np.abs(gz[~wall] - wall_sided_gz(heel[~wall], t, kg))) > 0.1
    np.testing.assert_allclose(ds["trim"].values, 0, atol=1e-11)
    # vanishing stability against the reference's own root
    phi_v = brentq(lambda p: reference_gz(p, t, kg), np.radians(60), np.radians(120), xtol=1e-13)
    assert ds.attrs["angle_of_vanishing_stability"] == pytest.approx(phi_v, abs=1e-8)
    assert ds.attrs["equilibrium_heel"] == 0.0
    assert ds.attrs["angle_of_vanishing_stability_deg"] == pytest.approx(np.degrees(phi_v), abs=1e-6)
    # upside down: zero lever
    assert abs(gz[-1]) < 1e-9


def test_downflooding_at_deck_edge_immersion_and_negative_side():
    """T = 7 > D - T: the deck edge immerses (tan phi = (D - T) / (B/2)) before the bilge
    emerges, and the waterline pivots about the centre line until then."""
    t, kg = 7.0, 6.0
    starboard_edge = (L / 2, -B / 2, D)
    port_edge = (L / 2, B / 2, D)
    heel = np.radians(np.arange(-60.0, 61.0, 2.0))
    ds = righting_lever(barge(), mass_for(t), (L / 2, 0, kg), heel=heel,
                        openings=[starboard_edge, port_edge])
    phi_f = np.arctan((D - t) / (B / 2))
    assert ds.attrs["downflooding_angle"] == pytest.approx(phi_f, abs=1e-9)
    assert ds.attrs["downflooding_angle_negative"] == pytest.approx(-phi_f, abs=1e-9)
    h = ds["opening_height"].values
    assert h.shape == (len(heel), 2)
    np.testing.assert_allclose(h[heel == 0], D - t, rtol=1e-12)
    # positive heel lifts port: the port edge rises (while it turns up, below ~50 deg)
    rising = (heel >= 0) & (heel <= np.radians(40))
    assert np.all(np.diff(h[rising, 1]) > 0)


def test_heeling_loads_shift_the_curve_by_the_load_lever():
    """h1 = wall-sided GZ of the combined G plus e cos(phi), e the combined G's offset to
    port (a port load lists the ship to port, i.e. to negative heel)."""
    t0, kg = 5.0, 7.0
    m = mass_for(t0)
    p_load, y_load, z_load = 0.02 * m * G, 8.0, 14.0
    loads = [((L / 2, y_load, z_load), p_load)]
    heel = np.radians(np.arange(-20.0, 21.0, 1.0))
    ds = righting_lever(barge(), m, (L / 2, 0, kg), heel=heel, heeling_loads=loads)
    w = m * G + p_load
    t = w / (RHO * G * L * B)
    kg_c = (m * G * kg + p_load * z_load) / w
    e = p_load * y_load / w
    expected = wall_sided_gz(heel, t, kg_c) + e * np.cos(heel)
    np.testing.assert_allclose(ds["righting_lever"].values, expected, atol=1e-10)
    assert ds.attrs["equilibrium_heel"] < 0
    eq = equilibrium(barge(), m, (L / 2, 0, kg), loads)
    assert ds.attrs["equilibrium_heel"] == pytest.approx(eq.heel, abs=1e-9)


def test_linearize_box_matches_waterplane_and_metacentric_heights():
    t, kg = 5.0, 7.0
    m = mass_for(t)
    lin = linearize(barge(), m, (L / 2, 0, kg))
    w = m * G
    gm_t = t / 2 + B ** 2 / (12 * t) - kg
    gm_l = t / 2 + L ** 2 / (12 * t) - kg
    expected = np.diag([RHO * G * L * B, w * gm_t, w * gm_l])
    np.testing.assert_allclose(lin.stiffness, expected, rtol=1e-7, atol=1e-7 * w)
    assert lin.buoyancy == pytest.approx(w, rel=1e-12)
    assert lin.z_ref == pytest.approx(kg - t, rel=1e-12)
    assert abs(lin.roll_ref) < 1e-12 and abs(lin.pitch_ref) < 1e-12
    np.testing.assert_allclose(lin.moment_at_equilibrium, 0, atol=1e-6 * w)
    assert lin.asymmetry < 1e-9


def test_linearize_with_balanced_load_reports_the_balancing_moment():
    """Counter-ballasted ship: load to port, ship COG to starboard, combined G on the
    centre line: upright, and the hydrostatic moment about the ship COG balances the load.
    In LinearHydrostatics' form the balance shows as a roll_ref to starboard (positive)."""

    t0, kg = 5.0, 7.0
    m = mass_for(t0)
    p_load, y_load = 0.03 * m * G, 9.0
    y_ship = -p_load * y_load / (m * G)
    lin = linearize(barge(), m, (L / 2, y_ship, kg), [((L / 2, y_load, 30.0), p_load)])
    assert abs(lin.roll_equilibrium) < 1e-11
    assert lin.buoyancy == pytest.approx(m * G + p_load, rel=1e-12)
    assert lin.moment_at_equilibrium[0] == pytest.approx(p_load * (y_load - y_ship), rel=1e-9)
    assert lin.roll_ref > 0  # the ship alone would list to starboard
    # the documented model Q = [B, 0, 0] - K (x - x_ref) at the equilibrium
    dx = np.array([lin.z_equilibrium - lin.z_ref, lin.roll_equilibrium - lin.roll_ref,
                   lin.pitch_equilibrium - lin.pitch_ref])
    q = np.array([lin.buoyancy, 0.0, 0.0]) - np.asarray(lin.stiffness) @ dx
    np.testing.assert_allclose(q, [lin.buoyancy, *lin.moment_at_equilibrium], rtol=1e-9,
                               atol=1e-9 * lin.buoyancy)


@pytest.mark.slow
def test_table_source_agrees_with_exact_hull():
    t, kg, e = 5.0, 7.0, 0.4
    hull = Hull.box(L, B, D, reference_point=(L / 2, 0, kg), divisions=2)
    table = HydrostaticTable.from_hull(hull, z=(-5.0, 7.0, 49), n_heel=144, trim=(-0.1, 0.1, 17), rho=RHO, g=G)
    exact = equilibrium(hull, mass_for(t), (L / 2, e, kg), rho=RHO, g=G)
    tab = equilibrium(table, mass_for(t), (L / 2, e, kg))
    # measured: 7e-10 m and 1.4e-9 rad (the box's wrench is nearly cubic near upright)
    assert tab.z == pytest.approx(exact.z, abs=1e-6)
    assert tab.heel == pytest.approx(exact.heel, abs=1e-6)
    with pytest.raises(InputError, match="differs from the hydrostatic table's rho"):
        equilibrium(table, mass_for(t), (L / 2, e, kg), rho=1000.0)
    lin_t = linearize(table, mass_for(t), (L / 2, 0, kg))
    lin_e = linearize(hull, mass_for(t), (L / 2, 0, kg), rho=RHO, g=G)
    np.testing.assert_allclose(np.diag(lin_t.stiffness), np.diag(lin_e.stiffness), rtol=1e-4)


def test_analytic_jacobian_matches_finite_differences():
    """The Newton solver's Jacobian (Reynolds transport over the submerged volume)
    against central differences of the exact net wrench, on a box and an off-centre
    sphere, with a point load, at random poses."""
    from lossofload.hydrostatics.equilibrium import _Floating

    hulls = [Hull.box(L, B, D, reference_point=(30.0, 3.0, 2.0), divisions=2),
             Hull.sphere(10.0, centre=(1.0, 2.0, 3.0), reference_point=(0.0, 0.0, 1.0), subdivisions=4)]
    for hull in hulls:
        p = _Floating(hull, 400 * hull.volume, (55.0, 1.0, 6.0), [((10.0, 5.0, 30.0), 1e6)], RHO, G)
        rng = np.random.default_rng(1)
        x = np.stack([rng.uniform(-5, 5, 6), rng.uniform(-3, 3, 6), rng.uniform(-0.3, 0.3, 6)], -1)
        _, jac = p.net(x[:, 0], x[:, 1], x[:, 2], True)
        steps = [1e-6, 1e-7, 1e-7]
        fd = np.zeros_like(jac)
        for c in range(3):
            xp, xm = x.copy(), x.copy()
            xp[:, c] += steps[c]
            xm[:, c] -= steps[c]
            fd[..., c] = (p.net(*xp.T) - p.net(*xm.T)) / (2 * steps[c])
        assert np.abs(fd - jac).max() < 1e-7 * np.abs(jac).max()


def test_linearized_stiffness_is_symmetric_at_a_heeled_trimmed_equilibrium():
    """Hydrostatic generalized forces derive from a potential, so the stiffness on
    (z_G, roll, pitch) is symmetric at any pose; it catches a wrong roll axis (Q_roll
    must be the moment about Ry(pitch) e_x)."""
    m = mass_for(5.0)
    lin = linearize(barge(), m, (L / 2 + 3.0, 0.8, 7.0), [((20.0, 5.0, 30.0), 1e6)])
    k = lin.stiffness
    assert abs(lin.roll_equilibrium) > 0.1 and abs(lin.pitch_equilibrium) > 0.005
    assert lin.asymmetry < 1e-9  # before symmetrising
    assert np.all(np.linalg.eigvalsh(k) > 0)  # a stable equilibrium
