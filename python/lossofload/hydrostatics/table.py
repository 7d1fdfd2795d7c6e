"""Pre-computed non-linear hydrostatic wrench over (heave, heel, trim) and its interpolation.

Dissertation Section 2.4: the hydrostatic wrench (eqs. 2.74, 2.75) is tabulated before the
time loop and interpolated in it. Conventions: docs/conventions.md.

What the table holds
--------------------
The still-water wrench on the hull, about the hull reference point, in the yaw-aligned
frame (x_h horizontal forward, y_h horizontal to port, z up), as a function of

* ``z``     height of the hull reference point above calm water [m] (z_E of that point),
* ``heel``  roll angle phi [rad], the full circle, periodic,
* ``trim``  pitch angle theta [rad],

with the hull attitude R = Ry(trim) Rx(heel) (R_ES = Rz(yaw) Ry(pitch) Rx(roll) with yaw
taken out; yaw and horizontal position do not change the still-water wrench, the core
rotates the table's force and moment by Rz(yaw)). Components stored:

* ``fz`` = rho g V [N], the buoyancy (the force is exactly (0, 0, fz): fx = fy = 0),
* ``mx``, ``my`` [N m]: moment (r_B - r_ref) x (0, 0, fz) about the reference point
  (mz = 0 exactly).

To get the moment about the ship COG: M_G = M_ref + (r_ref - r_G) x F, all in the
yaw-aligned frame.

Optionally (tables from :meth:`HydrostaticTable.from_hull` have it) the hydrostatic
potential U = -rho g int_V z dV [J] on the same grid, ``potential_hermite[p, q, r, i, j,
k]``, same scheme: -dU/dz = fz, -dU/dheel = cos(trim) mx, -dU/dtrim = my. It is for
energy bookkeeping (the interpolated wrench is the gradient of the interpolated
potential only to the interpolation error); the wrench stays the interpolated one.

Grid layout (exactly what ``lol-core`` must reproduce)
------------------------------------------------------
Three uniform axes, C order ``(z, heel, trim)``:

* ``z[i]    = z0 + i * dz``,        i = 0 .. nz - 1, nz >= 2;
* ``heel[j] = -pi + j * dheel``,    j = 0 .. nheel - 1, ``dheel = 2 pi / nheel``
  (periodic: node nheel is node 0 again, so heel covers [-pi, pi));
* ``trim[k] = trim0 + k * dtrim``,  k = 0 .. ntrim - 1, ntrim >= 2.

``hermite[p, q, r, i, j, k, c]`` (shape ``(2, 2, 2, nz, nheel, ntrim, 3)``, float64) holds
``d^(p+q+r) W_c / (dz^p dheel^q dtrim^r)`` at node (i, j, k) for component c in
(fz, mx, my), in SI units per m and per rad. ``hermite[0, 0, 0]`` are the wrench values.

Interpolation scheme (C2; a tensor-product cubic spline written in Hermite form)
-------------------------------------------------------------------------------
The node derivatives are those of the tensor-product interpolating cubic spline: along
heel a periodic cubic spline, along z and trim a not-a-knot cubic spline; mixed
derivatives by applying the 1-D operators in turn. Inside a cell the spline is the
tricubic Hermite polynomial of those 64 numbers per component:

    u = (z - z[i]) / dz,  v = (heel_w - heel[j]) / dheel,  w = (trim - trim[k]) / dtrim,
    i = min(floor((z - z0) / dz), nz - 2),  likewise k;  j = floor((heel_w + pi) / dheel),
    heel_w = heel wrapped into [-pi, pi), j+1 taken modulo nheel;
    H0(t) = 2t^3 - 3t^2 + 1,  H1(t) = t^3 - 2t^2 + t,  H2(t) = -2t^3 + 3t^2,  H3(t) = t^3 - t^2;
    basis(a, p; t, h) = [H0, h H1] [p] for corner a = 0, [H2, h H3] [p] for corner a = 1;
    W_c = sum over a, b, e in {0, 1} and p, q, r in {0, 1} of
          basis(a, p; u, dz) basis(b, q; v, dheel) basis(e, r; w, dtrim)
          * hermite[p, q, r, i + a, (j + b) mod nheel, k + e, c].

Out of range: z outside [z[0], z[-1]] or trim outside [trim[0], trim[-1]] raises
(``TableRangeError``, a ``ValueError``) naming the value and the range: never
extrapolated.
"""
from __future__ import annotations

