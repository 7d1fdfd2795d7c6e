"""The exact passivity test of a radiation model (`certify`, `RadiationModel.passivity`).

The model absorbs the power ``v . mu`` from the ship; over a period of a harmonic motion
``v = Re(V exp(i w t))`` (complex amplitudes V: the DOFs need not move in phase) it
absorbs ``V^* Herm H(i w) V / 2``, ``Herm H = (H + H^*) / 2``. With the scaling of the
check, ``H_s = D H D``, ``D = diag(1 / damping_scale)`` (every diagonal of Re H_s peaks
near 1, so mixed units do not weigh in), the model is passive to within ``eps`` when

    lambda(w) = smallest eigenvalue of Herm H_s(i w)  >=  -eps     for every w >= 0,

i.e. ``H_s + eps I`` is passive. ``eps`` is a fraction of the damping scales: a band where
lambda < -eps is a band where some motion draws more than ``eps`` x the peak damping
from the water. The test proves this, not samples it:

Crossings. ``Phi(s) = H_s(s) + H_s(-s)^T + 2 eps I`` equals ``2 (Herm H_s(i w) + eps I)`` at
``s = i w``, so ``det Phi(i w) = 0`` exactly where an eigenvalue of ``Herm H_s`` equals
``-eps``. With the real realization ``x' = A x + B v``, ``mu = C x`` (`real_realisation`,
no feed-through) and ``B_s = B D``, ``C_s = D C``, ``Phi`` has the realization
``[[A, 0], [0, -A^T]], [B_s; -C_s^T], [C_s, B_s^T], 2 eps I``; its zeros are the
eigenvalues of the Hamiltonian pencil (size 2 n + m, n states, m DOFs)

    s [[I, 0, 0], [0, I, 0], [0, 0, 0]]  -  [[A, 0, B_s], [0, -A^T, -C_s^T], [C_s, B_s^T, 2 eps I]]

(a null vector [x; z; u] gives ``x = (s - A)^-1 B_s u``, ``z = -(s + A^T)^-1 C_s^T u`` and
``Phi(s) u = 0``). Its other eigenvalues would be eigenvalues of A or -A^T (modes the
realization does not connect), off the imaginary axis for a stable model; so its
imaginary eigenvalues ``i w`` are exactly the crossings. The feed-through ``2 eps I`` is
what makes the pencil regular: with D = 0 (no eps) ``H_s + H_s^*`` vanishes as w -> inf
and the crossings of 0 run off to infinity. Inverting ``2 eps`` instead (the Hamiltonian
matrix) would scale its entries by 1 / eps and its rounding with them; the pencil keeps
A, B_s, C_s and eps as they are (QZ is backward stable for the pencil).

A symmetric model (``H = H^T``: every element (j, i) the same as (i, j), as `fit_radiation`
makes them) halves the size: then ``H_s(-s)^T = H_s(-s)`` and, A commuting with its
resolvents, ``H_s(s) + H_s(-s) = 2 C_s A (s^2 - A^2)^-1 B_s``, a function of ``p = s^2``.
Its zeros are the finite eigenvalues of the pencil (size n + m)

    p [[I, 0], [0, 0]]  -  [[A^2, B_s], [C_s A, eps I]],

the crossings are its real negative eigenvalues ``p = -w^2`` (A^2 has none: its
eigenvalues are a^2, positive for a real pole, non-real for a pair with Re a < 0).

Tolerance. Rounding moves a real eigenvalue p (or an imaginary s) off the axis only where
two meet, at a band of vanishing width or a tangency; candidates are taken with
``|Im p| <= CANDIDATE_RTOL |p|`` (``|Re s| <= CANDIDATE_RTOL |s|``). A spurious candidate
costs one evaluation: the bands are not read off the eigenvalues but decided by
evaluating lambda at every candidate and inside every interval between consecutive
candidates (no eigenvalue crosses -eps inside one, so lambda + eps keeps its sign there;
the last interval reaches w -> inf, where lambda -> 0 > -eps). A band is a run of points
and intervals where lambda < -eps: from the candidate before it to the one after it
(from w = 0 if it starts there). Its worst point is found by a scan of `SCAN_POINTS`
points across the band and a bounded local minimisation (Brent) between the scan
points around the scan's smallest value.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .realisation import real_realisation

#: Relative distance from the axis at which an eigenvalue of the pencil counts as a crossing.
CANDIDATE_RTOL = 1e-4
#: Points of the scan inside a band before its local minimisation.
SCAN_POINTS = 129


@dataclass(frozen=True)
class PassivityBand:
    """A frequency band where the smallest eigenvalue of ``Herm D H(i w) D`` is below -eps."""

    lo: float  # [rad/s], a crossing of -eps (or 0)
    hi: float  # [rad/s], a crossing of -eps
    omega_worst: float  # [rad/s], where the eigenvalue is smallest in the band
    worst: float  # the smallest scaled eigenvalue there (< -eps)

    def __str__(self) -> str:
        return (f"{self.lo:.6g} .. {self.hi:.6g} rad/s (smallest scaled eigenvalue {self.worst:.3g} at "
                f"{self.omega_worst:.6g} rad/s)")


@dataclass(frozen=True)
class PassivityCertificate:
    """The result of the exact passivity test (module docstring).

    ``passive`` is proven: every pole stable, no band where the smallest eigenvalue of the
    Hermitian part of ``D H(i w) D`` is below ``-eps`` at any frequency (D = diag(1 /
    damping_scale)), and ``Re H ~ -S / w^2`` positive semi-definite to ``-eps`` as w -> inf.
    """

    eps: float  # the tolerance, a fraction of the damping scales (scaled units)
    bands: tuple[PassivityBand, ...]
    crossings: np.ndarray  # the candidate crossings of -eps found by the pencil [rad/s]
    stable: bool
    asymptotic_margin: float  # smallest eigenvalue of -D S D / w_top^2 (`RadiationModel.asymptotic_margin`)
    symmetric: bool  # the halved pencil was used (H = H^T)

    @property
    def passive(self) -> bool:
        return bool(self.stable and not self.bands and self.asymptotic_margin >= -self.eps)

    @property
    def worst(self) -> float:
        """The smallest scaled eigenvalue over the bands (+inf without bands)."""
        return min((b.worst for b in self.bands), default=math.inf)

    def describe(self) -> str:
        """One line for messages: passive, or what is not."""
        if self.passive:
            return f"passive to within {self.eps:g} of the damping scales at every frequency (proven)"
        parts = []
        if not self.stable:
            parts.append("unstable poles")
        if self.bands:
            parts.append("not passive in " + "; ".join(str(b) for b in self.bands))
        if self.asymptotic_margin < -self.eps:
            parts.append(f"asymptote -S / w^2 not positive semi-definite (margin {self.asymptotic_margin:.3g})")
        return ", ".join(parts) + f" (eps {self.eps:g} of the damping scales)"


def true_runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) index of every run of consecutive True in `mask`, in order."""
    on = np.concatenate([[False], np.asarray(mask, dtype=bool), [False]])
    edges = np.flatnonzero(on[1:] != on[:-1])
    return [(int(a), int(b) - 1) for a, b in zip(edges[0::2], edges[1::2])]


