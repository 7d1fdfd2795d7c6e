"""Frequency-domain radiation data of a rigid body: A(omega), B(omega), A_inf.

One class, `HydroData`; the readers that fill it from the files BEM codes write
(`read_capytaine`, `read_wamit`, `read_nemoh`) are in :mod:`lossofload.io.bem`.

Conventions (docs/conventions.md): DOF order surge, sway, heave, roll, pitch, yaw,
in body axes about the data's reference point; SI units; matrices are indexed
``[influenced, radiating]`` -- element (i, j) is the force on DOF i due to motion
of DOF j, Capytaine's (influenced_dof, radiating_dof) and WAMIT's (I, J).
"""
from __future__ import annotations

import math
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from ..constants import GRAVITY, RHO_SEAWATER
from ..errors import InputError
from ..results import describe

DOF_NAMES = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
_DOF_INDEX = {name.lower(): k for k, name in enumerate(DOF_NAMES)}

#: A and B are symmetrised always; an asymmetry above this (relative to the geometric
#: mean of the two diagonal scales, see `HydroData._check_symmetric`) gets a
#: HydroDataWarning naming the worst element and frequency. Real zero-speed BEM data are
#: symmetric only to 7-75 % at some frequencies (coarse meshes, irregular frequencies).
SYMMETRY_WARN = 1e-3
#: A suggested opt-in limit (``symmetry_rtol=``) that raises instead: a coarse BEM mesh
#: gives a few per cent (the barge of the tests: 4 % in sway-roll damping).
SYMMETRY_RTOL = 0.05


class HydroDataWarning(UserWarning):
    """Something about the data that a user must know, but that does not stop a fit."""


def _dof_name(name: str) -> str:
    try:
        return DOF_NAMES[_DOF_INDEX[str(name).strip().lower()]]
    except KeyError:
        raise InputError(
            f"unknown degree of freedom {name!r}: expected one of {', '.join(DOF_NAMES)}"
        ) from None


