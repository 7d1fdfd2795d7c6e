"""Hull: a closed, outward-oriented triangle mesh in hull coordinates.

Conventions (docs/conventions.md): the mesh is given in *hull coordinates*, a
ship-fixed Cartesian frame parallel to S (x forward, y to port, z up), e.g. x from the
aft perpendicular, y from the centre line, z from the base line, in metres. The
``reference_point`` is a point fixed in the hull, given in the same coordinates; the
hydrostatic table (:mod:`lossofload.hydrostatics.table`) poses the hull by the position of
that point and reports its wrench about it. The ship COG is given in the same hull
coordinates wherever it is needed.

The hydrostatic integrals (divergence theorem over the clipped hull) are exact for a
polyhedron only if the surface is closed and every face's normal, by the right-hand
rule over ``faces[i] = (a, b, c)``, points out of the hull. ``Hull`` therefore checks
the mesh when it is made and either repairs it where the repair cannot change the
solid (and says so with a :class:`MeshRepairWarning`) or refuses it with a
``ValueError`` that names the problem:

========================================  =========================================
problem                                   what ``Hull`` does
========================================  =========================================
vertex index out of range, NaN/inf        ValueError
coincident vertices (unshared STL-style)  merged (tolerance ``merge_tolerance``),
                                          warned unless ``quiet_merge`` (the readers
                                          of STL, GDF and mirrored meshes, whose
                                          formats store corners separately)
face with a repeated vertex index         removed (it bounds no area), warned
zero-area face with distinct vertices     kept (contributes exactly zero; removing
                                          it would open the edge topology), warned
coincident face pair, opposite normals    both removed (internal wall between two
                                          touching closed bodies), warned
other duplicate faces (same vertex set)   ValueError
edge used by one face only (open mesh)    ValueError with the count and an example
edge used by more than two faces          ValueError (non-manifold)
inconsistent orientation within a shell   faces flipped to agree, warned
shell with inward normals                 shell flipped, warned
non-orientable shell / zero volume        ValueError
flat mesh (all vertices in one plane)     ValueError
========================================  =========================================

Readers: :meth:`Hull.from_file` reads STL and OBJ through ``trimesh`` (optional
dependency, extra ``mesh``), WAMIT ``.gdf`` and Nemoh ``.dat``/``.nemoh`` (own parsers in :mod:`lossofload.io.mesh`,
no dependency).

The free surface: a BEM mesh is the wetted surface, in the BEM program's body
coordinates, and those put the free surface at z = 0 unless the program is told
otherwise (WAMIT: XBODY(3) in the .pot, the height of the body origin above the free
surface; a body origin below the water puts the waterline at z = -XBODY(3) > 0 in the
file). ``Hull(..., waterline=z)`` and ``Hull.from_file(..., waterline=z)`` say where the
free surface is, in hull coordinates; the mesh is not moved (hull coordinates stay the
file's, in which the BEM program's reference point and centre of gravity are given
too). A hull that ends at its waterline (no freeboard: a wetted surface closed by a lid)
is refused for a :class:`~lossofload.hydrostatics.table.HydrostaticTable`.
"""
from __future__ import annotations

import os
import warnings
from dataclasses import dataclass
from typing import cast

import numpy as np

from .._validate import finite_scalar
from ..errors import InputError
from ..io.mesh import check_stl_or_obj, read_gdf_mesh, read_nemoh_mesh

__all__ = ["Hull", "MeshRepairWarning"]


class MeshRepairWarning(UserWarning):
    """A hull mesh was repaired (the repair cannot change the enclosed solid)."""


class MeshWarning(UserWarning):
    """A hull mesh that reads, but whose axes or units look unlike a ship's in metres, or
    a BEM mesh whose top is one flat plane (the lid of a wetted surface, or a deck)."""


#: A ship's largest dimension [m] beyond which a mesh is taken to be in millimetres.
LARGEST_SHIP = 1500.0

