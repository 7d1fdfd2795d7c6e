"""Static floating positions of a hull: equilibrium, lever-arm curves, linearisation.

All three work on either a :class:`~lossofload.hydrostatics.Hull` (exact hydrostatics, clipped
mesh) or a :class:`~lossofload.hydrostatics.HydrostaticTable` (interpolated).
Conventions (docs/conventions.md): hull coordinates for the mesh, the ship COG and every
load or opening point (x forward, y to port, z up); the pose is (z of the hull reference
point above calm water, heel, trim) with attitude R = Ry(trim) Rx(heel): positive heel
lifts port, positive trim puts the bow down. SI units, radians.

Point loads are vertical and given as ``[(point, force), ...]``: ``point`` in hull
coordinates [m], ``force`` [N] **positive downwards** (a weight; a load hanging from a
crane tip acts at the tip). A negative value is an upward pull.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import xarray as xr

from .. import _core
from .._validate import as_float, finite_array
from ..errors import InputError, SimulationError
from ..model.linear import warn_if_asymmetric
from ..results import describe
from .exact import GRAVITY, RHO_SEAWATER, raw_integrals, rotation_heel_trim
from .hull import Hull
from .table import HydrostaticTable

__all__ = ["Equilibrium", "Linearization", "equilibrium", "righting_lever", "linearize"]


# ---------------------------------------------------------------------- the problem
class _Floating:
    """Net vertical force and moments (about the reference point, yaw-aligned axes) of
    hydrostatics + ship weight + point loads, vectorised over poses."""

    def __init__(self, source, mass, cog, loads, rho, g):
        if isinstance(source, HydrostaticTable):
            self.table, self.hull = source, None
            self.rho, self.g = source.rho, source.g
            for name, given, own in (("rho", rho, source.rho), ("g", g, source.g)):
                if given is not None and abs(float(given) - own) > 1e-12 * own:
                    raise InputError(f"{name} = {given} differs from the hydrostatic table's {name} = {own}: "
                                     "build the table with the water and gravity wanted")
            self.ref = source.reference_point
            self.size = max(float(np.ptp(source.z)), 1.0)
            self.buoyancy_max = np.inf
        elif isinstance(source, Hull):
            self.table, self.hull = None, source
            self.rho = RHO_SEAWATER if rho is None else float(rho)
            self.g = GRAVITY if g is None else float(g)
            self.ref = source.reference_point
            self.size = float(np.linalg.norm(np.ptp(source.vertices, axis=0)))
            self.buoyancy_max = self.rho * self.g * source.volume
        else:
            raise TypeError(f"expected a Hull or a HydrostaticTable, got {type(source).__name__}")
        mass = as_float("ship mass", mass)
        _core.check_mass("ship mass", mass)  # lol-core's rule of a body's mass
        cog = np.asarray(cog, float).reshape(-1)
        if cog.shape != (3,) or not np.all(np.isfinite(cog)):
            raise InputError(f"cog must be 3 finite hull coordinates, got {cog!r}")
        pts, forces = _parse_loads(loads)
        # all weights as one list: ship first
        self.points = np.concatenate([cog[None, :], pts]) - self.ref  # relative to the reference point
        self.weights = np.concatenate([[mass * self.g], forces])  # N, downwards
        self.mass, self.cog = mass, cog
        self.total_weight = float(self.weights.sum())
        if self.total_weight <= 0:
            raise InputError(f"total weight {self.total_weight:g} N is not positive: nothing to float")
        if self.total_weight >= self.buoyancy_max:
            raise InputError(f"the ship sinks: weight {self.total_weight:.6g} N exceeds the buoyancy of the "
                             f"whole hull {self.buoyancy_max:.6g} N")
        self.r_max = (float(np.max(np.linalg.norm(self.hull.vertices - self.ref, axis=1)))
                      if self.hull is not None else None)

    def hydro(self, z, heel, trim, jacobian=False):
        """(..., 3): fz, mx, my about the reference point; with ``jacobian`` also
        d/d(z, heel, trim), (..., 3, 3).

        For the exact hull the derivatives are analytic (Reynolds transport over the
        submerged volume, the water plane moving relative to the hull): for a rigid
        motion with velocity u(r) of the hull, d/dt int_V f dV = int_V grad f . u dV
        - int_WP f u_z dA. Heave: u = e_z. Heel and trim: rotations about the reference
        point with axes R e_x = (cos trim, 0, -sin trim) and e_y."""
        if self.table is not None:
            return self.table.evaluate(z, heel, trim, gradient=jacobian)
        z, heel, trim = np.broadcast_arrays(*(np.asarray(a, float) for a in (z, heel, trim)))
        v, vx, vy, vz, a, sx, sy, ixx, iyy, ixy, _ = raw_integrals(self.hull, z, heel, trim)
        k = self.rho * self.g
        h = k * np.stack([v, vy, -vx], -1)
        if not jacobian:
            return h
        c, s = np.cos(trim), np.sin(trim)
        vz_r = vz - z * v  # int (z - z_ref) dV
        # columns: heave, heel (axis (c, 0, -s)), trim (axis e_y); rows: V, int x dV, int y dV
        d_v = np.stack([-a, -c * sy, sx], -1)
        d_vx = np.stack([-sx, s * vy - c * ixy, vz_r + ixx], -1)
        d_vy = np.stack([-sy, -s * vx - c * vz_r - c * iyy, ixy], -1)
        return h, k * np.stack([d_v, d_vy, -d_vx], -2)

    def weight_positions(self, heel, trim):
        """(..., n_weights, 3) positions relative to the reference point in the
        yaw-aligned axes."""
        rot = rotation_heel_trim(heel, trim)
        return np.einsum("...ij,wj->...wi", rot, self.points)

    def net(self, z, heel, trim, jacobian=False):
        """(..., 3) net (Fz, Mx, My): hydrostatics minus weights, moments about the
        reference point; with ``jacobian`` also d/d(z, heel, trim), (..., 3, 3). The
        weights' part is lol-core's (``point_loads::point_load_net``)."""
        z, heel, trim = np.broadcast_arrays(*(np.asarray(a, float) for a in (z, heel, trim)))
        shape = z.shape
        out = self.hydro(z, heel, trim, jacobian)
        h, dh = out if jacobian else (out, None)
        flat = (lambda a, n: np.ascontiguousarray(np.reshape(a, (-1,) + n), dtype=float))
        res = _core.point_load_net(flat(h, (3,)), None if dh is None else flat(dh, (3, 3)), self.points,
                                   self.weights, flat(heel, ()), flat(trim, ()))
        if not jacobian:
            return res.reshape(shape + (3,))
        r, jac = res
        return r.reshape(shape + (3,)), jac.reshape(shape + (3, 3))

    @functools.cached_property
    def residual(self):
        """The scaled residual and its Jacobian at poses (m, 3) for `_newton`: for a table
        lol-core's own (``_core.FloatingTable``: the Newton runs without calls into Python),
        for the exact hull `scaled` with the analytic Jacobian."""
        if self.table is not None:
            return _core.FloatingTable(self.table._core, self.points, self.weights, self.scale)

        def resid(xx):
            r, j = self.scaled(xx[:, 0], xx[:, 1], xx[:, 2], True)
            return np.ascontiguousarray(r, dtype=float), np.ascontiguousarray(j, dtype=float)

        return resid

    @property
    def scale(self):
        return np.array([self.total_weight, self.total_weight * self.size, self.total_weight * self.size])

    def scaled(self, z, heel, trim, jacobian=False):
        if jacobian:
            r, j = self.net(z, heel, trim, True)
            return r / self.scale, j / self.scale[:, None]
        return self.net(z, heel, trim) / self.scale

    def sinkage(self, heel, trim, tol=None, guess=None):
        """z at which buoyancy equals the total weight, for each (heel, trim) (vectorised;
        lol-core's level-floating search, for a table and the exact hull alike: for the
        hull from ``guess``, done at |buoyancy / weight - 1| <= ``tol``, 1e-13 by default)."""
        heel, trim = np.broadcast_arrays(np.asarray(heel, float), np.asarray(trim, float))
        shape = heel.shape
        if self.table is not None:  # lol-core's level-floating search on the table
            return np.asarray(self.table.level_heave(self.total_weight, heel, trim), float).reshape(shape)
        heel, trim = heel.reshape(-1), trim.reshape(-1)
        # the exact hull: lol-core's level-floating search, the buoyancy and its slope from
        # the exact integration of the poses still open (buoyancy decreases with z)
        lo = np.full(heel.shape, -self.r_max * 1.01)  # fully submerged: f > 0
        hi = np.full(heel.shape, self.r_max * 1.01)   # dry: f < 0
        W = self.total_weight

        def f(k, zz):
            h, j = self.hydro(zz, heel[k], trim[k], jacobian=True)
            return (np.ascontiguousarray(h[..., 0] / W - 1.0, dtype=float),
                    np.ascontiguousarray(j[..., 0, 0] / W, dtype=float))

        everything = np.arange(heel.size)
        if np.any(f(everything, lo)[0] < 0) or np.any(f(everything, hi)[0] > 0):
            raise InputError("no sinkage in range: the weight cannot be carried at some heel/trim")
        start = None if guess is None else np.broadcast_to(np.asarray(guess, float), heel.shape).tolist()
        z = _core.level_search(f, lo.tolist(), hi.tolist(), start, 1e-13 if tol is None else float(tol))
        return z.reshape(shape)


def _parse_loads(loads):
    if loads is None or len(loads) == 0:
        return np.zeros((0, 3)), np.zeros(0)
    pts, forces = [], []
    for item in loads:
        try:
            p, f = item
        except (TypeError, ValueError) as exc:
            raise InputError(f"a point load must be (point, force_N_down), got {item!r}") from exc
        p = np.asarray(p, float).reshape(-1)
        if p.shape != (3,) or not np.all(np.isfinite(p)) or not np.isfinite(f):
            raise InputError(f"a point load must be (3 finite hull coordinates, finite force), got {item!r}")
        pts.append(p)
        forces.append(float(f))
    return np.array(pts), np.array(forces)


def _newton(problem: _Floating, x0, free, tol, max_iter, max_step):
    """lol-core's damped Newton (the package's one, lol_core::newton) on the scaled
    residual for the unknown columns ``free`` of (z, heel, trim); ``x0`` (n, 3).
    Equations used: (Fz, Mx, My)[free]. The Jacobian is analytic (exact hull) or the
    spline's own (table); a step that does not lower the residual is halved up to 7
    times, then taken."""

    step = (float(max_step[0]), float(max_step[1]), float(max_step[2]))
    x, r, it = _core.newton(problem.residual, np.ascontiguousarray(np.array(x0, float).reshape(-1, 3)), list(free),
                            float(tol), int(max_iter), step)
    return x, r[:, list(free)], it


# ---------------------------------------------------------------------- equilibrium
@dataclass(frozen=True)
class Equilibrium:
    """A static floating position.

    z : height of the hull reference point above calm water [m]
    heel, trim : [rad]
    z_cog : height of the ship COG above calm water [m]
    residual : net (Fz [N], Mx [N m], My [N m]) left at the solution
    relative_residual : residual / (total weight, total weight * hull size)
    total_weight : ship weight plus point loads [N]
    iterations : Newton iterations
    """

    z: float
    heel: float
    trim: float
    z_cog: float
    residual: np.ndarray
    relative_residual: float
    total_weight: float
    iterations: int


def equilibrium(source, mass, cog, loads=None, *, heel=0.0, trim=0.0, rho=None, g=None,
                tol=1e-12, max_iter=60) -> Equilibrium:
    """Free-floating equilibrium (heave, heel, trim) of a ship in calm water.

    Parameters
    ----------
    source : Hull or HydrostaticTable
    mass : ship mass [kg] (without the point loads)
    cog : ship COG, hull coordinates [m]
    loads : list of (point, force) vertical point loads, force [N] positive downwards
    heel, trim : starting attitude [rad]; Newton finds the equilibrium nearest to it
        (start at a loll angle to find a loll equilibrium)
    rho, g : water density and gravity (ignored for a table, which carries its own)
    tol : convergence on the relative residual (forces / total weight, moments /
        (total weight * hull size))
    """
    p = _Floating(source, mass, cog, loads, rho, g)
    # Newton from the given attitude; where it stalls (a ship unstable upright, lolling),
    # again from heels on both sides of it (all of them in one batched solve), keeping the
    # converged pose whose start is nearest the given one.
    step = [0.1 * p.size, 0.2, 0.1]

    def solve(h0):
        h0 = np.asarray(h0, float)
        z0 = p.sinkage(h0, np.full(h0.shape, trim), tol=1e-6)
        return _newton(p, np.stack([z0, h0, np.full(h0.shape, trim)], -1), [0, 1, 2], tol, max_iter, step)

    x, r, it = solve([heel])
    if not float(np.max(np.abs(r))) <= tol * 10:
        others = [heel + s * np.radians(d) for d in (5, 10, 20, 30, 45, 60) for s in (1, -1)]
        xs, rs, its = solve(others)
        ok = np.flatnonzero(np.max(np.abs(rs), -1) <= tol * 10)
        if ok.size:
            k = int(ok[0])
            x, r, it = xs[k:k + 1], rs[k:k + 1], its[k:k + 1]
    x = x[0]
    rel = float(np.max(np.abs(r)))
    if not rel <= tol * 10:
        raise SimulationError(f"equilibrium not found: relative residual {rel:.3g} after {max_iter} Newton "
                           f"iterations, at z = {x[0]:.6g} m, heel = {np.degrees(x[1]):.4g} deg, "
                           f"trim = {np.degrees(x[2]):.4g} deg")
    x[1] = (x[1] + np.pi) % (2 * np.pi) - np.pi
    d = p.weight_positions(x[1], x[2])[0]
    return Equilibrium(z=float(x[0]), heel=float(x[1]), trim=float(x[2]), z_cog=float(x[0] + d[2]),
                       residual=p.net(x[0], x[1], x[2]), relative_residual=rel,
                       total_weight=p.total_weight, iterations=int(it[0]))


# ---------------------------------------------------------------------- lever arms
def _crossings(x, y, downward):
    """x where y crosses zero between grid points (linear estimate); downward: + to -.
    A value within 1e-12 of the largest |y| of zero is zero: round-off (a symmetric hull
    upright) decides no crossing."""
    y = np.asarray(y, float)
    y = np.where(np.abs(y) <= 1e-12 * max(float(np.abs(y).max()), 1e-300), 0.0, y)
    s = np.sign(y)
    # a zero on a node counts once: on the side it is left from
    idx = np.flatnonzero((s[:-1] >= 0) & (s[1:] < 0) if downward else (s[:-1] <= 0) & (s[1:] > 0))
    return [(i, x[i] - y[i] * (x[i + 1] - x[i]) / (y[i + 1] - y[i])) for i in idx]


def _refine(heel, crossings, solve, value, what=None, xtol=1e-12, max_iter=100) -> np.ndarray:
    """The roots of the crossings ``[((i, estimate), node_values), ...]`` between heel[i]
    and heel[i + 1], all at once: a bracketed secant search (Illinois), each iteration one
    batched ``solve`` of every unfinished root; ``value(x, gz, what)`` is the function
    whose zero is sought. A crossing whose node values do not change sign (a zero on a
    node) keeps its estimate. Converged when the bracket is below ``xtol``."""
    n = len(crossings)
    if n == 0:
        return np.zeros(0)
    what = np.zeros(n, dtype=int) if what is None else np.asarray(what)
    idx = np.array([c[0] for c, _ in crossings])
    a, b = heel[idx].astype(float), heel[idx + 1].astype(float)
    fa = np.array([nodes[i] for (i, _), nodes in crossings], float)
    fb = np.array([nodes[i + 1] for (i, _), nodes in crossings], float)
    root = np.array([c[1] for c, _ in crossings], float)
    active = fa * fb < 0
    for _ in range(max_iter):
        if not np.any(active):
            break
        k = np.flatnonzero(active)
        c = b[k] - fb[k] * (b[k] - a[k]) / (fb[k] - fa[k])
        c = np.where((c > np.minimum(a[k], b[k])) & (c < np.maximum(a[k], b[k])), c, 0.5 * (a[k] + b[k]))
        xx, gz = solve(c)
        fc = value(xx, gz, what[k])
        root[k] = c
        same = np.sign(fc) == np.sign(fb[k])
        # Illinois: c replaces b; a becomes the old b if the sign changed, else a stays and
        # its value is halved (so that a stuck end moves)
        a_new = np.where(same, a[k], b[k])
        fa_new = np.where(same, 0.5 * fa[k], fb[k])
        a[k], fa[k], b[k], fb[k] = a_new, fa_new, c, fc
        active[k] = (np.abs(b[k] - a[k]) > xtol) & (fc != 0)
    return root


def righting_lever(source, mass, cog, heel=None, *, free_trim=True, heeling_loads=None,
                   openings=None, rho=None, g=None, tol=1e-11) -> xr.Dataset:
    """Lever-arm curve GZ(heel) with free sinkage and (by default) free trim.

    The lever is that of all forces about the common centre of gravity of ship and
    ``heeling_loads``: h(heel) = -Mx_net / W_total [m], with Mx_net the net moment of
    buoyancy, ship weight and loads about the horizontal longitudinal axis (the net force
    is zero, so any point serves). Positive h rights the ship towards smaller heel. With
    loads this is the curve h1 of the loss-of-load criteria (righting lever minus heeling
    lever); without, the plain GZ.

    Parameters
    ----------
    source : Hull or HydrostaticTable
    mass, cog : ship mass [kg] and COG (hull coordinates [m])
    heel : array of heel angles [rad]; default 0..90 deg every degree
    free_trim : solve trim for zero trimming moment at every heel; else keep the trim of
        the upright equilibrium (with loads)
    heeling_loads : list of (point, force [N, down positive]) loads at points
    openings : (k, 3) points in hull coordinates whose first immersion is downflooding

    Returns
    -------
    xarray.Dataset with dims ``heel`` (and ``opening``): ``righting_lever`` [m], ``z``
    (reference point), ``trim``, ``z_cog``, ``opening_height`` [m] (height above water,
    negative when immersed); attributes ``equilibrium_heel``,
    ``angle_of_vanishing_stability`` (first + to - zero crossing above the equilibrium),
    ``angle_of_vanishing_stability_negative`` (below it), ``downflooding_angle`` and
    ``downflooding_angle_negative`` (first immersion of any opening going up / down from
    the equilibrium), each in rad and with a ``_deg`` twin; NaN where not reached on the
    heel range; ``downflooding_opening`` and ``downflooding_opening_negative``: the index
    into ``openings`` of the one that floods first there (-1 where none does).
    """
    p = _Floating(source, mass, cog, heeling_loads, rho, g)
    heel = np.radians(np.arange(0.0, 91.0)) if heel is None else np.asarray(heel, float).reshape(-1)
    if heel.size < 2 or not np.all(np.diff(heel) > 0):
        raise InputError("heel must be an increasing array of at least 2 angles [rad]")
    upright = equilibrium(source, mass, cog, heeling_loads, rho=rho, g=g)

    def solve(h):
        h = np.atleast_1d(np.asarray(h, float))
        t0 = np.full(h.shape, upright.trim)
        z0 = p.sinkage(h, t0, tol=1e-6, guess=upright.z)  # a start; Newton polishes z
        free = [0, 2] if free_trim else [0]
        x, r, _ = _newton(p, np.stack([z0, h, t0], -1), free, tol, 60,
                          max_step=[0.1 * p.size, 0.2, 0.1])
        if np.max(np.abs(r)) > 10 * tol:
            bad = np.argmax(np.max(np.abs(r), -1))
            raise SimulationError(f"no floating position at heel {np.degrees(h[bad]):.3f} deg "
                               f"(relative residual {np.max(np.abs(r)):.3g})")
        net = p.net(x[:, 0], x[:, 1], x[:, 2])
        return x, -net[:, 1] / p.total_weight

    x, gz = solve(heel)
    ds = xr.Dataset(
        {"righting_lever": ("heel", gz, {"long_name": "net righting lever about the common COG"}),
         "z": ("heel", x[:, 0], {"long_name": "height of the hull reference point above water"}),
         "trim": ("heel", x[:, 2]),
         "z_cog": ("heel", x[:, 0] + p.weight_positions(x[:, 1], x[:, 2])[:, 0, 2])},
        coords={"heel": ("heel", heel)})

    # equilibrium: the - to + crossing nearest to zero heel; vanishing: + to - beyond it
    up = _crossings(heel, gz, downward=False)
    equilibrium_crossing = [min(up, key=lambda c: abs(c[1]))] if up else []
    phi_e = _refine(heel, [(c, gz) for c in equilibrium_crossing], solve, lambda xx, g, w: g)[0] if up else np.nan
    down = _crossings(heel, gz, downward=True)
    above = [c for c in down if not np.isfinite(phi_e) or c[1] > phi_e]
    below = [c for c in down if np.isfinite(phi_e) and c[1] < phi_e]
    # the crossings to refine, (crossing, node values, what): all in one bracketed search
    wanted: dict[str, tuple] = {}
    if above:
        wanted["angle_of_vanishing_stability"] = (above[0], gz, 0)
    if below:
        wanted["angle_of_vanishing_stability_negative"] = (below[-1], gz, 0)
    heights = None
    if openings is not None:
        op = np.asarray(openings, float).reshape(-1, 3)
        rel = op - p.ref

        def heights(xx):
            rot = rotation_heel_trim(xx[:, 1], xx[:, 2])
            return xx[:, 0][:, None] + np.einsum("nj,kj->nk", rot[:, 2, :], rel)

        hgt = heights(x)
        ds["opening_height"] = (("heel", "opening"), hgt, {"long_name": "height of opening above water"})
        lowest = hgt.min(1)
        ref_phi = phi_e if np.isfinite(phi_e) else 0.0
        pos = [c for c in _crossings(heel, lowest, downward=True) if c[1] > ref_phi]  # emerging -> immersed
        neg = [c for c in _crossings(heel, lowest, downward=False) if c[1] < ref_phi]  # immersed -> emerging
        if pos:
            wanted["downflooding_angle"] = (pos[0], lowest, 1)
        if neg:
            wanted["downflooding_angle_negative"] = (neg[-1], lowest, 1)

    def value(xx, gz_values, what):
        return np.where(what == 0, gz_values, heights(xx).min(1) if heights is not None else 0.0)

    roots = _refine(heel, [(c, nodes) for c, nodes, _ in wanted.values()], solve,
                    value, np.array([w for _, _, w in wanted.values()], dtype=int))
    attrs = {"equilibrium_heel": phi_e, "angle_of_vanishing_stability": np.nan,
             "angle_of_vanishing_stability_negative": np.nan}
    attrs.update(zip(wanted, roots))
    if heights is not None:
        # which opening floods first at each: its index into `openings` (-1: none)
        for key in ("downflooding_angle", "downflooding_angle_negative"):
            attrs.setdefault(key, np.nan)
        flood = [k for k in ("downflooding_angle", "downflooding_angle_negative") if np.isfinite(attrs[k])]
        first = dict(zip(flood, np.argmin(heights(solve([attrs[k] for k in flood])[0]), 1))) if flood else {}
        for key in ("downflooding_angle", "downflooding_angle_negative"):
            ds.attrs[key.replace("angle", "opening")] = int(first.get(key, -1))
    for k in list(attrs):
        attrs[k + "_deg"] = float(np.degrees(attrs[k]))
    ds.attrs.update({k: float(v) for k, v in attrs.items()})
    ds.attrs.update({"displacement": p.total_weight / p.g, "rho": p.rho, "g": p.g,
                     "free_trim": int(bool(free_trim)), "upright_trim": upright.trim,
                     "conventions": "docs/conventions.md; positive heel lifts port"})
    return describe(ds)


# ---------------------------------------------------------------------- linearisation
class Linearization(NamedTuple):
    """Linear hydrostatics about an equilibrium, in the form of
    ``lol.LinearHydrostatics(stiffness, buoyancy, z_ref, roll_ref, pitch_ref)`` (the first
    five fields, in that order): generalized hydrostatic forces on (z of the ship COG,
    roll, pitch)

        Q = [buoyancy, 0, 0] - stiffness @ [z - z_ref, roll - roll_ref, pitch - pitch_ref]

    stiffness : (3, 3) symmetric, [N/m, N, N m], rows/columns (z, roll, pitch)
    buoyancy : rho g V at the equilibrium [N]
    z_ref, roll_ref, pitch_ref : where this linear model's moments vanish. Without point
        loads that is the equilibrium itself. With loads the hydrostatic moment about the
        ship COG at the equilibrium balances the loads, M_eq = moment_at_equilibrium, and
        the reference is shifted, q_ref = q_eq + stiffness^-1 [0, M_eq], so that Q equals
        the exact [buoyancy, M_eq] at the equilibrium (a counter-ballasted ship has a
        non-zero roll_ref).
    z_equilibrium, roll_equilibrium, pitch_equilibrium : the equilibrium of ship + loads
    moment_at_equilibrium : (2,) hydrostatic generalized moments (roll, pitch) about the
        ship COG there [N m]
    asymmetry : max |K - K^T| / max |K| of the differenced stiffness before symmetrising
    """

    stiffness: np.ndarray
    buoyancy: float
    z_ref: float
    roll_ref: float
    pitch_ref: float
    z_equilibrium: float
    roll_equilibrium: float
    pitch_equilibrium: float
    moment_at_equilibrium: np.ndarray
    asymmetry: float


def linearize(source, mass, cog, loads=None, *, rho=None, g=None, heel=0.0, trim=0.0,
              step=None) -> Linearization:
    """Hydrostatic stiffness at the equilibrium of ship + loads (central differences of
    the exact or tabulated hydrostatics), in the form ``LinearHydrostatics`` takes.

    The generalized forces are those of the hydrostatic wrench alone (gravity stays in the
    multibody model): Q_z = Fz, Q_roll = cos(pitch) M_x^G, Q_pitch = M_y^G with M^G the
    hydrostatic moment about the ship COG (for R = Ry(pitch) Rx(roll) the roll axis is
    Ry(pitch) e_x and M_z^G = 0). They derive from a potential, so the stiffness is
    symmetric; it is symmetrised, and an asymmetry above 1e-6 (a table too coarse where
    the wrench is not smooth) is warned about.
    """
    p = _Floating(source, mass, cog, loads, rho, g)
    eq = equilibrium(source, mass, cog, loads, heel=heel, trim=trim, rho=rho, g=g)
    d_ref = p.ref - p.cog  # reference point relative to COG, hull axes

    def q(zc, roll, pitch):
        rot = rotation_heel_trim(roll, pitch)
        d = np.einsum("...ij,j->...i", rot, d_ref)
        h = p.hydro(zc + d[..., 2], roll, pitch)
        fz = h[..., 0]
        mx = h[..., 1] + d[..., 1] * fz  # M_G = M_ref + (r_ref - r_G) x F
        my = h[..., 2] - d[..., 0] * fz
        return np.stack([fz, np.cos(pitch) * mx, my], -1)

    x0 = np.array([eq.z_cog, eq.heel, eq.trim])
    # lol-core's difference scheme, the one of its GM (stability::difference_steps,
    # difference_poses, stiffness_from_differences); q evaluated here on the hull or table
    hs = _core.difference_steps(p.size) if step is None else list(finite_array("step", step, (3,)))
    pert = _core.difference_poses(x0.tolist(), list(hs))
    qp = q(pert[:, 0], pert[:, 1], pert[:, 2])
    k, asym = _core.stiffness_from_differences(np.ascontiguousarray(qp, dtype=float), list(hs))
    warn_if_asymmetric(asym)
    q0 = q(*x0)
    shift = np.linalg.solve(k, np.array([0.0, q0[1], q0[2]]))
    ref = x0 + shift
    return Linearization(stiffness=k, buoyancy=float(q0[0]), z_ref=float(ref[0]), roll_ref=float(ref[1]),
                         pitch_ref=float(ref[2]), z_equilibrium=eq.z_cog, roll_equilibrium=eq.heel,
                         pitch_equilibrium=eq.trim, moment_at_equilibrium=q0[1:].copy(), asymmetry=asym)
