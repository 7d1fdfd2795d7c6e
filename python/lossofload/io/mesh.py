"""Mesh files: WAMIT ``.gdf`` and Nemoh ``.dat``/``.nemoh`` readers and writers (own
parsers, no dependency). :meth:`lossofload.hydrostatics.Hull.from_file` reads them
(and STL/OBJ through ``trimesh``, after `check_stl_or_obj`); the readers return
``(vertices, faces)``.
"""
from __future__ import annotations

import os

import numpy as np

from .._validate import text_of
from ..errors import InputError

__all__ = ["check_stl_or_obj", "read_gdf_mesh", "read_nemoh_mesh", "write_gdf_mesh", "write_nemoh_mesh"]


def check_stl_or_obj(path, fmt: str) -> None:
    """Refuse, saying what is wrong with it, a file that cannot be a ``fmt`` ("stl" or
    "obj") mesh, before trimesh reads it (on a file that is not UTF-8 text trimesh guesses
    an encoding through a module that is none of its own dependencies, and reports that
    module missing). A binary STL is an 80-byte header, the triangle count n (uint32,
    little-endian) and 50 bytes per triangle, 84 + 50 n bytes in all; an ASCII STL is text
    starting with ``solid``; an OBJ is text."""
    if fmt == "obj":
        text_of(path, "OBJ mesh")
        return
    if not os.path.isfile(path):
        raise InputError(f"hull mesh {path} " + ("is a folder" if os.path.isdir(path) else "not found"))
    size = os.path.getsize(path)
    with open(path, "rb") as fh:
        head = fh.read(84)
    n = int.from_bytes(head[80:84], "little") if size >= 84 else 0
    if size >= 84 and size == 84 + 50 * n:
        return
    if head.lstrip()[:5].lower() == b"solid":
        text_of(path, "ASCII STL mesh (a file starting with 'solid')")
        return
    binary = (f"as a binary STL its header counts {n} triangles, which take 84 + 50 x {n} = {84 + 50 * n} bytes, "
              f"but the file has {size} (cut short, or not an STL)" if size >= 84 else
              f"a binary STL has at least 84 bytes (header and triangle count), the file {size}")
    raise InputError(f"hull mesh {path} is not an STL file: {binary}; nor is it an ASCII STL, "
                     "text starting with 'solid'. Is it the right file, and whole?")


