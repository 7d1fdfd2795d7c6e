"""Wave spectra: one-sided variance densities S(omega) [m^2 s/rad] of the elevation,
``m0 = int S d omega`` the elevation's variance. docs/conventions.md, "Waves and
excitation".

- :class:`PiersonMoskowitz` ``(hs, tp)``: the two-parameter (ISSC / Bretschneider) form
  of the fully developed sea, ``S = 5/16 hs^2 wp^4 / w^5 exp(-5/4 (wp / w)^4)``,
  ``wp = 2 pi / tp``. Its m0 is ``hs^2 / 16`` and its cumulative energy
  ``hs^2 / 16 exp(-5/4 (wp / w)^4)`` in closed form.
- :class:`Jonswap` ``(hs, tp, gamma=3.3)``: ``C(gamma) S_PM gamma^r``, ``r = exp(-(w -
  wp)^2 / (2 sigma^2 wp^2))``, sigma 0.07 for ``w <= wp`` and 0.09 above. The
  normalisation ``C(gamma)`` is computed, not approximated: ``m0 = hs^2 / 16`` to
  rounding (Goda's ``1 - 0.287 ln gamma``, the usual shortcut, is off by 0.2 % in m0 at
  gamma = 2 and by 1.8 % at gamma = 7).
- :class:`TabulatedSpectrum` ``(omega, density)``: a measured or hindcast spectrum,
  linear between its points and zero outside them.

Each has ``spectrum(omega)``, the moments ``m0``, ``m1``, ``m2``, ``hs = 4 sqrt(m0)``,
``tp`` (the period of the density's maximum), the cumulative energy
``cumulative(omega)`` and ``energy_outside(omega_min, omega_max)``, the fraction of m0
outside a band of frequencies (``warn_outside`` warns with it).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .._validate import as_float, finite_scalar, float_array
from ..errors import InputError

#: ``warn_outside`` warns when more than this fraction of m0 lies outside the band.
ENERGY_OUTSIDE_THRESHOLD = 0.01
#: JONSWAP's peak widths below and above the peak frequency.
SIGMA_BELOW, SIGMA_ABOVE = 0.07, 0.09
# the peak enhancement gamma^r - 1 is below 1e-30 of its peak beyond 12 sigma from wp
_PEAK_REACH = 12.0
# composite Gauss-Legendre on each side of the peak: 16 panels of 16 nodes integrate the
# smooth enhancement (its width sigma wp is 1/12 of a side) to rounding
_PANELS, _NODES = 16, 16
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(_NODES)
_BISECTIONS = 2100  # bisection halvings of a quantile at the most (it stops at the last bit, within 1100)
_WIDENINGS = 1100  # doublings of a quantile's bracket at the most (from the peak frequency to the largest double)
# JONSWAP's inverse: a table of the cumulative energy on frequencies in geometric
# progression over [wp / 4, 32 wp] (its ends hold 1e-139 and 1 - 1.2e-6 of m0), a cubic
# Hermite of omega(E) in the cell, then Newton's steps with the density as derivative
_TABLE_RANGE, _TABLE_NODES, _NEWTON_STEPS = (0.25, 32.0), 4097, 2


class WaveWarning(UserWarning):
    """A wave whose energy lies partly where the hydrodynamic data end, or another
    quirk of a wave input that the package lived with (the message says what it did)."""


def warn_energy_outside(fraction: float, omega_min, omega_max, what: str, source: str, threshold) -> None:
    """The :class:`WaveWarning` of ``warn_outside``: ``fraction`` of ``what`` lies
    outside ``source``'s band, when it exceeds ``threshold``."""
    limit = finite_scalar("threshold", threshold, nonnegative=True)
    if fraction > limit:
        warnings.warn(
            f"{fraction:.2%} of {what} lies outside {source}'s frequency range [{float(omega_min):g}, "
            f"{float(omega_max):g}] rad/s (warned above {limit:.2%}): the wave excitation there is missing. "
            "Extend the frequency range of the data, or accept it.", WaveWarning, stacklevel=3)


