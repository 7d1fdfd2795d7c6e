"""Prony's method (eqs. 2.89-2.92) for the retardation functions, and the flip of
unstable poles (eqs. 2.93-2.94). Poles and residues are in the state layout of
:mod:`lossofload.radiation.model`.
"""
from __future__ import annotations

import numpy as np

from ..errors import InputError
from .hydrodata import HydroData


def _classify_roots(roots: np.ndarray, rtol: float = 1e-9):
    """Split roots of a real polynomial into real ones and one member (Im > 0) of each pair."""
    real = roots[np.abs(roots.imag) <= rtol * np.maximum(np.abs(roots), 1e-300)].real
    upper = roots[roots.imag > rtol * np.maximum(np.abs(roots), 1e-300)]
    return real, upper


def parameter_layout(pair: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The real residue parameters theta of a state layout: Re c and Im c per pair, c per
    real pole, in state order. Returns (state of each parameter, True where it is Im c)."""
    state = np.repeat(np.arange(pair.size), np.where(pair, 2, 1))
    imag = np.zeros(state.size, bool)
    imag[1:] = (state[1:] == state[:-1])
    return state, imag


def time_columns(poles: np.ndarray, pair: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """K_fit(t) and K_fit'(0) are linear in the real residue parameters theta (`parameter_layout`):
    returns d K(t) / d theta, shape (n_t, n_params), and the row d K'(0) / d theta."""
    state, imag = parameter_layout(pair)
    a = poles[state]
    weight = np.where(pair[state], 2.0, 1.0) * np.where(imag, -1.0, 1.0)
    e = np.exp(np.outer(np.asarray(t, dtype=float), a))
    cols = weight * np.where(imag, e.imag, e.real)
    slope = weight * np.where(imag, a.imag, a.real)
    return cols, slope


def zero_slope_solve(basis: np.ndarray, rhs: np.ndarray, slope: np.ndarray | None) -> np.ndarray:
    """Least squares basis @ theta ~ rhs, subject to slope @ theta = 0 if `slope` is given
    (solved in the null space of that one linear constraint)."""
    if slope is not None and basis.shape[1] > 1:
        from scipy.linalg import null_space

        null = null_space(slope[None, :])
        z, *_ = np.linalg.lstsq(basis @ null, rhs, rcond=None)
        return null @ z
    coef, *_ = np.linalg.lstsq(basis, rhs, rcond=None)
    return coef


def unpack(coef: np.ndarray, pair: np.ndarray) -> np.ndarray:
    """Complex residues (state layout) from the real parameters theta (`parameter_layout`)."""
    state, imag = parameter_layout(pair)
    out = np.zeros(pair.size, dtype=complex)
    np.add.at(out, state, np.where(imag, 1j, 1.0) * coef)
    return out


def pack(residues: np.ndarray, pair: np.ndarray) -> np.ndarray:
    """The real parameters theta of complex residues (inverse of `unpack`)."""
    state, imag = parameter_layout(pair)
    return np.where(imag, residues[state].imag, residues[state].real)


def _residues(samples: np.ndarray, t: np.ndarray, poles: np.ndarray, pair: np.ndarray,
              zero_slope: bool = False) -> np.ndarray:
    """Least-squares residues for given poles (eq. 2.92), real-valued model by construction.

    With `zero_slope`, subject to K_fit'(0) = sum Re(a_k c_k) = 0 (solved in the null
    space of that one linear constraint).
    """
    basis, slope = time_columns(poles, pair, t)
    return unpack(zero_slope_solve(basis, samples, slope if zero_slope else None), pair)


def prony(samples: np.ndarray, dt: float, order: int, zero_slope: bool = False):
    """Fit s(t) ~ sum_k c_k exp(a_k t) to equally spaced samples (eqs. 2.89-2.92).

    Linear prediction s_l = sum_{k=1..n} kappa_k s_{l-k} (least squares over
    l = n .. m-1), poles from the roots of z^n - sum kappa_k z^(n-k) (eigenvalues of the
    companion matrix), a_k = log(z_k) / dt, residues by least squares over all samples.
    Returns ``(poles, residues, pair)`` in the state layout of the module docstring
    (pairs as one entry with Im a > 0). A root on the negative real axis (an
    oscillation at the sampling frequency, no conjugate partner) is replaced by its
    modulus, a root at zero is dropped; both are rare with well-sampled kernels.

    ``zero_slope=True`` constrains the residues to K_fit'(0) = sum Re(a c) = 0. The
    exact kernel has K'(0) = -(2/pi) int w B(w) sin(0) dw = 0, and the fit's slope s
    sets its damping at high frequency, Re H ~ -s / w^2 (eq. 2.112): a fit with s > 0
    is non-passive for all large w, and removing that by a correction pole costs a
    residue of order s / |a| -- large for a coarse-sampled kernel. With s = 0 the
    asymptote is of order w^-4 and any positive correction dominates it.
    """
    s = np.asarray(samples, dtype=float)
    m, n = s.size, int(order)
    if n < 1:
        raise InputError(f"order must be at least 1, got {order}")
    if m < 2 * n + 1:
        raise InputError(f"Prony order {n} needs at least {2 * n + 1} samples, got {m}")
    lp = np.column_stack([s[n - k:m - k] for k in range(1, n + 1)])
    kappa, *_ = np.linalg.lstsq(lp, s[n:], rcond=None)
    roots = np.roots(np.concatenate([[1.0], -kappa]))
    roots = roots[np.abs(roots) > 1e-12]
    real, upper = _classify_roots(roots)
    real = np.abs(real)  # negative real roots -> their modulus (see docstring)
    poles = np.concatenate([np.log(real) / dt + 0j, np.log(upper) / dt])
    pair = np.concatenate([np.zeros(real.size, bool), np.ones(upper.size, bool)])
    t = np.arange(m) * dt
    residues = _residues(s, t, poles, pair, zero_slope)
    return poles, residues, pair


def prony_step(hydro: HydroData, energy: float = 0.99, points_per_period: float = 8.0) -> float:
    """Default sampling step of the kernel for Prony's method.

    w_e is the frequency below which `energy` of int |B_ii| dw lies (the largest over the
    diagonal); the step samples the period 2 pi / w_e with `points_per_period` points.
    """
    w = hydro.omega
    b = np.abs(np.diagonal(hydro.radiation_damping, axis1=1, axis2=2))
    cum = np.concatenate([np.zeros((1, b.shape[1])), np.cumsum(0.5 * (b[1:] + b[:-1]) * np.diff(w)[:, None], axis=0)])
    w_e = 0.0
    for k in range(b.shape[1]):
        if cum[-1, k] > 0:
            w_e = max(w_e, float(np.interp(energy * cum[-1, k], cum[:, k], w)))
    w_e = w_e if w_e > 0 else float(w[-1])
    return 2.0 * np.pi / (points_per_period * w_e)


def flip_unstable(poles: np.ndarray, residues: np.ndarray):
    """Eqs. (2.93-2.94): a -> a - 2 Re a, c -> c - 2 Re c where Re a > 0.

    Leaves Re H(w), the fitted damping, unchanged (it changes Im H and K(t)).
    Returns the new poles, residues and the mask of flipped states.
    """
    flip = poles.real > 0
    poles, residues = poles.copy(), residues.copy()
    poles[flip] -= 2 * poles[flip].real
    residues[flip] -= 2 * residues[flip].real
    return poles, residues, flip
