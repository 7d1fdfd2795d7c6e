"""Hull mesh: validation, repair, and readers."""
import re
import warnings

import numpy as np
import pytest
from lossofload.errors import InputError
from lossofload.hydrostatics.hull import Hull, MeshRepairWarning
from lossofload.io.mesh import read_gdf_mesh, write_gdf_mesh, write_nemoh_mesh

L, B, D = 12.0, 5.0, 3.0


def box_arrays(divisions=2):
    h = Hull.box(L, B, D, divisions=divisions)
    return np.array(h.vertices), np.array(h.faces)


def test_box_is_closed_and_outward():
    h = Hull.box(L, B, D, divisions=3)
    assert h.volume == pytest.approx(L * B * D, rel=1e-13)
    np.testing.assert_allclose(h.centroid, [L / 2, 0, D / 2], atol=1e-12)
    assert h.area == pytest.approx(2 * (L * B + L * D + B * D), rel=1e-13)


def test_open_mesh_is_refused_with_edge_count():
    v, f = box_arrays()
    with pytest.raises(InputError, match=r"not closed: 3 boundary edges"):
        Hull(v, f[1:])


def test_non_manifold_edge_is_refused():
    v, f = box_arrays()
    # a second box touching the first along its port deck edge: four faces on that edge
    verts = np.concatenate([v, v + np.array([0.0, B, D])])
    faces = np.concatenate([f, f + len(v)])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", MeshRepairWarning)  # the shared edge is merged
        with pytest.raises(InputError, match="not manifold: 2 edges"):
            Hull(verts, faces)


def test_inconsistent_face_is_flipped_and_reported():
    v, f = box_arrays()
    f[5] = f[5][::-1]
    with pytest.warns(MeshRepairWarning, match="flipped 1 faces"):
        h = Hull(v, f)
    assert h.volume == pytest.approx(L * B * D, rel=1e-13)
    assert h.repairs["flipped_faces"] == 1


def test_inward_mesh_is_flipped_and_reported():
    v, f = box_arrays()
    with pytest.warns(MeshRepairWarning, match=r"flipped 1 shell\(s\) whose normals pointed inward"):
        h = Hull(v, f[:, ::-1])
    assert h.volume == pytest.approx(L * B * D, rel=1e-13)


def test_degenerate_faces_removed_or_kept_and_reported():
    v, f = box_arrays()
    f2 = np.concatenate([f, [[0, 0, 1]]])
    with pytest.warns(MeshRepairWarning, match="removed 1 faces with a repeated vertex"):
        h = Hull(v, f2)
    assert h.n_faces == len(f)


def test_unshared_vertices_are_merged():
    v, f = box_arrays()
    tri = v[f].reshape(-1, 3)  # STL-style: every corner its own vertex
    with pytest.warns(MeshRepairWarning, match="merged"):
        h = Hull(tri, np.arange(len(tri)).reshape(-1, 3))
    assert len(h.vertices) == len(np.unique(v, axis=0))
    assert h.volume == pytest.approx(L * B * D, rel=1e-13)


def test_bad_indices_and_duplicates_are_refused():
    v, f = box_arrays()
    bad = f.copy()
    bad[3, 1] = len(v) + 7
    with pytest.raises(InputError, match="outside 0..") as info:
        Hull(v, bad)
    assert "face 3" in str(info.value)
    with pytest.raises(InputError, match="more than once"):
        Hull(v, np.concatenate([f, f[:1]]))
    with pytest.raises(InputError, match="non-finite"):
        vv = v.copy()
        vv[0, 0] = np.nan
        Hull(vv, f)


def test_two_disjoint_shells_are_fine_and_each_is_oriented():
    v, f = box_arrays()
    v2 = v + np.array([0.0, 2 * B, 0.0])
    with pytest.warns(MeshRepairWarning, match="1 shell"):
        h = Hull(np.concatenate([v, v2]), np.concatenate([f, f[:, ::-1] + len(v)]))
    assert h.volume == pytest.approx(2 * L * B * D, rel=1e-13)


def test_sphere_and_cylinder_constructors():
    s = Hull.sphere(2.0, subdivisions=3)
    assert s.n_faces == 20 * 4 ** 3
    np.testing.assert_allclose(np.linalg.norm(s.vertices, axis=1), 2.0, rtol=1e-14)
    c = Hull.vertical_cylinder(1.0, 3.0, segments=16)
    n = 16
    assert c.volume == pytest.approx(0.5 * n * np.sin(2 * np.pi / n) * 3.0, rel=1e-13)


