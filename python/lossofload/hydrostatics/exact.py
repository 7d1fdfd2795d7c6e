"""Exact still-water hydrostatics of a closed hull mesh in any pose.

Method (dissertation eqs. 2.74, 2.75; docs/model.md, "Still-water hydrostatics"). The hull is a
closed polyhedron. Its triangles are placed in the pose, clipped by the calm-water plane
z = 0 (each clipped piece is a triangle or a quadrilateral, split into two triangles),
and the submerged solid is integrated with the divergence theorem. All vector fields are
chosen to vanish on z = 0 (F = (0, 0, z), (0, 0, x z), (0, 0, z^2 / 2), ...), so the
waterplane "lid" that closes the submerged solid contributes nothing to the volume
integrals and never has to be built. The waterplane's own area and moments follow from
the same closure: for F = (0, 0, x^k y^l), div F = 0, so the lid integral equals minus
the wetted-surface integral of x^k y^l n_z. Over a flat triangle every integrand here is
a polynomial of degree <= 2, integrated exactly by

    int_T u w dS = A / 12 * (sum_i u_i w_i + (sum_i u_i)(sum_i w_i)),

so the results are exact for the polyhedron (round-off only): no sampling. lol-core
integrates (``lol_core::hull``, in parallel over attitudes); this module turns its
integrals into hydrostatic properties.

Frames (docs/conventions.md). The pose is given either in the yaw-aligned frame
(x_h horizontal forward, y_h horizontal to port, z up, origin on calm water below the
hull reference point) by (z of the reference point, heel, trim), with the hull rotated by
R = Ry(trim) Rx(heel) about the reference point; or, with :func:`hydrostatics_pose`, by
any rotation R_ES and reference-point position in E (results then in E). Yaw and
horizontal position do not change the still-water wrench. Positive heel (roll) lifts
port and immerses starboard; positive trim (pitch) puts the bow down.

Everything is vectorised over poses: pass arrays of poses, not a loop.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .hull import Hull

__all__ = ["HydrostaticState", "hydrostatics", "hydrostatics_pose", "rotation_heel_trim",
           "RHO_SEAWATER", "GRAVITY"]

from .. import _core
from ..constants import GRAVITY, RHO_SEAWATER  # noqa: E402  (one home: constants.py)
from ..errors import InputError

# names of the integrals returned by the kernel, in order
_FIELDS = ("volume", "vx", "vy", "vz", "waterplane_area", "wx", "wy", "wxx", "wyy", "wxy",
           "wetted_area")


def rotation_heel_trim(heel, trim):
    """R = Ry(trim) Rx(heel) (DIN ISO 8855 with yaw = 0), shape (..., 3, 3): lol-core's
    rotations (the table's placement uses the same)."""
    heel, trim = np.broadcast_arrays(np.asarray(heel, float), np.asarray(trim, float))
    r = _core.rotation_heel_trim(np.ascontiguousarray(heel.ravel()), np.ascontiguousarray(trim.ravel()))
    return r.reshape(heel.shape + (3, 3))


def integrate(points: np.ndarray, faces: np.ndarray, rotation: np.ndarray,
               translation: np.ndarray) -> np.ndarray:
    """The kernel, in lol-core (``lol_core::hull::clipped_integrals``, parallel over
    rotations). ``points`` (n, 3) hull vertices relative to the rotation centre,
    ``rotation`` (P, 3, 3), ``translation`` (P, 3). Returns (len(_FIELDS), P) integrals in
    the frame of the pose (z = 0 the water plane)."""
    raw = _core.clipped_integrals(np.ascontiguousarray(points, dtype=float),
                                  np.ascontiguousarray(faces, dtype=np.int64),
                                  np.ascontiguousarray(rotation, dtype=float).reshape(-1, 3, 3),
                                  np.ascontiguousarray(translation, dtype=float).reshape(-1, 3))
    return raw.T


@dataclass(frozen=True)
class HydrostaticState:
    """Hydrostatic properties of a hull in one or many poses (arrays of the pose shape).

    All positions and moments are in the frame of the pose: the yaw-aligned frame with
    its origin on calm water vertically below/above the hull reference point for
    :func:`hydrostatics`, or E for :func:`hydrostatics_pose`. z = 0 is the water plane.

    Attributes
    ----------
    volume : displaced volume [m^3]
    centre_of_buoyancy : (..., 3) [m]
    waterplane_area : [m^2]
    waterplane_centroid : (..., 2) centroid (x, y) of the waterplane [m] (NaN if no waterplane)
    waterplane_inertia : (..., 3) second moments about the waterplane centroid
        [I_xx = int (y-y_F)^2 dA, I_yy = int (x-x_F)^2 dA, I_xy = int (x-x_F)(y-y_F) dA] [m^4]
    wetted_area : [m^2]
    volume_moment : (..., 3) first moment of the displaced volume, int r dV [m^4]
    rho, g : water density [kg/m^3] and gravity [m/s^2] used for forces
    reference_position : (..., 3) position of the hull reference point in this frame
    """

    volume: np.ndarray
    volume_moment: np.ndarray
    centre_of_buoyancy: np.ndarray
    waterplane_area: np.ndarray
    waterplane_centroid: np.ndarray
    waterplane_inertia: np.ndarray
    wetted_area: np.ndarray
    rho: float
    g: float
    reference_position: np.ndarray

    @property
    def buoyancy(self) -> np.ndarray:
        """Buoyancy force rho g V [N] (upward)."""
        return self.rho * self.g * self.volume

    @property
    def force(self) -> np.ndarray:
        """(..., 3) hydrostatic force [N]: (0, 0, rho g V); exactly vertical in still water."""
        f = np.zeros(self.volume.shape + (3,))
        f[..., 2] = self.buoyancy
        return f

    def moment_about(self, point) -> np.ndarray:
        """(..., 3) hydrostatic moment [N m] about ``point`` (in this frame):
        (r_B - point) x (0, 0, rho g V)."""
        # rho g (int r dV - V point) x e_z; finite (zero) also when nothing is immersed
        d = self.volume_moment - self.volume[..., None] * np.asarray(point, float)
        m = np.zeros_like(d)
        m[..., 0] = self.rho * self.g * d[..., 1]
        m[..., 1] = -self.rho * self.g * d[..., 0]
        return m

    @property
    def moment(self) -> np.ndarray:
        """(..., 3) moment [N m] about the hull reference point."""
        return self.moment_about(self.reference_position)

    @property
    def transverse_metacentric_radius(self) -> np.ndarray:
        """BM_T = I_xx / V [m] (about the waterplane's longitudinal centroidal axis)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.waterplane_inertia[..., 0] / self.volume

    @property
    def longitudinal_metacentric_radius(self) -> np.ndarray:
        """BM_L = I_yy / V [m]."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return self.waterplane_inertia[..., 1] / self.volume


def _state(raw: np.ndarray, shape, rho, g, ref_pos) -> HydrostaticState:
    r = dict(zip(_FIELDS, raw))
    vol = r["volume"]
    with np.errstate(divide="ignore", invalid="ignore"):
        cob = np.stack([r["vx"], r["vy"], r["vz"]], -1) / vol[:, None]
        a = r["waterplane_area"]
        xf, yf = r["wx"] / a, r["wy"] / a
        ixx = r["wyy"] - a * yf * yf
        iyy = r["wxx"] - a * xf * xf
        ixy = r["wxy"] - a * xf * yf
    none = vol <= 0
    cob[none] = np.nan
    return HydrostaticState(
        volume=vol.reshape(shape),
        volume_moment=np.stack([r["vx"], r["vy"], r["vz"]], -1).reshape(shape + (3,)),
        centre_of_buoyancy=cob.reshape(shape + (3,)),
        waterplane_area=a.reshape(shape),
        waterplane_centroid=np.stack([xf, yf], -1).reshape(shape + (2,)),
        waterplane_inertia=np.stack([ixx, iyy, ixy], -1).reshape(shape + (3,)),
        wetted_area=r["wetted_area"].reshape(shape),
        rho=float(rho), g=float(g),
        reference_position=np.asarray(ref_pos).reshape(shape + (3,)),
    )


def _check_env(rho, g):
    if not (np.isfinite(rho) and rho > 0):
        raise InputError(f"water density rho must be positive, got {rho!r}")
    if not (np.isfinite(g) and g > 0):
        raise InputError(f"gravity g must be positive, got {g!r}")


def raw_integrals(hull: Hull, z, heel, trim):
    """The kernel's integrals (rows as in ``_FIELDS``) for yaw-aligned poses, shape
    (len(_FIELDS),) + broadcast shape of the pose arrays."""
    z, heel, trim = np.broadcast_arrays(*(np.asarray(a, float) for a in (z, heel, trim)))
    if not (np.all(np.isfinite(z)) and np.all(np.isfinite(heel)) and np.all(np.isfinite(trim))):
        raise InputError("pose (z, heel, trim) contains non-finite values")
    rot = rotation_heel_trim(heel.reshape(-1), trim.reshape(-1))
    trans = np.zeros((rot.shape[0], 3))
    trans[:, 2] = z.reshape(-1)
    raw = integrate(hull.vertices - hull.reference_point, hull.faces, rot, trans)
    return raw.reshape((len(_FIELDS),) + z.shape)


def hydrostatics(hull: Hull, z, heel=0.0, trim=0.0, *, rho: float = RHO_SEAWATER,
                 g: float = GRAVITY) -> HydrostaticState:
    """Exact hydrostatics in the yaw-aligned frame for poses (z, heel, trim).

    Parameters
    ----------
    hull : Hull
    z : array_like
        Height of the hull reference point above calm water [m] (negative: below).
    heel, trim : array_like
        Roll and pitch [rad]; the hull is rotated by Ry(trim) Rx(heel) about its reference
        point. ``z``, ``heel``, ``trim`` broadcast against each other.
    rho, g : float
        Water density [kg/m^3] and gravity [m/s^2].
    """
    _check_env(rho, g)
    raw = raw_integrals(hull, z, heel, trim)
    shape = raw.shape[1:]
    ref_pos = np.zeros((int(np.prod(shape)), 3))
    ref_pos[:, 2] = np.broadcast_to(np.asarray(z, float), shape).reshape(-1)
    return _state(raw.reshape(len(_FIELDS), -1), shape, rho, g, ref_pos)


def hydrostatics_pose(hull: Hull, rotation, position, *, cog=None, rho: float = RHO_SEAWATER,
                      g: float = GRAVITY) -> HydrostaticState:
    """Exact hydrostatics for general poses, results in E.

    ``rotation``: (..., 3, 3) R_ES (hull axes to E); ``position``: (..., 3) position in E
    (z up, z = 0 calm water) of the hull reference point, or of the ship COG if ``cog``
    (hull coordinates) is given. Use ``state.moment_about(r_G)`` for the moment about the
    COG.
    """
    _check_env(rho, g)
    rot = np.asarray(rotation, float)
    pos = np.asarray(position, float)
    if rot.shape[-2:] != (3, 3) or pos.shape[-1] != 3:
        raise InputError(f"rotation must be (..., 3, 3) and position (..., 3), got {rot.shape}, {pos.shape}")
    if cog is not None:  # reference point = COG + R (ref - cog)
        pos = pos + np.einsum("...ij,j->...i", rot, hull.reference_point - np.asarray(cog, float))
    shape = np.broadcast_shapes(rot.shape[:-2], pos.shape[:-1])
    rot = np.broadcast_to(rot, shape + (3, 3)).reshape(-1, 3, 3)
    pos = np.broadcast_to(pos, shape + (3,)).reshape(-1, 3)
    raw = integrate(hull.vertices - hull.reference_point, hull.faces, rot, pos)
    return _state(raw, shape, rho, g, pos)
