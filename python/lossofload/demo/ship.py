"""The demo heavy-lift ship: a synthetic hull with the particulars of the seed's test case.

The dissertation's ship (Hatecke 2016, Chapter 3; docs/model.md, "Test case") is not public;
its main particulars are. This module builds a parametric hull with those particulars
and loads the data made from it that ship with the package (``lossofload/demo/data/``,
described in its README):

* ``demo_hull()``: the hull mesh (:class:`~lossofload.hydrostatics.Hull`), from the committed
  mesh file;
* ``demo_table()``: its hydrostatic table
  (:class:`~lossofload.hydrostatics.HydrostaticTable`), full circle of heel;
* ``demo_hydrodata()``: Capytaine radiation data, 6 DOF, deep water, with A_inf
  (:class:`~lossofload.radiation.HydroData`);
* ``demo_excitation()``: the same with the first-order wave excitation at eight headings;
* ``demo_radiation(order=14)``: the passive state-space radiation model
  (:func:`~lossofload.radiation.fit_radiation`), shipped for order 14 (other orders are
  fitted at the first call, a few seconds).

Hull coordinates (docs/conventions.md): x forward from the aft perpendicular (AP), y
from the centre line to port, z up from the base line (BL), metres. The **reference
point** of the hull, of the table and of the radiation data is midship on the centre
line at the design waterline, ``REFERENCE_POINT = (Lpp / 2, 0, 9.00)``. Move the
radiation data to the ship COG with ``demo_hydrodata().transferred(cog)`` (``cog`` in
hull coordinates).

The hull (``make_demo_hull``)
-----------------------------
* Lpp 149.38 m, beam 27.50 m, depth 16.70 m, design draught 9.00 m.
* Sections: a flat bottom, a bilge, straight sides, a flat deck. In the parallel
  midbody the bilge is a circle of radius 2.5 m and the sides are vertical. Towards
  the ends the bilge becomes an ellipse whose horizontal semi-axis grows to 0.9 of the
  local half-breadth and whose vertical one grows to 5 m above the design waterline,
  so the end sections are fine U-sections below the waterline; the bow sides flare
  out above the bilge (deck edge within the beam).
* Waterlines: parallel midbody from x = 47.34 to 77.34 m (the pontoon's length); the
  half-breadth falls as ``1 - (1 - s) u**p`` over the entrance (to a stem of half-
  breadth 0.02 B/2) and over the run (to a transom of half-breadth 0.5 B/2), ``u``
  running from 0 at the end of the midbody to 1 at the end of the ship, the fullness
  exponent ``p`` the same fore and aft (p > 1: no knuckle at the shoulders).
* Profile: vertical stem at the forward perpendicular with a forefoot rounded up over
  the last 12 m; aft the bottom rises as a parabola from x = 45 m, crosses the design
  waterline at the AP and ends in a transom 4 m aft of the AP, 1.7 m above the design
  waterline (dry in the design condition).
* The fullness exponent ``p`` is solved (brentq on the exact hydrostatics of the mesh,
  ``solve_fullness``) so that hull and pontoon displace 23,300 t at 9.00 m in sea water
  of 1025 kg/m^3; p = 1.2224, Cb of the hull alone 0.568 (0.615 with the pontoon).

The stability pontoon
---------------------
A box fixed to the starboard side shell of the parallel midbody: 30 m long
(x = 47.34 .. 77.34 m, centred at 62.34 m between the two crane tips at x = 56.02 and
68.66 m), 11.5 m wide (y = -13.75 .. -25.25 m), from 4.0 m above the base line to the
deck (16.7 m): 5 m immersed at the design draught, 345 m^2 of waterplane.

Why: the cranes swing to port with the 1,200 t load 31.22 m off the centre line;
counter-ballast on starboard keeps the ship upright. The pontoon on that side puts
waterplane far from the centre line (its centroid 19.5 m off), which raises the
transverse metacentre by about 5 m: the hull alone, a fine hull of Cb 0.57, has a
slightly negative GM at the test case's KG of 11.61 m (the dissertation calls the
pontoon *necessary*), with the pontoon GM is 4.48 m (free trim; the dissertation's
4.49 m; the width was chosen for that, the other dimensions as a plausible pontoon:
as long as the crane pair's span, deep enough to stay immersed to about 11 deg of
heel towards the load, up to the deck so that it keeps adding buoyancy when the ship
rolls away from the load). Longitudinally off the hull's centre of flotation, it
rotates the waterplane's principal axes, so heel and trim couple (the dissertation's
"free trim" GM).
"""
from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path