# ---------------------------------------------------------------------- readers
def test_gdf_round_trip(tmp_path):
    h = Hull.box(L, B, D, divisions=2)
    p = tmp_path / "box.gdf"
    write_gdf_mesh(p, h.vertices, h.faces)
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshRepairWarning)  # merging GDF corners is no defect
        h2 = Hull.from_file(p, waterline=D / 2)  # the box's deck above the water: not flagged
    assert h2.repairs["merged_vertices"] > 0 and h2.repairs["removed_degenerate"] == 0
    assert h2.volume == pytest.approx(h.volume, rel=1e-12)
    np.testing.assert_allclose(h2.centroid, h.centroid, atol=1e-12)


def half_box_gdf(isy):
    """Half a box (y >= 0) as WAMIT quads."""
    x0, x1, y1, z0, z1 = 0.0, L, B / 2, 0.0, D
    quads = [  # counter-clockwise seen from outside
        [(x0, 0, z0), (x0, y1, z0), (x1, y1, z0), (x1, 0, z0)],  # bottom half, -z
        [(x0, 0, z1), (x1, 0, z1), (x1, y1, z1), (x0, y1, z1)],  # deck half, +z
        [(x0, y1, z0), (x0, y1, z1), (x1, y1, z1), (x1, y1, z0)],  # port side, +y
        [(x0, 0, z0), (x0, 0, z1), (x0, y1, z1), (x0, y1, z0)],  # transom half, -x
        [(x1, 0, z0), (x1, y1, z0), (x1, y1, z1), (x1, 0, z1)],  # bow half, +x
    ]
    return f"half box\n1.0 9.80665\n0 {isy}\n5\n" + "\n".join(
        " ".join(f"{c:g}" for c in corner) for q in quads for corner in q) + "\n"


def test_gdf_quads_and_isy_symmetry(tmp_path):
    """ISY = 1: the reader mirrors the half box into the whole box."""
    p = tmp_path / "half.gdf"
    p.write_text(half_box_gdf(1))
    v, f = read_gdf_mesh(p)
    assert len(f) == 2 * 5 * 2  # two triangles per quad, mirrored
    h = Hull.from_file(p, waterline=D / 2)
    assert h.volume == pytest.approx(L * B * D, rel=1e-13)
    np.testing.assert_allclose(h.centroid, [L / 2, 0, D / 2], atol=1e-12)


def test_gdf_half_without_symmetry_flag_is_open(tmp_path):
    p = tmp_path / "half.gdf"
    p.write_text(half_box_gdf(0))
    with pytest.raises(InputError, match="not closed: 4 boundary edges"), \
            warnings.catch_warnings():
        warnings.simplefilter("ignore", MeshRepairWarning)
        Hull.from_file(p)


def test_nemoh_round_trip_and_symmetry(tmp_path):
    h = Hull.box(L, B, D, divisions=2)
    p = tmp_path / "box.dat"
    write_nemoh_mesh(p, h.vertices, h.faces)
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshRepairWarning)  # triangles stored as quads: no defect
        h2 = Hull.from_file(p, file_format="nemoh", waterline=D / 2)
    assert h2.volume == pytest.approx(h.volume, rel=1e-12)
    # half box in Nemoh format with ISYM = 1
    nodes = [(0, 0, 0), (0, B / 2, 0), (L, B / 2, 0), (L, 0, 0),
             (0, 0, D), (0, B / 2, D), (L, B / 2, D), (L, 0, D)]
    panels = [(1, 2, 3, 4), (5, 8, 7, 6), (2, 6, 7, 3), (1, 5, 6, 2), (4, 3, 7, 8)]
    lines = ["2 1"] + [f"{i} {x} {y} {z}" for i, (x, y, z) in enumerate(nodes, 1)] + ["0 0. 0. 0."]
    lines += [" ".join(map(str, q)) for q in panels] + ["0 0 0 0"]
    q = tmp_path / "half.nemoh"
    q.write_text("\n".join(lines) + "\n")
    h3 = Hull.from_file(q, waterline=D / 2)
    assert h3.repairs["merged_vertices"] == 4  # the nodes on the plane of symmetry
    assert h3.volume == pytest.approx(L * B * D, rel=1e-13)


@pytest.mark.parametrize("ext", ["stl", "obj"])
def test_stl_obj_through_trimesh(tmp_path, ext):
    trimesh = pytest.importorskip("trimesh")
    h = Hull.sphere(3.0, centre=(1.0, 2.0, -0.5), subdivisions=2)
    p = tmp_path / f"sphere.{ext}"
    trimesh.Trimesh(h.vertices, h.faces, process=False).export(p)
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshRepairWarning)  # STL's unshared corners: merged quietly
        h2 = Hull.from_file(p, reference_point=(1.0, 2.0, 0.0))
    assert h2.volume == pytest.approx(h.volume, rel=1e-6)  # text formats round digits
    np.testing.assert_allclose(h2.centroid, [1.0, 2.0, -0.5], atol=1e-6)
    np.testing.assert_array_equal(h2.reference_point, [1.0, 2.0, 0.0])