def _quads_to_triangles(vertices: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """Split quads (a, b, c, d) into (a, b, c), (a, c, d). A triangle written as a quad
    (a corner repeated, by index or by coordinates) is the format's way of storing a
    triangle: its degenerate half is dropped here, not reported as a mesh defect."""
    tri = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    p = vertices[tri]
    same = ((tri[:, 0] == tri[:, 1]) | (tri[:, 1] == tri[:, 2]) | (tri[:, 2] == tri[:, 0])
            | np.all(p[:, 0] == p[:, 1], axis=1) | np.all(p[:, 1] == p[:, 2], axis=1)
            | np.all(p[:, 2] == p[:, 0], axis=1))
    return tri[~same]


def _mirror(vertices, faces, axis):
    """Add the mirror image about the plane ``coordinate[axis] = 0``; reverse the
    mirrored faces so that their normals stay outward."""
    mv = vertices.copy()
    mv[:, axis] *= -1
    return np.concatenate([vertices, mv]), np.concatenate([faces, faces[:, ::-1] + len(vertices)])


def read_gdf_mesh(path):
    """Read a WAMIT low-order geometry file (``.gdf``).

    Layout: header line; ``ULEN GRAV``; ``ISX ISY``; ``NPAN``; then 4 x 3 coordinates per
    panel in free format (WAMIT allows them spread over lines). ISX = 1: the body is
    symmetric about x = 0 and only x >= 0 (or one half) is given; ISY = 1: symmetric about
    y = 0. Panels are mirrored accordingly. Returns ``(vertices, faces)`` with unshared
    vertices (Hull merges them).
    """
    lines = text_of(path, "GDF mesh").splitlines()
    if len(lines) < 4:
        raise InputError(f"{path}: too short for a GDF file")
    try:
        isx, isy = (int(float(s)) for s in lines[2].split()[:2])
        npan = int(lines[3].split()[0])
        numbers = np.array(" ".join(lines[4:]).replace(",", " ").split(), dtype=float)
    except (ValueError, IndexError) as exc:
        raise InputError(f"{path}: malformed GDF header or panel data ({exc})") from exc
    if numbers.size < 12 * npan:
        raise InputError(f"{path}: NPAN = {npan} needs {12 * npan} coordinates, found {numbers.size}")
    vertices = numbers[: 12 * npan].reshape(npan * 4, 3)
    quads = np.arange(npan * 4).reshape(npan, 4)
    faces = _quads_to_triangles(vertices, quads)
    if isx:
        vertices, faces = _mirror(vertices, faces, 0)
    if isy:
        vertices, faces = _mirror(vertices, faces, 1)
    return vertices, faces


def write_gdf_mesh(path, vertices, faces, ulen=1.0, grav=9.80665, header="lossofload hull"):
    """Write triangles as a WAMIT ``.gdf`` (each triangle as a quad with a repeated last
    corner), ISX = ISY = 0."""
    v, f = np.asarray(vertices, float), np.asarray(faces)
    with open(path, "w") as fh:
        fh.write(f"{header}\n{ulen:g} {grav:g}\n0 0\n{len(f)}\n")
        for tri in f:
            for k in (0, 1, 2, 2):
                fh.write("{:.12g} {:.12g} {:.12g}\n".format(*v[tri[k]]))


def read_nemoh_mesh(path):
    """Read a Nemoh mesh file (the solver's ``.dat`` format).

    Layout: ``2 ISYM``; node lines ``index x y z`` ended by a line starting with ``0``;
    panel lines ``i j k l`` (1-based node indices, triangles repeat a node) ended by a line
    ``0 0 0 0``. ISYM = 1: symmetric about y = 0, the other half is mirrored.
    """
    rows = [ln.split() for ln in text_of(path, "Nemoh mesh").splitlines() if ln.strip()]
    try:
        isym = int(rows[0][1]) if len(rows[0]) > 1 else 0
        i = 1
        nodes = []
        while int(float(rows[i][0])) != 0:
            nodes.append([float(x) for x in rows[i][1:4]])
            i += 1
        i += 1
        panels = []
        while i < len(rows) and int(rows[i][0]) != 0:
            panels.append([int(x) for x in rows[i][:4]])
            i += 1
    except (ValueError, IndexError) as exc:
        raise InputError(f"{path}: malformed Nemoh mesh ({exc})") from exc
    vertices = np.array(nodes, float)
    quads = np.array(panels, np.int64) - 1
    if quads.min() < 0 or quads.max() >= len(vertices):
        raise InputError(f"{path}: panel refers to node outside 1..{len(vertices)}")
    faces = _quads_to_triangles(vertices, quads)
    if isym:
        vertices, faces = _mirror(vertices, faces, 1)
    return vertices, faces


def write_nemoh_mesh(path, vertices, faces):
    """Write triangles as a Nemoh mesh file (ISYM = 0, triangles as quads with a repeated
    last node)."""
    v, f = np.asarray(vertices, float), np.asarray(faces)
    with open(path, "w") as fh:
        fh.write("2 0\n")
        for k, p in enumerate(v, 1):
            fh.write(f"{k} {p[0]:.12g} {p[1]:.12g} {p[2]:.12g}\n")
        fh.write("0 0. 0. 0.\n")
        for tri in f + 1:
            fh.write(f"{tri[0]} {tri[1]} {tri[2]} {tri[2]}\n")
        fh.write("0 0 0 0\n")
