"""Loss-of-load stability criteria (lossofload.stability.criteria): areas and angles of a box barge
against an independent 2-D computation, the pass/fail logic at and around each limit,
and the sign of the tandem adjustment (Section 4.4) on a case computed by hand."""
import math

import numpy as np
import pytest
from lossofload.errors import InputError
from lossofload.hydrostatics.hull import Hull
from lossofload.stability.criteria import TABLE_1_1, Criterion, assess, loss_of_load, tandem_phi_x
from scipy.integrate import quad
from scipy.optimize import brentq

RHO, G = 1025.0, 9.81
L, B, D, T = 100.0, 20.0, 10.0, 4.0
DISP = RHO * L * B * T
M_LOAD = 0.05 * DISP
M_SHIP = DISP - M_LOAD
TIP_IN, TIP_OUT = (50.0, 10.0, 25.0), (50.0, 14.0, 25.0)  # inboard fails first; port side
F_LOAD = M_LOAD * G
HOOK_LOADS = [(TIP_IN, F_LOAD / 2), (TIP_OUT, F_LOAD / 2)]
# counter-ballast short of upright so that phi1 != 0 (load side, negative heel)
COG = (50.0, -0.8 * M_LOAD * 12.0 / M_SHIP, 6.0)
OPENING = (50.0, -8.0, 10.0)  # starboard deck, 2 m inboard of the deck edge
DEG = math.pi / 180


# ---------------------------------------------------------------- independent 2-D box
def _clip_below(poly, level):
    """Sutherland-Hodgman: the part of polygon (n, 2) [(y, z)] with z <= level."""
    out = []
    n = len(poly)
    for i in range(n):
        p, q = poly[i], poly[(i + 1) % n]
        pin, qin = p[1] <= level, q[1] <= level
        if pin:
            out.append(p)
        if pin != qin:
            t = (level - p[1]) / (q[1] - p[1])
            out.append(p + t * (q - p))
    return np.array(out)


def _area(poly):
    y, z = poly[:, 0], poly[:, 1]
    return (y * np.roll(z, -1) - np.roll(y, -1) * z).sum() / 2 if len(poly) >= 3 else 0.0


def _area_centroid(poly):
    y, z = poly[:, 0], poly[:, 1]
    y1, z1 = np.roll(y, -1), np.roll(z, -1)
    cr = y * z1 - y1 * z
    a = cr.sum() / 2
    return a, (y + y1) @ cr / (6 * a), (z + z1) @ cr / (6 * a)


def _section(phi):
    """Rectangle corners in earth (y, z) for heel phi (Rx: positive lifts port y > 0)."""
    c, s = math.cos(phi), math.sin(phi)
    corners = np.array([[-B / 2, 0.0], [B / 2, 0.0], [B / 2, D], [-B / 2, D]])
    return np.stack([corners[:, 0] * c - corners[:, 1] * s, corners[:, 0] * s + corners[:, 1] * c], -1)


def _waterline(phi, mass):
    poly = _section(phi)
    need = mass / (RHO * L)
    return brentq(lambda h: _area(_clip_below(poly, h)) - need, poly[:, 1].min(), poly[:, 1].max(), xtol=1e-14)


def _lever(phi, mass, g_yz):
    """h = y_G - y_B in earth axes [m], the lever of righting_lever (positive rights)."""
    poly = _section(phi)
    h = _waterline(phi, mass)
    _, yb, _ = _area_centroid(_clip_below(poly, h))
    c, s = math.cos(phi), math.sin(phi)
    return (g_yz[0] * c - g_yz[1] * s) - yb


def _opening_height(phi, mass):
    c, s = math.cos(phi), math.sin(phi)
    return OPENING[1] * s + OPENING[2] * c - _waterline(phi, mass)


def _combined_g(loads):
    m = M_SHIP + sum(f / G for _, f in loads)
    y = (M_SHIP * COG[1] + sum(f / G * p[1] for p, f in loads)) / m
    z = (M_SHIP * COG[2] + sum(f / G * p[2] for p, f in loads)) / m
    return m, (y, z)


def _h2(phi):
    return _lever(phi, M_SHIP, COG[1:])