import numpy as np

from ..constants import RHO_SEAWATER as RHO  # sea water
from ..errors import InputError
from ..hydrostatics.hull import Hull, MeshRepairWarning

__all__ = ["DemoShipParameters", "LPP", "BEAM", "DEPTH", "DRAUGHT", "DISPLACEMENT", "RHO",
           "REFERENCE_POINT", "Resolution", "make_demo_hull", "solve_fullness", "demo_hull",
           "demo_parameters", "demo_table", "demo_hydrodata", "demo_excitation", "demo_radiation", "data_path"]

LPP = 149.38  # m, length between perpendiculars
BEAM = 27.50  # m
DEPTH = 16.70  # m
DRAUGHT = 9.00  # m, design draught
DISPLACEMENT = 23.3e6  # kg, ship with the 1200 t load (Table 3.3)

REFERENCE_POINT = (LPP / 2, 0.0, DRAUGHT)  # midship, centre line, design waterline

MESH_FILE = "demo_ship_hull.npz"
TABLE_FILE = "demo_ship_hydrostatics.nc"
BEM_FILE = "demo_ship_bem.nc"
EXCITATION_FILE = "demo_ship_excitation.nc"
# the order-14 fit of BEM_FILE, shipped so that nothing is fitted at run time
# (scripts/make_demo_radiation.py; used when its data key matches, see demo_radiation)
RADIATION_FILE = "demo_ship_radiation.npz"
RADIATION_ORDER = 14