def test_unknown_format_is_refused(tmp_path):
    p = tmp_path / "x.step"
    p.write_text("")
    with pytest.raises(InputError, match="unknown hull mesh format"):
        Hull.from_file(p)


def test_touching_bodies_lose_their_internal_wall():
    """A pontoon box against the hull's side: the shared wall appears twice with
    opposite normals; both copies go, and the union is one closed shell."""
    hull = Hull.box(L, B, D, divisions=2)
    pontoon = Hull.box(L, B, D, divisions=2)
    v2 = np.array(pontoon.vertices) + np.array([0.0, -B, 0.0])  # starboard of the hull, touching at y = -B/2
    with pytest.warns(MeshRepairWarning, match="removed 8 pairs of coincident opposite faces"):
        both = Hull(np.concatenate([hull.vertices, v2]),
                    np.concatenate([hull.faces, np.array(pontoon.faces) + len(hull.vertices)]))
    assert both.volume == pytest.approx(2 * L * B * D, rel=1e-13)
    assert both.area == pytest.approx(2 * (L * 2 * B + L * D + 2 * B * D), rel=1e-13)
    assert both.n_faces == 2 * hull.n_faces - 16


def test_a_gdf_bem_mesh_with_a_lid_is_refused_naming_the_lid(tmp_path):
    """A WAMIT mesh of the wetted surface closed by lid panels at z = 0 looks closed, but
    has no freeboard: refused, naming the lid; the whole hull (above water too) loads,
    its flat deck flagged as a possible lid until the waterline is given."""
    from lossofload.hydrostatics.hull import MeshWarning
    from lossofload.io.mesh import write_gdf_mesh

    box = Hull.box(20.0, 8.0, 6.0, reference_point=(10.0, 0.0, 2.0))
    v = box.vertices - np.array([0.0, 0.0, 2.0])  # free surface at z = 0: 2 m draught, 4 m freeboard
    whole = tmp_path / "whole.gdf"
    write_gdf_mesh(whole, v, box.faces)
    with pytest.warns(MeshWarning, match=r"flat plane, z = 4 m, with 160 m\^2"):
        assert Hull.from_file(whole).volume == pytest.approx(20.0 * 8.0 * 6.0, rel=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshWarning)
        assert Hull.from_file(whole, waterline=0.0).volume == pytest.approx(20.0 * 8.0 * 6.0, rel=1e-12)
    wetted = np.where(v[:, 2:] > 0, np.c_[v[:, :2], np.zeros(len(v))], v)  # the part above water folded down
    lid = tmp_path / "lid.gdf"
    write_gdf_mesh(lid, wetted, box.faces)
    with pytest.raises(InputError, match=r"ends at the free surface z = 0.*lie in the plane z = 0 \(an interior lid\)"):
        Hull.from_file(lid)


def test_a_hull_along_y_or_in_millimetres_gets_a_warning():
    from lossofload.hydrostatics.hull import MeshWarning

    box = Hull.box(20.0, 8.0, 6.0)
    along_y = box.vertices[:, [1, 0, 2]]
    with pytest.warns(MeshWarning, match="length lies along y"):
        Hull(along_y, box.faces[:, ::-1])  # the swap mirrors: reverse the faces to keep them outward
    with pytest.warns(MeshWarning, match="millimetres"):
        Hull(box.vertices * 1000.0, box.faces)
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshWarning)
        Hull(box.vertices, box.faces)


# ---------------------------------------------------------------------- the free surface of a BEM mesh
def cylinder_gdf(radius, draft, waterline, segments, freeboard=0.0, layers=2):
    """A vertical cylinder as WAMIT quads, half of it (y >= 0, ISY = 1), in the body
    coordinates of a body origin ``waterline`` under the free surface (WAMIT's XBODY(3) =
    -waterline): the wetted surface from z = waterline - draft up to the free surface at
    z = waterline, closed by a lid there (freeboard 0, like WEC-Sim's RM3 float.gdf) or,
    with a freeboard, the whole hull up to a deck at z = waterline + freeboard. Bottom and
    top are fans of triangles written as quads with a repeated corner."""
    m = segments // 2
    ang = np.pi * np.arange(m + 1) / m
    zb, zt = waterline - draft, waterline + freeboard
    zs = np.linspace(zb, zt, layers + 1)

    def p(a, z):
        return (radius * np.cos(a), radius * np.sin(a), z)

    quads = []
    for j in range(m):  # counter-clockwise seen from outside
        a0, a1 = ang[j], ang[j + 1]
        quads += [[p(a0, z0), p(a1, z0), p(a1, z1), p(a0, z1)] for z0, z1 in zip(zs[:-1], zs[1:])]
        quads.append([(0.0, 0.0, zb), p(a1, zb), p(a0, zb), p(a0, zb)])  # bottom, -z
        quads.append([(0.0, 0.0, zt), p(a0, zt), p(a1, zt), p(a1, zt)])  # lid or deck, +z
    return (f"vertical cylinder, body origin {waterline:g} m under water\n1 9.80665\n0 1\n{len(quads)}\n"
            + "\n".join(" ".join(f"{c:.15g}" for c in corner) for q in quads for corner in q) + "\n")