# kinks of the box curve after the loss (deck edge immersion, bilge emergence)
def _kinks(mass):
    t = mass / (RHO * L * B)
    return [math.atan(2 * (D - t) / B), math.atan(2 * t / B)]


@pytest.fixture(scope="module")
def report():
    hull = Hull.box(L, B, D)
    return loss_of_load(hull, M_SHIP, COG, HOOK_LOADS, remaining_tip=TIP_OUT, openings=[OPENING], rho=RHO, g=G)


@pytest.fixture(scope="module")
def reference():
    return box_reference()


def box_reference():
    """phi1, phi2, phi_v, phi_f (OPENING), A1, A2, phi_c, phi_x, A1_tandem of the box with
    HOOK_LOADS by 2-D polygon clipping and adaptive quadrature (also used by test_cli_verbs)."""
    m1, g1 = _combined_g(HOOK_LOADS)
    phi1 = brentq(lambda p: _lever(p, m1, g1), -20 * DEG, 20 * DEG, xtol=1e-14)
    phi2 = brentq(_h2, 0.5 * DEG, 30 * DEG, xtol=1e-14)
    phi_v = brentq(_h2, 50 * DEG, 89 * DEG, xtol=1e-14)
    phi_f = brentq(lambda p: _opening_height(p, M_SHIP), phi2, 60 * DEG, xtol=1e-14)
    kinks = _kinks(M_SHIP)
    lim = min(phi_f, phi_v)
    a1 = -quad(_h2, phi1, phi2, epsabs=1e-13, epsrel=1e-12)[0]
    a2 = quad(_h2, phi2, lim, points=[k for k in kinks if phi2 < k < lim], epsabs=1e-13, epsrel=1e-12,
              limit=200)[0]
    # phi_c by hand: the wall-sided formula with the whole load at the remaining tip
    m_c, (yg, zg) = _combined_g([(TIP_OUT, F_LOAD)])
    t_c = m_c / (RHO * L * B)

    def wall_sided(p):
        yb = -B ** 2 * math.tan(p) / (12 * t_c)
        zb = t_c / 2 + B ** 2 * math.tan(p) ** 2 / (24 * t_c)
        return (yg - yb) * math.cos(p) - (zg - zb) * math.sin(p)

    phi_c = brentq(wall_sided, -20 * DEG, 0.0, xtol=1e-14)
    assert math.tan(abs(phi_c)) < min(2 * (D - t_c), 2 * t_c) / B  # inside the wall-sided range
    phi_x = 2 * phi_c - phi1
    a1_t = -quad(_h2, phi_x, phi2, epsabs=1e-13, epsrel=1e-12)[0]
    return dict(phi1=phi1, phi2=phi2, phi_v=phi_v, phi_f=phi_f, A1=a1, A2=a2, phi_c=phi_c, phi_x=phi_x,
                A1_tandem=a1_t)


def test_box_angles_and_areas_against_2d_polygon_clipping(report, reference):
    r, ref = report, reference
    assert r.phi1 == pytest.approx(ref["phi1"], abs=1e-8)
    assert r.phi2 == pytest.approx(ref["phi2"], abs=1e-8)
    assert r.phi_v == pytest.approx(ref["phi_v"], abs=1e-8)
    assert r.phi_f == pytest.approx(ref["phi_f"], abs=1e-8)
    assert r.phi_limit == pytest.approx(min(ref["phi_f"], ref["phi_v"]), abs=1e-8)
    # spline of the 0.5 deg grid against adaptive quadrature of the exact box
    assert r.A1 == pytest.approx(ref["A1"], rel=1e-6)
    assert r.A2 == pytest.approx(ref["A2"], rel=1e-6)
    assert r.ratio == pytest.approx(ref["A2"] / ref["A1"], rel=2e-6)


def test_box_signs_follow_the_conventions(report, reference):
    # cranes to port: the load heels the ship to negative heel, the loss to positive
    assert report.phi1 < 0 < report.phi2 < report.phi_f < report.phi_v
    assert report.A1 > 0 and report.A2 > 0