@dataclass(frozen=True)
class DemoShipParameters:
    """Shape parameters of the demo hull [m unless stated]; defaults are the demo ship
    (``fullness`` as solved by ``solve_fullness``, see the committed data)."""

    lpp: float = LPP
    beam: float = BEAM
    depth: float = DEPTH
    draught: float = DRAUGHT
    fullness: float = 1.2223845024287243  # exponent p of the waterline ends (solve_fullness)
    midbody_aft: float = 47.34          # start of the parallel midbody, from AP
    midbody_fore: float = 77.34         # end of the parallel midbody
    bilge_radius: float = 2.5           # in the parallel midbody
    bilge_growth: float = 0.3           # exponent of the bilge growth towards the ends
    bilge_height_margin: float = 5.0    # end sections: bilge top this far above the DWL
    stem_breadth: float = 0.02          # half-breadth at the stem / (B/2)
    forefoot_length: float = 12.0       # the keel rises over the last forefoot_length
    forefoot_rise: float = 4.0          # ... to this height at the stem
    bow_flare: float = 0.25             # side slope dy/dz above the bilge at the stem
    run_start: float = 45.0             # the bottom starts to rise aft of this x
    transom_x: float = -4.0             # transom position (aft of AP)
    transom_breadth: float = 0.50       # transom half-breadth / (B/2)
    pontoon: tuple = (47.34, 77.34, 11.5, 4.0, 16.7)  # x0, x1, width, z0, z1; None: no pontoon

    # -- shape functions of x ---------------------------------------------------
    def half_breadth(self, x):
        """Half-breadth of the section at the top of the bilge [m]."""
        x = np.asarray(x, float)
        b = np.full_like(x, self.beam / 2)
        p = self.fullness
        fore = x > self.midbody_fore
        u = (x[fore] - self.midbody_fore) / (self.lpp - self.midbody_fore)
        b[fore] *= 1 - (1 - self.stem_breadth) * u ** p
        aft = x < self.midbody_aft
        u = (self.midbody_aft - x[aft]) / (self.midbody_aft - self.transom_x)
        b[aft] *= 1 - (1 - self.transom_breadth) * u ** p
        return b

    def keel_height(self, x):
        """Height of the bottom (keel line) above BL [m]."""
        x = np.asarray(x, float)
        z = np.zeros_like(x)
        aft = x < self.run_start
        # parabola through (run_start, 0) tangent to the base line and (0, draught): the
        # bottom leaves the design waterline at the AP
        z[aft] = self.draught * ((self.run_start - x[aft]) / self.run_start) ** 2
        x_ff = self.lpp - self.forefoot_length
        fore = x > x_ff
        z[fore] = self.forefoot_rise * ((x[fore] - x_ff) / self.forefoot_length) ** 2
        return z

    def _end_coordinate(self, x):
        """0 in the parallel midbody, rising linearly to 1 at the stem and the transom."""
        x = np.asarray(x, float)
        w = np.zeros_like(x)
        fore = x > self.midbody_fore
        w[fore] = (x[fore] - self.midbody_fore) / (self.lpp - self.midbody_fore)
        aft = x < self.midbody_aft
        w[aft] = (self.midbody_aft - x[aft]) / (self.midbody_aft - self.transom_x)
        return w

    def bilge(self, x):
        """Bilge semi-axes (horizontal, vertical) [m]: a circle of ``bilge_radius`` in the
        midbody; towards the ends the horizontal one grows to 0.9 of the half-breadth and
        the vertical one to the height of the design waterline above the keel plus
        ``bilge_height_margin`` (so the end sections are half-ellipses below the
        waterline, U-shaped, fine), linear in the end coordinate."""
        x = np.asarray(x, float)
        b, zk = self.half_breadth(x), self.keel_height(x)
        w = self._end_coordinate(x)
        r0 = self.bilge_radius
        ry = r0 + (0.9 * b - r0) * w ** self.bilge_growth
        rz_end = np.maximum(self.draught + self.bilge_height_margin - zk, r0)
        rz = r0 + (rz_end - r0) * w ** self.bilge_growth
        ry = np.minimum(ry, 0.9 * b)
        rz = np.minimum(rz, self.depth - zk - 0.5)
        return ry, rz

    def flare(self, x):
        """Side slope dy/dz above the bilge (bow flare), limited so that the deck edge
        stays within the beam."""
        x = np.asarray(x, float)
        f = np.zeros_like(x)
        fore = x > self.midbody_fore
        u = (x[fore] - self.midbody_fore) / (self.lpp - self.midbody_fore)
        f[fore] = self.bow_flare * u
        zs = self.keel_height(x) + self.bilge(x)[1]
        room = (self.beam / 2 - self.half_breadth(x)) / np.maximum(self.depth - zs, 1e-9)
        return np.minimum(f, room)


@dataclass(frozen=True)
class Resolution:
    """Mesh resolution: station spacing [m] in the midbody and at the ends, and the
    number of segments of each part of the half-section."""

    dx_mid: float = 3.0
    dx_end: float = 1.5
    n_bottom: int = 5
    n_bilge: int = 6
    dz_side: float = 1.0
    n_deck: int = 5
    n_pontoon_y: int = 3


def _intervals(breaks, spacing):
    """Nodes on [breaks[0], breaks[-1]] containing every break, spacing about ``spacing``
    (a function of the interval's midpoint)."""
    out = [breaks[0]]
    for a, b in zip(breaks[:-1], breaks[1:]):
        n = max(1, int(math.ceil((b - a) / spacing(0.5 * (a + b)) - 1e-9)))
        out.extend(np.linspace(a, b, n + 1)[1:])
    return np.array(out)


def _side_levels(p: DemoShipParameters, res: Resolution):
    """z nodes of the vertical side in the midbody, from the top of the bilge to the deck,
    with the pontoon's bottom and top and the design waterline among them."""
    zs = p.bilge_radius
    breaks = [zs, p.draught, p.depth]
    if p.pontoon is not None:
        breaks += [p.pontoon[3], p.pontoon[4]]
    breaks = sorted(set(round(b, 9) for b in breaks))
    return _intervals(breaks, lambda _: res.dz_side)