def is_symmetric(model) -> bool:
    """Every element (i, j) has an element (j, i) with the same states: H = H^T exactly."""
    for e in model.elements:
        if e.influenced == e.radiating:
            continue
        t = model.element(e.radiating, e.influenced)
        if t is None or not (np.array_equal(t.poles, e.poles) and np.array_equal(t.residues, e.residues)
                             and np.array_equal(t.pair, e.pair)):
            return False
    return True


def crossings(model, eps: float, symmetric: bool | None = None) -> np.ndarray:
    """The frequencies [rad/s], sorted, at which an eigenvalue of ``Herm D H(i w) D``
    equals -eps, with the candidates near them (module docstring): the imaginary
    eigenvalues of the Hamiltonian pencil, or the real negative ones of the halved
    pencil of a symmetric model (``symmetric=None``: whichever applies)."""
    from scipy.linalg import eigvals


    a, b, c, _ = real_realisation(model)
    n, m = a.shape[0], model.n_dofs
    if n == 0:
        return np.zeros(0)
    d = 1.0 / np.asarray(model.damping_scale, dtype=float)
    b_s, c_s = b * d[None, :], d[:, None] * c
    if symmetric is None:
        symmetric = is_symmetric(model)
    if symmetric:
        s_mat = np.block([[a @ a, b_s], [c_s @ a, eps * np.eye(m)]])
        size = n
    else:
        z = np.zeros((n, n))
        s_mat = np.block([[a, z, b_s], [z, -a.T, -c_s.T], [c_s, b_s.T, 2.0 * eps * np.eye(m)]])
        size = 2 * n
    t_mat = np.zeros_like(s_mat)
    t_mat[np.arange(size), np.arange(size)] = 1.0
    alpha, beta = eigvals(s_mat, t_mat, homogeneous_eigvals=True, check_finite=False)
    finite = np.abs(beta) > 0.0
    with np.errstate(over="ignore", invalid="ignore"):
        lam = alpha[finite] / beta[finite]
    lam = lam[np.isfinite(lam)]
    if symmetric:  # p = -w^2
        on = (np.abs(lam.imag) <= CANDIDATE_RTOL * np.abs(lam)) & (lam.real <= 0.0)
        omega = np.sqrt(-lam[on].real)
    else:  # s = +-i w
        on = np.abs(lam.real) <= CANDIDATE_RTOL * np.abs(lam)
        omega = np.abs(lam[on].imag)
    return np.unique(omega)


