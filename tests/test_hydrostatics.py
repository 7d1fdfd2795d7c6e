"""Exact hydrostatics of a hull mesh in any pose: references are closed forms
and an independent 2-D polygon clipping written here."""
import numpy as np
import pytest
from lossofload.errors import InputError
from lossofload.hydrostatics.exact import hydrostatics, hydrostatics_pose, rotation_heel_trim
from lossofload.hydrostatics.hull import Hull
from polygon_reference import rect_clip_reference

L, B, D, T = 120.0, 20.0, 12.0, 5.0
RHO, G = 1025.0, 9.81


@pytest.fixture(scope="module")
def barge():
    return Hull.box(L, B, D, divisions=2)  # reference point (0, 0, 0): AP, CL, BL


def test_box_barge_upright_exact(barge):
    s = hydrostatics(barge, z=-T, rho=RHO, g=G)
    kb = s.centre_of_buoyancy[2] + T  # from the base line
    bm = s.transverse_metacentric_radius
    assert s.volume == pytest.approx(L * B * T, rel=1e-12)
    assert kb == pytest.approx(T / 2, rel=1e-12)
    assert bm == pytest.approx(B ** 2 / (12 * T), rel=1e-12)
    assert s.longitudinal_metacentric_radius == pytest.approx(L ** 2 / (12 * T), rel=1e-12)
    kg = 7.0
    gm = kb + bm - kg
    assert gm == pytest.approx(T / 2 + B ** 2 / (12 * T) - kg, rel=1e-9)
    assert s.waterplane_area == pytest.approx(L * B, rel=1e-12)
    np.testing.assert_allclose(s.waterplane_centroid, [L / 2, 0], atol=1e-9)
    assert s.wetted_area == pytest.approx(L * B + 2 * (L + B) * T, rel=1e-12)
    np.testing.assert_allclose(s.force, [0, 0, RHO * G * L * B * T], rtol=1e-12)
    # moment about the reference point (AP, CL, BL): buoyancy at x = L/2 gives -x F about y
    np.testing.assert_allclose(s.moment, [0, -L / 2 * RHO * G * L * B * T, 0], rtol=1e-12, atol=1e-3)


def test_box_barge_trimmed_exact(barge):
    """Trim by the stern about the keel point at the AP: the submerged solid is a
    trapezoidal prism, closed forms for volume and its centroid."""
    trim = -np.radians(1.0)  # negative trim: bow up
    z_ap = -T
    s = hydrostatics(barge, z=z_ap, trim=trim)
    # draught along the keel: d(x) = T + x tan(trim), x along the keel; in the heeled frame
    # the keel's horizontal projection is x cos(trim). Section perpendicular to the keel:
    # depth below water measured along the hull's z axis: T/cos(trim) + x tan(trim)
    t_ap = T / np.cos(trim)
    t_fp = t_ap + L * np.tan(trim)
    assert t_fp > 0
    vol = B * L * (t_ap + t_fp) / 2
    assert s.volume == pytest.approx(vol, rel=1e-12)


@pytest.mark.parametrize("heel_deg", [0, 3, 17, 33, 47, 60, 89, 90, 120, 179, 180, -135])
@pytest.mark.parametrize("t", [2.0, 5.0, 9.5])
def test_box_heeled_matches_polygon_clipping(barge, heel_deg, t):
    phi = np.radians(heel_deg)
    s = hydrostatics(barge, z=-t, heel=phi)
    a, cy, cz = rect_clip_reference(B, D, phi, t)
    assert s.volume == pytest.approx(L * a, rel=1e-11, abs=1e-9)
    if a > 0:
        np.testing.assert_allclose(s.centre_of_buoyancy, [L / 2, cy, cz], rtol=1e-10, atol=1e-9)