def _grid_faces(n_u, n_w, base, flip=False, closed_w=False):
    """Triangles of a structured (n_u x n_w) grid of vertex indices base + u * n_w + w,
    quad (a, b, c, d) = ((u, w), (u+1, w), (u+1, w+1), (u, w+1)) split along a-c."""
    w_next = n_w if closed_w else n_w - 1
    u, w = np.meshgrid(np.arange(n_u - 1), np.arange(w_next), indexing="ij")
    u, w = u.ravel(), w.ravel()
    w1 = (w + 1) % n_w
    a, b = base + u * n_w + w, base + (u + 1) * n_w + w
    c, d = base + (u + 1) * n_w + w1, base + u * n_w + w1
    f = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return f[:, ::-1] if flip else f


def make_demo_hull(params: DemoShipParameters | None = None, resolution: Resolution | None = None,
                   *, name: str = "demo heavy-lift ship") -> Hull:
    """Build the demo hull mesh from its parameters (hull coordinates, see module doc)."""
    p = params or DemoShipParameters()
    res = resolution or Resolution()
    # stations: every shape break is a node; finer at the ends
    breaks = [p.transom_x, 0.0, p.run_start, p.midbody_aft, p.midbody_fore,
              p.lpp - p.forefoot_length, p.lpp]
    if p.pontoon is not None:
        x0, x1, width, z0, z1 = p.pontoon
        if not (p.midbody_aft <= x0 < x1 <= p.midbody_fore):
            raise InputError(f"the pontoon (x = {x0}..{x1} m) must lie in the parallel midbody "
                             f"({p.midbody_aft}..{p.midbody_fore} m)")
        breaks += [x0, x1]
    if not p.run_start <= p.midbody_aft:
        raise InputError("run_start must not lie in the parallel midbody")
    breaks = sorted(set(round(b, 9) for b in breaks))
    xs = _intervals(breaks, lambda x: res.dx_mid if p.midbody_aft <= x <= p.midbody_fore else res.dx_end)

    side_mid = _side_levels(p, res)  # (n_side + 1) z nodes, midbody
    t_side = (side_mid - side_mid[0]) / (side_mid[-1] - side_mid[0])
    b, zk, fl = p.half_breadth(xs), p.keel_height(xs), p.flare(xs)
    ry, rz = p.bilge(xs)
    # starboard half-section from the keel (y = 0) to the deck centre, then mirrored:
    # bottom (y = 0 .. b - r), bilge arc, side, deck (y = edge .. 0)
    sections = []
    tb = np.linspace(0.0, 1.0, res.n_bottom + 1)[:-1]
    ta = np.linspace(0.0, 0.5 * np.pi, res.n_bilge + 1)[:-1]
    td = np.linspace(1.0, 0.0, res.n_deck + 1)[1:-1]
    for bi, zi, ryi, rzi, fi in zip(b, zk, ry, rz, fl):
        y_bot, z_bot = (bi - ryi) * tb, np.full(tb.shape, zi)
        y_arc, z_arc = bi - ryi + ryi * np.sin(ta), zi + rzi - rzi * np.cos(ta)
        zs = zi + rzi
        z_side = zs + t_side * (p.depth - zs)
        y_side = bi + fi * (z_side - zs)
        y_deck, z_deck = y_side[-1] * td, np.full(td.shape, p.depth)
        y = np.concatenate([y_bot, y_arc, y_side, y_deck])
        z = np.concatenate([z_bot, z_arc, z_side, z_deck])
        # starboard is y < 0; loop: keel -> starboard -> deck centre -> port -> keel
        ring = np.concatenate([np.stack([-y, z], 1), [[0.0, p.depth]], np.stack([y, z], 1)[::-1][:-1]])
        sections.append(ring)
    ring_n = len(sections[0])
    verts = np.concatenate([np.column_stack([np.full(ring_n, x), s[:, 0], s[:, 1]]) for x, s in zip(xs, sections)])
    # consecutive rings joined by quads: every face agrees with its neighbours; whether
    # they point out is settled below by the signed volume
    faces = _grid_faces(len(xs), ring_n, 0, closed_w=True)
    # end caps: fans from the section centroid
    caps: list[np.ndarray] = []
    extra: list[np.ndarray] = []
    for k in (0, len(xs) - 1):
        c = len(verts) + len(extra)
        extra.append(np.array([xs[k], 0.0, sections[k][:, 1].mean()]))
        i = k * ring_n + np.arange(ring_n)
        j = k * ring_n + (np.arange(ring_n) + 1) % ring_n
        caps.append(np.stack([np.full(ring_n, c), i, j], 1))
    verts = np.concatenate([verts, np.array(extra)])
    faces = np.concatenate([faces] + caps)
    # orient: flip the whole hull if the signed volume is negative (a consistent ring
    # orientation makes every face agree; Hull would flip it too, with a warning)
    tri = verts[faces]
    if np.einsum("ij,ij->", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])) < 0:
        faces = faces[:, ::-1]
    # caps: make them agree with the hull (their fan direction was a guess)
    for k, sign in ((0, -1), (1, +1)):
        sl = slice(len(faces) - (2 - k) * ring_n, len(faces) - (1 - k) * ring_n)
        t = verts[faces[sl]]
        nx = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])[:, 0]
        if np.sum(nx) * sign < 0:
            faces[sl] = faces[sl][:, ::-1]

    if p.pontoon is not None:
        verts, faces = _attach_pontoon(p, res, xs, side_mid, ring_n, verts, faces)
    with warnings.catch_warnings():
        warnings.simplefilter("error", MeshRepairWarning)  # anything but a merge is a bug here
        hull = Hull(verts, faces, (p.lpp / 2, 0.0, p.draught), quiet_merge=True, name=name)
    return hull


