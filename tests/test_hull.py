"""Hull mesh: validation, repair, and readers (issue 3)."""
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
        h2 = Hull.from_file(p)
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
    h = Hull.from_file(p)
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
        h2 = Hull.from_file(p, file_format="nemoh")
    assert h2.volume == pytest.approx(h.volume, rel=1e-12)
    # half box in Nemoh format with ISYM = 1
    nodes = [(0, 0, 0), (0, B / 2, 0), (L, B / 2, 0), (L, 0, 0),
             (0, 0, D), (0, B / 2, D), (L, B / 2, D), (L, 0, D)]
    panels = [(1, 2, 3, 4), (5, 8, 7, 6), (2, 6, 7, 3), (1, 5, 6, 2), (4, 3, 7, 8)]
    lines = ["2 1"] + [f"{i} {x} {y} {z}" for i, (x, y, z) in enumerate(nodes, 1)] + ["0 0. 0. 0."]
    lines += [" ".join(map(str, q)) for q in panels] + ["0 0 0 0"]
    q = tmp_path / "half.nemoh"
    q.write_text("\n".join(lines) + "\n")
    h3 = Hull.from_file(q)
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
    has no freeboard: refused, naming the lid; the whole hull (above water too) loads."""
    from lossofload.io.mesh import write_gdf_mesh

    box = Hull.box(20.0, 8.0, 6.0, reference_point=(10.0, 0.0, 2.0))
    v = box.vertices - np.array([0.0, 0.0, 2.0])  # free surface at z = 0: 2 m draught, 4 m freeboard
    whole = tmp_path / "whole.gdf"
    write_gdf_mesh(whole, v, box.faces)
    assert Hull.from_file(whole).volume == pytest.approx(20.0 * 8.0 * 6.0, rel=1e-12)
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
