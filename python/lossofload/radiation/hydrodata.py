"""Frequency-domain hydrodynamic data of a rigid body: A(omega), B(omega), A_inf and the
first-order wave excitation X(omega, heading).

One class, `HydroData`, with its quality report (`HydroData.quality`) and the passivity
pre-check of the fit (`passive_data`); the readers that fill it from the files BEM codes
write (`read_capytaine`, `read_wamit`, `read_nemoh`, `read_hams`) are in
:mod:`lossofload.io.bem`.

Conventions (docs/conventions.md): DOF order surge, sway, heave, roll, pitch, yaw,
in body axes about the data's reference point; SI units; matrices are indexed
``[influenced, radiating]`` -- element (i, j) is the force on DOF i due to motion
of DOF j, Capytaine's (influenced_dof, radiating_dof) and WAMIT's (I, J). The excitation X
is the package's (docs/conventions.md, "Waves and excitation"): a wave of elevation
``a cos(omega t + p)`` at the reference point exerts ``Re(a e^{ip} X e^{i omega t})``.
"""
from __future__ import annotations

import math
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike

from ..constants import GRAVITY, RHO_SEAWATER
from ..dofs import DOF_INDEX, DOF_NAMES, dof_name
from ..errors import InputError, PassivityError
from ..results import describe
from .retardation import UNDAMPED_RTOL, retardation_functions, significant_elements, tail_ratio

#: A and B are symmetrised always; an asymmetry above this (relative to the geometric
#: mean of the two diagonal scales, see `HydroData._check_symmetric`) gets a
#: HydroDataWarning naming the worst element and frequency. Real zero-speed BEM data are
#: symmetric only to 7-75 % at some frequencies (coarse meshes, irregular frequencies).
SYMMETRY_WARN = 1e-3
#: A suggested opt-in limit (``symmetry_rtol=``) that raises instead: a coarse BEM mesh
#: gives a few per cent (the barge of the tests: 4 % in sway-roll damping).
SYMMETRY_RTOL = 0.05
#: B(omega) counts as positive semi-definite at a frequency when the smallest eigenvalue of
#: D^-1/2 B(omega) D^-1/2 (D = diag of max over omega |B_ii|, the diagonal scales) is at
#: least -NONPASSIVE_TOL. BEM noise stays far below: the tilted barge of the tests reaches
#: -1.2e-5; data below -1e-3 are not passive, and no passive fit can follow them.
NONPASSIVE_TOL = 1e-3
#: `HydroData.quality` / `spikes`: a point off the line through its two neighbours by more
#: than this fraction of the element's diagonal ranges (and 3 times its neighbours' own).
SPIKE_RTOL = 0.02
#: A wave heading is one of the data's headings when within this [rad] (modulo 2 pi).
HEADING_TOLERANCE = 1e-9