#: Distance from a plane, relative to the mesh's bounding-box diagonal, within which a
#: vertex lies in it (the free surface, a flat top).
PLANE_TOLERANCE = 1e-6


def _plane_tolerance(vertices: np.ndarray) -> float:
    return PLANE_TOLERANCE * float(np.linalg.norm(np.ptp(vertices, axis=0))) if vertices.size else 0.0


@dataclass(frozen=True)
class _Report:
    merged_vertices: int = 0
    removed_degenerate: int = 0
    zero_area_kept: int = 0
    flipped_faces: int = 0
    flipped_shells: int = 0
    removed_internal: int = 0


class Hull:
    """Closed, outward-oriented triangle mesh of a hull, in hull coordinates [m].

    Parameters
    ----------
    vertices : (n, 3) array_like of float
        Vertex coordinates in hull coordinates (x forward, y to port, z up).
    faces : (m, 3) array_like of int
        Triangles as 0-based vertex indices. Quads are not accepted here; readers split
        them. Orientation: counter-clockwise seen from outside (outward normal by the
        right-hand rule); a consistently inward mesh is flipped with a warning.
    reference_point : (3,) array_like, default (0, 0, 0)
        Point fixed in the hull, in hull coordinates, about which tables report the
        wrench and whose height in E is the table's heave coordinate.
    quiet_merge : bool
        Merge coincident vertices without a warning (still counted in ``repairs``).
    merge_tolerance : float, optional
        Vertices closer than this are merged. Default ``1e-9`` times the bounding-box
        diagonal.
    name : str, optional
    waterline : float, optional
        Height of the free surface in hull coordinates [m] for which the mesh was made
        (a BEM mesh's still waterline), when known. The mesh is not moved; a hull that
        ends there (no freeboard) is refused for a hydrostatic table.

    Attributes
    ----------
    vertices, faces : ndarray
        The checked (and possibly repaired) mesh.
    repairs : dict
        What was repaired (counts), empty values when nothing was.
    waterline : float or None
    """

    def __init__(self, vertices, faces, reference_point=(0.0, 0.0, 0.0), *,
                 merge_tolerance: float | None = None, quiet_merge: bool = False,
                 name: str = "hull", waterline: float | None = None):
        v = np.array(vertices, dtype=float)
        f = np.array(faces)
        if v.ndim != 2 or v.shape[1] != 3 or v.shape[0] < 4:
            raise InputError(f"vertices must have shape (n >= 4, 3), got {v.shape}")
        if not np.all(np.isfinite(v)):
            raise InputError(f"vertices contain {np.count_nonzero(~np.isfinite(v).all(1))} "
                             "non-finite rows (NaN or inf)")
        if f.ndim != 2 or f.shape[1] != 3 or f.shape[0] < 4:
            raise InputError(f"faces must have shape (m >= 4, 3) of vertex indices, got {f.shape}")
        if not np.issubdtype(f.dtype, np.integer):
            if not np.all(np.equal(np.mod(f, 1), 0)):
                raise InputError("faces must hold integer vertex indices")
        f = f.astype(np.int64)
        bad = (f < 0) | (f >= len(v))
        if bad.any():
            i = int(np.argwhere(bad.any(1))[0, 0])
            raise InputError(f"{int(bad.any(1).sum())} faces refer to vertex indices outside "
                             f"0..{len(v) - 1}, e.g. face {i} = {f[i].tolist()}")
        ref = np.array(reference_point, dtype=float).reshape(-1)
        if ref.shape != (3,) or not np.all(np.isfinite(ref)):
            raise InputError(f"reference_point must be 3 finite numbers, got {reference_point!r}")
        self.name = name
        self.reference_point = ref
        self.waterline = None if waterline is None else finite_scalar("waterline", waterline)
        self.vertices, self.faces, report = _check_and_repair(v, f, merge_tolerance, quiet_merge)
        self.repairs = report.__dict__.copy()
        _warn_unlike_a_ship(name, self.vertices)
        self.vertices.setflags(write=False)
        self.faces.setflags(write=False)
        self.reference_point.setflags(write=False)

    # ------------------------------------------------------------------ properties
    @property
    def n_faces(self) -> int:
        return len(self.faces)

    @property
    def triangles(self) -> np.ndarray:
        """(m, 3, 3) corner coordinates of every face."""
        return self.vertices[self.faces]

    @property
    def volume(self) -> float:
        """Enclosed volume [m^3] (divergence theorem)."""
        t = self.triangles
        return float(np.einsum("ij,ij->", t[:, 0], np.cross(t[:, 1], t[:, 2])) / 6.0)

    @property
    def centroid(self) -> np.ndarray:
        """Centroid of the enclosed solid, hull coordinates [m]."""
        t = self.triangles
        det = np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2]))
        return (det[:, None] * t.sum(1)).sum(0) / (24.0 * self.volume)

    @property
    def area(self) -> float:
        """Surface area [m^2]."""
        t = self.triangles
        return float(0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1).sum())

    @property
    def bounds(self) -> np.ndarray:
        """(2, 3) minimum and maximum corner of the bounding box, hull coordinates."""
        return np.stack([self.vertices.min(0), self.vertices.max(0)])

    def __repr__(self) -> str:
        return (f"Hull({self.name!r}, {len(self.vertices)} vertices, {self.n_faces} faces, "
                f"volume={self.volume:.6g} m^3, reference_point={self.reference_point.tolist()})")

    def with_reference_point(self, reference_point) -> Hull:
        """Same mesh, another reference point."""
        return Hull(self.vertices, self.faces, reference_point, name=self.name, waterline=self.waterline)

    def _refuse_without_freeboard(self, use: str) -> None:
        """InputError when the hull ends at its known waterline: a ``use`` (a hydrostatic
        table) heels and heaves the hull, which moves the waterline up its sides."""
        if self.waterline is None:
            return
        if abs(float(self.vertices[:, 2].max()) - self.waterline) > _plane_tolerance(self.vertices):
            return
        raise InputError(f"hull {self.name!r} ends at its waterline z = {self.waterline:.6g} m (no freeboard: a BEM "
                         f"mesh of the wetted surface, closed by a lid): {use} needs the hull above water too, as "
                         "heel and heave move the waterline up its sides. Give the closed hull up to the deck "
                         "(Hull.from_file of a mesh of the whole hull, with waterline= where the free surface is)")

    # ------------------------------------------------------------------ simple shapes
    @classmethod
    def box(cls, length, beam, depth, reference_point=(0.0, 0.0, 0.0), *, divisions=1,
            name="box") -> Hull:
        """Box barge: x in [0, length] (from AP), y in [-beam/2, beam/2], z in [0, depth]
        (from BL). ``divisions`` subdivides every side into that many strips per edge."""
        n = int(divisions)
        xs = np.linspace(0.0, length, n + 1)
        ys = np.linspace(-beam / 2, beam / 2, n + 1)
        zs = np.linspace(0.0, depth, n + 1)
        verts: list[np.ndarray] = []
        faces: list[np.ndarray] = []

        def grid(p0, du, dv, u, w):
            # quads over a (u, w) grid spanned by unit directions du, dv from p0,
            # oriented so that du x dv is the outward normal
            base = sum(len(a) for a in verts)
            pts = p0 + u[:, None, None] * du + w[None, :, None] * dv
            verts.append(pts.reshape(-1, 3))
            nu, nw = len(u), len(w)
            idx = np.arange(nu * nw).reshape(nu, nw) + base
            a, b, c, d = idx[:-1, :-1], idx[1:, :-1], idx[1:, 1:], idx[:-1, 1:]
            faces.append(np.stack([a, b, c], -1).reshape(-1, 3))
            faces.append(np.stack([a, c, d], -1).reshape(-1, 3))

        ex, ey, ez = np.eye(3)
        x0, y0 = np.array([0.0, -beam / 2, 0.0]), ys[0]
        grid(np.array([0, -beam / 2, 0.0]), ey, ex, ys - y0, xs)           # bottom, normal -z
        grid(np.array([0, -beam / 2, depth]), ex, ey, xs, ys - y0)         # deck, +z
        grid(np.array([0, -beam / 2, 0.0]), ex, ez, xs, zs)                # starboard, -y
        grid(np.array([0, beam / 2, 0.0]), ez, ex, zs, xs)                 # port, +y
        grid(np.array([0, -beam / 2, 0.0]), ez, ey, zs, ys - y0)           # transom, -x
        grid(np.array([length, -beam / 2, 0.0]), ey, ez, ys - y0, zs)      # bow, +x
        del x0
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", MeshRepairWarning)  # shared edges are merged
            return cls(np.concatenate(verts), np.concatenate(faces), reference_point, name=name)

    @classmethod
    def sphere(cls, radius, centre=(0.0, 0.0, 0.0), reference_point=(0.0, 0.0, 0.0), *,
               subdivisions=3, name="sphere") -> Hull:
        """Icosphere of the given radius: an icosahedron subdivided ``subdivisions`` times
        (20 * 4**subdivisions faces), vertices on the sphere (so the mesh is inscribed)."""
        t = (1 + 5 ** 0.5) / 2
        v = np.array([[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0], [0, -1, t], [0, 1, t],
                      [0, -1, -t], [0, 1, -t], [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]], float)
        f = np.array([[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9],
                      [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2],
                      [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5], [2, 4, 11], [6, 2, 10],
                      [8, 6, 7], [9, 8, 1]])
        for _ in range(int(subdivisions)):
            edges = np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1)
            uniq, inv = np.unique(edges, axis=0, return_inverse=True)
            inv = inv.reshape(3, -1).T + len(v)
            v = np.concatenate([v, 0.5 * (v[uniq[:, 0]] + v[uniq[:, 1]])])
            a, b, c = f.T
            ab, bc, ca = inv.T
            f = np.concatenate([np.stack([a, ab, ca], 1), np.stack([b, bc, ab], 1),
                                np.stack([c, ca, bc], 1), np.stack([ab, bc, ca], 1)])
        v = radius * v / np.linalg.norm(v, axis=1, keepdims=True) + np.asarray(centre, float)
        return cls(v, f, reference_point, name=name)

    @classmethod
    def vertical_cylinder(cls, radius, height, centre=(0.0, 0.0, 0.0),
                          reference_point=(0.0, 0.0, 0.0), *, segments=64, layers=1,
                          name="cylinder") -> Hull:
        """Vertical cylinder, axis along z through ``centre`` (the centre of its bottom),
        z from centre[2] to centre[2] + height; the circle is an inscribed regular polygon
        with ``segments`` sides, the wall cut into ``layers`` rings."""
        n, k = int(segments), int(layers)
        ang = 2 * np.pi * np.arange(n) / n
        ring = np.stack([radius * np.cos(ang), radius * np.sin(ang)], 1)
        zs = np.linspace(0.0, height, k + 1)
        wall = np.concatenate([np.column_stack([ring, np.full(n, z)]) for z in zs])
        c = np.asarray(centre, float)
        v = np.concatenate([wall, [[0, 0, 0], [0, 0, height]]]) + c
        bottom_c, top_c = len(wall), len(wall) + 1
        j = np.arange(n)
        jn = (j + 1) % n
        faces = []
        for r in range(k):
            lo, hi = r * n, (r + 1) * n
            faces.append(np.stack([lo + j, lo + jn, hi + jn], 1))
            faces.append(np.stack([lo + j, hi + jn, hi + j], 1))
        faces.append(np.stack([np.full(n, bottom_c), jn, j], 1))
        faces.append(np.stack([np.full(n, top_c), k * n + j, k * n + jn], 1))
        return cls(v, np.concatenate(faces), reference_point, name=name)

    # ------------------------------------------------------------------ readers
    @classmethod
    def from_file(cls, path, reference_point=(0.0, 0.0, 0.0), *, file_format: str | None = None,
                  name: str | None = None, waterline: float | None = None, **kwargs) -> Hull:
        """Read a hull mesh from a file.

        ``file_format`` is taken from the extension unless given: ``stl``, ``obj``
        (through trimesh, install the ``mesh`` extra), ``gdf`` (WAMIT, quads split into
        two triangles, symmetry flags ISX/ISY applied by mirroring), ``nemoh`` (Nemoh
        mesh ``.dat`` / ``.nemoh``: header ``2 ISYM``, nodes, ``0`` line, panels, ``0``
        line; ISYM = 1 mirrors about y = 0).
        Coordinates are used as they are (hull coordinates, metres).

        ``waterline``: the free surface's z in the file's coordinates (see
        :class:`Hull`; WAMIT: -XBODY(3) of the .pot). Without it a GDF or Nemoh mesh
        (BEM formats, free surface at z = 0) that ends at z = 0 is refused, and one whose
        top is one flat plane gets a :class:`MeshWarning` naming the plane: it may be
        the lid of a wetted surface whose body origin lies below the water. With it the
        mesh loads as it is and a hull without freeboard is refused for a table.
        """
        path = os.fspath(path)
        fmt = (file_format or os.path.splitext(path)[1].lstrip(".")).lower()
        name = name or os.path.splitext(os.path.basename(path))[0]
        if fmt in ("stl", "obj"):
            try:
                import trimesh
            except ImportError as exc:  # pragma: no cover - depends on the environment
                raise ImportError("reading STL/OBJ needs trimesh: pip install 'lossofload[mesh]'") from exc
            check_stl_or_obj(path, fmt)
            # force="mesh" makes it a Trimesh; trimesh annotates load() as the base Geometry
            try:
                mesh = cast("trimesh.Trimesh", trimesh.load(path, file_type=fmt, force="mesh", process=False))
                vertices, faces = np.asarray(mesh.vertices, float), np.asarray(mesh.faces, np.int64)
            except Exception as exc:  # trimesh raises many kinds on a file it cannot parse
                raise InputError(f"hull mesh {path} cannot be read as {fmt.upper()}: {type(exc).__name__}: {exc}; "
                                 "is it the right file?") from None
            if faces.ndim != 2 or faces.shape[0] == 0:
                raise InputError(f"hull mesh {path} holds no triangles as {fmt.upper()}: is it the right file?")
        elif fmt in ("gdf", "nemoh", "dat"):
            vertices, faces = read_gdf_mesh(path) if fmt == "gdf" else read_nemoh_mesh(path)
            if waterline is None:
                _refuse_a_wetted_surface(path, vertices, faces)
        else:
            raise InputError(f"unknown hull mesh format {fmt!r} of {path!r}; "
                             "expected stl, obj, gdf or nemoh/dat")
        kwargs.setdefault("quiet_merge", True)  # these formats store corners separately
        try:
            hull = cls(vertices, faces, reference_point, name=name, waterline=waterline, **kwargs)
        except InputError as exc:
            raise InputError(f"hull mesh {path}: {exc}") from None
        if waterline is None and fmt not in ("stl", "obj"):
            _warn_a_flat_top(path, hull)
        return hull