R, T, H, N = 5.0, 4.0, 0.72, 64  # radius, draft, height of the waterline above the file's origin, sides


def polygon_area(n=N):
    return 0.5 * n * R ** 2 * np.sin(2 * np.pi / n)


def test_a_gdf_whose_top_is_a_lid_above_its_origin_is_flagged(tmp_path):
    """RM3's case: a wetted surface closed by its lid at z = +0.72 m, the body origin
    under water. It reads as a closed hull with 0.72 m of freeboard unless flagged: the
    warning names the plane's z and area. The lid is the inscribed 64-gon, whose area is
    pi R^2 (1 - x^2/6 + ...), x = 2 pi / 64: 1.6e-3 below the circle's."""
    from lossofload.hydrostatics.hull import MeshWarning

    p = tmp_path / "float.gdf"
    p.write_text(cylinder_gdf(R, T, H, N))
    with pytest.warns(MeshWarning, match="top is one flat plane") as record:
        hull = Hull.from_file(p)
    message = str(record[0].message)
    z, area = (float(s) for s in re.search(r"z = (\S+) m, with (\S+) m\^2", message).groups())
    assert z == pytest.approx(H, rel=1e-6)
    assert area == pytest.approx(polygon_area(), rel=1e-5)  # the whole lid: both mirrored halves
    assert area == pytest.approx(np.pi * R ** 2, rel=(2 * np.pi / N) ** 2 / 6 * 1.01)
    assert area != pytest.approx(np.pi * R ** 2, rel=1e-3)  # the polygon's error, not zero
    assert "XBODY(3) = -0.72" in message and "waterline=" in message and "needs the hull above water" in message
    assert hull.volume == pytest.approx(polygon_area() * T, rel=1e-12)  # the displacement
    assert hull.waterline is None


def test_waterline_keeps_the_frame_and_refuses_a_hull_without_freeboard_for_a_table(tmp_path):
    """waterline= says where the free surface is: no warning, the mesh stays in the file's
    coordinates, and a hull that ends at its waterline is refused for a table."""
    from lossofload import HydrostaticTable
    from lossofload.hydrostatics.hull import MeshWarning

    p = tmp_path / "float.gdf"
    p.write_text(cylinder_gdf(R, T, H, N))
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshWarning)
        hull = Hull.from_file(p, waterline=H)
    assert hull.waterline == H
    np.testing.assert_allclose(hull.bounds[:, 2], [H - T, H], atol=1e-12)
    with pytest.raises(InputError, match=r"'float' ends at its waterline z = 0.72 m \(no freeboard.*a hydrostatic "
                                         r"table needs the hull above water.*Give the closed hull up to the deck"):
        HydrostaticTable.from_hull(hull)
    with pytest.raises(InputError, match="ends at its waterline"):  # the reference point changes nothing
        HydrostaticTable.from_hull(hull.with_reference_point((0.0, 0.0, H)))


def test_a_whole_hull_above_its_waterline_makes_a_table_that_floats_it_there(tmp_path):
    """The whole cylinder, deck 2 m above the waterline of z = 0.72: no warning with
    waterline=, and with the file's origin 0.72 m under water (table heave -0.72 of the
    reference point at that origin) the buoyancy is rho g A T, A the 64-gon's area (at
    a grid node the table holds the exact integral)."""
    from lossofload import HydrostaticTable
    from lossofload.hydrostatics.hull import MeshWarning

    p = tmp_path / "whole.gdf"
    p.write_text(cylinder_gdf(R, T, H, N, freeboard=2.0))
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshWarning)
        hull = Hull.from_file(p, waterline=H)
    table = HydrostaticTable.from_hull(hull, z=(-H - 1.0, -H + 1.0, 3), n_heel=8, trim=(-0.01, 0.01, 3))
    fz, mx, my = table.evaluate(-H, 0.0, 0.0)
    assert fz == pytest.approx(table.rho * table.g * polygon_area() * T, rel=1e-12)
    assert abs(mx) < 1e-9 * fz * R and abs(my) < 1e-9 * fz * R