def band(omega_min, omega_max) -> tuple[float, float]:
    """A band of circular frequencies [rad/s], ``0 <= omega_min < omega_max`` (the upper
    end may be ``math.inf``)."""
    lo = finite_scalar("omega_min [rad/s]", omega_min, nonnegative=True)
    hi = as_float("omega_max [rad/s]", omega_max)
    if not hi > lo:  # also NaN
        raise InputError(f"omega_max must be above omega_min = {lo:g} rad/s (math.inf for no upper end), got {hi!r}")
    return lo, hi


class Spectrum:
    """What every spectrum has; a subclass defines ``spectrum``, ``cumulative``,
    ``moment``, ``peak_frequency``, and ``hs`` [m] and ``tp`` [s] (its inputs, or for a
    table ``4 sqrt(m0)`` and ``2 pi / peak_frequency``)."""

    def spectrum(self, omega) -> np.ndarray:
        """The one-sided variance density S(omega) [m^2 s/rad] at ``omega`` [rad/s]."""
        raise NotImplementedError

    def cumulative(self, omega) -> np.ndarray:
        """The energy below ``omega``: ``int_0^omega S dw`` [m^2]."""
        raise NotImplementedError

    def moment(self, n: int) -> float:
        """The spectral moment ``m_n = int w^n S dw`` (n = 0, 1, 2)."""
        raise NotImplementedError

    @property
    def peak_frequency(self) -> float:
        """The circular frequency [rad/s] of the density's maximum."""
        raise NotImplementedError

    @property
    def m0(self) -> float:
        """The elevation's variance [m^2]."""
        return self.moment(0)

    @property
    def m1(self) -> float:
        """The first spectral moment [m^2 rad/s]."""
        return self.moment(1)

    @property
    def m2(self) -> float:
        """The second spectral moment [m^2 rad^2/s^2]: the variance of the elevation's rate."""
        return self.moment(2)

    @property
    def mean_period(self) -> float:
        """The mean period ``T1 = 2 pi m0 / m1`` [s]."""
        return 2.0 * math.pi * self.m0 / self.m1

    @property
    def zero_crossing_period(self) -> float:
        """The mean zero up-crossing period ``Tz = 2 pi sqrt(m0 / m2)`` [s]."""
        return 2.0 * math.pi * math.sqrt(self.m0 / self.m2)

    def energy_outside(self, omega_min, omega_max) -> float:
        """The fraction of m0 outside ``[omega_min, omega_max]`` [rad/s]
        (``omega_max = math.inf``: only the energy below ``omega_min``)."""
        lo, hi = band(omega_min, omega_max)
        inside = float(self.cumulative(hi)) - float(self.cumulative(lo)) if math.isfinite(hi) \
            else self.m0 - float(self.cumulative(lo))
        return min(1.0, max(0.0, 1.0 - inside / self.m0))

    def warn_outside(self, omega_min, omega_max, *, source: str = "the hydrodynamic data",
                     threshold: float = ENERGY_OUTSIDE_THRESHOLD) -> float:
        """``energy_outside(omega_min, omega_max)``, with a :class:`WaveWarning` naming
        the fraction and the band when it exceeds ``threshold`` (default 1 %).
        ``source`` names what the band is (in the message)."""
        fraction = self.energy_outside(omega_min, omega_max)
        warn_energy_outside(fraction, omega_min, omega_max, "the wave spectrum's energy (m0)", source, threshold)
        return fraction

    def quantile(self, energy) -> np.ndarray:
        """The frequency [rad/s] below which the spectrum holds ``energy`` [m^2] (0 <= energy
        <= m0): the inverse of ``cumulative``, by bisection to the last bit."""
        e = _energies(energy, self.m0)
        lo = np.zeros_like(e)
        hi = np.full_like(e, self.peak_frequency)
        for _ in range(_WIDENINGS):  # widen the bracket upwards (the tail), at most to the largest double
            short = self.cumulative(hi) < e
            if not np.any(short):
                break
            hi = np.where(short, 2.0 * hi, hi)
        for _ in range(_BISECTIONS):
            mid = 0.5 * (lo + hi)
            if not np.any((mid > lo) & (mid < hi)):
                break
            below = self.cumulative(mid) < e
            lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
        return hi


