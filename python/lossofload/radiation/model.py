"""The state-space model of the radiation memory force: `RadiationModel`, one
`ElementFit` per element, its real realization (`real_state_space`) and OpenFAST
HydroDyn output (`write_hydrodyn_ss`). Fitted by :func:`lossofload.radiation.fit_radiation`.

State-space layout (what the Rust core receives, `RadiationModel.state_arrays`)
-----------------------------------------------------------------------------
One entry per carried state k, all elements concatenated in row-major element order
(i influenced, j radiating):

    influenced[k], radiating[k]  : int     element (i, j) of the state
    pole[k]                      : complex a_k, Re a_k < 0
    residue[k]                   : complex c_k
    weight[k]                    : 2.0 for a conjugate pair carried as one state
                                   (the one with Im a_k > 0), 1.0 for a real pole
                                   (then Im a_k = Im c_k = 0)

    dx_k/dt = a_k x_k + v[radiating[k]]           (complex x_k, x_k(0) = 0)
    mu[i]   = sum_{k: influenced[k] = i} weight[k] * Re(c_k x_k)
    force on the body = -mu

so the kernel is K_ij(t) = sum_k weight_k Re(c_k exp(a_k t)) and the transfer function
(eq. 2.82) H_ij(w) = sum_k [c_k / (i w - a_k) + (pair) conj(c_k) / (i w - conj(a_k))],
with Re H = B(w) and Im H = w (A(w) - A_inf) of the fit (eq. 2.83).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..dofs import DOF_NAMES
from .certificate import PassivityCertificate, certify
from .realisation import real_state_space
from .storage import StorageFunction

#: K'(0) = sum Re(a c) of an element within this fraction of sum |Re(a c)| is zero (rounding).
SLOPE_RTOL = 1e-12


def element_transfer(poles, residues, pair, omega):
    iw = 1j * np.asarray(omega, dtype=float)[:, None]
    h = residues / (iw - poles)
    h = h + np.where(pair, np.conj(residues) / (iw - np.conj(poles)), 0.0)
    return h.sum(axis=1)


def element_impulse(poles, residues, pair, t):
    t = np.asarray(t, dtype=float)[:, None]
    weight = np.where(pair, 2.0, 1.0)
    return (weight * (residues * np.exp(poles * t)).real).sum(axis=1)


@dataclass
class ElementFit:
    """The fit of one element K_ij: states in the module's layout, plus its report."""

    influenced: int
    radiating: int
    poles: np.ndarray
    residues: np.ndarray
    pair: np.ndarray
    origin: np.ndarray  # per state: "prony", "flipped", "low-frequency", "high-frequency", "coupled"
    kernel_error: float = math.nan  # max |K_fit - K| / max |K| over the fitted samples
    damping_error: float = math.nan  # max |B_fit - B| / max |B| over the BEM frequencies
    prony_kernel_error: float = math.nan  # the same before the passivity corrections
    prony_damping_error: float = math.nan
    added_mass_error: float = math.nan  # max |A_fit - A| / max |A - A_inf| over the BEM frequencies
    prony_added_mass_error: float = math.nan

    @property
    def n_states(self) -> int:
        return int(self.poles.size)

    @property
    def order(self) -> int:
        """Number of poles, a conjugate pair counting two (the dissertation's order)."""
        return int(self.poles.size + self.pair.sum())

    def transfer(self, omega) -> np.ndarray:
        return element_transfer(self.poles, self.residues, self.pair, omega)

    def impulse_response(self, t) -> np.ndarray:
        return element_impulse(self.poles, self.residues, self.pair, t)

    def high_frequency_slope(self) -> float:
        """s = sum Re(a_k c_k) over all poles (eq. 2.112): Re H ~ -s / w^2 as w -> inf.

        K'(0) = s, and a zero-slope fit makes s zero only to the rounding of its terms,
        whose sign is then that of the rounding (it flips under a change of units or a
        1e-14 change of the data): an s within `SLOPE_RTOL` of the sum of the terms'
        magnitudes is returned as 0, so that no decision is taken on its sign."""
        weight = np.where(self.pair, 2.0, 1.0)
        terms = weight * (self.poles * self.residues).real
        s = float(np.sum(terms))
        return 0.0 if abs(s) <= SLOPE_RTOL * float(np.sum(np.abs(terms))) else s

    def with_states(self, poles, residues, pair, origin) -> ElementFit:
        return replace(self, poles=np.concatenate([self.poles, np.asarray(poles, complex)]),
                       residues=np.concatenate([self.residues, np.asarray(residues, complex)]),
                       pair=np.concatenate([self.pair, np.asarray(pair, bool)]),
                       origin=np.concatenate([self.origin, np.asarray(origin, dtype=object)]))