def _attach_pontoon(p, res, xs, side_mid, ring_n, verts, faces):
    """Replace the starboard side faces of the contact rectangle by the other five faces
    of the pontoon box, sharing the hull's vertices on the rectangle's border."""
    x0, x1, width, z0, z1 = p.pontoon
    ix = np.flatnonzero((xs >= x0 - 1e-9) & (xs <= x1 + 1e-9))
    px = xs[ix]
    pz = side_mid[(side_mid >= z0 - 1e-9) & (side_mid <= z1 + 1e-9)]
    # remove hull faces lying in the plane y = -B/2 inside the rectangle
    t = verts[faces]
    c = t.mean(1)
    inside = (np.all(np.abs(t[:, :, 1] + p.beam / 2) < 1e-9, axis=1)
              & (c[:, 0] > x0) & (c[:, 0] < x1) & (c[:, 2] > z0) & (c[:, 2] < z1))
    n_removed = int(inside.sum())
    expected = 2 * (len(px) - 1) * (len(pz) - 1)
    if n_removed != expected:
        raise RuntimeError(f"pontoon contact: removed {n_removed} side faces, expected {expected}")
    faces = faces[~inside]
    yb = -p.beam / 2 - np.linspace(0.0, width, res.n_pontoon_y + 1)  # inner -> outer
    new_v, new_f = [], []
    base = len(verts)

    def grid(points, outward):
        nonlocal base
        nu, nw = points.shape[:2]
        f = _grid_faces(nu, nw, base)
        q = points.reshape(-1, 3)
        tt = q[f - base]
        n = np.cross(tt[:, 1] - tt[:, 0], tt[:, 2] - tt[:, 0])
        if np.sum(n @ np.asarray(outward, float)) < 0:
            f = f[:, ::-1]
        new_v.append(q)
        new_f.append(f)
        base += len(q)

    X, Y = np.meshgrid(px, yb, indexing="ij")
    grid(np.stack([X, Y, np.full(X.shape, z1)], -1), (0, 0, 1))    # top
    grid(np.stack([X, Y, np.full(X.shape, z0)], -1), (0, 0, -1))   # bottom
    X, Z = np.meshgrid(px, pz, indexing="ij")
    grid(np.stack([X, np.full(X.shape, yb[-1]), Z], -1), (0, -1, 0))  # outer side
    Y, Z = np.meshgrid(yb, pz, indexing="ij")
    grid(np.stack([np.full(Y.shape, x0), Y, Z], -1), (-1, 0, 0))   # aft end
    grid(np.stack([np.full(Y.shape, x1), Y, Z], -1), (1, 0, 0))    # fore end
    return np.concatenate([verts] + new_v), np.concatenate([faces] + new_f)


