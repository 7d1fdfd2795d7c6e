"""Frequency-domain refinement of a Prony fit: the poles and residues of
one element adjusted by least squares against the BEM damping B(w), the BEM added
mass A(w) - A_inf and the retardation function K(t), with the number of states
unchanged and every pole stable by construction.

Prony's method fits K(t) only, and K comes from B(w) alone (with the assumptions of
:mod:`lossofload.radiation.retardation` outside the BEM range): a good fit of K can
miss A(w) by 10 % of its variation and B(w) by a few per cent. The refinement
minimises, per element, the sum of three blocks of squared residuals, each divided
by the element's peak and by the square root of its number of points:

    (B_fit(w) - B(w)) / max|B|        at w = 0 (B = 0 exactly) and the BEM w_k
    (A_fit(w_k) - A(w_k)) / max|A - A_inf|                     at the BEM w_k
    kernel_weight (K_fit(t_m) - K(t_m)) / max|K|              at the Prony samples

B_fit = Re H, A_fit - A_inf = Im H / w (eq. 2.83, :mod:`lossofload.radiation.model`).
For given poles the residues are linear, solved by linear least squares with
K_fit'(0) = 0 when `zero_slope` (as :func:`lossofload.radiation.prony.prony`); the
poles are moved by nonlinear least squares (`refine_element`: variable projection,
Kaufman's Jacobian, scipy's trust-region reflective method) over their logarithms,
a = -exp(u) for a real pole and -exp(u) + i exp(v) for a pair, so that they stay
stable and pairs stay pairs. Bounds: |Re a| and Im a at most the larger of the
fastest Prony pole and the last BEM frequency (no stiffer model than Prony's), and
no pole slower than both its start and 1 / t_max (the samples cannot see slower
decay). `refine_fit` raises the kernel weight until the kernel is kept.
"""
from __future__ import annotations

import math

import numpy as np

from .prony import parameter_layout, time_columns, unpack, zero_slope_solve