@pytest.mark.parametrize("heel_deg", [4.0, -11.0, 20.0])
def test_box_heeled_waterplane_and_wetted_area(barge, heel_deg):
    """Wall-sided range (no deck edge in the water, bilge immersed): the waterplane is a
    rectangle L x B / cos(phi) centred on the centre line point at the draught."""
    phi = np.radians(heel_deg)
    # keel point at depth T cos(phi): the centre line meets the water at hull height T,
    # horizontally T sin(phi) to starboard of the keel point
    s = hydrostatics(barge, z=-T * np.cos(phi), heel=phi)
    width = B / np.cos(phi)
    assert s.waterplane_area == pytest.approx(L * width, rel=1e-12)
    np.testing.assert_allclose(s.waterplane_centroid, [L / 2, -T * np.sin(phi)], atol=1e-9)
    np.testing.assert_allclose(s.waterplane_inertia, [L * width ** 3 / 12, width * L ** 3 / 12, 0],
                               rtol=1e-12, atol=1e-6)
    assert s.volume == pytest.approx(L * B * T, rel=1e-12)
    # wetted: bottom + two trapezoidal sides + two end sections
    side_s = T + B / 2 * np.tan(phi)  # starboard side immersion along the side
    side_p = T - B / 2 * np.tan(phi)
    wetted = L * B + L * (side_s + side_p) + 2 * B * T
    assert s.wetted_area == pytest.approx(wetted, rel=1e-12)


def test_upside_down_barge(barge):
    s = hydrostatics(barge, z=D - T, heel=np.pi)  # deck down, draught T from the deck
    assert s.volume == pytest.approx(L * B * T, rel=1e-12)
    np.testing.assert_allclose(s.centre_of_buoyancy, [L / 2, 0, -T / 2], atol=1e-9)
    assert s.transverse_metacentric_radius == pytest.approx(B ** 2 / (12 * T), rel=1e-12)


def test_dry_and_fully_submerged(barge):
    s = hydrostatics(barge, z=np.array([1.0, -D - 1.0]))
    assert s.volume[0] == 0.0 and s.waterplane_area[0] == 0.0 and s.wetted_area[0] == 0.0
    assert s.volume[1] == pytest.approx(L * B * D, rel=1e-12)
    assert s.waterplane_area[1] == pytest.approx(0.0, abs=1e-9)
    assert s.wetted_area[1] == pytest.approx(barge.area, rel=1e-12)


def test_general_pose_yaw_and_position_only_move_the_result(barge):
    heel, trim, yaw = 0.3, -0.05, 1.1
    ref = hydrostatics(barge, z=-T, heel=heel, trim=trim)
    rz = np.array([[np.cos(yaw), -np.sin(yaw), 0], [np.sin(yaw), np.cos(yaw), 0], [0, 0, 1]])
    pos = np.array([30.0, -7.0, -T])
    s = hydrostatics_pose(barge, rz @ rotation_heel_trim(heel, trim), pos)
    assert s.volume == pytest.approx(float(ref.volume), rel=1e-12)
    np.testing.assert_allclose(s.centre_of_buoyancy, rz @ ref.centre_of_buoyancy + [pos[0], pos[1], 0],
                               rtol=1e-12, atol=1e-9)
    assert s.waterplane_area == pytest.approx(float(ref.waterplane_area), rel=1e-12)
    # the same pose given by the COG's position
    cog = np.array([L / 2, 0.5, 7.0])
    r = rz @ rotation_heel_trim(heel, trim)
    r_g = pos + r @ (cog - barge.reference_point)
    by_cog = hydrostatics_pose(barge, r, r_g, cog=cog)
    assert float(by_cog.volume) == pytest.approx(float(s.volume), rel=1e-12)
    np.testing.assert_allclose(by_cog.moment_about(r_g), s.moment_about(r_g), rtol=1e-12, atol=1e-3)
    # second moments about the centroid are invariant under horizontal shift (no yaw here)
    s0 = hydrostatics_pose(barge, rotation_heel_trim(heel, trim), pos)
    np.testing.assert_allclose(s0.waterplane_inertia, ref.waterplane_inertia, rtol=1e-9)