@dataclass
class RadiationModel:
    """A stable state-space model of the radiation memory force, one block per element.

    Elements not listed are zero (dropped as negligible). See the module docstring for
    the state layout handed to the Rust core (`state_arrays`).
    """

    dofs: tuple[str, ...]
    elements: list[ElementFit]
    added_mass_inf: np.ndarray
    reference_point: np.ndarray
    omega_check: np.ndarray  # the grid of the passivity check
    damping_scale: np.ndarray  # (n,) sqrt of the peak diagonal BEM damping, for the check
    passivity_margin: float = math.nan  # min_eigenvalue over omega_check (a scan; the proof: passivity())
    passivity_iterations: int = 0
    diagonal_shift: np.ndarray = field(default_factory=lambda: np.zeros(0))  # damping added by step 6 per DOF
    damping_change: float = 0.0  # max change of B_ii by the enforcement over omega_data / peak B_ii
    coupling_change: float = 0.0  # max change of any B_ij by it over omega_data / sqrt(peak B_ii peak B_jj)
    omega_data: np.ndarray = field(default_factory=lambda: np.zeros(0))  # the BEM frequencies
    source: str = ""
    #: The storage function of the passive model (`storage_function`), once computed.
    storage: StorageFunction | None = None

    def storage_function(self) -> StorageFunction:
        """The energy held in the radiation states as a quadratic form of them
        (:mod:`lossofload.radiation.storage`): computed once (a Riccati solve, about 15 s
        for the demo's 518 real states), then kept with the model (and by `save_model`).
        A lift built from the model afterwards carries it: a sweep's early stop needs it."""
        if self.storage is None:
            from .storage import storage_function

            self.storage = storage_function(self)
        return self.storage

    @property
    def n_dofs(self) -> int:
        return len(self.dofs)

    @property
    def n_states(self) -> int:
        """Complex states carried (a conjugate pair is one state)."""
        return int(sum(e.n_states for e in self.elements))

    def element(self, i: int, j: int) -> ElementFit | None:
        for e in self.elements:
            if e.influenced == i and e.radiating == j:
                return e
        return None

    def transfer(self, omega) -> np.ndarray:
        """H(w), shape (n_omega, n, n), eq. (2.82); Re H = B_fit, Im H = w (A_fit - A_inf)."""
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        h = np.zeros((omega.size, self.n_dofs, self.n_dofs), dtype=complex)
        for e in self.elements:
            h[:, e.influenced, e.radiating] = e.transfer(omega)
        return h

    def damping(self, omega) -> np.ndarray:
        return self.transfer(omega).real

    def added_mass(self, omega) -> np.ndarray:
        omega = np.atleast_1d(np.asarray(omega, dtype=float))
        return self.added_mass_inf + self.transfer(omega).imag / omega[:, None, None]

    def added_mass_zero(self) -> np.ndarray:
        """lim A_fit(w), w -> 0: A_inf - sum over all poles of Re(c / a^2) per element
        (Im H(w) = w sum Re(-c / a^2) + O(w^3) near zero)."""
        a0 = self.added_mass_inf.copy()
        for e in self.elements:
            weight = np.where(e.pair, 2.0, 1.0)
            a0[e.influenced, e.radiating] -= float(np.sum(weight * (e.residues / e.poles ** 2).real))
        return a0

    def impulse_response(self, t) -> np.ndarray:
        """K_fit(t), shape (n_t, n, n)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        k = np.zeros((t.size, self.n_dofs, self.n_dofs))
        for e in self.elements:
            k[:, e.influenced, e.radiating] = e.impulse_response(t)
        return k

    def fastest_pole(self) -> float:
        """max |a_k| [1/s]: an explicit integrator needs dt well below 2.8 / this for RK4."""
        return float(max((np.max(np.abs(e.poles)) for e in self.elements if e.n_states), default=0.0))

    def min_eigenvalue(self, omega=None) -> np.ndarray:
        """Smallest eigenvalue of the Hermitian part of D H(i w) D per frequency (default:
        the check grid `omega_check`), D = diag(1 / damping_scale) so that mixed units do
        not weigh in; for a symmetric model (as `fit_radiation` makes them) the symmetric
        part of D Re H D. A scan: `passivity` is the proof."""
        omega = self.omega_check if omega is None else np.asarray(omega, dtype=float)
        return _min_eig(self.transfer(omega), self.damping_scale)

    def passivity(self, eps: float = 1e-9) -> PassivityCertificate:
        """The exact passivity test (:mod:`lossofload.radiation.certificate`): the bands
        where `min_eigenvalue` is below ``-eps`` (a fraction of the damping scales) at any
        frequency, from the imaginary-axis eigenvalues of the Hamiltonian pencil of
        ``D H D + eps I``, each with its worst point; ``.passive`` when there are none."""

        return certify(self, eps)

    def asymptotic_margin(self) -> float:
        """Smallest eigenvalue of -D S D / w_top^2, S_ij = sum Re(a c) of element ij: Re H ~
        -S / w^2 as w -> inf, so this is the asymptote's D Re H D at the top of the check
        grid, w_top = omega_check[-1]: a fraction of the damping scales like `min_eigenvalue`
        (-D S D alone is in 1/s^2, and a tolerance on it would depend on the units of time)."""
        s = np.zeros((self.n_dofs, self.n_dofs))
        for e in self.elements:
            s[e.influenced, e.radiating] = e.high_frequency_slope()
        top = float(self.omega_check[-1]) if np.size(self.omega_check) and self.omega_check[-1] > 0 else 1.0
        return float(_min_eig(-s[None], self.damping_scale)[0]) / top**2

    def is_passive(self, tol: float = 1e-9) -> bool:
        """Proven passive to within ``tol`` of the damping scales (`passivity`): all poles
        stable, the smallest eigenvalue of the Hermitian part of D H(i w) D at least -tol at
        every frequency (not only on a grid), and the asymptote -D S D as well."""
        return self.passivity(tol).passive

    def fit_report(self) -> list[dict]:
        """One row per element: DOFs, order, states, kernel and damping error, corrections."""
        rows = []
        for e in self.elements:
            origins = list(e.origin)
            rows.append({
                "element": (self.dofs[e.influenced], self.dofs[e.radiating]),
                "order": e.order, "n_states": e.n_states,
                "kernel_error": e.kernel_error, "damping_error": e.damping_error,
                "added_mass_error": e.added_mass_error,
                "prony_kernel_error": e.prony_kernel_error, "prony_damping_error": e.prony_damping_error,
                "prony_added_mass_error": e.prony_added_mass_error,
                "flipped": origins.count("flipped"),
                "corrections": sum(o in ("low-frequency", "high-frequency", "coupled") for o in origins),
            })
        return rows

    def state_arrays(self) -> dict[str, np.ndarray]:
        """Flat per-state arrays for the Rust core (layout: module docstring)."""
        inf_, rad, pole, res, weight = [], [], [], [], []
        for e in sorted(self.elements, key=lambda e: (e.influenced, e.radiating)):
            inf_ += [e.influenced] * e.n_states
            rad += [e.radiating] * e.n_states
            pole.append(e.poles)
            res.append(e.residues)
            weight.append(np.where(e.pair, 2.0, 1.0))
        cat = (lambda x, dt: np.concatenate(x).astype(dt) if x else np.zeros(0, dt))
        return {"influenced": np.asarray(inf_, dtype=np.int64), "radiating": np.asarray(rad, dtype=np.int64),
                "pole": cat(pole, complex), "residue": cat(res, complex), "weight": cat(weight, float)}


_ELEMENT_FLOATS = ("kernel_error", "damping_error", "prony_kernel_error", "prony_damping_error", "added_mass_error",
                   "prony_added_mass_error")
_MODEL_ARRAYS = ("added_mass_inf", "reference_point", "omega_check", "damping_scale", "diagonal_shift", "omega_data")
_STORAGE_FIELDS = ("coordinates", "matrix", "epsilon", "relative_epsilon", "residual")
_MODEL_SCALARS = ("passivity_margin", "passivity_iterations", "damping_change", "coupling_change")


def save_model(model: RadiationModel, path, **extra: str) -> None:
    """Write a fitted model to ``path`` (.npz, no pickle): everything `load_model` needs to
    give the same model back, bit for bit, and the strings ``extra`` (e.g. the hash of
    the data it was fitted to)."""
    els = sorted(model.elements, key=lambda e: (e.influenced, e.radiating))
    counts = np.array([e.n_states for e in els], dtype=np.int64)
    cat = (lambda xs, dt: np.concatenate(xs).astype(dt) if xs else np.zeros(0, dt))
    out: dict[str, Any] = {name: np.asarray(getattr(model, name), float) for name in _MODEL_ARRAYS}
    out.update({name: np.asarray(getattr(model, name), float) for name in _MODEL_SCALARS})
    out.update(dofs=np.array(model.dofs, dtype=str), source=np.array(model.source, dtype=str),
               element_index=np.array([(e.influenced, e.radiating) for e in els], dtype=np.int64).reshape(-1, 2),
               element_states=counts, poles=cat([e.poles for e in els], complex),
               residues=cat([e.residues for e in els], complex), pair=cat([e.pair for e in els], bool),
               origin=cat([np.asarray(e.origin, dtype=str) for e in els], str),
               element_floats=np.array([[getattr(e, f) for f in _ELEMENT_FLOATS] for e in els], float
                                       ).reshape(-1, len(_ELEMENT_FLOATS)))
    if model.storage is not None:
        out.update({f"storage_{name}": np.asarray(getattr(model.storage, name)) for name in _STORAGE_FIELDS})
    out.update({f"extra_{k}": np.array(v, dtype=str) for k, v in extra.items()})
    np.savez(path, **out)


def load_model(path) -> tuple[RadiationModel, dict[str, str]]:
    """The model `save_model` wrote, and its extra strings."""
    with np.load(path, allow_pickle=False) as z:
        bounds = np.concatenate([[0], np.cumsum(z["element_states"])])
        # each z[name] reads the array from the file anew: once each, not once an element
        poles, residues, pair, origin = z["poles"], z["residues"], z["pair"], z["origin"].astype(object)
        element_floats = z["element_floats"]
        elements = []
        for k, (i, j) in enumerate(z["element_index"]):
            sl = slice(int(bounds[k]), int(bounds[k + 1]))
            floats = dict(zip(_ELEMENT_FLOATS, (float(v) for v in element_floats[k])))
            elements.append(ElementFit(int(i), int(j), poles[sl].copy(), residues[sl].copy(), pair[sl].copy(),
                                       origin[sl].copy(), **floats))
        model = RadiationModel(dofs=tuple(str(d) for d in z["dofs"]), elements=elements,
                               **{name: z[name].copy() for name in _MODEL_ARRAYS},
                               passivity_margin=float(z["passivity_margin"]),
                               passivity_iterations=int(z["passivity_iterations"]),
                               damping_change=float(z["damping_change"]), coupling_change=float(z["coupling_change"]),
                               source=str(z["source"]))
        if "storage_matrix" in z.files:
            model.storage = StorageFunction(z["storage_coordinates"].copy(), z["storage_matrix"].copy(),
                                            z["storage_epsilon"].copy(), float(z["storage_relative_epsilon"]),
                                            float(z["storage_residual"]))
        extra = {k[len("extra_"):]: str(z[k]) for k in z.files if k.startswith("extra_")}
    return model, extra


def write_hydrodyn_ss(model: RadiationModel, path) -> None:
    """Write the model as an OpenFAST HydroDyn state-space file (``.ss``, RdtnMod = 2).

    Layout as HydroDyn's SS_Radiation reads it: a title line; the six enabled-DOF
    flags; the number of states; the states per DOF; then A (n x n), B (n x 6) and C
    (6 x n) row by row. The realization is `real_state_space`, states grouped by the
    radiating DOF; DOFs the model lacks are written as disabled with no states. SI
    units, body axes about the model's reference point (the file cannot say which:
    keep it with the model). HydroDyn adds its output y = C x to the platform load as
    it is (SS_Radiation's CalcOutput, WAMIT_CalcOutput: F_Rdtn = y, no scaling), so
    the file's C is the negative of ours: y = -mu, the radiation force.
    """
    from pathlib import Path


    a_mat, b_mat, c_mat, per_dof = real_state_space(model)
    index = [DOF_NAMES.index(d) for d in model.dofs]
    n = a_mat.shape[0]
    b6 = np.zeros((n, 6))
    c6 = np.zeros((6, n))
    spdof = np.zeros(6, dtype=int)
    enabled = np.zeros(6, dtype=int)
    for k, dof in enumerate(index):
        b6[:, dof] = b_mat[:, k]
        c6[dof, :] = -c_mat[k, :]  # HydroDyn: force = C x
        spdof[dof] = per_dof[k]
        enabled[dof] = 1
    lines = [f"lossofload radiation state space (Prony fit, Hatecke 2016 Section 2.5, refined) from {model.source}",
             " ".join(str(v) for v in enabled) + "   %Enabled DoFs",
             f"{n}   %Radiation states",
             " ".join(str(v) for v in spdof) + "   %Radiation states per DOFs"]
    for matrix in (a_mat, b6, c6):
        lines += [" ".join(f"{v: .10e}" for v in row) for row in matrix]
    Path(path).write_text("\n".join(lines) + "\n")


def _min_eig(h: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """Smallest eigenvalue of the Hermitian part of D h D per frequency (h (n_omega, n, n),
    complex or real), D = diag(1 / scale). Where Im h is symmetric (a symmetric model)
    that part is real: the symmetric part of D Re h D, computed as a real matrix."""
    d = 1.0 / scale
    if np.iscomplexobj(h) and not np.array_equal(h.imag, np.swapaxes(h.imag, 1, 2)):
        m = h * d[None, :, None] * d[None, None, :]
        return np.linalg.eigvalsh(0.5 * (m + np.conj(np.swapaxes(m, 1, 2))))[:, 0]
    m = h.real * d[None, :, None] * d[None, None, :]
    return np.linalg.eigvalsh(0.5 * (m + np.swapaxes(m, 1, 2)))[:, 0]