def test_tandem_phi_c_by_hand_and_sign_of_phi_x(report, reference):
    r, ref = report, reference
    assert r.phi_c == pytest.approx(ref["phi_c"], abs=1e-9)
    # the whole load on the outboard tip heels further to the load side (negative)
    assert r.phi_c < r.phi1 < 0
    assert r.phi_x == pytest.approx(2 * ref["phi_c"] - ref["phi1"], abs=1e-8)
    assert r.phi_x < r.phi_c  # beyond phi_c, away from phi2: not the dissertation's phi1 - 2 (phi_c - phi1)
    assert abs(r.phi_x - (3 * r.phi1 - 2 * r.phi_c)) > 1 * DEG
    assert r.phi_start == r.phi_x
    assert r.A1_tandem == pytest.approx(ref["A1_tandem"], rel=1e-6)
    assert r.A1_tandem > r.A1
    assert r.ratio_tandem < r.ratio
    assert r.result("IMO", "area_ratio", "sheltered", tandem=True).value == pytest.approx(r.ratio_tandem)


def test_tandem_with_the_inboard_crane_remaining_keeps_phi1():
    hull = Hull.box(L, B, D)
    r = loss_of_load(hull, M_SHIP, COG, HOOK_LOADS, remaining_tip=TIP_IN,
                     heel=np.radians(np.arange(-30, 85.1, 0.5)), rho=RHO, g=G)
    assert r.phi1 < r.phi_c < 0  # less heel with the load on the inboard tip
    assert r.phi_x == pytest.approx(2 * r.phi_c - r.phi1)
    assert r.phi_start == r.phi1 and r.A1_tandem == pytest.approx(r.A1)
    assert any("inboard" in n for n in r.notes)


def test_tandem_phi_x_formula():
    assert tandem_phi_x(0.0, -0.1) == pytest.approx(-0.2)
    assert tandem_phi_x(-0.02, -0.1) == pytest.approx(-0.18)


def test_report_prints_as_table(report):
    text = str(report)
    assert "IMO area ratio (sheltered)" in text and "PASS" in text and "phi_x" in text
    ds = report.to_dataset()
    assert ds.sizes["criterion"] == len(report.results)
    assert ds.attrs["A1"] == report.A1


# ---------------------------------------------------------------- exact synthetic curve
PHI2, PHIV, C = 0.2, 1.2, 0.8
GRID = np.linspace(-0.5, 1.5, 201)


def _poly(phi):
    """h2 = C (phi - phi2)(phi_v - phi): a quadratic, reproduced exactly by the spline."""
    return C * (phi - PHI2) * (PHIV - phi)


def _antiderivative(p):
    # int C (p - a)(b - p) dp = C (-(p^3)/3 + (a + b) p^2 / 2 - a b p)
    return C * (-(p ** 3) / 3 + (PHI2 + PHIV) * p ** 2 / 2 - PHI2 * PHIV * p)


def _exact(phi1, lim):
    return -(_antiderivative(PHI2) - _antiderivative(phi1)), _antiderivative(lim) - _antiderivative(PHI2)


def test_synthetic_curve_areas_exact_and_mirrored():
    r = assess(None, (GRID, _poly(GRID)), phi1=0.0, phi_f=0.9)
    a1, a2 = _exact(0.0, 0.9)
    assert r.phi2 == pytest.approx(PHI2, abs=1e-12) and r.phi_v == pytest.approx(PHIV, abs=1e-12)
    assert r.phi_limit == 0.9
    assert r.A1 == pytest.approx(a1, rel=1e-12) and r.A2 == pytest.approx(a2, rel=1e-12)
    # the mirror image (cranes to starboard): same areas, angles negated
    m = assess(None, (-GRID[::-1], -_poly(GRID[::-1])), phi1=0.0, phi_f=-0.9, phi_c=0.05)
    assert m.phi2 == pytest.approx(-PHI2, abs=1e-12) and m.phi_v == pytest.approx(-PHIV, abs=1e-12)
    assert m.A1 == pytest.approx(a1, rel=1e-12) and m.A2 == pytest.approx(a2, rel=1e-12)
    assert m.phi_x == pytest.approx(0.1)  # load side is now positive
    assert m.A1_tandem == pytest.approx(_exact(-0.1, 0.9)[0], rel=1e-12)
    # without phi_f the limit is phi_v
    r = assess(None, (GRID, _poly(GRID)), phi1=0.0)
    assert math.isnan(r.phi_f) and r.A2 == pytest.approx(_exact(0.0, PHIV)[1], rel=1e-12)