def test_batch_equals_single_poses(barge):
    rng = np.random.default_rng(1)
    z = rng.uniform(-D, 0, 20)
    heel = rng.uniform(-np.pi, np.pi, 20)
    trim = rng.uniform(-0.1, 0.1, 20)
    batch = hydrostatics(barge, z, heel, trim)
    for i in range(0, 20, 7):
        one = hydrostatics(barge, z[i], heel[i], trim[i])
        assert float(one.volume) == pytest.approx(batch.volume[i], rel=1e-13)


def cap_volume(r, h):
    return np.pi * h * h * (3 * r - h) / 3


def cap_centroid_depth(r, h):
    # depth of the centroid of a cap of height h below its flat face: h (4r - h) / (4 (3r - h))
    return h * (4 * r - h) / (4 * (3 * r - h))


@pytest.mark.slow
def test_sphere_volume_and_buoyancy_centre_convergence():
    """Icosphere (vertices on the sphere): errors fall as the square of the edge length,
    i.e. by 4 per subdivision (second order)."""
    r = 2.0
    draughts = np.array([0.5, 1.3, 2.0, 3.1, 4.0])
    errs_v, errs_c = [], []
    for level in (2, 3, 4, 5):
        h = Hull.sphere(r, subdivisions=level)  # centre at the reference point
        s = hydrostatics(h, z=r - draughts)
        exact_v = cap_volume(r, draughts)
        exact_zc = -cap_centroid_depth(r, draughts)
        errs_v.append(np.max(np.abs(s.volume / exact_v - 1)))
        # waterplane disc radius a, wetted cap area 2 pi r h: second order too
        a2 = draughts * (2 * r - draughts)
        np.testing.assert_allclose(s.waterplane_area, np.pi * a2, rtol=3 * 4.0 ** -level, atol=1e-9)
        np.testing.assert_allclose(s.waterplane_inertia[:, 0], np.pi * a2 ** 2 / 4, rtol=6 * 4.0 ** -level, atol=1e-9)
        np.testing.assert_allclose(s.wetted_area, 2 * np.pi * r * draughts, rtol=3 * 4.0 ** -level)
        errs_c.append(np.max(np.abs(s.centre_of_buoyancy[:, 2] - exact_zc)) / r)
        np.testing.assert_allclose(s.centre_of_buoyancy[:, :2], 0, atol=1e-12)
    rates_v = np.log2(np.array(errs_v[:-1]) / errs_v[1:])  # per halving of the edge
    rates_c = np.log2(np.array(errs_c[:-1]) / errs_c[1:])
    assert np.all((rates_v > 1.8) & (rates_v < 2.2)), rates_v
    assert np.all(rates_c > 1.7), rates_c
    print('sphere: max rel. volume error per level', errs_v, 'rates', rates_v, 'centre', errs_c, rates_c)
    assert errs_v[-1] < 2e-3  # 20480 faces
    assert errs_c[-1] < 1e-3


def test_vertical_cylinder_exact_for_polygon_and_converges_to_circle():
    r, height = 1.5, 6.0
    d = np.array([0.3, 2.0, 4.5, 5.9])
    errs = []
    for n in (16, 32, 64, 128):
        c = Hull.vertical_cylinder(r, height, segments=n, layers=3)
        s = hydrostatics(c, z=-d)
        polygon = 0.5 * n * r * r * np.sin(2 * np.pi / n)
        np.testing.assert_allclose(s.volume, polygon * d, rtol=1e-12)
        np.testing.assert_allclose(s.centre_of_buoyancy[:, 2], -d / 2, rtol=1e-12)
        np.testing.assert_allclose(s.waterplane_area, polygon, rtol=1e-12)
        errs.append(np.max(np.abs(s.volume / (np.pi * r * r * d) - 1)))
    rates = np.log2(np.array(errs[:-1]) / errs[1:])
    np.testing.assert_allclose(rates, 2.0, atol=0.05)  # (2 pi / n)^2 / 6


def test_bad_environment_is_refused(barge):
    with pytest.raises(InputError, match="rho"):
        hydrostatics(barge, z=-T, rho=-1.0)
    with pytest.raises(InputError, match="non-finite"):
        hydrostatics(barge, z=np.nan)