def solve_fullness(params: DemoShipParameters | None = None, resolution: Resolution | None = None, *,
                   displacement: float = DISPLACEMENT, rho: float = RHO, bracket=(0.8, 8.0),
                   xtol: float = 1e-6) -> DemoShipParameters:
    """The parameters with ``fullness`` such that the hull (with pontoon) displaces
    ``displacement`` [kg] upright at the design draught in water of density ``rho``
    (brentq on the exact hydrostatics of the mesh)."""
    from scipy.optimize import brentq

    from ..hydrostatics.exact import hydrostatics

    p0 = params or DemoShipParameters()
    target = displacement / rho

    def excess(fullness):
        hull = make_demo_hull(replace(p0, fullness=fullness), resolution)
        z = p0.draught - hull.reference_point[2]  # design waterline relative to the ref. point
        return float(hydrostatics(hull, -z).volume) - target

    return replace(p0, fullness=brentq(excess, *bracket, xtol=xtol))


# ---------------------------------------------------------------------- package data
def data_path(name: str):
    """A file of the package data directory (``importlib.resources`` traversable)."""
    return resources.files("lossofload.demo") / "data" / name


@functools.cache
def demo_hull() -> Hull:
    """The demo hull, from the committed mesh (``data/demo_ship_hull.npz``)."""
    with resources.as_file(data_path(MESH_FILE)) as path, np.load(path) as z:
        return Hull(z["vertices"], z["faces"], z["reference_point"], name=str(z["name"]))


def demo_parameters() -> DemoShipParameters:
    """The shape parameters the committed mesh was made with."""
    with resources.as_file(data_path(MESH_FILE)) as path, np.load(path) as z:
        return replace(DemoShipParameters(), fullness=float(z["fullness"]))


#: the name of the demo table's entry in the user's cache (lossofload._cache)
TABLE_CACHE = "demo_table"


def table_cache_key() -> str:
    """What the demo table's node derivatives depend on: the SHA-256 of the table file's
    bytes and of the code that computes them (lossofload/hydrostatics/table.py)."""
    from .. import _cache
    from ..hydrostatics import table as table_module

    return _cache.key_of(data_path(TABLE_FILE).read_bytes(), Path(table_module.__file__).read_bytes())


def _table_from_file():
    """The demo table from the committed node values, the spline's node derivatives computed."""
    from ..hydrostatics.table import HydrostaticTable
    from ..io.netcdf3 import read_netcdf3

    with resources.as_file(data_path(TABLE_FILE)) as path:
        ds = read_netcdf3(path)
    potential = ds["potential"].transpose("z", "heel", "trim").values if "potential" in ds else None
    return HydrostaticTable(ds["z"].values, ds["heel"].values, ds["trim"].values,
                            ds["wrench"].transpose("z", "heel", "trim", "component").values,
                            reference_point=np.asarray(ds.attrs["reference_point"], float),
                            rho=float(ds.attrs["rho"]), g=float(ds.attrs["g"]), potential=potential,
                            attrs={"hull": str(ds.attrs.get("hull", "")),
                                   "hull_faces": int(ds.attrs.get("hull_faces", 0))})


@functools.cache
def _table():
    from .. import _cache
    from ..hydrostatics.table import HydrostaticTable

    key = table_cache_key()
    a = _cache.load(TABLE_CACHE, key)
    if a is None:
        table = _table_from_file()
        _cache.store(TABLE_CACHE, key, {
            "z": table.z, "heel": table.heel, "trim": table.trim, "wrench": table.wrench, "hermite": table.hermite,
            "potential": table.potential, "potential_hermite": table.potential_hermite,
            "reference_point": table.reference_point, "rho_g": np.array([table.rho, table.g]),
            "hull": np.array(table.attrs["hull"]), "hull_faces": np.array(table.attrs["hull_faces"])})
        return table
    return HydrostaticTable(a["z"], a["heel"], a["trim"], a["wrench"], reference_point=a["reference_point"],
                            rho=float(a["rho_g"][0]), g=float(a["rho_g"][1]), hermite=a["hermite"],
                            potential=a["potential"], potential_hermite=a["potential_hermite"],
                            attrs={"hull": str(a["hull"]), "hull_faces": int(a["hull_faces"])})