def _energies(energy, m0: float) -> np.ndarray:
    e = float_array("energy [m^2]", energy)
    if not np.all((e >= 0.0) & (e <= m0)):  # also NaN
        raise InputError(f"energy must lie between 0 and the spectrum's m0 = {m0:g} m^2, got {energy!r}")
    return e


def _sea_state(owner: str, hs, tp) -> tuple[float, float]:
    return (finite_scalar(f"{owner} hs [m]", hs, positive=True), finite_scalar(f"{owner} tp [s]", tp, positive=True))


def _pm_cumulative(hs: float, wp: float, omega) -> np.ndarray:
    w = np.asarray(omega, dtype=float)
    with np.errstate(divide="ignore", over="ignore"):
        return hs * hs / 16.0 * np.where(w > 0.0, np.exp(-1.25 * (wp / np.where(w > 0.0, w, 1.0)) ** 4), 0.0)


def _pm_density(hs: float, wp: float, omega) -> np.ndarray:
    w = np.asarray(omega, dtype=float)
    safe = np.where(w > 0.0, w, 1.0)
    with np.errstate(over="ignore", under="ignore"):
        s = 5.0 / 16.0 * hs * hs * wp ** 4 / safe ** 5 * np.exp(-1.25 * (wp / safe) ** 4)
    return np.where(w > 0.0, s, 0.0)


def _pm_moment(hs: float, wp: float, n: int) -> float:
    # m_n = m0 wp^n (5/4)^(n/4) Gamma(1 - n/4), finite for n < 4
    return hs * hs / 16.0 * wp ** n * 1.25 ** (n / 4.0) * math.gamma(1.0 - n / 4.0)


def _moment_order(n) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 0 <= n <= 2:
        raise InputError(f"the moment's order n must be 0, 1 or 2, got {n!r}")
    return int(n)


@dataclass(frozen=True)
class PiersonMoskowitz(Spectrum):
    """The Pierson-Moskowitz spectrum of a fully developed sea, in its two-parameter
    (ISSC, Bretschneider) form: ``S = 5/16 hs^2 wp^4 / w^5 exp(-5/4 (wp / w)^4)``, with
    ``wp = 2 pi / tp``.

    ``hs`` [m]: significant wave height, ``4 sqrt(m0)``; ``tp`` [s]: peak period. The
    moments are in closed form, ``m_n = m0 wp^n (5/4)^(n/4) Gamma(1 - n/4)``
    (``Tz = 0.710 tp``, ``T1 = 0.772 tp``). It is ``Jonswap(hs, tp, gamma=1)``.
    """

    hs: float
    tp: float

    def __post_init__(self) -> None:
        hs, tp = _sea_state("PiersonMoskowitz", self.hs, self.tp)
        object.__setattr__(self, "hs", hs)
        object.__setattr__(self, "tp", tp)

    @property
    def peak_frequency(self) -> float:
        return 2.0 * math.pi / self.tp

    def spectrum(self, omega) -> np.ndarray:
        return _pm_density(self.hs, self.peak_frequency, omega)

    def cumulative(self, omega) -> np.ndarray:
        return _pm_cumulative(self.hs, self.peak_frequency, omega)

    def moment(self, n: int) -> float:
        return _pm_moment(self.hs, self.peak_frequency, _moment_order(n))

    def quantile(self, energy) -> np.ndarray:
        # the closed-form inverse of exp(-5/4 (wp / w)^4)
        q = _energies(energy, self.m0) / self.m0
        with np.errstate(divide="ignore"):  # 0 at q = 0, inf at q = 1
            return self.peak_frequency * (1.25 / -np.log(q)) ** 0.25