def _warn_unlike_a_ship(name: str, vertices: np.ndarray) -> None:
    """Warn where the mesh's length lies along y (lossofload takes x forward) or its size
    suggests millimetres; the mesh is used as it is."""
    extent = np.ptp(vertices, axis=0)
    if extent[1] > 1.5 * extent[0]:
        warnings.warn(f"hull {name!r}: its extent along y ({extent[1]:.4g}) is {extent[1] / extent[0]:.2g} times "
                      f"that along x ({extent[0]:.4g}): lossofload takes x forward along the length "
                      "(docs/conventions.md); rotate the mesh if its length lies along y", MeshWarning, stacklevel=3)
    if extent.max() > LARGEST_SHIP:
        warnings.warn(f"hull {name!r}: {extent.max():.4g} long, larger than any ship in metres: are the "
                      "coordinates in millimetres? lossofload takes metres (scale the mesh by 1e-3)",
                      MeshWarning, stacklevel=3)


def _warn_a_flat_top(path, hull: Hull) -> None:
    """Warn when the top of a BEM-format mesh is one flat horizontal plane: the faces
    whose corners all lie at the highest z hold some area. A BEM mesh's lid at a
    waterline above the file's z = 0 looks so (RM3's float in WEC-Sim: body origin 0.72 m
    under water, lid at z = 0.72), and so does a flat deck: only the user knows which."""
    v, t = hull.vertices, hull.triangles
    top = float(v[:, 2].max())
    on_top = np.all(np.abs(t[..., 2] - top) <= _plane_tolerance(v), axis=1)
    if not on_top.any():
        return
    e1, e2 = t[on_top, 1] - t[on_top, 0], t[on_top, 2] - t[on_top, 0]
    area = float(0.5 * np.linalg.norm(np.cross(e1, e2), axis=1).sum())
    warnings.warn(f"hull mesh {path}: its top is one flat plane, z = {top:.6g} m, with {area:.6g} m^2 of faces in it. "
                  "So looks a BEM mesh of the wetted surface closed by a lid at its waterline, its body origin "
                  f"below the free surface (WAMIT: XBODY(3) = {-top:.6g} in the .pot), and so does a flat deck. A "
                  "hydrostatic table needs the hull above water too. Say where the free surface is with "
                  "Hull.from_file(..., waterline=z), its z in the file (no warning then; a hull that ends there "
                  "is refused for a table)", MeshWarning, stacklevel=3)