def demo_table():
    """The hydrostatic table of the demo hull (sea water, 1025 kg/m^3), with its potential,
    from the committed node values; the spline's node derivatives are computed at the
    first load and kept in the user's cache (lossofload._cache), keyed by the SHA-256 of
    the table file and of the code that computes them (``table_cache_key``). Grid and
    measured accuracy: ``data/README.md``."""
    return _table()


def _read_bem(name: str, source: str):
    """A Capytaine file of the package data, about the reference point in hull coordinates."""
    from ..io.bem import read_capytaine
    from ..io.netcdf3 import read_netcdf3

    with resources.as_file(data_path(name)) as path:
        ds = read_netcdf3(path)
    # Capytaine's frame has z = 0 on the design waterline: the reference point (the
    # rotation centre) is given in hull coordinates (z from BL) like every other point of
    # the demo ship; x and y are the hull's, so the excitation's phase, that of the wave at
    # (0, 0) of the mesh, is moved from the AP to the reference point
    centre = np.asarray(ds.attrs["rotation_center"], float) + np.array([0.0, 0.0, float(ds.attrs["mesh_z_shift"])])
    ds.attrs["source"] = source
    return read_capytaine(ds, reference_point=centre)


@functools.cache
def _hydrodata():
    return _read_bem(BEM_FILE, "demo ship (Capytaine)")


def demo_hydrodata():
    """Capytaine radiation data of the demo ship at its design draught: 6 DOF, deep water,
    sea water, about ``REFERENCE_POINT`` (in hull coordinates), with A_inf."""
    return _hydrodata()


@functools.cache
def _excitation():
    return _read_bem(EXCITATION_FILE, "demo ship excitation (Capytaine)")


def demo_excitation():
    """Capytaine radiation and first-order wave excitation of the demo ship at its design
    draught (``data/demo_ship_excitation.nc``): 6 DOF, deep water, sea water, about
    ``REFERENCE_POINT`` (in hull coordinates), with A_inf; the excitation (``excitation``,
    package convention: the phase that of the wave at the reference point's plan position)
    at the headings 0, 45, .., 315 deg (``headings`` [rad], the direction the waves travel
    to: 0 forward, waves from astern; pi/2 towards port, waves from starboard) and the
    frequencies of `demo_hydrodata`, whose radiation the same solve repeats. Cached."""
    return _excitation()


def radiation_data_key(order: int) -> str:
    """What the shipped fit depends on: the SHA-256 of the BEM file's bytes and the order."""
    import hashlib

    return hashlib.sha256(data_path(BEM_FILE).read_bytes() + f"|order={int(order)}".encode()).hexdigest()


@functools.cache
def _radiation(order: int):
    from ..radiation.model import load_model

    if order == RADIATION_ORDER:
        with resources.as_file(data_path(RADIATION_FILE)) as path:
            if path.exists():
                model, extra = load_model(path)
                if extra.get("data_key") == radiation_data_key(order):
                    return model
    from ..radiation.fit import fit_radiation  # only when there is something to fit

    return fit_radiation(demo_hydrodata(), order=order)


def demo_radiation(order: int = 14):
    """The passive state-space radiation model of the demo ship (order ``order`` per
    element, Prony refined in the frequency domain), cached. Order 14 is shipped
    (``data/demo_ship_radiation.npz``, made by ``scripts/make_demo_radiation.py``) and
    loaded when its data key (hash of the BEM file and the order) matches; any other
    order is fitted to ``demo_hydrodata()`` at the first call (a few seconds)."""
    return _radiation(int(order))