@pytest.mark.parametrize("eps, passes", [(0.0, True), (1e-6, True), (-1e-6, False)])
def test_pass_fail_at_and_around_the_limits(eps, passes):
    phi1, phi_f = 0.0, 0.9
    a1, a2 = _exact(phi1, phi_f)
    ratio = a2 / a1
    crit = [
        Criterion("X", "static_heel", "sheltered", max_heel=PHI2 + eps),
        Criterion("X", "area_ratio", "sheltered", ratio=ratio - eps),
        # 1 + e / A1 = ratio at eps = 0; the margin (in ratio) moves by de / A1
        Criterion("X", "area_ratio", "exposed", excess=(a2 - a1) - eps * a1),
        Criterion("Y", "area_ratio", "exposed", ratio=ratio - eps, excess=a2 - a1 + 1.0, combine="either"),
        Criterion("Z", "area_ratio", "exposed", ratio=ratio - eps, excess=0.0, combine="both"),
        Criterion("X", "dynamic_roll", "sheltered", flooding_margin=3 * DEG, vanishing_margin=7 * DEG),
    ]
    dyn_limit = min(phi_f - 3 * DEG, PHIV - 7 * DEG)
    r = assess(None, (GRID, _poly(GRID)), phi1=phi1, phi_f=phi_f, phi_max=dyn_limit - eps, criteria=crit)
    verdicts = [res.passed for res in r.results]
    assert verdicts == [passes] * len(crit)
    for res in r.results:
        assert res.margin == pytest.approx(eps, abs=1e-9)


def test_excess_rule_depends_on_a1():
    # A2 >= A1 + e: the same ratio passes with a large A1 and fails with a small one
    crit = [Criterion("X", "area_ratio", "exposed", excess=0.037)]
    big = assess(None, (GRID, 10 * _poly(GRID)), phi1=0.0, phi_f=0.9, criteria=crit)
    small = assess(None, (GRID, 0.01 * _poly(GRID)), phi1=0.0, phi_f=0.9, criteria=crit)
    assert big.ratio == pytest.approx(small.ratio)
    assert big.results[0].passed and not small.results[0].passed


def test_table_1_1_defaults():
    rows = {(c.institution, c.kind, c.waters): c for c in TABLE_1_1}
    assert rows["DNV GL", "static_heel", "sheltered"].max_heel == pytest.approx(20 * DEG)
    assert rows["DNV GL", "static_heel", "exposed"].max_heel == pytest.approx(15 * DEG)
    assert rows["DNV GL", "area_ratio", "sheltered"].ratio == 1.15
    assert rows["DNV GL", "area_ratio", "exposed"].ratio == 1.40
    assert rows["USA", "area_ratio", "exposed"].excess == pytest.approx(37.18e-3)
    assert rows["Australia", "area_ratio", "exposed"].excess == pytest.approx(37.00e-3)
    imo = rows["IMO", "area_ratio", "exposed"]
    assert (imo.ratio, imo.excess, imo.combine) == (1.4, pytest.approx(37e-3), "either")
    for inst in ("USA", "Australia", "IMO"):
        assert rows[inst, "area_ratio", "sheltered"].ratio == 1.00
    assert not rows["DNV GL (CFD)", "dynamic_roll", "exposed"].allowed
    assert rows["DNV GL (CFD)", "dynamic_roll", "sheltered"].flooding_margin == pytest.approx(2 * DEG)
    assert rows["DNV GL (linear hydrodynamics)", "dynamic_roll", "sheltered"].flooding_margin == pytest.approx(3 * DEG)


def test_capsize_after_the_loss_fails_every_area_criterion():
    # h2 negative everywhere on the positive side: no phi2
    grid = np.linspace(-0.2, 1.5, 100)
    r = assess(None, (grid, -0.1 - 0.0 * grid), phi1=0.0)
    assert math.isnan(r.phi2)
    assert all(res.passed is False for res in r.results if res.criterion.kind in ("area_ratio", "static_heel"))


def test_bad_inputs():
    with pytest.raises(InputError, match="h1 or phi1"):
        assess(None, (GRID, _poly(GRID)))
    with pytest.raises(InputError, match="kind"):
        Criterion("X", "area", "sheltered", ratio=1.0)
    with pytest.raises(InputError, match="heel range"):
        assess(None, (GRID, _poly(GRID)), phi1=0.0, phi_c=-0.6)