from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from .. import _core as _core_module
from ..errors import InputError, TableRangeError
from ..results import describe
from .exact import GRAVITY, RHO_SEAWATER, integrate, rotation_heel_trim
from .hull import Hull

if TYPE_CHECKING:
    from ..io.netcdf import NetCDFEngine

__all__ = ["HydrostaticTable", "TableRangeError"]

COMPONENTS = ("fz", "mx", "my")
#: what `HydrostaticTable.to_dataset` always writes, variables with their dimensions (the
#: potential is optional)
TABLE_VARIABLES = {"z": ("z",), "heel": ("heel",), "trim": ("trim",),
                   "wrench": ("z", "heel", "trim", "component"),
                   "hermite": ("d_z", "d_heel", "d_trim", "z", "heel", "trim", "component")}
TABLE_ATTRIBUTES = ("reference_point", "rho", "g")


def _grid(name, values):
    a = np.asarray(values, float)
    if a.ndim != 1:
        raise InputError(f"{name} grid must be a 1-D array of nodes, got shape {a.shape}")
    return a


def _uniform(name, a):
    """``a`` (with as many nodes as lol-core's rule asks, checked before) if its nodes
    are uniform and increasing."""
    d = np.diff(a)
    if not np.all(d > 0) or not np.allclose(d, d[0], rtol=1e-9, atol=0):
        raise InputError(f"{name} grid must be uniform and increasing")
    return a


def _derivative_operator(x, periodic) -> np.ndarray:
    """Matrix D with (D f)_i = S'(x_i), S the interpolating cubic spline of f on x:
    periodic (uniform x, period n h: m_{i-1} + 4 m_i + m_{i+1} = 3 (f_{i+1} - f_{i-1}) / h)
    or not-a-knot."""
    n = len(x)
    if periodic:
        h = x[1] - x[0]
        eye = np.eye(n)
        m = 4 * eye + np.roll(eye, 1, axis=1) + np.roll(eye, -1, axis=1)
        c = (np.roll(eye, 1, axis=1) - np.roll(eye, -1, axis=1)) * 3.0 / h
        return np.linalg.solve(m, c)
    # not-a-knot cubic; on 2 or 3 nodes the interpolating polynomial (lol-core's rule: 2
    # nodes). On the uniform grid a table has, with slopes m at the nodes: the interior rows
    # as above, and the third derivative continuous at x_1 and x_{n-2} (on a segment it is
    # 6 (m_i + m_{i+1}) / h^2 - 12 (f_{i+1} - f_i) / h^3), i.e.
    # m_0 - m_2 = -2 (f_0 - 2 f_1 + f_2) / h and m_{n-1} - m_{n-3} = 2 (f_{n-1} - 2 f_{n-2} + f_{n-3}) / h.
    # (SciPy's make_interp_spline gives the same to rounding, tests/test_hydrostatics_table.py,
    # and costs 0.3-1 s of import at a cold demo start.)
    h = (x[-1] - x[0]) / (n - 1)
    if n == 2:
        return np.array([[-1.0, 1.0], [-1.0, 1.0]]) / h
    if n == 3:
        return np.array([[-3.0, 4.0, -1.0], [-1.0, 0.0, 1.0], [1.0, -4.0, 3.0]]) / (2.0 * h)
    m = np.zeros((n, n))
    c = np.zeros((n, n))
    for i in range(1, n - 1):
        m[i, i - 1:i + 2] = (1.0, 4.0, 1.0)
        c[i, i - 1], c[i, i + 1] = -3.0 / h, 3.0 / h
    m[0, 0], m[0, 2] = 1.0, -1.0
    c[0, :3] = np.array([-2.0, 4.0, -2.0]) / h
    m[-1, -1], m[-1, -3] = 1.0, -1.0
    c[-1, -3:] = np.array([2.0, -4.0, 2.0]) / h
    return np.linalg.solve(m, c)