def _refuse_a_wetted_surface(path, vertices: np.ndarray, faces: np.ndarray) -> None:
    """BEM formats put the free surface at z = 0. A mesh that ends there is a BEM mesh of
    the wetted surface (closed or not by a lid of interior free-surface panels): it has
    no freeboard, so its hydrostatics at any heel are wrong. Refused, naming the lid."""
    v = np.asarray(vertices, float)
    tol = _plane_tolerance(v)
    top = float(v[:, 2].max()) if v.size else 0.0
    if tol == 0.0 or top > tol:
        return
    tri = np.asarray(faces)
    lid = int(np.count_nonzero(np.all(np.abs(v[tri][..., 2]) <= tol, axis=1)))
    what = (f"{lid} of its {len(tri)} triangles lie in the plane z = 0 (an interior lid)" if lid
            else "it is open there")
    raise InputError(f"{path}: the mesh ends at the free surface z = 0 (highest vertex z = {top:.3g} m) and {what}: "
                     "a BEM mesh of the wetted surface has no freeboard, so hydrostatics at heel would be wrong. "
                     "Give the closed hull including the part above water (up to the deck); if the free surface "
                     "is not at z = 0 in the file, say where with waterline=")


# ---------------------------------------------------------------------- checking
def _check_and_repair(v: np.ndarray, f: np.ndarray, merge_tolerance, quiet_merge=False):
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    rep = {}
    diag = float(np.linalg.norm(v.max(0) - v.min(0)))
    if diag == 0:
        raise InputError("all vertices coincide")
    tol = 1e-9 * diag if merge_tolerance is None else float(merge_tolerance)

    # 1. merge coincident vertices (STL and GDF store every corner separately)
    if tol > 0:
        pairs = cKDTree(v).query_pairs(tol, output_type="ndarray")
        if len(pairs):
            n = len(v)
            g = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
            _, label = connected_components(g, directed=False)
            # keep the lowest-numbered vertex of every cluster, renumber compactly
            lowest = np.full(label.max() + 1, n, np.int64)
            np.minimum.at(lowest, label, np.arange(n))
            keep = np.sort(lowest)
            new_index = np.searchsorted(keep, lowest)[label]
            f = new_index[f]
            rep["merged_vertices"] = n - len(keep)
            v = v[keep]
    # drop vertices that no face uses (they would only confuse bounds)
    used = np.unique(f)
    if len(used) < len(v):
        remap = np.full(len(v), -1, np.int64)
        remap[used] = np.arange(len(used))
        v, f = v[used], remap[f]
    # a flat mesh bounds no solid (its faces would pair up or leave open edges below)
    centred = v - v.mean(0)
    normal = np.linalg.svd(centred, full_matrices=False)[2][-1]
    if np.abs(centred @ normal).max() <= 1e-9 * diag:
        raise InputError(f"the mesh is flat: all its {len(v)} vertices lie in one plane, so it encloses no "
                         "volume; a hull is a closed surface around a solid, every edge shared by two "
                         "triangles facing out")

    # 2. degenerate faces
    repeated = (f[:, 0] == f[:, 1]) | (f[:, 1] == f[:, 2]) | (f[:, 2] == f[:, 0])
    if repeated.any():
        rep["removed_degenerate"] = int(repeated.sum())
        f = f[~repeated]
    if len(f) < 4:
        raise InputError(f"only {len(f)} non-degenerate faces remain: not a closed surface")
    t = v[f]
    area2 = np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
    zero = area2 <= 1e-14 * diag * diag
    if zero.any():
        rep["zero_area_kept"] = int(zero.sum())

    # 3. duplicate faces. A pair with opposite orientation is an internal wall between
    # two closed bodies that touch (a pontoon against the hull): its two faces cancel in
    # every volume integral and bound no wetted surface, so both are removed.
    key = np.sort(f, axis=1)
    _, first, inverse, counts = np.unique(key, axis=0, return_index=True, return_inverse=True,
                                          return_counts=True)
    inverse = inverse.reshape(-1)
    if (counts > 1).any():
        # orientation: rotate each face so that its smallest index comes first
        r = np.argmin(f, axis=1)
        rot = f[np.arange(len(f))[:, None], (r[:, None] + np.arange(3)) % 3]
        ccw = rot[:, 1] < rot[:, 2]
        dup = np.flatnonzero(counts > 1)
        internal = []
        for gidx in dup:
            members = np.flatnonzero(inverse == gidx)
            if len(members) == 2 and ccw[members[0]] != ccw[members[1]]:
                internal.extend(members.tolist())
            else:
                i = int(members[0])
                raise InputError(f"{len(dup)} faces occur more than once (same three vertices), "
                                 f"e.g. face {i} = {f[i].tolist()}")
        rep["removed_internal"] = len(internal) // 2
        f = np.delete(f, internal, axis=0)
        if len(f) < 4:
            raise InputError(f"{len(f)} faces remain after removing {len(internal) // 2} internal walls (pairs of "
                             "coincident faces facing opposite ways): the mesh encloses no volume; a hull is a "
                             "closed surface around a solid")

    # 4. edge topology: every undirected edge in exactly two faces
    m = len(f)
    he = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])  # half-edges, face i at i, m+i, 2m+i
    he_face = np.tile(np.arange(m), 3)
    und = np.sort(he, axis=1)
    uniq, inverse, counts = np.unique(und, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.reshape(-1)
    if (counts == 1).any():
        e = uniq[counts == 1]
        raise InputError(f"hull mesh is not closed: {len(e)} boundary edges (used by one face only), "
                         f"e.g. edge between vertices {e[0].tolist()} at {v[e[0][0]].tolist()}; "
                         "a BEM mesh of the wetted surface alone cannot give hydrostatics at "
                         "large angles: supply the whole hull up to and including the deck")
    if (counts > 2).any():
        e = uniq[counts > 2]
        raise InputError(f"hull mesh is not manifold: {len(e)} edges are shared by more than two "
                         f"faces, e.g. edge {e[0].tolist()}")

    # 5. orientation: pair the two half-edges of each edge
    order = np.argsort(inverse, kind="stable")
    h1, h2 = order[0::2], order[1::2]
    fa, fb = he_face[h1], he_face[h2]
    same_dir = he[h1, 0] == he[h2, 0]  # both faces traverse the edge the same way -> disagree
    # face graph: label edges 1 (agree) / 2 (disagree); find a flip set by BFS per shell
    n_comp, comp = connected_components(
        coo_matrix((np.ones(len(fa)), (fa, fb)), shape=(m, m)), directed=False)
    flip = np.zeros(m, bool)
    nbrs: list[list[tuple[int, bool]]] = [[] for _ in range(m)]  # adjacency with parity; small python loop over faces
    for a, b, s in zip(fa.tolist(), fb.tolist(), same_dir.tolist()):
        nbrs[a].append((b, s))
        nbrs[b].append((a, s))
    seen = np.zeros(m, bool)
    for c in range(n_comp):
        start = int(np.argmax(comp == c))
        seen[start] = True
        stack = [start]
        while stack:
            a = stack.pop()
            for b, s in nbrs[a]:
                want = flip[a] ^ s
                if not seen[b]:
                    seen[b] = True
                    flip[b] = want
                    stack.append(b)
                elif flip[b] != want:
                    raise InputError(f"hull mesh shell {c} is not orientable (e.g. at faces {a} and {b})")
    if flip.any():
        # flip the minority within each shell so that as few faces as possible change
        for c in range(n_comp):
            in_c = comp == c
            if flip[in_c].sum() * 2 > in_c.sum():
                flip[in_c] = ~flip[in_c]
        if flip.any():
            rep["flipped_faces"] = int(flip.sum())
            f[flip] = f[flip][:, ::-1]
    # 6. outward normals: signed volume of each shell must be positive
    t = v[f]
    det = np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])) / 6.0
    shell_vol = np.bincount(comp, weights=det, minlength=n_comp)
    scale = diag ** 3
    if np.any(np.abs(shell_vol) <= 1e-12 * scale):
        c = int(np.argmin(np.abs(shell_vol)))
        raise InputError(f"hull mesh shell {c} encloses no volume ({shell_vol[c]:.3g} m^3)")
    inward = shell_vol < 0
    if inward.any():
        rep["flipped_shells"] = int(inward.sum())
        sel = inward[comp]
        f[sel] = f[sel][:, ::-1]

    report = _Report(**rep)
    msgs = []
    if report.merged_vertices and not quiet_merge:
        msgs.append(f"merged {report.merged_vertices} coincident vertices (tolerance {tol:.3g} m)")
    if report.removed_degenerate:
        msgs.append(f"removed {report.removed_degenerate} faces with a repeated vertex")
    if report.removed_internal:
        msgs.append(f"removed {report.removed_internal} pairs of coincident opposite faces "
                    "(internal walls between touching bodies)")
    if report.zero_area_kept:
        msgs.append(f"kept {report.zero_area_kept} zero-area faces (they contribute nothing)")
    if report.flipped_faces:
        msgs.append(f"flipped {report.flipped_faces} faces to make the orientation consistent")
    if report.flipped_shells:
        msgs.append(f"flipped {report.flipped_shells} shell(s) whose normals pointed inward")
    if msgs:
        warnings.warn("hull mesh repaired: " + "; ".join(msgs), MeshRepairWarning, stacklevel=3)
    return np.ascontiguousarray(v), np.ascontiguousarray(f), report