class HydroDataWarning(UserWarning):
    """Something about the data that a user must know, but that does not stop a fit."""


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
    excitation : (n_omega, n_headings, n) complex or None
        First-order wave excitation (Froude-Krylov plus diffraction) per unit wave amplitude
        [N/m, N m/m] about `reference_point`, in the package's convention: a regular wave
        of heading beta whose elevation at the reference point's plan position is
        ``a cos(omega t + p)`` exerts ``Re(a e^{ip} X e^{i omega t})``. None: the source
        holds none.
    headings : (n_headings,) float or None
        The excitation's wave headings [rad], the direction the waves travel to (0 towards
        +x, pi/2 towards +y of the data's axes); distinct; given with `excitation` only.
    source : str
        Where the data came from (file name), quoted in error messages.
    attrs : dict
        What the producer of the data states about them (lossofload.bem.capytaine: the
        mesh, the settings, the mesh-convergence change); kept by copies, not compared.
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
    excitation: np.ndarray | None = None
    headings: np.ndarray | None = None
    symmetry_rtol: float | None = field(default=None, repr=False, compare=False)
    attrs: dict = field(default_factory=dict, compare=False)
    # relative asymmetry |X_ij - X_ji| / sqrt(s_i s_j) per frequency of the matrices as given,
    # before symmetrisation (see _check_symmetric), for `quality`
    _asymmetry: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self.dofs = tuple(dof_name(d) for d in self.dofs)
        order = [DOF_INDEX[d.lower()] for d in self.dofs]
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
        self.attrs = dict(self.attrs)  # a copy's attrs are its own
        self._check_excitation()
        self._check_finite()
        self._check_symmetric()

    def _check_excitation(self) -> None:
        if (self.excitation is None) != (self.headings is None):
            raise InputError(f"{self.source}: excitation and headings go together: give both or neither")
        if self.excitation is None or self.headings is None:
            return
        self.headings = np.asarray(self.headings, dtype=float).reshape(-1)
        self.excitation = np.asarray(self.excitation, dtype=complex)
        shape = (self.omega.size, self.headings.size, self.n_dofs)
        if self.excitation.shape != shape:
            raise InputError(f"{self.source}: excitation has shape {self.excitation.shape}, expected {shape} "
                             "(frequencies, headings, DOFs)")
        if not np.all(np.isfinite(self.headings)) or np.unique(self.headings).size != self.headings.size:
            raise InputError(f"{self.source}: headings must be finite and distinct [rad], got {self.headings}")
        bad = np.argwhere(~np.isfinite(self.excitation))
        if bad.size:
            k, m, i = bad[0]
            raise InputError(f"{self.source}: excitation is not finite at omega = {self.omega[k]:.6g} rad/s, "
                             f"heading {np.degrees(self.headings[m]):.6g} deg, DOF {self.dofs[i]}")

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
            self._asymmetry[name] = excess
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
        return self.dofs.index(dof_name(dof))

    def select(self, dofs: Iterable[str]) -> HydroData:
        """The data restricted to a subset of DOFs (kept in the standard order)."""
        wanted = sorted({dof_name(d) for d in dofs}, key=lambda d: DOF_INDEX[d.lower()])
        missing = [d for d in wanted if d not in self.dofs]
        if missing:
            raise InputError(f"{self.source}: DOFs {missing} are not in the data ({self.dofs})")
        idx = np.array([self.dofs.index(d) for d in wanted])
        sub = np.ix_(idx, idx)

        def pick(m):
            return None if m is None else m[sub]

        sub_data = replace(self, dofs=tuple(wanted),
                           added_mass=self.added_mass[:, idx][:, :, idx],
                           radiation_damping=self.radiation_damping[:, idx][:, :, idx],
                           added_mass_inf=pick(self.added_mass_inf),
                           added_mass_zero=pick(self.added_mass_zero),
                           hydrostatic_stiffness=pick(self.hydrostatic_stiffness),
                           excitation=None if self.excitation is None else self.excitation[:, :, idx])
        sub_data._asymmetry = {k: v[:, idx][:, :, idx] for k, v in self._asymmetry.items()}
        return sub_data

    def transferred(self, point: Sequence[float]) -> HydroData:
        """The same data about another reference point (e.g. the ship COG), body axes.

        Rigid-body kinematics: the velocity at the old point P is u_P = T u_Q with
        ``T = [[I, -[r]x], [0, I]]``, r = P - Q; the wrench about Q is f_Q = T^T f_P.
        Hence X_Q = T^T X_P T for X = A(omega), B(omega), A_inf, A_0 (the
        hydrostatic stiffness is not a tensor of this kind -- its gravity terms
        depend on the point -- and is dropped). All six DOFs are required unless the shift is zero.

        The excitation wrench moves the same way, ``f_Q = T^T f_P``: the force stays, the moment
        becomes ``M_Q = M_P + (P - Q) x F``. Its phase is that of the wave at the reference
        point's plan position, so it is moved too: ``X_Q = X_P exp(i k (dx cos beta + dy sin
        beta))`` with (dx, dy) the horizontal shift Q - P and k the wave number of omega at
        the data's g and depth (`lossofload.waves.wave_number`).
        """
        new_point = np.asarray(point, dtype=float).reshape(3)
        r = self.reference_point - new_point
        if not np.any(r):
            return replace(self, reference_point=new_point)
        if self.dofs != DOF_NAMES:
            raise InputError(f"{self.source}: transfer to another reference point needs all six DOFs, "
                             f"the data hold {self.dofs}")
        t = rigid_transfer(self.reference_point, new_point)

        def move(m):
            return None if m is None else t.T @ m @ t

        excitation = None
        if self.excitation is not None and self.headings is not None:
            # row vectors: f_Q = T^T f_P is f_P @ T; then the phase to the new plan position
            excitation = (self.excitation @ t) * self.excitation_phase_shift(new_point - self.reference_point)
        return replace(self, reference_point=new_point,
                       added_mass=t.T @ self.added_mass @ t,
                       radiation_damping=t.T @ self.radiation_damping @ t,
                       added_mass_inf=move(self.added_mass_inf),
                       added_mass_zero=move(self.added_mass_zero),
                       hydrostatic_stiffness=None, excitation=excitation)

    def heading_index(self, heading: float) -> int | None:
        """The index of the data's heading that ``heading`` [rad] is (within
        `HEADING_TOLERANCE`, modulo 2 pi), or None: excitation is never interpolated
        between headings. Needs the excitation's headings."""
        assert self.headings is not None
        gap = np.abs(np.angle(np.exp(1j * (float(heading) - np.asarray(self.headings, float)))))
        if not np.all(np.isfinite(gap)):
            return None
        k = int(np.argmin(gap))
        return k if gap[k] <= HEADING_TOLERANCE else None

    def excitation_at(self, omega, heading: int) -> np.ndarray:
        """The excitation (n, n_dofs) at frequencies ``omega`` inside the data's range, at
        the data's heading number ``heading``: linear in omega between the data's
        frequencies, real and imaginary parts apart (the one interpolation of X that the
        time domain and the RAO share)."""
        assert self.excitation is not None
        w = np.asarray(omega, float)
        x = self.excitation[:, heading, :]
        return np.stack([np.interp(w, self.omega, x[:, i].real) + 1j * np.interp(w, self.omega, x[:, i].imag)
                         for i in range(x.shape[1])], axis=-1)

    def excitation_phase_shift(self, shift: Sequence[float]) -> np.ndarray:
        """The factor ``exp(i k (dx cos beta + dy sin beta))``, shape (n_omega, n_headings, 1),
        that takes an excitation whose phase is that of the wave at a point P to the phase
        of the wave at P + shift (only the horizontal dx, dy count): a wave of elevation
        ``a cos(omega t)`` at P + shift has ``a cos(omega t + k s)`` at P (s the shift along
        the heading: the crest passes P first), so it exerts ``Re(a e^{i k s} X_P e^{i omega
        t})``. k from the data's omega, g and water depth."""
        from ..waves.dispersion import wave_number

        if self.headings is None:
            raise InputError(f"{self.source}: the data hold no excitation headings")
        d = np.asarray(shift, dtype=float).reshape(-1)[:2]
        depth = None if math.isinf(self.water_depth) else self.water_depth
        k = wave_number(self.omega, depth=depth, gravity=self.g)
        along = d[0] * np.cos(self.headings) + d[1] * np.sin(self.headings)
        return np.exp(1j * k[:, None] * along[None, :])[:, :, None]

    def drop_frequencies(self, omega_or_mask, *, rtol: float = 1e-6) -> HydroData:
        """A copy without some frequencies: ``omega_or_mask`` is either a boolean mask over
        `omega` (True: drop) or frequencies [rad/s], each matched to one of `omega` within
        ``rtol`` (relative); a frequency not in the data is refused, naming the nearest.
        A_inf, A_0 and the rest are kept as they are (an A_inf estimated from the full
        data stays that estimate)."""
        values = np.atleast_1d(np.asarray(omega_or_mask))
        if values.dtype == bool:
            if values.shape != self.omega.shape:
                raise InputError(f"{self.source}: a mask over {self.omega.size} frequencies is needed, "
                                 f"got shape {values.shape}")
            drop = values
        else:
            drop = np.zeros(self.omega.size, dtype=bool)
            for w in values.astype(float).ravel():
                k = int(np.argmin(np.abs(self.omega - w)))
                if not abs(self.omega[k] - w) <= rtol * abs(w):
                    raise InputError(f"{self.source}: omega = {w:.6g} rad/s is not among the data's frequencies "
                                     f"(nearest {self.omega[k]:.6g} rad/s; rtol = {rtol:g})")
                drop[k] = True
        keep = ~drop
        if np.count_nonzero(keep) < 2:
            raise InputError(f"{self.source}: dropping {np.count_nonzero(drop)} of {self.omega.size} frequencies "
                             "leaves fewer than two")
        out = replace(self, omega=self.omega[keep], added_mass=self.added_mass[keep],
                      radiation_damping=self.radiation_damping[keep],
                      excitation=None if self.excitation is None else self.excitation[keep])
        out._asymmetry = {k: v[keep] for k, v in self._asymmetry.items()}
        return out

    def _spike_deviation(self, name: str, rtol: float = SPIKE_RTOL) -> tuple[np.ndarray, np.ndarray]:
        """Deviation of every point from the line through its two neighbours, per element,
        shape (n_omega, n, n), NaN at the two end frequencies:
        ``|X_ij(w_k) - line_k| / sqrt(r_ii r_jj)`` with r_ii the range over frequency of
        X_ii (max |X_ii| where that is constant); and where it flags an isolated spike:
        above `rtol` and above three times the largest of the same measure at w_{k-3},
        w_{k-2}, w_{k+2}, w_{k+3} (w_{k+-1} carry the spike's own effect), so that smooth
        curvature is not flagged. Needs 5 points."""
        x = getattr(self, name)
        w = self.omega
        dev = np.full(x.shape, np.nan)
        flagged = np.zeros(x.shape, dtype=bool)
        if w.size < 3:
            return dev, flagged
        diag = np.diagonal(x, axis1=1, axis2=2)
        span = np.ptp(diag, axis=0)  # a constant diagonal: its size instead
        span = np.where(span > 0, span, np.max(np.abs(diag), axis=0))
        span = np.where(span > 0, span, 1.0)
        t = (w[1:-1] - w[:-2]) / (w[2:] - w[:-2])
        line = x[:-2] + t[:, None, None] * (x[2:] - x[:-2])
        inner = np.abs(x[1:-1] - line) / np.sqrt(np.outer(span, span))
        dev[1:-1] = inner
        if w.size < 5:
            return dev, flagged
        m = inner.shape[0]
        neighbours = np.zeros_like(inner)
        has = np.zeros(m, dtype=bool)
        for off in (-3, -2, 2, 3):
            idx = np.arange(m) + off
            ok = (idx >= 0) & (idx < m)
            neighbours[ok] = np.maximum(neighbours[ok], inner[idx[ok]])
            has |= ok
        flagged[1:-1] = (inner > rtol) & (~has[:, None, None] | (inner > 3.0 * neighbours))
        return dev, flagged

    def spikes(self, rtol: float = SPIKE_RTOL) -> list[tuple[float, str, str]]:
        """Isolated bad BEM points of the diagonal: (omega, quantity, element) where A_ii or
        B_ii is flagged by the spike measure of `quality` (off the line through its two
        neighbours by more than `rtol` of the element's range over frequency, and by more
        than three times the same measure at the neighbouring points). Typical causes:
        irregular frequencies, a mesh too coarse for the wavelength."""
        found: list[tuple[float, str, str]] = []
        for name in ("added_mass", "radiation_damping"):
            _, flagged = self._spike_deviation(name, rtol)
            for i in range(self.n_dofs):
                for k in np.nonzero(flagged[:, i, i])[0]:
                    found.append((float(self.omega[k]), name, f"({self.dofs[i]}, {self.dofs[i]})"))
        return found

    def damping_definiteness(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per frequency the smallest eigenvalue of D^-1/2 B(omega) D^-1/2 (D = diag of max
        over omega |B_ii|) and its unit eigenvector, over the damped DOFs.

        Returns (eigenvalue (n_omega,), eigenvector (n_omega, n) -- zero on undamped DOFs,
        damped (n,) bool). Passive data have eigenvalues >= 0 (`NONPASSIVE_TOL` for noise):
        the mean power absorbed by radiation, (omega^2/2) xi^H B xi, cannot be negative."""
        b = self.radiation_damping
        diag = np.max(np.abs(np.diagonal(b, axis1=1, axis2=2)), axis=0)
        damped = diag > UNDAMPED_RTOL * np.max(diag) if np.max(diag) > 0 else np.zeros(self.n_dofs, dtype=bool)
        vectors = np.zeros((self.omega.size, self.n_dofs))
        if not np.any(damped):
            return np.zeros(self.omega.size), vectors, damped
        inv = 1.0 / np.sqrt(diag[damped])
        sub = b[:, damped][:, :, damped] * np.outer(inv, inv)
        values, vecs = np.linalg.eigh(0.5 * (sub + np.swapaxes(sub, 1, 2)))
        vectors[:, damped] = vecs[:, :, 0]
        return values[:, 0], vectors, damped

    def nonpassive_report(self, tol: float = NONPASSIVE_TOL) -> tuple[np.ndarray, str]:
        """The frequencies where B(omega) is not positive semi-definite beyond `tol` (see
        `damping_definiteness`), and a description naming the worst five (most negative
        first) with the eigenvalue and the dominant DOFs of its eigenvector (components of
        at least 0.3 of the largest), then how many more."""
        values, vectors, _ = self.damping_definiteness()
        bad = values < -tol
        worst = np.nonzero(bad)[0][np.argsort(values[bad])]
        lines = []
        for k in worst[:5]:
            v = vectors[k]
            order = np.argsort(-np.abs(v))
            dominant = [f"{self.dofs[d]} {v[d]:+.2f}" for d in order if abs(v[d]) >= 0.3 * np.max(np.abs(v))]
            lines.append(f"omega = {self.omega[k]:.6g} rad/s: smallest eigenvalue {values[k]:.3g} "
                         f"(DOFs {', '.join(dominant)})")
        more = f" and {worst.size - 5} more frequencies" if worst.size > 5 else ""
        return self.omega[bad], "; ".join(lines) + more

    def quality(self, *, spike_rtol: float = SPIKE_RTOL, nonpassive_tol: float = NONPASSIVE_TOL,
                decay_tol: float = 0.01):
        """A report on the data as an `xarray.Dataset` (nothing is changed or warned):

        - ``added_mass_asymmetry``, ``radiation_damping_asymmetry`` (influenced, radiating):
          max over omega of |X_ij - X_ji| / sqrt(max|X_ii| max|X_jj|) of the matrices as
          given, before symmetrisation (kept by `select` and `drop_frequencies`; a
          `transferred` copy starts from the symmetrised data), and ``..._asymmetry_omega``
          where it occurs;
        - ``added_mass_spike``, ``radiation_damping_spike`` (omega, influenced, radiating): the
          deviation of each point from the line through its two neighbours over
          sqrt(r_ii r_jj), r_ii the range of X_ii over frequency (NaN at the ends), and
          ``..._spike_flag`` where it is an isolated spike (above `spike_rtol` and three times
          the measure at w_{k+-2}, w_{k+-3}); irregular frequencies show as spikes;
        - ``damping_min_eigenvalue`` (omega): the smallest eigenvalue of D^-1/2 B D^-1/2
          over the damped DOFs, and ``damping_psd`` where it is >= -`nonpassive_tol`;
        - ``excitation_max`` (influenced_dof): max |X_i| over frequency and heading, where the
          data carry an excitation (N/m, N m/m), with its ``headings`` [rad] as an attribute;
        - ``kernel_tail`` (influenced, radiating): max |K_ij| over the last 10 % of
          `retardation_functions`'s default t_max over max |K_ij|, and ``kernel_decayed``
          where it is <= `decay_tol` (or the element is insignificant); ``kernel_significant``
          (influenced, radiating): the elements a fit keeps (max |K_ij| at least 1e-3 of
          sqrt(max |K_ii| max |K_jj|)).
        """
        import xarray as xr


        dims2 = ("influenced_dof", "radiating_dof")
        dims3 = ("omega",) + dims2
        data: dict[str, tuple] = {}
        for name in ("added_mass", "radiation_damping"):
            excess = self._asymmetry.get(name, np.zeros(getattr(self, name).shape))
            k = np.argmax(excess, axis=0)
            data[f"{name}_asymmetry"] = (dims2, np.max(excess, axis=0), {
                "long_name": f"largest relative asymmetry of {name.replace('_', ' ')} over frequency",
                "units": "1", "description": "|X_ij - X_ji| / sqrt(max|X_ii| max|X_jj|) before symmetrisation"})
            data[f"{name}_asymmetry_omega"] = (dims2, self.omega[k], {
                "long_name": f"frequency of the largest asymmetry of {name.replace('_', ' ')}", "units": "rad/s"})
            dev, flagged = self._spike_deviation(name, spike_rtol)
            data[f"{name}_spike"] = (dims3, dev, {
                "long_name": f"deviation of {name.replace('_', ' ')} from the line through its neighbours",
                "units": "1", "description": "|X_ij(w_k) - line through w_k-1, w_k+1| / sqrt(r_ii r_jj), "
                                             "r_ii the range of X_ii over frequency; NaN at the end points"})
            data[f"{name}_spike_flag"] = (dims3, flagged, {
                "long_name": f"isolated spike of {name.replace('_', ' ')}",
                "description": f"deviation > {spike_rtol:g} and > 3 x that at w_k+-2, w_k+-3"})
        values, _, damped = self.damping_definiteness()
        data["damping_min_eigenvalue"] = ("omega", values, {
            "long_name": "smallest eigenvalue of the scaled radiation damping", "units": "1",
            "description": "of D^-1/2 B D^-1/2, D = diag(max over omega |B_ii|), over the damped DOFs "
                           f"({', '.join(d for d, ok in zip(self.dofs, damped) if ok)})"})
        data["damping_psd"] = ("omega", values >= -nonpassive_tol, {
            "long_name": "radiation damping positive semi-definite (passive data)",
            "description": f"damping_min_eigenvalue >= -{nonpassive_tol:g}"})
        kernel = retardation_functions(self, decay_tol=decay_tol, warn=False)
        data["kernel_tail"] = (dims2, tail_ratio(kernel.kernel), {
            "long_name": "tail level of the retardation function relative to its peak", "units": "1",
            "description": "max |K_ij| over the last 10 % of t in [0, t_max] / max |K_ij|"})
        peak = np.max(np.abs(kernel.kernel), axis=0)
        data["kernel_significant"] = (dims2, significant_elements(np.diagonal(peak), peak, 1e-3), {
            "long_name": "retardation function significant",
            "description": "max |K_ij| >= 1e-3 sqrt(max |K_ii| max |K_jj|) (fit_radiation's default drop_tol)"})
        data["kernel_decayed"] = (dims2, kernel.decayed, {
            "long_name": "retardation function decayed within t_max",
            "description": f"kernel_tail <= {decay_tol:g}, or the element is insignificant"})
        if self.excitation is not None and self.headings is not None:
            data["excitation_max"] = ("influenced_dof", np.max(np.abs(self.excitation), axis=(0, 1)), {
                "long_name": "largest first-order wave excitation over frequency and heading",
                "units": "N/m or N m/m", "headings": self.headings.tolist()})
        ds = xr.Dataset(data, coords={"omega": self.omega, "influenced_dof": list(self.dofs),
                                      "radiating_dof": list(self.dofs)},
                        attrs={"source": self.source, "kernel_t_max": float(kernel.time[-1]),
                               "symmetry_warn": SYMMETRY_WARN, "spike_rtol": spike_rtol,
                               "nonpassive_tol": nonpassive_tol, "decay_tol": decay_tol})
        return describe(ds)

    def to_dataset(self):
        """The data as an `xarray.Dataset` in Capytaine's layout (omega = inf row last). The
        excitation, where there is one, is ``excitation_force`` (omega, wave_direction,
        influenced_dof) in Capytaine's convention, the complex conjugate of X (NaN at omega =
        inf), so that `read_capytaine` reads it back."""
        import xarray as xr

        omega = self.omega
        a, b = self.added_mass, self.radiation_damping
        force = None if self.excitation is None else np.conj(self.excitation)
        if self.added_mass_inf is not None:
            omega = np.append(omega, np.inf)
            a = np.concatenate([a, self.added_mass_inf[None]])
            b = np.concatenate([b, np.zeros((1,) + b.shape[1:])])
            if force is not None:
                force = np.concatenate([force, np.full((1,) + force.shape[1:], np.nan + 0j)])
        dims = ("omega", "influenced_dof", "radiating_dof")
        variables = {"added_mass": (dims, a), "radiation_damping": (dims, b)}
        coords = {}
        if force is not None and self.headings is not None:
            variables["excitation_force"] = (("omega", "wave_direction", "influenced_dof"), force)
            coords["wave_direction"] = self.headings
        return describe(xr.Dataset(
            variables,
            coords={"omega": omega, "influenced_dof": list(self.dofs), "radiating_dof": list(self.dofs),
                    "rho": self.rho, "g": self.g, "water_depth": self.water_depth,
                    "rotation_center": ("space_coordinate", self.reference_point),
                    "space_coordinate": ["x", "y", "z"], **coords},
            attrs={"source": self.source}))


def passive_data(hydro: HydroData, nonpassive: str = "raise", tol: float = NONPASSIVE_TOL) -> HydroData:
    """The data checked for passivity before a fit: where B(omega) is not positive
    semi-definite beyond `tol` (`HydroData.nonpassive_report`) no passive model can follow
    them. ``nonpassive="raise"``: PassivityError naming the frequencies, eigenvalues and
    DOFs, the likely cause and the way out; ``"drop"``: those frequencies are dropped
    (`HydroData.drop_frequencies`) with a HydroDataWarning naming them."""
    if nonpassive not in ("raise", "drop"):
        raise InputError(f"nonpassive must be 'raise' or 'drop', got {nonpassive!r}")
    bad, report = hydro.nonpassive_report(tol)
    if bad.size == 0:
        return hydro
    listed = ", ".join(f"{w:.6g}" for w in bad)
    if nonpassive == "raise":
        raise PassivityError(
            f"{hydro.source}: the radiation damping data themselves are not passive: B(omega) is not positive "
            f"semi-definite beyond {tol:g} of the diagonal scales (eigenvalues of D^-1/2 B D^-1/2) at {report}. "
            "No passive model can follow them. Likely cause: irregular frequencies of the BEM mesh (a lid on "
            "the waterplane removes them) or a mesh too coarse there. Way out: drop them, "
            f"hydro.drop_frequencies([{listed}]), or fit_radiation(..., nonpassive='drop')")
    warnings.warn(f"{hydro.source}: dropped omega = {listed} rad/s, where the damping data are not passive "
                  f"({report}); irregular frequencies?", HydroDataWarning, stacklevel=3)
    return hydro.drop_frequencies(bad)


def rigid_transfer(p: ArrayLike, q: ArrayLike) -> np.ndarray:
    """The 6x6 ``T = [[I, -[r]x], [0, I]]``, r = P - Q, that takes the velocity
    (translation, rotation) about Q to that about P, ``u_P = T u_Q``; a wrench about P
    moves to Q as ``f_Q = T^T f_P``, a radiation matrix as ``T^T X T``."""
    t = np.eye(6)
    t[0:3, 3:6] = -_skew(np.asarray(p, dtype=float).reshape(3) - np.asarray(q, dtype=float).reshape(3))
    return t


def _skew(r: np.ndarray) -> np.ndarray:
    """[r]x, so that _skew(r) @ w == cross(r, w)."""
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])
