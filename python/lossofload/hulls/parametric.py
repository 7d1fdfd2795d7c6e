"""Parametric heavy-lift hulls from main particulars.

`HullParticulars` (Lpp, beam, depth, draught, block coefficient or fullness, bilge radius,
an optional stability pontoon) makes the shape parameters (`HullShape`) of one generator,
`make_hull`, the one the demo ship is built with (lossofload.demo.ship describes the demo
hull and why its pontoon). ``HullParticulars.demo()`` is the demo ship; its hull is the
demo hull.

The shape
---------
Sections: a flat bottom, a bilge, straight sides, a flat deck. In the parallel midbody
the bilge is a circle of ``bilge_radius`` and the sides are vertical; towards the ends
the bilge becomes an ellipse whose horizontal semi-axis grows to 0.9 of the local
half-breadth and whose vertical one to ``bilge_height_margin`` above the design
waterline (fine U-sections at the ends); the bow sides flare out above the bilge (deck
edge within the beam). Waterlines: the half-breadth falls as ``1 - (1 - s) u**p`` over
the entrance (to a stem of half-breadth ``stem_breadth`` B/2) and over the run (to a
transom of half-breadth ``transom_breadth`` B/2), ``u`` from 0 at the end of the
midbody to 1 at the end of the ship, the fullness exponent ``p`` the same fore and aft.
Profile: a vertical stem at the FP with the forefoot rounded up over
``forefoot_length``; aft the bottom rises as a parabola from ``run_start``, crosses the
design waterline at the AP and ends in a transom aft of the AP (``transom_x`` < 0),
above the design waterline. The pontoon is a box on the starboard side shell of the
parallel midbody, from ``z_bottom`` to ``z_top``.

From particulars to shape
-------------------------
The demo's proportions: every length along the ship is the demo's times Lpp / 149.38 m
(midbody 47.34 .. 77.34 m unless ``midbody`` is given, run start 45 m, transom 4 m aft
of the AP, forefoot 12 m), the forefoot's rise the demo's 4 m times T / 9.00 m, the end
bilge's top the demo's 5 m above the waterline times the freeboard over the demo's
7.70 m, the deck clearance of the bilge the demo's 0.5 m times D / 16.70 m; the
dimensionless shape numbers are the demo's. So the demo's particulars give the demo's
shape bit for bit, and a ship of the demo's proportions is the demo scaled.

The block coefficient ``Cb`` is that of everything below the design waterline, the
pontoon included: displaced volume / (Lpp B T). Given ``Cb``, the fullness exponent is
solved for it (brentq on the exact hydrostatics of the hydrostatic-resolution mesh,
``xtol`` 1e-6 in ``p``), within what the generator can make (``p`` in 0.8 .. 8).

Froude scaling: ``particulars.scaled(lam)`` has every length times ``lam``; its meshes
are the original's vertices times ``lam`` exactly (the original's mesh is made and
scaled), so the displaced volume is ``lam**3`` times, areas ``lam**2`` times, and a
scaled ship's hydrodynamics are exactly Froude-scaled.

Meshes: ``hull()`` at the hydrostatic resolution (the demo's: stations every 3 m in the
midbody, 1.5 m at the ends, for Lpp 149.38 m; proportional to Lpp), ``bem_hull()`` at a
BEM resolution whose panel size follows the ship's size (default ``Lpp / 33.2``, 4.5 m
for the demo; `Resolution.for_panel_size`).
"""
from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass, field, replace

import numpy as np

from .._validate import finite_number
from ..errors import InputError
from ..hydrostatics.hull import Hull, MeshRepairWarning

__all__ = ["HullParticulars", "Pontoon", "HullShape", "Resolution", "make_hull", "solve_fullness",
           "displaced_volume"]


