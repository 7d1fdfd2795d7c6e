"""Retardation functions of the radiation memory force, and A_inf by Ogilvie's relation.

Cummins' equation (eq. 2.76) with the memory force

    mu(t) = int_0^t K(tau) v(t - tau) dtau,   K(t) = (2/pi) int_0^inf B(w) cos(w t) dw  (2.78)

(B_inf = 0: zero speed, potential flow), entering the equations of motion as -mu, in
body axes about the data's reference point (docs/conventions.md).

This module computes K(t) from B(omega) (`retardation_functions`) -- see "Spectrum"
below -- checks A_inf against Ogilvie's relation (`check_ogilvie`) and estimates it
when the data lack it (`estimate_added_mass_inf`).

Spectrum used for K(t)
----------------------
- Low-frequency gap: below the first BEM frequency B is taken linear from B(0) = 0
  (no waves at zero frequency, true of every element of a free-floating body at
  zero speed) to the first BEM value.
- Inside the BEM range: a shape-preserving cubic (PCHIP) through the BEM points,
  sampled `refine` times finer.
- High-frequency tail: B is tapered from its last BEM value to zero by a half cosine
  over [w_N, (1 + taper) w_N] (default taper 0.5), never cut.
- K(t) is then the exact cosine transform of that piecewise-linear spectrum, so there
  is no aliasing in t; memory is meaningful up to about 2 pi / (BEM frequency step).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..errors import InputError

if TYPE_CHECKING:
    from .hydrodata import HydroData

#: A DOF whose largest damping is below this fraction of the largest diagonal damping is
#: undamped (yaw of an axisymmetric body): it carries only noise, is left out of the
#: definiteness check of the data and is not fitted.
UNDAMPED_RTOL = 1e-9


class RadiationWarning(UserWarning):
    """A result that is usable but that a user should look at."""


#: `retardation_functions` warns when the taper above the last BEM frequency (assumed,
#: not computed) makes more than this share of a diagonal K_ii(0) = (2/pi) int B_ii dw.
TAPER_SHARE_WARN = 0.05


@dataclass
class DampingSpectrum:
    """Piecewise-linear B(w) (nodes, values) from which K(t) is computed exactly."""

    omega: np.ndarray  # (n_f,) increasing, starts at 0, ends with B = 0
    damping: np.ndarray  # (n_f, n, n)
    omega_bem_max: float
    taper_end: float

    def taper_share(self) -> np.ndarray:
        """Per DOF, the share of K_ii(0) = (2/pi) int B_ii dw that the taper above the
        last BEM frequency makes (0 where B_ii has no positive integral)."""
        b = np.diagonal(self.damping, axis1=1, axis2=2)
        area = 0.5 * (b[1:] + b[:-1]) * np.diff(self.omega)[:, None]
        tail, total = area[self.omega[1:] > self.omega_bem_max].sum(axis=0), area.sum(axis=0)
        return np.where(total > 0, tail / np.where(total > 0, total, 1.0), 0.0)

    def kernel(self, t: np.ndarray) -> np.ndarray:
        """K(t) = (2/pi) int B cos(w t) dw of the piecewise-linear B, shape (n_t, n, n).

        For t > 0 per segment [w0, w1] with slope m: int (B0 + m (w - w0)) cos(w t) dw
        = [B sin(w t) / t + m cos(w t) / t^2]; the cosine difference is written as
        -2 sin(wbar t) sin(dw t / 2) so that small t loses no digits.
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        w, b = self.omega, self.damping.reshape(self.omega.size, -1)
        dw = np.diff(w)
        slope = np.diff(b, axis=0) / dw[:, None]
        out = np.empty((t.size, b.shape[1]))
        zero = t == 0
        if np.any(zero):
            out[zero] = (2 / np.pi) * np.sum(0.5 * (b[1:] + b[:-1]) * dw[:, None], axis=0)
        tp = t[~zero]
        if tp.size:
            wbar = 0.5 * (w[1:] + w[:-1])
            chunk = max(1, int(2e7 // max(1, w.size)))
            res = np.empty((tp.size, b.shape[1]))
            for s in range(0, tp.size, chunk):
                tt = tp[s:s + chunk, None]
                dcos = -2.0 * np.sin(wbar * tt) * np.sin(0.5 * dw * tt)
                res[s:s + chunk] = (dcos @ slope) / tt ** 2
                ends = (np.sin(w[-1] * tt) * b[-1] - np.sin(w[0] * tt) * b[0]) / tt
                res[s:s + chunk] += ends
            out[~zero] = (2 / np.pi) * res
        return out.reshape((t.size,) + self.damping.shape[1:])


def damping_spectrum(hydro: HydroData, *, refine: int = 8, taper: float = 0.5,
                     taper_points: int = 64) -> DampingSpectrum:
    """The spectrum K(t) is computed from (see the module docstring for the choices)."""
    if taper <= 0:
        raise InputError(f"taper must be positive (a cut spectrum rings in K(t)), got {taper}")
    w_bem, b_bem = hydro.omega, hydro.radiation_damping
    n = hydro.n_dofs
    # Low-frequency gap: linear from 0 (the first segment); BEM range: PCHIP, refined.
    # SciPy's interpolate is slow to import, and reading or checking BEM data needs none of it
    from scipy.interpolate import PchipInterpolator

    pchip = PchipInterpolator(w_bem, b_bem, axis=0)
    fine = np.concatenate([np.linspace(w_bem[k], w_bem[k + 1], refine, endpoint=False)
                           for k in range(w_bem.size - 1)] + [w_bem[-1:]])
    w_end = w_bem[-1] * (1.0 + taper)
    s = np.linspace(0.0, 1.0, taper_points + 1)[1:]
    w_tail = w_bem[-1] + s * (w_end - w_bem[-1])
    b_tail = b_bem[-1][None] * (0.5 * (1.0 + np.cos(np.pi * s)))[:, None, None]
    omega = np.concatenate([[0.0], fine, w_tail])
    damping = np.concatenate([np.zeros((1, n, n)), pchip(fine), b_tail])
    return DampingSpectrum(omega=omega, damping=damping, omega_bem_max=float(w_bem[-1]), taper_end=float(w_end))


@dataclass
class RetardationFunctions:
    """K_ij(t) sampled at equal steps, shape (n_t, n, n), with the spectrum it came from."""

    time: np.ndarray
    kernel: np.ndarray
    dofs: tuple[str, ...]
    spectrum: DampingSpectrum
    decayed: np.ndarray  # (n, n) bool: tail below decay_tol of the element's peak

    @property
    def dt(self) -> float:
        return float(self.time[1] - self.time[0])

    def at(self, t) -> np.ndarray:
        """K at arbitrary times (exact transform of the same spectrum)."""
        return self.spectrum.kernel(t)


def tail_ratio(kernel: np.ndarray, fraction: float = 0.1) -> np.ndarray:
    """max |K| over the last `fraction` of the samples / max |K| overall, per element."""
    n_tail = max(2, int(math.ceil(fraction * kernel.shape[0])))
    peak = np.max(np.abs(kernel), axis=0)
    tail = np.max(np.abs(kernel[-n_tail:]), axis=0)
    return np.where(peak > 0, tail / np.where(peak > 0, peak, 1.0), 0.0)


def significant_elements(peaks_diag: np.ndarray, peak: np.ndarray, drop_tol: float) -> np.ndarray:
    scale = np.sqrt(np.outer(peaks_diag, peaks_diag))
    return peak > drop_tol * np.where(scale > 0, scale, np.inf)


def retardation_functions(hydro: HydroData, t_max: float | None = None, dt: float | None = None, *,
                          refine: int = 8, taper: float = 0.5, decay_tol: float = 0.01,
                          drop_tol: float = 1e-3, warn: bool = True) -> RetardationFunctions:
    """K_ij(t) of eq. (2.78) on 0, dt, ..., t_max.

    t_max default: the time after which every significant element stays below
    `decay_tol` of its peak, times 1.5, capped at pi / (median BEM step) (about half
    the memory the data can resolve). dt default: pi / (4 w_end), w_end the end of the
    taper. A `RadiationWarning` says which elements have not decayed within t_max
    (their tail, the last 10 % of the samples, exceeds `decay_tol` of their peak):
    the frequency range or its resolution is then too coarse for the memory.
    Elements smaller than `drop_tol` times the geometric mean of their diagonal peaks
    are not checked. Isolated bad BEM points (`HydroData.spikes`) are reported by a
    `RadiationWarning` as well: they are fitted like good ones.

    A `RadiationWarning` also says when the BEM frequencies stop short: when the taper
    above the last BEM frequency makes more than `TAPER_SHARE_WARN` (5 %) of a diagonal
    K_ii(0) = (2/pi) int B_ii dw. K(0) is the integral of the whole damping spectrum, and
    the first instants of K(t) (and the model's damping above the data) follow its high
    frequencies, so that share of them comes from the assumed half-cosine, not from the
    BEM; the data end where the damping still has that much weight (B_ii at the last
    frequency a fair part of its peak, or still rising). Well-resolved data end with B
    at a few per cent of its peak or less (the cylinder of the tests: 1e-5, share 0).
    """
    spectrum = damping_spectrum(hydro, refine=refine, taper=taper)
    if warn:
        spikes = hydro.spikes()
        if spikes:
            listed = ", ".join(f"{q} {el} at {w:.4g} rad/s" for w, q, el in spikes[:6])
            warnings.warn(f"{hydro.source}: isolated bad BEM points (irregular frequencies?): {listed}"
                          + (" ..." if len(spikes) > 6 else ""), RadiationWarning, stacklevel=2)
        _warn_short_range(hydro, spectrum)
    if dt is None:
        dt = np.pi / (4.0 * spectrum.taper_end)
    resolvable = np.pi / float(np.median(np.diff(hydro.omega)))
    if t_max is None:
        t_long = np.arange(0.0, resolvable + dt / 2, dt)
        k_long = spectrum.kernel(t_long)
        peak = np.max(np.abs(k_long), axis=0)
        sig = significant_elements(np.diagonal(peak), peak, drop_tol)
        last = 0.0
        for i, j in zip(*np.nonzero(sig)):
            above = np.nonzero(np.abs(k_long[:, i, j]) > decay_tol * peak[i, j])[0]
            last = max(last, t_long[above[-1]] if above.size else 0.0)
        t_max = min(1.5 * last, resolvable) if last > 0 else resolvable
    n_t = int(round(t_max / dt)) + 1
    time = np.arange(n_t) * dt
    kernel = spectrum.kernel(time)
    peak = np.max(np.abs(kernel), axis=0)
    sig = significant_elements(np.diagonal(peak), peak, drop_tol)
    decayed = (tail_ratio(kernel) <= decay_tol) | ~sig
    if warn and not np.all(decayed):
        bad = [f"({hydro.dofs[i]}, {hydro.dofs[j]})" for i, j in zip(*np.nonzero(~decayed))]
        warnings.warn(f"{hydro.source}: retardation functions {', '.join(bad)} have not decayed to "
                      f"{decay_tol:.0%} of their peak within t_max = {time[-1]:.3g} s; the BEM frequency "
                      "range or resolution may be too coarse for this memory", RadiationWarning, stacklevel=2)
    return RetardationFunctions(time=time, kernel=kernel, dofs=hydro.dofs, spectrum=spectrum, decayed=decayed)


def _warn_short_range(hydro: HydroData, spectrum: DampingSpectrum) -> None:
    """The warning of `retardation_functions` on a frequency range that stops short."""
    share = spectrum.taper_share()
    b = np.diagonal(hydro.radiation_damping, axis1=1, axis2=2)
    peak = np.max(np.abs(b), axis=0)
    damped = peak > UNDAMPED_RTOL * np.max(peak) if np.max(peak) > 0 else np.zeros(peak.size, dtype=bool)
    short = np.nonzero(damped & (share > TAPER_SHARE_WARN))[0]
    if short.size == 0:
        return
    w_last = spectrum.omega_bem_max
    listed = "; ".join(f"{hydro.dofs[i]}: B at {w_last:.4g} rad/s is {b[-1, i] / peak[i]:.0%} of its peak in the data"
                       + (" (still rising)" if b[-1, i] >= b[-2, i] and b[-1, i] >= peak[i] else "")
                       + f", the taper makes {share[i]:.0%} of K(0)" for i in short)
    warnings.warn(f"{hydro.source}: the BEM frequencies ({hydro.omega[0]:.4g} .. {w_last:.4g} rad/s) stop before the "
                  f"damping has fallen off ({listed}). Above {w_last:.4g} rad/s the damping is an assumed taper to "
                  f"zero at {spectrum.taper_end:.4g} rad/s, which makes more than {TAPER_SHARE_WARN:.0%} of "
                  "K_ii(0) = (2/pi) int B_ii dw: the first instants of these retardation functions and the fitted "
                  f"damping above {w_last:.4g} rad/s come from that assumption, not from the BEM. Compute the BEM "
                  "data up to higher frequencies, until the damping is a few per cent of its peak",
                  RadiationWarning, stacklevel=3)


def _sine_transform(kernel: RetardationFunctions, omega: np.ndarray) -> np.ndarray:
    """int_0^T K(t) sin(w t) dt by the trapezoidal rule on a grid fine for max(omega)."""
    t_end = kernel.time[-1]
    dt = min(kernel.dt, np.pi / (8.0 * float(np.max(omega))))
    t = np.linspace(0.0, t_end, int(math.ceil(t_end / dt)) + 1)
    k = kernel.at(t).reshape(t.size, -1)
    weights = np.full(t.size, t[1] - t[0])
    weights[[0, -1]] *= 0.5
    s = np.sin(np.outer(omega, t)) * weights
    return (s @ k).reshape((omega.size,) + kernel.kernel.shape[1:])


def ogilvie_added_mass_inf(hydro: HydroData, kernel: RetardationFunctions | None = None) -> np.ndarray:
    """Per-frequency estimates A_inf(w) = A(w) + (1/w) int_0^inf K(t) sin(w t) dt (Ogilvie)."""
    if kernel is None:
        kernel = retardation_functions(hydro, warn=False)
    sine = _sine_transform(kernel, hydro.omega)
    return hydro.added_mass + sine / hydro.omega[:, None, None]


def estimate_added_mass_inf(hydro: HydroData, kernel: RetardationFunctions | None = None) -> np.ndarray:
    """A_inf by Ogilvie's relation, the median of the per-frequency estimates over the
    upper half of the BEM range (where the truncation of K matters least)."""
    estimates = ogilvie_added_mass_inf(hydro, kernel)
    upper = hydro.omega >= 0.5 * (hydro.omega[0] + hydro.omega[-1])
    return np.median(estimates[upper], axis=0)


@dataclass
class OgilvieCheck:
    """A_inf of the data against Ogilvie's per-frequency estimates."""

    omega: np.ndarray
    estimates: np.ndarray  # (n_omega, n, n)
    added_mass_inf: np.ndarray
    relative_deviation: np.ndarray  # (n, n): max over the upper half band / diagonal scale
    ok: bool


def check_ogilvie(hydro: HydroData, kernel: RetardationFunctions | None = None, *,
                  rtol: float = 0.02, warn: bool = True) -> OgilvieCheck:
    """Consistency of A(w), A_inf and K(t): Ogilvie's relation evaluated per frequency.

    The deviation of element (i, j) is max |A_inf,est(w) - A_inf| over the upper half
    of the BEM band, over sqrt(|A_inf,ii| |A_inf,jj|). Above `rtol` a
    `RadiationWarning` names the elements (an A_inf that does not belong to A(w),
    or a K truncated too early).
    """
    if hydro.added_mass_inf is None:
        raise InputError(f"{hydro.source}: no added_mass_inf to check")
    estimates = ogilvie_added_mass_inf(hydro, kernel)
    upper = hydro.omega >= 0.5 * (hydro.omega[0] + hydro.omega[-1])
    diag = np.abs(np.diagonal(hydro.added_mass_inf))
    scale = np.sqrt(np.outer(diag, diag))
    scale = np.where(scale > 0, scale, 1.0)
    dev = np.max(np.abs(estimates[upper] - hydro.added_mass_inf), axis=0) / scale
    ok = bool(np.all(dev <= rtol))
    if warn and not ok:
        bad = [f"({hydro.dofs[i]}, {hydro.dofs[j]}): {dev[i, j]:.2%}" for i, j in zip(*np.nonzero(dev > rtol))]
        warnings.warn(f"{hydro.source}: A_inf disagrees with Ogilvie's relation beyond {rtol:.0%}: "
                      + "; ".join(bad), RadiationWarning, stacklevel=2)
    return OgilvieCheck(omega=hydro.omega, estimates=estimates, added_mass_inf=hydro.added_mass_inf,
                        relative_deviation=dev, ok=ok)