@dataclass(frozen=True)
class Jonswap(Spectrum):
    """The JONSWAP spectrum: ``S = C(gamma) S_PM(w) gamma^r``, ``r = exp(-(w - wp)^2 /
    (2 sigma^2 wp^2))``, with S_PM the :class:`PiersonMoskowitz` spectrum of the same
    ``hs`` [m] and ``tp`` [s], ``wp = 2 pi / tp``, and the peak width sigma = 0.07 for
    ``w <= wp``, 0.09 above (``SIGMA_BELOW``, ``SIGMA_ABOVE``).

    ``gamma`` (>= 1, default 3.3): the peak enhancement factor; 1 is Pierson-Moskowitz.
    The normalisation ``C(gamma)`` makes ``m0 = hs^2 / 16`` exactly (to rounding): the
    enhancement's extra energy ``int S_PM (gamma^r - 1) dw`` is integrated numerically
    (composite Gauss-Legendre within 12 sigma of the peak, outside which it is below
    1e-30 of its peak), the rest of the integral is Pierson-Moskowitz's closed form. The
    density peaks at ``wp``, so ``tp`` is the peak period.
    """

    hs: float
    tp: float
    gamma: float = 3.3
    _scale: float = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        hs, tp = _sea_state("Jonswap", self.hs, self.tp)
        gamma = finite_scalar("Jonswap gamma", self.gamma)
        if gamma < 1.0:
            raise InputError(f"Jonswap gamma must be >= 1 (1 is Pierson-Moskowitz), got {gamma!r}")
        object.__setattr__(self, "hs", hs)
        object.__setattr__(self, "tp", tp)
        object.__setattr__(self, "gamma", gamma)
        m0 = hs * hs / 16.0
        object.__setattr__(self, "_scale", m0 / (m0 + float(self._panels[1][-1])))

    @property
    def peak_frequency(self) -> float:
        return 2.0 * math.pi / self.tp

    def _enhancement(self, omega) -> np.ndarray:
        """``gamma^r - 1`` (0 for gamma = 1)."""
        w = np.asarray(omega, dtype=float)
        wp = self.peak_frequency
        sigma = np.where(w <= wp, SIGMA_BELOW, SIGMA_ABOVE)
        r = np.exp(-((w - wp) ** 2) / (2.0 * (sigma * wp) ** 2))
        return np.expm1(r * math.log(self.gamma))

    def _peak_integrand(self, omega, power: int = 0) -> np.ndarray:
        return _pm_density(self.hs, self.peak_frequency, omega) * self._enhancement(omega) * omega ** power

    @cached_property
    def _panels(self) -> tuple[np.ndarray, np.ndarray]:
        """The panel edges of the enhancement's integral (``_PANELS`` on each side of the
        peak, within ``_PEAK_REACH`` sigma of it) and the integral up to each edge."""
        wp = self.peak_frequency
        edges = np.concatenate([np.linspace(max(0.0, wp * (1.0 - _PEAK_REACH * SIGMA_BELOW)), wp, _PANELS + 1),
                                np.linspace(wp, wp * (1.0 + _PEAK_REACH * SIGMA_ABOVE), _PANELS + 1)[1:]])
        return edges, np.concatenate([[0.0], np.cumsum(self._panel_integral(edges[:-1], edges[1:]))])

    def _panel_integral(self, a, b, power: int = 0) -> np.ndarray:
        """Gauss-Legendre of the enhancement's integrand on each [a, b] (within a panel)."""
        a, b = np.asarray(a, float)[..., None], np.asarray(b, float)[..., None]
        nodes = 0.5 * (a + b) + 0.5 * (b - a) * _GAUSS_X
        return np.sum(0.5 * (b - a) * _GAUSS_W * self._peak_integrand(nodes, power), axis=-1)

    def _extra(self, omega) -> np.ndarray:
        """``int_0^omega S_PM (gamma^r - 1) dw``: the enhancement's part of the cumulative
        energy, before the normalisation: the whole panels below omega, then the part
        of omega's own panel."""
        edges, below = self._panels
        w = np.clip(np.asarray(omega, dtype=float), edges[0], edges[-1])
        j = np.clip(np.searchsorted(edges, w, side="right") - 1, 0, edges.size - 2)
        return below[j] + self._panel_integral(edges[j], w)

    def spectrum(self, omega) -> np.ndarray:
        w = np.asarray(omega, dtype=float)
        return self._scale * _pm_density(self.hs, self.peak_frequency, w) * (1.0 + self._enhancement(w))

    def cumulative(self, omega) -> np.ndarray:
        return self._scale * (_pm_cumulative(self.hs, self.peak_frequency, omega) + self._extra(omega))

    @cached_property
    def _inverse_table(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The frequencies, cumulative energies and densities of the inverse's table."""
        lo, hi = _TABLE_RANGE
        w = self.peak_frequency * np.geomspace(lo, hi, _TABLE_NODES)
        return w, self.cumulative(w), self.spectrum(w)

    def quantile(self, energy) -> np.ndarray:
        """The frequency [rad/s] below which the spectrum holds ``energy`` [m^2] (0 <= energy
        <= m0): in the table's cell of the energy, the cubic Hermite of omega(E) (slopes
        1/S at the nodes), clipped to the cell, then two Newton steps on the cumulative
        energy with the density as its derivative, kept in the cell: to about 1e-14
        relative, the rounding of the cumulative energy. Energies beyond the table (within
        1e-139 of 0 or 1.2e-6 of m0) by the bisection of :meth:`Spectrum.quantile`."""
        e = _energies(energy, self.m0)
        w, c, s = self._inverse_table
        inside = (e > c[0]) & (e < c[-1])
        out = np.empty_like(e)
        if not np.all(inside):
            out[~inside] = Spectrum.quantile(self, e[~inside])
        ei = e[inside]
        j = np.clip(np.searchsorted(c, ei, side="right") - 1, 0, c.size - 2)
        w0, w1, h = w[j], w[j + 1], c[j + 1] - c[j]
        t = (ei - c[j]) / h
        t2, t3 = t * t, t * t * t
        x = ((2 * t3 - 3 * t2 + 1) * w0 + (t3 - 2 * t2 + t) * h / s[j] + (-2 * t3 + 3 * t2) * w1
             + (t3 - t2) * h / s[j + 1])
        x = np.clip(x, w0, w1)
        for _ in range(_NEWTON_STEPS):
            x = np.clip(x - (self.cumulative(x) - ei) / self.spectrum(x), w0, w1)
        out[inside] = x
        return out

    def moment(self, n: int) -> float:
        n = _moment_order(n)
        edges = self._panels[0]
        extra = float(np.sum(self._panel_integral(edges[:-1], edges[1:], n)))
        return self._scale * (_pm_moment(self.hs, self.peak_frequency, n) + extra)


@dataclass(frozen=True, eq=False)
class TabulatedSpectrum(Spectrum):
    """A spectrum given as a table: ``omega`` [rad/s] (increasing strictly, >= 0) and
    the one-sided ``density`` S [m^2 s/rad] at them (>= 0, finite, not all zero), linear
    between the points and zero outside them. Its moments and cumulative energy are
    those of that piecewise-linear density, exactly; ``tp`` is the period of its largest
    tabulated value (the first, if several are equal)."""

    omega: np.ndarray
    density: np.ndarray

    def __post_init__(self) -> None:
        w = _table_column("TabulatedSpectrum omega [rad/s]", self.omega)
        s = _table_column("TabulatedSpectrum density [m^2 s/rad]", self.density)
        if w.size < 2:
            raise InputError(f"TabulatedSpectrum omega needs at least two frequencies, got {w.size}")
        if s.shape != w.shape:
            raise InputError(f"TabulatedSpectrum density must have one value per frequency ({w.size}), got {s.size}")
        if np.any(np.diff(w) <= 0.0):
            i = int(np.argmax(np.diff(w) <= 0.0))
            raise InputError(f"TabulatedSpectrum omega must increase strictly (sort the table): omega[{i}] = "
                             f"{w[i]:g}, omega[{i + 1}] = {w[i + 1]:g} rad/s")
        if w[0] < 0.0:
            raise InputError(f"TabulatedSpectrum omega must be >= 0, got {w[0]:g} rad/s")
        if np.any(s < 0.0):
            i = int(np.argmax(s < 0.0))
            raise InputError(f"TabulatedSpectrum density must be >= 0, got {s[i]:g} at omega = {w[i]:g} rad/s")
        if not np.any(s > 0.0):
            raise InputError("TabulatedSpectrum density is zero everywhere: a calm sea is a RegularWave of amplitude 0")
        if w[int(np.argmax(s))] == 0.0:
            raise InputError("TabulatedSpectrum density is largest at omega = 0, so it has no peak period: is the "
                             "first column the frequency [rad/s] and the second the density?")
        for name, a in (("omega", w), ("density", s)):
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, TabulatedSpectrum):
            return NotImplemented
        return bool(np.array_equal(self.omega, other.omega) and np.array_equal(self.density, other.density))

    def __hash__(self) -> int:
        return hash((self.omega.tobytes(), self.density.tobytes()))

    @property
    def peak_frequency(self) -> float:
        return float(self.omega[int(np.argmax(self.density))])

    @property
    def hs(self) -> float:
        """The significant wave height ``4 sqrt(m0)`` [m]."""
        return 4.0 * math.sqrt(self.m0)

    @property
    def tp(self) -> float:
        """The peak period ``2 pi / peak_frequency`` [s]."""
        return 2.0 * math.pi / self.peak_frequency

    def spectrum(self, omega) -> np.ndarray:
        return np.interp(np.asarray(omega, dtype=float), self.omega, self.density, left=0.0, right=0.0)

    @cached_property
    def _segment_energy(self) -> np.ndarray:
        """The cumulative energy at each tabulated frequency."""
        return np.concatenate([[0.0], np.cumsum(0.5 * np.diff(self.omega) * (self.density[1:] + self.density[:-1]))])

    def cumulative(self, omega) -> np.ndarray:
        w = np.clip(np.asarray(omega, dtype=float), self.omega[0], self.omega[-1])
        j = np.clip(np.searchsorted(self.omega, w, side="right") - 1, 0, self.omega.size - 2)
        d = w - self.omega[j]
        slope = (self.density[j + 1] - self.density[j]) / (self.omega[j + 1] - self.omega[j])
        return self._segment_energy[j] + self.density[j] * d + 0.5 * slope * d * d

    def moment(self, n: int) -> float:
        n = _moment_order(n)
        # the integrand w^n S is a polynomial of degree <= 3 per segment: Gauss-Legendre with
        # two nodes per segment is exact for it
        x, wt = np.polynomial.legendre.leggauss(2)
        a, b = self.omega[:-1, None], self.omega[1:, None]
        nodes = 0.5 * (a + b) + 0.5 * (b - a) * x
        return float(np.sum(0.5 * (b - a) * wt * nodes ** n * self.spectrum(nodes)))


def _table_column(name: str, value) -> np.ndarray:
    a = float_array(name, value)
    if a.ndim != 1:
        raise InputError(f"{name} must be one-dimensional, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InputError(f"{name} contains NaN or infinite values")
    return a


__all__ = ["Spectrum", "PiersonMoskowitz", "Jonswap", "TabulatedSpectrum", "WaveWarning", "ENERGY_OUTSIDE_THRESHOLD",
           "SIGMA_BELOW", "SIGMA_ABOVE"]