@dataclass(frozen=True)
class HullShape:
    """Shape parameters of the parametric hull [m unless stated] (the module's docstring
    describes the shape); the defaults are the demo ship's (lossofload.demo.ship, whose
    ``DemoShipParameters`` this is; ``fullness`` as solved by ``solve_fullness``).
    `HullParticulars` makes them from a ship's main particulars."""

    lpp: float = 149.38  # m, length between perpendiculars
    beam: float = 27.50
    depth: float = 16.70
    draught: float = 9.00  # design draught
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
    pontoon: tuple | None = (47.34, 77.34, 11.5, 4.0, 16.7)  # x0, x1, width, z0, z1; None: no pontoon
    deck_clearance: float = 0.5         # the bilge's top stays this far below the deck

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
        rz = np.minimum(rz, self.depth - zk - self.deck_clearance)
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

    def scaled(self, lam: float) -> Resolution:
        """The spacings times ``lam``, the counts kept: the same mesh on a ship ``lam`` times
        as large."""
        return replace(self, dx_mid=self.dx_mid * lam, dx_end=self.dx_end * lam, dz_side=self.dz_side * lam)

    @classmethod
    def for_panel_size(cls, panel_size: float, lpp: float) -> Resolution:
        """The BEM resolution of panels about ``panel_size`` [m] on a ship of ``lpp``: the
        demo's BEM mesh (stations every 4.5 m in the midbody and 3 m at the ends, sides
        every 1.5 m, 4 bottom, 4 bilge, 2 deck and 4 pontoon-width segments a section, for
        Lpp 149.38 m) scaled to ``lpp``, its spacings times ``q = default / panel_size``
        fewer, its counts times ``q`` rounded (at least 1), where the default is
        ``default_panel_size(lpp)`` (so the default panel size gives the demo's mesh scaled)."""
        default = 4.5 * (lpp / _DEMO_LPP)
        q = default / panel_size
        r = lpp / _DEMO_LPP
        return cls(dx_mid=panel_size, dx_end=3.0 * r / q, n_bottom=max(1, round(4 * q)),
                   n_bilge=max(1, round(4 * q)), dz_side=1.5 * r / q, n_deck=max(1, round(2 * q)),
                   n_pontoon_y=max(1, round(4 * q)))


def _intervals(breaks, spacing):
    """Nodes on [breaks[0], breaks[-1]] containing every break, spacing about ``spacing``
    (a function of the interval's midpoint)."""
    out = [breaks[0]]
    for a, b in zip(breaks[:-1], breaks[1:]):
        n = max(1, int(math.ceil((b - a) / spacing(0.5 * (a + b)) - 1e-9)))
        out.extend(np.linspace(a, b, n + 1)[1:])
    return np.array(out)


def _side_levels(p: HullShape, res: Resolution):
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


def make_hull(params: HullShape | None = None, resolution: Resolution | None = None,
              *, name: str = "demo heavy-lift ship") -> Hull:
    """The closed hull mesh of the shape ``params`` at ``resolution`` (hull coordinates:
    x forward from the AP, y to port, z up from the base line; the reference point midship
    on the centre line at the design waterline)."""
    p = params or HullShape()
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


def solve_fullness(params: HullShape, resolution: Resolution | None = None, *, volume: float,
                   bracket=(0.8, 8.0), xtol: float = 1e-6) -> HullShape:
    """The parameters with ``fullness`` such that the hull (with its pontoon) displaces
    ``volume`` [m^3] upright at the design draught (brentq on the exact hydrostatics of
    the mesh at ``resolution``)."""
    from scipy.optimize import brentq

    def excess(fullness):
        return displaced_volume(replace(params, fullness=fullness), resolution) - volume

    return replace(params, fullness=brentq(excess, *bracket, xtol=xtol))


def displaced_volume(params: HullShape, resolution: Resolution | None = None) -> float:
    """The volume [m^3] the hull of ``params`` (with its pontoon) displaces upright at the
    design draught, by exact integration of its mesh at ``resolution``."""
    from ..hydrostatics.exact import hydrostatics

    hull = make_hull(params, resolution)
    z = params.draught - hull.reference_point[2]  # design waterline relative to the ref. point
    return float(hydrostatics(hull, -z).volume)


# ---------------------------------------------------------------------- particulars
_DEMO = HullShape()
_DEMO_LPP = _DEMO.lpp
#: the fullness exponents the generator makes (p < 1 gives a knuckle at the shoulders;
#: p = 8 is a box-like entrance)
FULLNESS_RANGE = (0.8, 8.0)


def default_panel_size(lpp: float) -> float:
    """The BEM panel size [m] of a ship of ``lpp``: 4.5 m at the demo's 149.38 m (Lpp / 33.2),
    proportional to Lpp."""
    return 4.5 * (lpp / _DEMO_LPP)


def _positive(name: str, value) -> float:
    return finite_number(name, value, positive=True, units="m")


@dataclass(frozen=True)
class Pontoon:
    """A stability pontoon: a box on the starboard side shell (y < 0) of the parallel
    midbody, from ``x_aft`` to ``x_fore`` (from the AP), ``width`` outboard of the side,
    from ``z_bottom`` above the base line to ``z_top`` (None: the deck) [m]."""

    x_aft: float
    x_fore: float
    width: float
    z_bottom: float
    z_top: float | None = None

    def scaled(self, lam: float) -> Pontoon:
        return Pontoon(self.x_aft * lam, self.x_fore * lam, self.width * lam, self.z_bottom * lam,
                       None if self.z_top is None else self.z_top * lam)