def transfer_columns(poles: np.ndarray, pair: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """d H(w) / d theta, shape (n_omega, n_params): H is linear in the real residue
    parameters theta (Re c, Im c per pair, c per real pole: `prony.parameter_layout`)."""
    state, imag = parameter_layout(pair)
    iw = 1j * np.asarray(omega, dtype=float)[:, None]
    g = 1.0 / (iw - poles[state])
    gc = np.where(pair[state], 1.0 / (iw - np.conj(poles[state])), 0.0)
    return np.where(imag, 1j * (g - gc), g + gc)


class ElementData:
    """What one element is refined against and measured by: the BEM frequencies, B and
    A - A_inf there, and the kernel samples (module docstring for the blocks)."""

    def __init__(self, omega, damping, added_mass_rel, t, kernel):
        self.omega = np.asarray(omega, dtype=float)
        self.damping = np.asarray(damping, dtype=float)
        self.added_mass_rel = np.asarray(added_mass_rel, dtype=float)
        self.t = np.asarray(t, dtype=float)
        self.kernel = np.asarray(kernel, dtype=float)
        # B(0) = 0 exactly (no waves at zero frequency)
        self.omega_b = np.concatenate([[0.0], self.omega])
        self.damping_b = np.concatenate([[0.0], self.damping])
        b_peak = float(np.max(np.abs(self.damping)))
        a_peak = float(np.max(np.abs(self.added_mass_rel)))  # 0: A never leaves A_inf (made-up data)
        self.k_peak = float(np.max(np.abs(self.kernel)))
        self.peaks = (b_peak, a_peak, self.k_peak)
        self.w_b = 1.0 / (max(b_peak, 1e-300) * math.sqrt(self.omega_b.size))
        self.w_a = 1.0 / (a_peak * math.sqrt(self.omega.size)) if a_peak > 0 else 0.0
        self.w_k = 1.0 / (max(self.k_peak, 1e-300) * math.sqrt(self.t.size))
        self.kernel_weight = 1.0

    @property
    def rhs(self) -> np.ndarray:
        return np.concatenate([self.w_b * self.damping_b, self.w_a * self.added_mass_rel,
                               self.kernel_weight * self.w_k * self.kernel])

    def errors(self, poles: np.ndarray, residues: np.ndarray, pair: np.ndarray) -> tuple[float, float, float]:
        """max |B_fit - B| / max|B|, max |A_fit - A| / max|A - A_inf| (BEM frequencies; 0
        where A = A_inf throughout) and max |K_fit - K| / max|K| (the samples): the
        errors `fit_radiation` records per element."""
        from .model import element_impulse, element_transfer

        h = element_transfer(poles, residues, pair, self.omega)
        k = element_impulse(poles, residues, pair, self.t)
        b_peak, a_peak, k_peak = self.peaks
        a_error = float(np.max(np.abs(h.imag / self.omega - self.added_mass_rel))) / a_peak if a_peak > 0 else 0.0
        return (float(np.max(np.abs(h.real - self.damping))) / b_peak, a_error,
                float(np.max(np.abs(k - self.kernel))) / k_peak)

    def design(self, poles: np.ndarray, pair: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The weighted design matrix (rows as `rhs`) and the slope row K'(0) of theta."""
        h = transfer_columns(poles, pair, self.omega_b)
        k, slope = time_columns(poles, pair, self.t)
        return self.stack(h, k), slope

    def stack(self, h: np.ndarray, k: np.ndarray) -> np.ndarray:
        """Weighted rows in the order of `rhs` from H at omega_b and K at t."""
        return np.vstack([self.w_b * h.real, self.w_a * h[1:].imag / self.omega[:, None],
                          self.kernel_weight * self.w_k * k])


def solve_residues(data: ElementData, poles, pair, zero_slope: bool) -> tuple[np.ndarray, np.ndarray]:
    """Residues (complex, state layout) minimising the weighted residuals for fixed poles,
    and the residual vector."""
    rows, slope = data.design(poles, pair)
    theta = zero_slope_solve(rows, data.rhs, slope if zero_slope else None)
    return unpack(theta, pair), rows @ theta - data.rhs


def _to_params(poles: np.ndarray, pair: np.ndarray) -> np.ndarray:
    return np.concatenate([np.log(-poles.real), np.log(poles.imag[pair])])


def _to_poles(x: np.ndarray, pair: np.ndarray) -> np.ndarray:
    n = pair.size
    poles = -np.exp(x[:n]) + 0j
    poles[pair] += 1j * np.exp(x[n:])
    return poles


class _Projection:
    """Variable projection for the poles: the residues by linear least squares, the
    slope K'(0) = 0 as a heavily weighted row, Kaufman's Jacobian (the part of
    d(Phi theta) / dx outside the range of Phi; the gradient it gives is exact)."""

    def __init__(self, data: ElementData, pair: np.ndarray, zero_slope: bool, slope_scale: float):
        self.data, self.pair = data, pair
        self.w_s = 1e3 / slope_scale if zero_slope else 0.0
        self.rhs = np.concatenate([data.rhs, [0.0]])  # data.kernel_weight is fixed while this lives
        self.layout = parameter_layout(pair)
        self._x: np.ndarray | None = None

    def _rows(self, h: np.ndarray, k: np.ndarray, s: np.ndarray) -> np.ndarray:
        """Weighted rows as `ElementData.rhs` (+ the slope row) from H at omega_b, K at t, K'(0)."""
        return np.vstack([self.data.stack(h, k), self.w_s * s[None, :]])

    def _evaluate(self, x: np.ndarray) -> None:
        if self._x is not None and np.array_equal(x, self._x):
            return
        d, pair = self.data, self.pair
        poles = _to_poles(x, pair)
        # the pieces every column is made of, once per evaluation
        iw = 1j * d.omega_b[:, None]
        g = 1.0 / (iw - poles)
        gc = np.where(pair, 1.0 / (iw - np.conj(poles)), 0.0)
        e = np.exp(np.outer(d.t, poles))
        state, imag = self.layout
        weight = np.where(pair[state], 2.0, 1.0) * np.where(imag, -1.0, 1.0)
        h_cols = np.where(imag, 1j * (g - gc)[:, state], (g + gc)[:, state])
        k_cols = weight * np.where(imag, e.imag[:, state], e.real[:, state])
        s_row = weight * np.where(imag, poles.imag[state], poles.real[state])
        phi = self._rows(h_cols, k_cols, s_row)
        q, r_mat = np.linalg.qr(phi)
        theta = np.linalg.lstsq(r_mat, q.T @ self.rhs, rcond=None)[0]
        self.residual = phi @ theta - self.rhs
        c = unpack(theta, pair)
        # d(Phi theta) / d(Re a) and d / d(Im a) per pole, then the chain rule to u, v
        g2, gc2 = g ** 2, gc ** 2
        ce = c * e * d.t[:, None]
        by_re = self._rows(c * g2 + np.conj(c) * gc2, np.where(pair, 2.0 * ce.real, ce.real),
                           np.where(pair, 2.0 * c.real, c.real))
        by_im = self._rows(1j * (c * g2 - np.conj(c) * gc2), 2.0 * (1j * ce).real, -2.0 * c.imag)
        deriv = np.hstack([by_re * poles.real, (by_im * poles.imag)[:, pair]])
        self.jacobian = deriv - q @ (q.T @ deriv)
        self._x = x.copy()

    def fun(self, x: np.ndarray) -> np.ndarray:
        self._evaluate(x)
        return self.residual

    def jac(self, x: np.ndarray) -> np.ndarray:
        self._evaluate(x)
        return self.jacobian


def refine_element(data: ElementData, poles: np.ndarray, pair: np.ndarray, zero_slope: bool,
                   max_nfev: int = 60) -> tuple[np.ndarray, np.ndarray]:
    """Refine the poles of one element from `poles` (module docstring); returns the new
    poles and their least-squares residues (with K'(0) = 0 exactly when `zero_slope`)."""
    from scipy.optimize import least_squares

    cap = max(float(np.max(np.abs(poles))), float(data.omega[-1]))
    t_max = float(data.t[-1])
    sigma_min = np.maximum(np.minimum(-poles.real, 1.0 / t_max), 1e-3 / t_max)
    lo = np.concatenate([np.log(0.999 * sigma_min), np.full(int(pair.sum()), math.log(1e-3 * cap))])
    hi = np.full(lo.size, math.log(cap))
    x0 = np.clip(_to_params(poles, pair), lo + 1e-9, hi - 1e-9)
    problem = _Projection(data, pair, zero_slope, data.k_peak * cap)
    sol = least_squares(problem.fun, x0, jac=problem.jac, bounds=(lo, hi), max_nfev=max_nfev)
    new_poles = _to_poles(sol.x, pair)
    return new_poles, solve_residues(data, new_poles, pair, zero_slope)[0]


KERNEL_WEIGHTS = (1.0, 3.0, 10.0, 30.0)


def refine_fit(data: ElementData, poles: np.ndarray, residues: np.ndarray, pair: np.ndarray, zero_slope: bool,
               kernel_tol: float) -> tuple[np.ndarray, np.ndarray]:
    """The refinement of one element's Prony fit, with the kernel kept.

    The kernel block's weight is raised (`KERNEL_WEIGHTS`) until the refined kernel
    error is at most the larger of Prony's and `kernel_tol`: the refinement may
    trade no more of K(t) than that. Where B(w), A(w) and K(t) disagree (an A_inf
    inconsistent with A(w) by Ogilvie's relation, or a kernel shaped by the taper
    above the BEM range) the kernel wins. Of the refined fits that keep the kernel and
    the Prony fit itself, the one with the smallest max(B error, A error) is returned:
    the refinement never makes an element's damping and added mass worse together.
    """
    b0, a0, k0 = data.errors(poles, residues, pair)
    best = (max(b0, a0), poles, residues)
    bound = max(k0, kernel_tol)
    for weight in KERNEL_WEIGHTS:
        data.kernel_weight = weight
        new_poles, new_residues = refine_element(data, poles, pair, zero_slope)
        b, a, k = data.errors(new_poles, new_residues, pair)
        if k <= bound:
            if max(b, a) < best[0]:
                best = (max(b, a), new_poles, new_residues)
            break
    data.kernel_weight = 1.0
    return best[1], best[2]