def _node_derivatives(values, axis, x, periodic):
    """First derivatives at the nodes of the interpolating cubic spline along ``axis``."""
    d = _derivative_operator(x, periodic)
    return np.moveaxis(np.tensordot(d, values, axes=([1], [axis])), 0, axis)


class HydrostaticTable:
    """Tabulated still-water wrench W(z, heel, trim) = (fz, mx, my) about the hull
    reference point, yaw-aligned frame; see the module docstring for the exact layout and
    scheme. Build with :meth:`from_hull`."""

    def __init__(self, z, heel, trim, wrench, *, reference_point=(0.0, 0.0, 0.0),
                 rho=RHO_SEAWATER, g=GRAVITY, hermite=None, potential=None,
                 potential_hermite=None, attrs=None):
        z, heel, trim = _grid("z", z), _grid("heel", heel), _grid("trim", trim)
        _core_module.check_table_grid(len(z), len(heel), len(trim))  # lol-core's node counts
        self.z = _uniform("z", z)
        self.heel = heel
        n = len(self.heel)
        if not np.allclose(self.heel, -np.pi + 2 * np.pi * np.arange(n) / n, rtol=0, atol=1e-12):
            raise InputError("heel grid must be -pi + 2 pi j / n, j = 0..n-1")
        self.trim = _uniform("trim", trim)
        w = np.asarray(wrench, float)
        if w.shape != (len(self.z), n, len(self.trim), 3):
            raise InputError(f"wrench must have shape (nz, nheel, ntrim, 3), got {w.shape}")
        self.wrench = w
        self.reference_point = np.asarray(reference_point, float)
        self.rho, self.g = float(rho), float(g)
        self.attrs = dict(attrs or {})
        self.hermite = self._hermite(self.wrench) if hermite is None else np.asarray(hermite, float)
        # optional hydrostatic potential U = -rho g int_V z dV [J] (energy bookkeeping)
        if potential is None:
            self.potential = self.potential_hermite = None
        else:
            self.potential = np.asarray(potential, float)
            if self.potential.shape != w.shape[:3]:
                raise InputError(f"potential must have shape (nz, nheel, ntrim), got {self.potential.shape}")
            self.potential_hermite = (self._hermite(self.potential[..., None])[..., 0]
                                      if potential_hermite is None else np.asarray(potential_hermite, float))
        self._dz = self.z[1] - self.z[0]
        self._dh = 2 * np.pi / n
        self._dt = self.trim[1] - self.trim[0]
        _ = self._core  # lol-core takes the table now: its rules (node counts, finite data) apply here, once

    # ------------------------------------------------------------------ build
    @classmethod
    def from_hull(cls, hull: Hull, z=None, n_heel: int = 72, trim=(-0.2, 0.2, 21), *,
                  n_z: int = 41, rho: float = RHO_SEAWATER, g: float = GRAVITY) -> HydrostaticTable:
        """Integrate the exact hydrostatics of ``hull`` on the grid.

        Parameters
        ----------
        z : array_like or (min, max, n), optional
            Heave grid of the reference point [m]. Default: ``n_z`` points spanning every
            height at which the hull, at some heel and trim of the grid, is partly
            immersed.
        n_heel : int
            Number of heel nodes on [-pi, pi) (72: every 5 deg).
        trim : array_like or (min, max, n)
            Trim grid [rad].

        lol-core integrates the poses, in parallel over the attitudes (all cores; set
        ``RAYON_NUM_THREADS`` to limit them).

        A hull that ends at its known waterline (``Hull(..., waterline=)``: a BEM mesh of
        the wetted surface closed by a lid) is refused: the table needs the hull above
        water.
        """
        hull._refuse_without_freeboard("a hydrostatic table")
        trim = np.linspace(*trim) if isinstance(trim, tuple) else np.asarray(trim, float)
        heel = -np.pi + 2 * np.pi * np.arange(int(n_heel)) / int(n_heel)
        hh, tt = np.meshgrid(heel, trim, indexing="ij")
        rot = rotation_heel_trim(hh.reshape(-1), tt.reshape(-1))  # (nheel * ntrim, 3, 3)
        pts = hull.vertices - hull.reference_point
        if z is None:
            zr = np.einsum("pj,nj->pn", rot[:, 2, :], pts)
            z = np.linspace(-zr.max(), -zr.min(), int(n_z))
        elif isinstance(z, tuple):
            z = np.linspace(*z)
        z = np.asarray(z, float)
        nz, nr = len(z), rot.shape[0]
        rot_all = np.repeat(rot, nz, axis=0)  # pose order: (rotation, z)
        trans = np.zeros((nr * nz, 3))
        trans[:, 2] = np.tile(z, nr)
        raw = integrate(pts, hull.faces, rot_all, trans)
        vol, vx, vy, vz = raw[0], raw[1], raw[2], raw[3]
        fz = rho * g * vol
        w = np.stack([fz, rho * g * vy, -rho * g * vx], -1)  # (r_B - r_ref) x (0, 0, fz)
        w = w.reshape(len(heel), len(trim), nz, 3).transpose(2, 0, 1, 3)
        u = (-rho * g * vz).reshape(len(heel), len(trim), nz).transpose(2, 0, 1)
        return cls(z, heel, trim, w, reference_point=hull.reference_point, rho=rho, g=g, potential=u,
                   attrs={"hull": hull.name, "hull_faces": hull.n_faces})

    def _hermite(self, values) -> np.ndarray:
        out = np.empty((2, 2, 2) + values.shape)
        axes = [(0, self.z, False), (1, self.heel, True), (2, self.trim, False)]
        for p in (0, 1):
            for q in (0, 1):
                for r in (0, 1):
                    a = values
                    for (ax, x, per), order in zip(axes, (p, q, r)):
                        if order:
                            a = _node_derivatives(a, ax, x, per)
                    out[p, q, r] = a
        return out

    # ------------------------------------------------------------------ evaluate
    @cached_property
    def _core(self) -> _core_module.HydrostaticTable:
        """The table in lol-core (converted once, shared by every lift built on it),
        placed at the reference point; lol-core evaluates it, here and in the time loop."""
        return _core_module.HydrostaticTable(
            float(self.z[0]), float(self._dz), len(self.z), len(self.heel), float(self.trim[0]), float(self._dt),
            len(self.trim), np.ascontiguousarray(self.hermite, dtype=float).ravel(),
            None if self.potential_hermite is None
            else np.ascontiguousarray(self.potential_hermite, dtype=float).ravel(),
            np.zeros(3))

    def __getstate__(self) -> dict:
        # the lol-core copy is rebuilt where the table is unpickled (Dask workers)
        state = self.__dict__.copy()
        state.pop("_core", None)
        return state

    @staticmethod
    def _points(z, heel, trim) -> tuple[tuple[int, ...], tuple[np.ndarray, np.ndarray, np.ndarray]]:
        z, heel, trim = np.broadcast_arrays(*(np.asarray(a, float) for a in (z, heel, trim)))
        return z.shape, (np.ascontiguousarray(z.ravel()), np.ascontiguousarray(heel.ravel()),
                         np.ascontiguousarray(trim.ravel()))

    def evaluate(self, z, heel, trim, *, gradient: bool = False):
        """Interpolated (fz, mx, my), shape (..., 3), about the reference point (lol-core's
        interpolation, the one the time loop uses). Out of range: TableRangeError.

        With ``gradient=True`` also returns d/d(z, heel, trim), shape (..., 3, 3) with the
        last axis the variable."""
        shape, pts = self._points(z, heel, trim)
        if gradient:
            w, g = self._core.evaluate(*pts, gradient=True)
            return w.reshape(shape + (3,)), g.reshape(shape + (3, 3))
        return self._core.evaluate(*pts).reshape(shape + (3,))

    def level_heave(self, weight: float, heel=0.0, trim=0.0):
        """Heave z of the reference point [m] at which the buoyancy carries ``weight`` [N]
        at each heel and trim [rad] (lol-core's level-floating bisection; the shape of
        ``heel`` and ``trim`` broadcast). A weight the table's heave range cannot carry:
        TableRangeError."""
        heel, trim = np.broadcast_arrays(np.asarray(heel, float), np.asarray(trim, float))
        z = self._core.level_heave(float(weight), np.ascontiguousarray(heel.ravel()),
                                   np.ascontiguousarray(trim.ravel()))
        return z.reshape(heel.shape) if heel.shape else float(z[0])

    def evaluate_potential(self, z, heel, trim, *, gradient: bool = False):
        """Interpolated hydrostatic potential U = -rho g int_V z dV [J] (same scheme).

        U is the potential of the wrench: -dU/dz = fz, -dU/dheel = cos(trim) mx (the
        moment about the heel axis Ry(trim) e_x), -dU/dtrim = my. The interpolated wrench
        and potential agree to the interpolation error, which bounds the energy drift of
        a simulation with table hydrostatics. With ``gradient`` also d/d(z, heel, trim)."""
        if self.potential_hermite is None:
            raise InputError("this table has no potential (built without it); rebuild with from_hull")
        shape, pts = self._points(z, heel, trim)
        if gradient:
            with_gradient = self._core.potential(*pts, gradient=True)
            assert with_gradient is not None  # the core table was built with potential_hermite
            u, du = with_gradient
            return u.reshape(shape), du.reshape(shape + (3,))
        values = self._core.potential(*pts)
        assert values is not None  # the core table was built with potential_hermite
        return values.reshape(shape)

    def force_moment(self, z, heel, trim):
        """Full force (..., 3) and moment (..., 3) about the reference point, yaw-aligned
        frame (fx = fy = mz = 0 in still water)."""
        w = self.evaluate(z, heel, trim)
        f = np.zeros_like(w)
        m = np.zeros_like(w)
        f[..., 2] = w[..., 0]
        m[..., 0] = w[..., 1]
        m[..., 1] = w[..., 2]
        return f, m

    # ------------------------------------------------------------------ storage
    def to_dataset(self) -> xr.Dataset:
        """xarray Dataset (dims z, heel, trim, component, d_z, d_heel, d_trim)."""
        coords = {"z": ("z", self.z, {"long_name": "height of the hull reference point above calm water"}),
                  "heel": ("heel", self.heel, {"long_name": "roll angle, periodic on [-pi, pi)"}),
                  "trim": ("trim", self.trim, {"long_name": "pitch angle, positive bow down"}),
                  "component": ("component", list(COMPONENTS)),
                  "d_z": ("d_z", [0, 1]), "d_heel": ("d_heel", [0, 1]), "d_trim": ("d_trim", [0, 1])}
        ds = xr.Dataset(
            {"wrench": (("z", "heel", "trim", "component"), self.wrench,
                        {"description": "still-water wrench about the hull reference point, yaw-aligned frame"}),
             "hermite": (("d_z", "d_heel", "d_trim", "z", "heel", "trim", "component"), self.hermite,
                         {"description": "node derivatives of the tensor-product cubic spline, SI per m and per rad"})},
            coords=coords)
        if self.potential is not None:
            ds["potential"] = (("z", "heel", "trim"), self.potential,
                               {"description": "hydrostatic potential -rho g int_V z dV"})
            ds["potential_hermite"] = (("d_z", "d_heel", "d_trim", "z", "heel", "trim"), self.potential_hermite,
                                       {"description": "node derivatives of the potential, same scheme"})
        ds.attrs.update({k: v for k, v in self.attrs.items() if isinstance(v, (str, int, float))})
        ds.attrs.update({"reference_point": self.reference_point, "rho": self.rho, "g": self.g,
                         "frame": "yaw-aligned (x_h forward horizontal, y_h port, z up); docs/conventions.md",
                         "scheme": "tricubic Hermite of the tensor-product cubic spline: periodic in heel, "
                                   "not-a-knot in z and trim; see lossofload.hydrostatic_table"})
        return describe(ds)

    @classmethod
    def from_dataset(cls, ds: xr.Dataset, *, source: str = "the dataset") -> HydrostaticTable:
        """The table of a Dataset that `to_dataset` made (``source`` names it in errors)."""
        wrong = [f"no variable {k!r}" if k not in ds.variables else
                 f"variable {k!r} over {ds[k].dims}, not {dims}"
                 for k, dims in TABLE_VARIABLES.items() if k not in ds.variables or set(ds[k].dims) != set(dims)]
        wrong += [f"no attribute {k!r}" for k in TABLE_ATTRIBUTES if k not in ds.attrs]
        if wrong:
            raise InputError(f"{source} is not a hydrostatic table: it has {', '.join(wrong)}. A table file is what "
                             "HydrostaticTable.save writes (variables wrench and hermite over z, heel, trim and "
                             "component; attributes reference_point, rho, g): make one with "
                             "HydrostaticTable.from_hull(hull).save(path)")
        try:
            return cls._from_table_dataset(ds)
        except InputError as exc:
            raise InputError(f"{source}: {exc}") from None

    @classmethod
    def _from_table_dataset(cls, ds: xr.Dataset) -> HydrostaticTable:
        return cls(ds["z"].values, ds["heel"].values, ds["trim"].values,
                   ds["wrench"].transpose("z", "heel", "trim", "component").values,
                   reference_point=np.asarray(ds.attrs["reference_point"], float),
                   rho=ds.attrs["rho"], g=ds.attrs["g"],
                   hermite=ds["hermite"].transpose("d_z", "d_heel", "d_trim", "z", "heel", "trim", "component").values,
                   potential=ds["potential"].transpose("z", "heel", "trim").values if "potential" in ds else None,
                   potential_hermite=(ds["potential_hermite"].transpose("d_z", "d_heel", "d_trim", "z", "heel",
                                                                        "trim").values
                                      if "potential_hermite" in ds else None),
                   attrs={k: v for k, v in ds.attrs.items() if k in ("hull", "hull_faces")})

    def save(self, path, engine: NetCDFEngine | None = None) -> None:
        """Write to NetCDF by `lossofload.io.to_netcdf` (``engine`` as there; default: the
        first installed of netCDF4, h5netcdf, lossofload's NetCDF3 writer)."""
        from ..io.netcdf import to_netcdf

        to_netcdf(self.to_dataset(), path, engine=engine)

    @classmethod
    def load(cls, path, engine: NetCDFEngine | None = None) -> HydrostaticTable:
        """Read a table that `save` wrote, with any of its writers (`lossofload.io.netcdf.open_netcdf`:
        by default the reader the file's format needs). A NetCDF file that holds no table:
        InputError naming what it lacks."""
        import os

        from ..io.netcdf import open_netcdf

        if not os.path.isfile(path):
            raise InputError(f"table file {path} " + ("is a folder" if os.path.isdir(path) else "not found"))
        return cls.from_dataset(open_netcdf(path, engine), source=f"NetCDF file {path}")

    def __repr__(self) -> str:
        return (f"HydrostaticTable(z: {len(self.z)} in [{self.z[0]:g}, {self.z[-1]:g}] m, "
                f"heel: {len(self.heel)} on [-pi, pi), trim: {len(self.trim)} in "
                f"[{self.trim[0]:g}, {self.trim[-1]:g}] rad)")