@dataclass(frozen=True)
class HullParticulars:
    """A heavy-lift hull from its main particulars [m] (module docstring: the shape and
    the rules from particulars to shape).

    ``block_coefficient`` (of everything below the design waterline, the pontoon
    included) or ``fullness`` (the waterlines' exponent ``p``): exactly one.
    ``bilge_radius``: None is the demo's 2.5 m times B / 27.5 m. ``midbody``: the parallel
    midbody (x from, x to) [m from the AP]; None is the demo's proportion of Lpp. A
    ``pontoon`` must lie in the midbody."""

    lpp: float
    beam: float
    depth: float
    draught: float
    block_coefficient: float | None = None
    fullness: float | None = None
    bilge_radius: float | None = None
    pontoon: Pontoon | None = None
    midbody: tuple[float, float] | None = None
    name: str = "parametric heavy-lift ship"
    # a Froude-scaled copy: (the particulars it was scaled from, lam); its meshes are that
    # one's vertices times lam
    froude_of: tuple[HullParticulars, float] | None = field(default=None, repr=False)

    def __post_init__(self) -> None:
        for name in ("lpp", "beam", "depth", "draught"):
            object.__setattr__(self, name, _positive(name, getattr(self, name)))
        if self.draught >= self.depth:
            raise InputError(f"draught {self.draught} m must be less than the depth {self.depth} m")
        if (self.block_coefficient is None) == (self.fullness is None):
            raise InputError("give exactly one of block_coefficient= (Cb, e.g. 0.65) and fullness= (the waterlines' "
                             "exponent p)")
        if self.block_coefficient is not None:
            cb = finite_number("block_coefficient", self.block_coefficient, positive=True)
            if cb >= 1:
                raise InputError(f"block_coefficient must be below 1, got {cb}")
            object.__setattr__(self, "block_coefficient", cb)
        if self.fullness is not None:
            p = finite_number("fullness", self.fullness, positive=True)
            if not FULLNESS_RANGE[0] <= p <= FULLNESS_RANGE[1]:
                raise InputError(f"fullness must lie in {FULLNESS_RANGE[0]} .. {FULLNESS_RANGE[1]}, got {p}")
            object.__setattr__(self, "fullness", p)
        if self.bilge_radius is not None:
            r = _positive("bilge_radius", self.bilge_radius)
            if r >= self.beam / 2 or r >= self.draught:
                raise InputError(f"bilge_radius {r} m must be less than half the beam ({self.beam / 2} m) and the "
                                 f"draught ({self.draught} m)")
            object.__setattr__(self, "bilge_radius", r)
        shape = self._shape_without_fullness()  # checks the midbody and the pontoon
        keel_at_transom = shape.keel_height(np.array([shape.transom_x]))[0]
        if keel_at_transom >= self.depth - shape.deck_clearance:
            raise InputError(f"the depth {self.depth} m leaves no transom: the bottom rises to {keel_at_transom:.3g} m "
                             f"at the transom; the depth must exceed about {1.2 * self.draught:.3g} m (1.2 T)")

    @classmethod
    def demo(cls) -> HullParticulars:
        """The demo ship's particulars (lossofload.demo.ship): its hull is the demo hull."""
        from ..demo.ship import demo_parameters

        p = demo_parameters()
        assert p.pontoon is not None
        x0, x1, width, z0, z1 = p.pontoon
        return cls(p.lpp, p.beam, p.depth, p.draught, fullness=p.fullness, bilge_radius=p.bilge_radius,
                   pontoon=Pontoon(x0, x1, width, z0, z1), midbody=(p.midbody_aft, p.midbody_fore),
                   name="demo heavy-lift ship")

    def _shape_without_fullness(self) -> HullShape:
        """The shape of these particulars with the demo's fullness (module docstring)."""
        r = self.lpp / _DEMO_LPP
        aft, fore = self.midbody if self.midbody is not None else (_DEMO.midbody_aft * r, _DEMO.midbody_fore * r)
        aft, fore = float(aft), float(fore)
        if not 0 < aft < fore < self.lpp:
            raise InputError(f"midbody ({aft}, {fore}) must satisfy 0 < aft < fore < lpp = {self.lpp} m")
        pontoon = None
        if self.pontoon is not None:
            pt = self.pontoon
            top = self.depth if pt.z_top is None else float(pt.z_top)
            if not aft <= pt.x_aft < pt.x_fore <= fore:
                raise InputError(f"the pontoon (x = {pt.x_aft} .. {pt.x_fore} m) must lie in the parallel midbody "
                                 f"({aft} .. {fore} m; set midbody=)")
            _positive("pontoon width", pt.width)
            bilge = self.bilge_radius if self.bilge_radius is not None else _DEMO.bilge_radius * self.beam / _DEMO.beam
            if not bilge <= pt.z_bottom < top <= self.depth:
                raise InputError(f"the pontoon's z_bottom {pt.z_bottom} m and z_top {top} m must satisfy bilge radius "
                                 f"({bilge:.3g} m) <= z_bottom < z_top <= depth ({self.depth} m): it sits on the "
                                 "vertical side shell")
            pontoon = (float(pt.x_aft), float(pt.x_fore), float(pt.width), float(pt.z_bottom), top)
        run_start = _DEMO.run_start * r
        if run_start > aft:
            raise InputError(f"the midbody starts at {aft} m, aft of where the bottom starts to rise "
                             f"({run_start:.4g} m = 0.30 Lpp): move it forward (midbody=)")
        return replace(
            _DEMO, lpp=self.lpp, beam=self.beam, depth=self.depth, draught=self.draught,
            midbody_aft=aft, midbody_fore=fore,
            bilge_radius=self.bilge_radius if self.bilge_radius is not None else _DEMO.bilge_radius * (
                self.beam / _DEMO.beam),
            bilge_height_margin=_DEMO.bilge_height_margin * (
                (self.depth - self.draught) / (_DEMO.depth - _DEMO.draught)),
            forefoot_length=_DEMO.forefoot_length * r,
            forefoot_rise=_DEMO.forefoot_rise * (self.draught / _DEMO.draught),
            run_start=run_start, transom_x=_DEMO.transom_x * r,
            deck_clearance=_DEMO.deck_clearance * (self.depth / _DEMO.depth), pontoon=pontoon)

    def shape(self) -> HullShape:
        """The generator's parameters, the fullness solved for the block coefficient if it
        was given (cached)."""
        return _solved_shape(self)

    def resolution(self) -> Resolution:
        """The hydrostatic mesh's resolution: the demo's (`Resolution()`) times Lpp / 149.38 m."""
        return Resolution().scaled(self.lpp / _DEMO_LPP)

    def bem_resolution(self, panel_size: float | None = None) -> Resolution:
        """The BEM mesh's resolution for panels of about ``panel_size`` [m] (None:
        `default_panel_size`), `Resolution.for_panel_size`."""
        size = default_panel_size(self.lpp) if panel_size is None else _positive("panel_size", panel_size)
        return Resolution.for_panel_size(size, self.lpp)

    def hull(self, resolution: Resolution | None = None) -> Hull:
        """The closed hull mesh (hull coordinates, the reference point midship on the centre
        line at the design waterline) at ``resolution`` (None: `resolution()`)."""
        if self.froude_of is not None:
            base, lam = self.froude_of
            h = base.hull(None if resolution is None else resolution.scaled(1 / lam))
            return Hull(h.vertices * lam, h.faces, h.reference_point * lam, name=self.name)
        return make_hull(self.shape(), resolution or self.resolution(), name=self.name)

    def bem_hull(self, panel_size: float | None = None) -> Hull:
        """The hull at the BEM resolution (`bem_resolution`)."""
        if self.froude_of is not None:
            base, lam = self.froude_of
            h = base.bem_hull(None if panel_size is None else panel_size / lam)
            return Hull(h.vertices * lam, h.faces, h.reference_point * lam, name=self.name)
        return self.hull(self.bem_resolution(panel_size))

    def scaled(self, lam: float) -> HullParticulars:
        """Froude scaling: every length times ``lam``; the meshes are this one's vertices
        times ``lam`` exactly (module docstring)."""
        lam = finite_number("lam", lam, positive=True)
        base, total = (self, lam) if self.froude_of is None else (self.froude_of[0], self.froude_of[1] * lam)
        return _scaled(base, total)