def _convex_reference(points_world):
    """Independent reference for a convex body: the submerged part is the convex hull of
    the submerged vertices and the water-plane crossings of all vertex pairs' segments
    (a superset of the edges: still inside the body), integrated by scipy's Qhull
    (volume) and by a fan of tetrahedra (centroid); the waterplane is the 2-D convex hull
    of the crossings, with polygon formulas for area, centroid and second moments."""
    from scipy.spatial import ConvexHull

    z = points_world[:, 2]
    below = points_world[z <= 0]
    i, j = np.nonzero((z[:, None] <= 0) & (z[None, :] > 0))
    t = z[i] / (z[i] - z[j])
    cut = points_world[i] + t[:, None] * (points_world[j] - points_world[i])
    solid = np.concatenate([below, cut])
    hull = ConvexHull(solid)
    c0 = solid[hull.vertices].mean(0)
    tets = solid[hull.simplices]  # (k, 3, 3) boundary triangles, fan from an interior point
    vol = np.abs(np.einsum("ij,ij->i", tets[:, 0] - c0, np.cross(tets[:, 1] - c0, tets[:, 2] - c0))) / 6
    centroid = ((tets.sum(1) + c0) / 4 * vol[:, None]).sum(0) / vol.sum()
    wp = ConvexHull(cut[:, :2])
    poly = cut[wp.vertices, :2]  # counter-clockwise
    x, y = poly[:, 0], poly[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cr = x * yn - xn * y
    area = cr.sum() / 2
    cx = ((x + xn) * cr).sum() / (6 * area)
    cy = ((y + yn) * cr).sum() / (6 * area)
    iyy_o = ((x * x + x * xn + xn * xn) * cr).sum() / 12  # int x^2 dA
    ixx_o = ((y * y + y * yn + yn * yn) * cr).sum() / 12  # int y^2 dA
    ixy_o = ((x * yn + 2 * x * y + 2 * xn * yn + xn * y) * cr).sum() / 24
    inertia = [ixx_o - area * cy * cy, iyy_o - area * cx * cx, ixy_o - area * cx * cy]
    return hull.volume, vol.sum(), centroid, area, (cx, cy), inertia


def test_random_convex_body_in_random_poses_against_qhull():
    from scipy.spatial import ConvexHull

    rng = np.random.default_rng(11)
    pts = rng.normal(size=(60, 3)) * [8.0, 3.0, 2.0] + [20.0, 1.0, 4.0]
    ch = ConvexHull(pts)
    import warnings

    from lossofload.hydrostatics.hull import MeshRepairWarning
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MeshRepairWarning)  # Qhull's facet orientation varies
        body = Hull(pts, ch.simplices, reference_point=(18.0, 0.0, 3.0))
    assert body.volume == pytest.approx(ch.volume, rel=1e-12)
    for _ in range(8):
        z, heel, trim = rng.uniform(-2, 2), rng.uniform(-np.pi, np.pi), rng.uniform(-0.5, 0.5)
        s = hydrostatics(body, z, heel, trim)
        world = (rotation_heel_trim(heel, trim) @ (body.vertices - body.reference_point).T).T + [0, 0, z]
        v_qhull, v_fan, centroid, area, (cx, cy), inertia = _convex_reference(world)
        assert v_fan == pytest.approx(v_qhull, rel=1e-10)
        assert float(s.volume) == pytest.approx(v_qhull, rel=1e-10)
        np.testing.assert_allclose(s.centre_of_buoyancy, centroid, rtol=1e-9, atol=1e-9)
        assert float(s.waterplane_area) == pytest.approx(area, rel=1e-10)
        np.testing.assert_allclose(s.waterplane_centroid, [cx, cy], rtol=1e-9, atol=1e-9)
        np.testing.assert_allclose(s.waterplane_inertia, inertia, rtol=1e-8, atol=1e-8 * abs(inertia[0]))