@pytest.mark.slow
def test_plot_shades_the_areas(report):
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    ax = report.plot()
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(s.startswith("A1 (") for s in labels) and any(s.startswith("A2 (") for s in labels)
    assert any("tandem" in s for s in labels)
    # each shaded area is the report's area (deg m drawn, m rad computed): the curve's own
    # points joined straight against the spline's integral, on the box's fine curve
    shaded = {}
    for patch in ax.collections:
        v = patch.get_paths()[0].vertices
        area = 0.5 * abs(np.dot(v[:-1, 0], v[1:, 1]) - np.dot(v[1:, 0], v[:-1, 1]))
        shaded[patch.get_label().split(" (")[0]] = np.radians(area)
    assert shaded["A1"] == pytest.approx(report.A1, rel=1e-3)
    assert shaded["A2"] == pytest.approx(report.A2, rel=1e-3)
    assert shaded["A1 tandem"] == pytest.approx(report.A1_tandem - report.A1, rel=1e-3)
    mpl.pyplot.close(ax.figure)


def test_rule_limit_angle_caps_a2():
    crit = [Criterion("X", "area_ratio", "sheltered", ratio=1.0, limit_angle=0.5)]
    r = assess(None, (GRID, _poly(GRID)), phi1=0.0, phi_f=0.9, criteria=crit)
    a1, a2 = _exact(0.0, 0.5)
    assert r.A2 == pytest.approx(_exact(0.0, 0.9)[1], rel=1e-12)  # the report's own A2 is uncapped
    assert r.results[0].value == pytest.approx(a2 / a1, rel=1e-12)


def test_downflooding_before_phi2_leaves_no_residual_area():
    r = assess(None, (GRID, _poly(GRID)), phi1=0.0, phi_f=0.1)
    assert r.A2 == 0.0 and r.phi_limit == pytest.approx(PHI2)
    assert not r.result("IMO", "area_ratio", "sheltered").passed
    assert any("downflooding" in n for n in r.notes)


def test_box_opening_under_water_at_phi2():
    # 0.5 m above the design waterline at the starboard side: immersed before phi2 (6.1 deg)
    low = (50.0, -10.0, T + 0.5)
    hull = Hull.box(L, B, D)
    r = loss_of_load(hull, M_SHIP, COG, HOOK_LOADS, openings=[low], heel=np.radians(np.arange(-10, 60.1, 1.0)),
                     rho=RHO, g=G)
    ref = brentq(lambda p: 10.0 * -math.sin(p) + (T + 0.5) * math.cos(p) - _waterline(p, M_SHIP),
                 0.0, r.phi2)
    assert r.phi1 < r.phi_f < r.phi2
    assert r.phi_f == pytest.approx(ref, abs=2e-3)  # linear between 1 deg grid angles
    assert r.A2 == 0.0 and not r.result("DNV GL", "area_ratio", "sheltered").passed


def test_the_lever_arm_roll_is_the_energy_balance_of_h2():
    """lever_arm_roll: on h2 = phi - phi2 the ship released at rest at 0 swings to
    2 phi2 (the area gained returned, (phi - phi2)^2 / 2 = phi2^2 / 2); on
    h2 = (phi - 0.2)(0.5 - phi) the area to phi_v (0.3^3 / 6) is less than A1 (0.0087 m
    rad): by the lever arms the ship capsizes, NaN."""
    import xarray as xr
    from lossofload.stability.criteria import lever_arm_roll

    heel = np.linspace(-1.0, 2.0, 601)

    def curve(lever):
        return xr.Dataset({"righting_lever": ("heel", lever)}, coords={"heel": heel})

    linear = assess(None, curve(heel - 0.2), phi1=0.0)
    assert lever_arm_roll(linear) == pytest.approx(0.4, abs=1e-9)
    capsizing = assess(None, curve((heel - 0.2) * (0.5 - heel)), phi1=0.0)
    assert capsizing.A1 == pytest.approx(0.006 + 0.008 / 3, rel=1e-6)
    assert np.isnan(lever_arm_roll(capsizing))