def _worst_in(model, lo: float, hi: float) -> tuple[float, float]:
    """(omega, lambda) of the smallest eigenvalue on [lo, hi]: a scan, then Brent's bounded
    minimisation between the scan points around its smallest value."""
    from scipy.optimize import minimize_scalar

    w = np.linspace(lo, hi, SCAN_POINTS)
    lam = model.min_eigenvalue(w)
    k = int(np.argmin(lam))
    best = (float(w[k]), float(lam[k]))
    left, right = float(w[max(k - 1, 0)]), float(w[min(k + 1, w.size - 1)])
    if right > left:
        res = minimize_scalar(lambda x: float(model.min_eigenvalue([x])[0]), bounds=(left, right),
                              method="bounded", options={"xatol": 1e-12 * hi})
        if float(res.fun) < best[1]:
            best = (float(res.x), float(res.fun))
    return best


def certify(model, eps: float = 1e-9, symmetric: bool | None = None) -> PassivityCertificate:
    """The exact passivity test of ``model`` (a `RadiationModel`) to within ``eps`` (a
    fraction of the damping scales): module docstring."""
    eps = float(eps)
    if not (eps > 0.0 and math.isfinite(eps)):

        raise InputError(f"eps must be a positive fraction of the damping scales (e.g. 1e-9), got {eps!r}: "
                         "the test is of H + eps I, and without eps its crossings run off to infinity")
    if symmetric is None:
        symmetric = is_symmetric(model)
    found = crossings(model, eps, symmetric)
    points = np.unique(np.concatenate([[0.0], found]))
    # interior test points: the geometric mean of two positive ends, half the first from 0,
    # twice the last for the interval that reaches infinity
    inner = np.where(points[:-1] > 0.0, np.sqrt(points[:-1] * points[1:]), 0.5 * points[1:])
    inner = np.append(inner, 2.0 * points[-1] if points[-1] > 0.0 else max(model.fastest_pole(), 1e-300))
    # items in frequency order: point 0, interval 0, point 1, interval 1, ... (the last to inf)
    at = np.empty(2 * points.size)
    at[0::2], at[1::2] = points, inner
    below = model.min_eigenvalue(at) < -eps
    ends = np.append(points, math.inf)
    bands = []
    for start, k in true_runs(below):
        lo = float(points[start // 2])
        hi = float(points[k // 2]) if k % 2 == 0 else float(ends[k // 2 + 1])
        if math.isinf(hi):  # a crossing missed above the last one: find where lambda comes back
            hi = 2.0 * lo if lo > 0.0 else max(model.fastest_pole(), 1e-300)  # of the model's own scale
            for _ in range(60):
                if model.min_eigenvalue([hi])[0] >= -eps:
                    break
                hi *= 2.0
        omega_worst, worst = _worst_in(model, lo, hi)
        bands.append(PassivityBand(lo, hi, omega_worst, worst))
    stable = all(bool(np.all(e.poles.real < 0)) for e in model.elements)
    return PassivityCertificate(eps=eps, bands=tuple(bands), crossings=found, stable=stable,
                                asymptotic_margin=model.asymptotic_margin(), symmetric=bool(symmetric))
