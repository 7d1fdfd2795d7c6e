"""Long-crested incident waves: :class:`RegularWave` and :class:`IrregularWave`, their
elevation and their components. The phase convention, the wave frame and the ramp are
stated in docs/conventions.md, "Waves and excitation".

A wave is a sum of components ``(omega_i, a_i, p_i, beta_i)``; its elevation in the
wave frame W (E's axes, its origin at the ship COG's plan position at rest, on the
calm surface) is

    eta(x, y, t) = ramp(t) sum_i a_i cos(omega_i t - k_i (x cos beta_i + y sin beta_i) + p_i)

with ``k_i`` from the dispersion relation (:func:`~lossofload.waves.wave_number`), t the
run's time (``simulate``'s clock) and beta the direction the wave travels to (0: towards
+x of E, pi/2: towards +y). The first-order force of a component on a body at W's
origin is ``Re(a e^{i p} X e^{i omega t})``, X the complex excitation per unit
amplitude, multiplied by the same ramp.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields, replace

import numpy as np

from .. import _core
from .._validate import finite_scalar, float_array, whole_number
from ..constants import GRAVITY
from ..errors import InputError
from .dispersion import optional_depth, wave_number
from .spectra import ENERGY_OUTSIDE_THRESHOLD, Spectrum, band, warn_energy_outside

#: The default ramp lasts this many periods (a regular wave's, a spectrum's peak period).
RAMP_PERIODS = 3.0
#: The default number of components of an irregular wave.
DEFAULT_COMPONENTS = 200
#: The default band of an irregular wave leaves out this fraction of m0, half at each end.
TAIL_ENERGY = 1e-4
# the two random streams of a seed (SeedSequence spawn keys)
_PHASE_STREAM, _FREQUENCY_STREAM = 0, 1

Components = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def ramp_factor(t, duration: float, start: float = 0.0) -> np.ndarray:
    """The ramp at times ``t`` [s]: 0 until ``start``, then ``s^3 (10 - 15 s + 6 s^2)``
    with ``s = (t - start) / duration``, 1 from ``start + duration`` on. The quintic's
    first and second derivatives vanish at both ends (C2), so the force it multiplies
    stays as smooth as RK4 needs. ``duration = 0``: no ramp, 1 at every time. Evaluated
    by lol-core, whose wave force it multiplies (the same bits)."""
    t = np.asarray(t, dtype=float)
    return _core.ramp_factor(t.ravel(), float(duration), float(start)).reshape(t.shape)


def uniform_doubles(seed: int, stream: int, n: int) -> np.ndarray:
    """``n`` doubles uniform on [0, 1) from ``seed``'s ``stream``: the 53 high bits of each
    64-bit output of PCG64 seeded by ``SeedSequence(seed, spawn_key=(stream,))``, times
    2^-53. SeedSequence and PCG64's raw bit stream are fixed by NumPy's stability
    policy (NEP 19), unlike the ``Generator``'s distribution methods, so a seed gives
    the same doubles with every NumPy version, on every platform, process and thread."""
    bits = np.random.PCG64(np.random.SeedSequence(seed, spawn_key=(stream,))).random_raw(n)
    return (np.asarray(bits, dtype=np.uint64) >> np.uint64(11)).astype(np.float64) * 2.0 ** -53


def _checked_heading(owner: str, value) -> float:
    beta = finite_scalar(f"{owner} heading [rad]", value)
    if abs(beta) > 2.0 * math.pi:
        raise InputError(f"{owner} heading is in radians (the direction the wave travels to, 0 towards +x of E), "
                         f"got {beta:g}: for degrees give math.radians({beta:g})")
    return beta


def _coordinate(name: str, value) -> np.ndarray:
    a = float_array(name, value)
    if not np.all(np.isfinite(a)):
        raise InputError(f"{name} contains NaN or infinite values")
    return a


@dataclass(frozen=True, repr=False)
class _Wave:
    """What every wave has: the ramp, the depth and gravity of its wave numbers
    (keyword-only), its components, their elevation."""

    ramp: float | None = field(default=None, kw_only=True)
    ramp_start: float = field(default=0.0, kw_only=True)
    depth: float | None = field(default=None, kw_only=True)
    gravity: float = field(default=GRAVITY, kw_only=True)
    _omega: np.ndarray = field(init=False, repr=False, compare=False)
    _amplitude: np.ndarray = field(init=False, repr=False, compare=False)
    _phase: np.ndarray = field(init=False, repr=False, compare=False)
    _k: np.ndarray = field(init=False, repr=False, compare=False)
    _beta: float = field(init=False, repr=False, compare=False)  # the heading, kept by _settle

    def __repr__(self) -> str:
        shown = [f for f in fields(self) if f.repr]
        ordered = [f for f in shown if not f.kw_only] + [f for f in shown if f.kw_only]
        return f"{type(self).__name__}({', '.join(f'{f.name}={getattr(self, f.name)!r}' for f in ordered)})"

    def _settle(self, owner: str, omega: np.ndarray, amplitude: np.ndarray, phase: np.ndarray) -> None:
        """Check the shared inputs (the subclass's heading among them) and keep the
        components (read-only) and their wave numbers."""
        set_ = lambda name, value: object.__setattr__(self, name, value)  # noqa: E731 (frozen)
        beta = _checked_heading(owner, getattr(self, "heading"))  # noqa: B009 (a field of each subclass)
        set_("heading", beta)
        set_("_beta", beta)
        ramp = self.ramp
        set_("ramp", None if ramp is None else finite_scalar(f"{owner} ramp [s] (0 for none)", ramp, nonnegative=True))
        set_("ramp_start", finite_scalar(f"{owner} ramp_start [s]", self.ramp_start))
        set_("depth", optional_depth(self.depth))
        set_("gravity", finite_scalar(f"{owner} gravity [m/s^2]", self.gravity, positive=True))
        k = wave_number(omega, self.depth, self.gravity)
        for name, a in (("_omega", omega), ("_amplitude", amplitude), ("_phase", phase), ("_k", k)):
            a.setflags(write=False)
            set_(name, a)

    @property
    def ramp_duration(self) -> float:
        """The ramp's duration [s]: ``ramp``, or its default."""
        raise NotImplementedError

    def components(self) -> Components:
        """``(omega, amplitude, phase, heading)``: arrays [rad/s, m, rad, rad] of one
        value per component (read-only)."""
        return self._omega, self._amplitude, self._phase, np.full(self._omega.shape, self._beta)

    def wave_numbers(self) -> np.ndarray:
        """The components' wave numbers k [rad/m] (deep water, or on ``depth``)."""
        return self._k

    def ramp_factor(self, t) -> np.ndarray:
        """The ramp at times ``t`` [s] (:func:`ramp_factor` of this wave's ramp)."""
        return ramp_factor(_coordinate("t [s]", t), self.ramp_duration, self.ramp_start)

    def elevation(self, t, x=0.0, y=0.0) -> np.ndarray:
        """The incident elevation [m] at times ``t`` [s] and plan positions ``x``, ``y``
        [m] of the wave frame (E's axes from the ship COG's plan position at rest;
        default its origin), ramp included; the arguments broadcast. Each term is
        ``a cos(omega t + (p - k (x cos beta + y sin beta)))``, the terms summed one by
        one in the components' order, so the value at a point does not depend on the
        other points asked for."""
        t = _coordinate("t [s]", t)
        x = _coordinate("x [m]", x)
        y = _coordinate("y [m]", y)
        shape = np.broadcast_shapes(t.shape, x.shape, y.shape)
        along = x * math.cos(self._beta) + y * math.sin(self._beta)  # the distance along the heading
        eta = np.zeros(shape)
        arg = np.empty(shape)
        for w, a, p, k in zip(self._omega, self._amplitude, self._phase, self._k):
            # a cos(omega t + (p - k along)), in place
            np.multiply(w, t, out=arg)
            arg += p - k * along
            np.cos(arg, out=arg)
            arg *= a
            eta += arg
        return eta * ramp_factor(t, self.ramp_duration, self.ramp_start)


@dataclass(frozen=True, repr=False)
class RegularWave(_Wave):
    """A regular (monochromatic) long-crested wave.

    ``amplitude`` a [m] (>= 0; 0 is calm water), ``omega`` [rad/s] (> 0), ``heading``
    beta [rad]: the direction it travels to (0 towards +x of E, pi/2 towards +y), and
    ``phase`` p [rad]: ``eta = a cos(omega t - k (x cos beta + y sin beta) + p)`` in the
    wave frame, k from ``omega^2 = g k`` (or ``g k tanh(k h)`` on a finite ``depth`` h
    [m]; ``gravity`` g [m/s^2], default 9.81).

    ``ramp`` [s]: the smooth start (:func:`ramp_factor`, C2) that multiplies elevation
    and forces, from 0 at ``ramp_start`` [s] (default 0, the first rope's failure) to 1
    after ``ramp`` seconds; ``None`` (default) is three periods, ``3 * 2 pi / omega``;
    0 is none.
    """

    amplitude: float
    omega: float
    heading: float = 0.0
    phase: float = 0.0

    def __post_init__(self) -> None:
        set_ = lambda name, value: object.__setattr__(self, name, value)  # noqa: E731 (frozen)
        set_("amplitude", finite_scalar("RegularWave amplitude [m]", self.amplitude, nonnegative=True))
        set_("omega", finite_scalar("RegularWave omega [rad/s]", self.omega, positive=True))
        set_("phase", finite_scalar("RegularWave phase [rad]", self.phase))
        self._settle("RegularWave", np.array([self.omega]), np.array([self.amplitude]), np.array([self.phase]))

    @property
    def period(self) -> float:
        """``2 pi / omega`` [s]."""
        return 2.0 * math.pi / self.omega

    @property
    def wave_number(self) -> float:
        """k [rad/m]."""
        return float(self._k[0])

    @property
    def wavelength(self) -> float:
        """``2 pi / k`` [m]."""
        return 2.0 * math.pi / self.wave_number

    @property
    def ramp_duration(self) -> float:
        return RAMP_PERIODS * self.period if self.ramp is None else self.ramp

    def energy_outside(self, omega_min, omega_max) -> float:
        """1.0 if the wave's frequency lies outside ``[omega_min, omega_max]`` [rad/s] (and
        its amplitude is not 0), else 0.0."""
        lo, hi = band(omega_min, omega_max)
        return 1.0 if self.amplitude > 0.0 and not lo <= self.omega <= hi else 0.0

    def warn_outside(self, omega_min, omega_max, *, source: str = "the hydrodynamic data",
                     threshold: float = ENERGY_OUTSIDE_THRESHOLD) -> float:
        """``energy_outside``, with a :class:`WaveWarning` when the wave lies outside."""
        fraction = self.energy_outside(omega_min, omega_max)
        warn_energy_outside(fraction, omega_min, omega_max, f"the regular wave (omega = {self.omega:g} rad/s)",
                            source, threshold)
        return fraction


@dataclass(frozen=True, repr=False)
class IrregularWave(_Wave):
    """A long-crested irregular sea from a ``spectrum`` (:class:`Jonswap`,
    :class:`PiersonMoskowitz`, :class:`TabulatedSpectrum`), travelling to ``heading``
    [rad] (0 towards +x of E, pi/2 towards +y). Short-crested (spread) seas, e.g. a
    cos-2s spreading, are not modelled.

    Components: the band ``omega_range`` (default: where the spectrum holds all but
    ``TAIL_ENERGY`` = 1e-4 of its m0, half of it cut at each end) is split into
    ``n_components`` (default 200) bins of equal energy E/n, E the band's energy. Each
    component carries its bin's energy, amplitude ``a = sqrt(2 E / n)``, at a frequency
    drawn within its bin from the spectrum (the frequency below which the spectrum
    holds ``E_lo + (i + u_i) E / n``, u_i uniform on [0, 1)). The frequencies lie on no
    uniform grid, so the record does not repeat within a run; over many seeds the
    components reproduce the spectrum. The phases are uniform on [0, 2 pi).

    ``seed`` (a whole number >= 0, default 0): phases and frequencies come from it
    alone (:func:`uniform_doubles`: two streams of PCG64's raw bits), the same in every
    process, thread, Dask worker and NumPy version.

    ``ramp`` [s]: the smooth start (:func:`ramp_factor`, C2) that multiplies elevation
    and forces, from 0 at ``ramp_start`` [s] (default 0) to 1 after ``ramp`` seconds;
    ``None`` (default) is three peak periods, ``3 tp``; 0 is none. ``depth`` [m] (None:
    deep water) and ``gravity`` [m/s^2] give the wave numbers.

    ``energy_outside(omega_min, omega_max)``: the fraction of the *spectrum's* m0
    outside a band (e.g. the BEM data's); ``warn_outside`` warns with it.
    """

    spectrum: Spectrum
    heading: float = 0.0
    seed: int = 0
    n_components: int = DEFAULT_COMPONENTS
    omega_range: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        set_ = lambda name, value: object.__setattr__(self, name, value)  # noqa: E731 (frozen)
        if not isinstance(self.spectrum, Spectrum):
            raise InputError("IrregularWave spectrum must be a Jonswap, PiersonMoskowitz or TabulatedSpectrum, got "
                             f"{type(self.spectrum).__name__}")
        set_("seed", whole_number("IrregularWave seed", self.seed, minimum=0))
        set_("n_components", whole_number("IrregularWave n_components", self.n_components, minimum=1))
        if self.omega_range is not None:
            try:
                lo, hi = self.omega_range
            except (TypeError, ValueError):
                raise InputError("IrregularWave omega_range must be two frequencies (omega_min, omega_max) [rad/s] "
                                 f"or None, got {self.omega_range!r}") from None
            set_("omega_range", band(lo, hi))
            if not math.isfinite(self.omega_range[1]):
                raise InputError(f"IrregularWave omega_range must be finite, got {self.omega_range!r}")
        omega, amplitude = self._frequencies()
        self._settle("IrregularWave", omega, amplitude,
                     2.0 * math.pi * uniform_doubles(self.seed, _PHASE_STREAM, self.n_components))

    def with_seed(self, seed: int) -> IrregularWave:
        """This sea with another ``seed``: the same spectrum, heading, number of
        components, band, ramp, depth and gravity; another realisation (its phases and
        frequencies from ``seed`` alone), the same as the constructor with that seed."""
        return replace(self, seed=seed)

    @property
    def frequency_band(self) -> tuple[float, float]:
        """The band [rad/s] the components are drawn from: ``omega_range``, or where the
        spectrum holds all but 1e-4 of its m0."""
        if self.omega_range is not None:
            return self.omega_range
        m0 = self.spectrum.m0
        lo, hi = self.spectrum.quantile(np.array([0.5 * TAIL_ENERGY, 1.0 - 0.5 * TAIL_ENERGY]) * m0)
        return float(lo), float(hi)

    def _frequencies(self) -> tuple[np.ndarray, np.ndarray]:
        lo, hi = self.frequency_band
        e_lo, e_hi = (float(e) for e in self.spectrum.cumulative(np.array([lo, hi])))
        energy = e_hi - e_lo
        if not energy > 0.0:
            raise InputError(f"IrregularWave omega_range [{lo:g}, {hi:g}] rad/s holds none of the spectrum's energy")
        n = self.n_components
        u = uniform_doubles(self.seed, _FREQUENCY_STREAM, n)
        # (i + u) E / n may round up to E: the energies are kept within the band
        e = np.clip(e_lo + (np.arange(n) + u) * (energy / n), e_lo, e_hi)
        omega = np.clip(self.spectrum.quantile(e), lo, hi)
        return omega, np.full(n, math.sqrt(2.0 * energy / n))

    @property
    def ramp_duration(self) -> float:
        return RAMP_PERIODS * 2.0 * math.pi / self.spectrum.peak_frequency if self.ramp is None else self.ramp

    def energy_outside(self, omega_min, omega_max) -> float:
        """The fraction of the spectrum's m0 outside ``[omega_min, omega_max]`` [rad/s]."""
        return self.spectrum.energy_outside(omega_min, omega_max)

    def warn_outside(self, omega_min, omega_max, *, source: str = "the hydrodynamic data",
                     threshold: float = ENERGY_OUTSIDE_THRESHOLD) -> float:
        """``energy_outside``, with a :class:`WaveWarning` naming the fraction and the band
        when it exceeds ``threshold`` (default 1 %)."""
        fraction = self.energy_outside(omega_min, omega_max)
        warn_energy_outside(fraction, omega_min, omega_max, "the wave spectrum's energy (m0)", source, threshold)
        return fraction


__all__ = ["RegularWave", "IrregularWave", "ramp_factor", "uniform_doubles", "RAMP_PERIODS", "DEFAULT_COMPONENTS",
           "TAIL_ENERGY"]