def _scaled(base: HullParticulars, lam: float) -> HullParticulars:
    shape = base.shape()
    pontoon = None if base.pontoon is None else base.pontoon.scaled(lam)
    return HullParticulars(base.lpp * lam, base.beam * lam, base.depth * lam, base.draught * lam,
                           fullness=shape.fullness, bilge_radius=shape.bilge_radius * lam, pontoon=pontoon,
                           midbody=(shape.midbody_aft * lam, shape.midbody_fore * lam),
                           name=f"{base.name} (Froude-scaled x {lam:g})", froude_of=(base, lam))


@functools.lru_cache(maxsize=64)
def _solved_shape(particulars: HullParticulars) -> HullShape:
    shape = particulars._shape_without_fullness()
    if particulars.fullness is not None:
        return replace(shape, fullness=particulars.fullness)
    cb = particulars.block_coefficient
    assert cb is not None
    box = particulars.lpp * particulars.beam * particulars.draught
    resolution = particulars.resolution()
    lo, hi = (displaced_volume(replace(shape, fullness=p), resolution) / box for p in FULLNESS_RANGE)
    if not lo < cb < hi:
        raise InputError(f"block_coefficient {cb} is outside what the hull generator makes for these particulars "
                         f"({lo:.3f} .. {hi:.3f}, pontoon included): change the particulars, or the pontoon")
    return solve_fullness(shape, resolution, volume=cb * box, bracket=FULLNESS_RANGE)