@dataclass
class HydroData:
    """Added mass and radiation damping of one rigid body over frequency.

    Attributes
    ----------
    omega : (n_omega,) float
        Finite, positive, strictly increasing circular frequencies [rad/s].
    added_mass, radiation_damping : (n_omega, n, n) float
        A(omega), B(omega) indexed ``[frequency, influenced, radiating]``, SI units
        (kg, kg m, kg m^2; N s/m, N s, N m s).
    added_mass_inf : (n, n) float or None
        A at infinite frequency; None only while it is being estimated.
    dofs : tuple of str
        Names of the n DOFs, a subset of `DOF_NAMES` in that order.
    rho, g, water_depth : float
        Water density [kg/m^3], gravity [m/s^2], depth [m] (``inf`` for deep water).
    reference_point : (3,) float
        Point about which the rotational DOFs and moments are taken, in body axes [m].
    added_mass_zero : (n, n) float or None
        A at zero frequency, if the source gives it (kept, not used by the fits).
    hydrostatic_stiffness : (n, n) float or None
        Linear hydrostatic stiffness if the source gives it (WAMIT ``.hst``).
    source : str
        Where the data came from (file name), quoted in error messages.
    """

    omega: np.ndarray
    added_mass: np.ndarray
    radiation_damping: np.ndarray
    added_mass_inf: np.ndarray | None
    dofs: tuple[str, ...] = DOF_NAMES
    rho: float = RHO_SEAWATER
    g: float = GRAVITY
    water_depth: float = math.inf
    reference_point: np.ndarray = field(default_factory=lambda: np.zeros(3))
    added_mass_zero: np.ndarray | None = None
    hydrostatic_stiffness: np.ndarray | None = None
    source: str = "<memory>"
    symmetry_rtol: float | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        self.dofs = tuple(_dof_name(d) for d in self.dofs)
        order = [_DOF_INDEX[d.lower()] for d in self.dofs]
        if len(set(order)) != len(order) or order != sorted(order):
            raise InputError(f"{self.source}: DOFs {self.dofs} must be distinct and in the order "
                             f"{', '.join(DOF_NAMES)}")
        n = len(self.dofs)
        self.omega = np.asarray(self.omega, dtype=float).reshape(-1)
        self.added_mass = np.asarray(self.added_mass, dtype=float)
        self.radiation_damping = np.asarray(self.radiation_damping, dtype=float)
        shape = (self.omega.size, n, n)
        for name in ("added_mass", "radiation_damping"):
            if getattr(self, name).shape != shape:
                raise InputError(f"{self.source}: {name} has shape {getattr(self, name).shape}, "
                                 f"expected {shape} (frequencies, influenced, radiating)")
        if self.omega.size < 2:
            raise InputError(f"{self.source}: at least two finite frequencies are needed")
        if not np.all(np.isfinite(self.omega)) or np.any(self.omega <= 0):
            raise InputError(f"{self.source}: frequencies must be finite and positive "
                             "(pass omega = 0 and omega = inf separately)")
        if np.any(np.diff(self.omega) <= 0):
            k = int(np.nonzero(np.diff(self.omega) <= 0)[0][0])
            raise InputError(f"{self.source}: frequencies must increase strictly; "
                             f"omega[{k}] = {self.omega[k]} >= omega[{k + 1}] = {self.omega[k + 1]}")
        self.reference_point = np.asarray(self.reference_point, dtype=float).reshape(3)
        for name in ("added_mass_inf", "added_mass_zero", "hydrostatic_stiffness"):
            value = getattr(self, name)
            if value is not None:
                value = np.asarray(value, dtype=float)
                if value.shape != (n, n):
                    raise InputError(f"{self.source}: {name} has shape {value.shape}, expected {(n, n)}")
                setattr(self, name, value)
        self._check_finite()
        self._check_symmetric()

    # -- validation ---------------------------------------------------------------

    def _element(self, i: int, j: int) -> str:
        return f"({self.dofs[i]}, {self.dofs[j]}) [element {i + 1},{j + 1}]"

    def _check_finite(self) -> None:
        for name in ("added_mass", "radiation_damping"):
            bad = np.argwhere(~np.isfinite(getattr(self, name)))
            if bad.size:
                k, i, j = bad[0]
                raise InputError(f"{self.source}: {name} is not finite at omega = "
                                 f"{self.omega[k]:.6g} rad/s, element {self._element(i, j)}")
        for name in ("added_mass_inf", "added_mass_zero", "hydrostatic_stiffness"):
            value = getattr(self, name)
            if value is not None and not np.all(np.isfinite(value)):
                i, j = np.argwhere(~np.isfinite(value))[0]
                raise InputError(f"{self.source}: {name} is not finite at element {self._element(i, j)}")

    def _check_symmetric(self) -> None:
        """Symmetrise A and B; warn (HydroDataWarning) where the asymmetry exceeds
        `SYMMETRY_WARN`, naming the worst element and frequency; with the opt-in
        `symmetry_rtol`, raise beyond it instead.

        The scale of element (i, j) is sqrt(s_i s_j) with s_i the largest |X_ii| over
        frequency, so that the check does not depend on the units of mixed elements.
        Zero-speed radiation matrices are symmetric in theory; BEM results are so to a
        few digits, and the fits use the symmetric part.
        """
        for name in ("added_mass", "radiation_damping"):
            x = getattr(self, name)
            diag = np.max(np.abs(np.diagonal(x, axis1=1, axis2=2)), axis=0)
            # floor: a DOF without damping (yaw of an axisymmetric body) carries only noise
            diag = np.maximum(diag, 1e-10 * np.max(diag))
            scale = np.sqrt(np.outer(diag, diag))
            scale = np.where(scale > 0, scale, 1.0)
            excess = np.abs(x - np.swapaxes(x, 1, 2)) / scale
            k, i, j = (int(v) for v in np.unravel_index(int(np.argmax(excess)), excess.shape))
            worst = (f"{name} is not symmetric at omega = {self.omega[k]:.6g} rad/s: "
                     f"element {self._element(i, j)} = {x[k, i, j]:.6g} but "
                     f"{self._element(j, i)} = {x[k, j, i]:.6g} (relative difference {excess[k, i, j]:.2g}")
            if self.symmetry_rtol is not None and excess[k, i, j] > self.symmetry_rtol:
                raise InputError(f"{self.source}: {worst} > symmetry_rtol = {self.symmetry_rtol})")
            if excess[k, i, j] > SYMMETRY_WARN:
                n_bad = int(np.count_nonzero(np.any(excess > SYMMETRY_WARN, axis=(1, 2))))
                warnings.warn(f"{self.source}: {worst}, the worst of {n_bad} frequencies above "
                              f"{SYMMETRY_WARN:g}); the symmetric part (X + X^T) / 2 is used. Pass "
                              "symmetry_rtol= to refuse such data instead", HydroDataWarning, stacklevel=4)
            setattr(self, name, 0.5 * (x + np.swapaxes(x, 1, 2)))
        for name in ("added_mass_inf", "added_mass_zero"):
            value = getattr(self, name)
            if value is not None:
                setattr(self, name, 0.5 * (value + value.T))

    # -- derived data -------------------------------------------------------------

    @property
    def n_dofs(self) -> int:
        return len(self.dofs)

    def index(self, dof: str) -> int:
        return self.dofs.index(_dof_name(dof))

    def select(self, dofs: Iterable[str]) -> HydroData:
        """The data restricted to a subset of DOFs (kept in the standard order)."""
        wanted = sorted({_dof_name(d) for d in dofs}, key=lambda d: _DOF_INDEX[d.lower()])
        missing = [d for d in wanted if d not in self.dofs]
        if missing:
            raise InputError(f"{self.source}: DOFs {missing} are not in the data ({self.dofs})")
        idx = np.array([self.dofs.index(d) for d in wanted])
        sub = np.ix_(idx, idx)

        def pick(m):
            return None if m is None else m[sub]

        return replace(self, dofs=tuple(wanted),
                       added_mass=self.added_mass[:, idx][:, :, idx],
                       radiation_damping=self.radiation_damping[:, idx][:, :, idx],
                       added_mass_inf=pick(self.added_mass_inf),
                       added_mass_zero=pick(self.added_mass_zero),
                       hydrostatic_stiffness=pick(self.hydrostatic_stiffness))

    def transferred(self, point: Sequence[float]) -> HydroData:
        """The same data about another reference point (e.g. the ship COG), body axes.

        Rigid-body kinematics: the velocity at the old point P is u_P = T u_Q with
        ``T = [[I, -[r]x], [0, I]]``, r = P - Q; the wrench about Q is f_Q = T^T f_P.
        Hence X_Q = T^T X_P T for X = A(omega), B(omega), A_inf, A_0 (the
        hydrostatic stiffness is not a tensor of this kind -- its gravity terms
        depend on the point -- and is dropped). All six DOFs are required unless the shift is zero.
        """
        new_point = np.asarray(point, dtype=float).reshape(3)
        r = self.reference_point - new_point
        if not np.any(r):
            return replace(self, reference_point=new_point)
        if self.dofs != DOF_NAMES:
            raise InputError(f"{self.source}: transfer to another reference point needs all six DOFs, "
                             f"the data hold {self.dofs}")
        t = np.eye(6)
        t[0:3, 3:6] = -_skew(r)

        def move(m):
            return None if m is None else t.T @ m @ t

        return replace(self, reference_point=new_point,
                       added_mass=t.T @ self.added_mass @ t,
                       radiation_damping=t.T @ self.radiation_damping @ t,
                       added_mass_inf=move(self.added_mass_inf),
                       added_mass_zero=move(self.added_mass_zero),
                       hydrostatic_stiffness=None)

    def spikes(self, rtol: float = 0.02) -> list[tuple[float, str, str]]:
        """Isolated bad BEM points: (omega, quantity, element) where a diagonal A_ii or
        B_ii sits off the line through its two neighbours by more than `rtol` of the
        element's range over frequency, and by more than three times the same measure
        at the neighbouring points (so that smooth curvature is not flagged). Typical
        causes: irregular frequencies, a mesh too coarse for the wavelength."""
        found: list[tuple[float, str, str]] = []
        w = self.omega
        if w.size < 5:
            return found
        for name in ("added_mass", "radiation_damping"):
            x = np.diagonal(getattr(self, name), axis1=1, axis2=2)
            span = np.ptp(x, axis=0)
            t = (w[1:-1] - w[:-2]) / (w[2:] - w[:-2])
            line = x[:-2] + t[:, None] * (x[2:] - x[:-2])
            dev = np.abs(x[1:-1] - line) / np.where(span > 0, span, 1.0)
            for i in range(self.n_dofs):
                d = dev[:, i]
                for k in range(d.size):
                    neighbours = np.concatenate([d[max(0, k - 3):max(0, k - 1)], d[k + 2:k + 4]])
                    if d[k] > rtol and (neighbours.size == 0 or d[k] > 3.0 * np.max(neighbours)):
                        found.append((float(w[k + 1]), name, f"({self.dofs[i]}, {self.dofs[i]})"))
        return found

    def to_dataset(self):
        """The data as an `xarray.Dataset` in Capytaine's layout (omega = inf row last)."""
        import xarray as xr

        omega = self.omega
        a, b = self.added_mass, self.radiation_damping
        if self.added_mass_inf is not None:
            omega = np.append(omega, np.inf)
            a = np.concatenate([a, self.added_mass_inf[None]])
            b = np.concatenate([b, np.zeros((1,) + b.shape[1:])])
        dims = ("omega", "influenced_dof", "radiating_dof")
        return describe(xr.Dataset(
            {"added_mass": (dims, a, {"units": "SI (kg, kg m, kg m^2)"}),
             "radiation_damping": (dims, b, {"units": "SI (N s/m, N s, N m s)"})},
            coords={"omega": omega, "influenced_dof": list(self.dofs), "radiating_dof": list(self.dofs),
                    "rho": self.rho, "g": self.g, "water_depth": self.water_depth,
                    "rotation_center": ("space_coordinate", self.reference_point),
                    "space_coordinate": ["x", "y", "z"]},
            attrs={"source": self.source}))


def _skew(r: np.ndarray) -> np.ndarray:
    """[r]x, so that _skew(r) @ w == cross(r, w)."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
