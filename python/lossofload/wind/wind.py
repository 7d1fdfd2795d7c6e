"""A run's wind: its mean speed at the windage centre's height (a stated profile), its
gust (a sum of cosines of a stated spectrum, random phases from the seed) and the lol-core
force of it on the ship (docs/conventions.md, "Wind and cross-flow drag").

Spectra are one-sided variance densities of the longitudinal wind speed S(f) [m^2/s^2
per Hz], f in Hz, of the 1-hour mean wind speed U0 [m/s] at 10 m above the sea:

- NPD (Froya; ISO 19901-1, DNV-RP-C205 "Wind spectra"): ``S(f) = 320 (U0/10)^2
  (z/10)^0.45 / (1 + f~^n)^(5/(3n))``, ``f~ = 172 f (z/10)^(2/3) (U0/10)^(-3/4)``,
  ``n = 0.468``, z the height [m];
- API (API RP 2A): ``S(f) = sigma^2 / f_p / (1 + 1.5 f/f_p)^(5/3)``, ``f_p = a U(z)/z``
  with ``a = 0.025``, ``sigma = I(z) U(z)``, the turbulence intensity ``I = 0.15
  (z/20)^-0.125`` up to 20 m and ``0.15 (z/20)^-0.275`` above; its integral over all f
  is sigma^2.

The mean profile: ``"npd"`` (ISO 19901-1, DNV-RP-C205): ``U(z) = U0 (1 + C ln(z/10))``,
``C = 5.73e-2 sqrt(1 + 0.148 U0)``; or a number alpha, the power law ``U(z) = U0
(z/10)^alpha`` (API RP 2A's 1-hour profile has alpha = 0.125).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .. import _core
from .._validate import finite_array, finite_scalar, whole_number
from ..constants import RHO_AIR
from ..errors import InputError
from ..waves.wave import uniform_doubles

#: The gust spectra a Wind may have (None: a steady wind).
GUSTS = ("npd", "api")
#: The named mean profiles (a number is a power law's exponent).
PROFILES = ("npd",)
#: The gust series repeats after this time [s]: its components lie on the grid k / GUST_PERIOD Hz.
GUST_PERIOD = 3600.0
#: The highest gust component [Hz]: components k / GUST_PERIOD for k = 1 .. GUST_PERIOD * GUST_MAX_FREQUENCY.
GUST_MAX_FREQUENCY = 1.0
#: Samples of the series per period of its highest component (lol-core interpolates between them).
GUST_SAMPLES_PER_PERIOD = 16
# the seed's stream of the gust phases (SeedSequence spawn key; the waves use 0 and 1)
_GUST_STREAM = 2
#: API RP 2A's spectral parameter a in f_p = a U(z) / z.
API_PEAK_PARAMETER = 0.025


def _height(z) -> np.ndarray:
    z = np.asarray(z, float)
    if np.any(~np.isfinite(z)) or np.any(z <= 0.0):
        raise InputError(f"the wind's height above the sea must be > 0 m, got {z}: the windage centre must be above "
                         "the water at the static start")
    return z


def mean_speed(speed: float, z, profile="npd") -> np.ndarray:
    """The mean wind speed [m/s] at heights ``z`` [m] above the sea of the 1-hour mean
    ``speed`` at 10 m, by ``profile`` ("npd": the logarithmic profile of the module
    docstring; a number: the power law's exponent)."""
    z = _height(z)
    if isinstance(profile, str):
        if profile != "npd":
            raise InputError(f"profile must be 'npd' (the logarithmic NPD profile) or a power-law exponent, "
                             f"got {profile!r}")
        c = 5.73e-2 * math.sqrt(1.0 + 0.148 * speed)
        return speed * (1.0 + c * np.log(z / 10.0))
    alpha = finite_scalar("profile (a power-law exponent)", profile, nonnegative=True)
    return speed * (z / 10.0) ** alpha


def npd_spectrum(f, speed: float, z: float) -> np.ndarray:
    """The NPD gust spectrum S(f) [m^2/s^2/Hz] at frequencies ``f`` [Hz], height ``z``
    [m], of the 1-hour mean ``speed`` [m/s] at 10 m (module docstring)."""
    f = np.asarray(f, float)
    n = 0.468
    ft = 172.0 * f * (z / 10.0) ** (2.0 / 3.0) * (speed / 10.0) ** -0.75
    return 320.0 * (speed / 10.0) ** 2 * (z / 10.0) ** 0.45 / (1.0 + ft**n) ** (5.0 / (3.0 * n))


def api_spectrum(f, speed: float, z: float, profile="npd") -> np.ndarray:
    """The API RP 2A gust spectrum S(f) [m^2/s^2/Hz] (module docstring), with U(z) of
    ``profile`` from the 1-hour mean ``speed`` at 10 m."""
    f = np.asarray(f, float)
    u = float(mean_speed(speed, z, profile))
    intensity = 0.15 * (z / 20.0) ** (-0.125 if z <= 20.0 else -0.275)
    fp = API_PEAK_PARAMETER * u / z
    return (intensity * u) ** 2 / fp / (1.0 + 1.5 * f / fp) ** (5.0 / 3.0)


def gust_series(gust: str, speed: float, z: float, seed: int, profile="npd") -> tuple[np.ndarray, float]:
    """The gust u(t) [m/s] at the height ``z`` as samples over one GUST_PERIOD and their
    spacing [s]: ``u(t) = sum_k a_k cos(2 pi f_k t + p_k)``, ``f_k = k / GUST_PERIOD``
    (k = 1 .. GUST_PERIOD GUST_MAX_FREQUENCY), ``a_k = sqrt(2 S(f_k) / GUST_PERIOD)``,
    the phases ``p_k = 2 pi x_k`` with x_k the seed's doubles (``uniform_doubles``, stream
    2): summed at the samples by the inverse real FFT."""
    k = np.arange(1, int(round(GUST_PERIOD * GUST_MAX_FREQUENCY)) + 1)
    f = k / GUST_PERIOD
    s = npd_spectrum(f, speed, z) if gust == "npd" else api_spectrum(f, speed, z, profile)
    amplitude = np.sqrt(2.0 * s / GUST_PERIOD)
    phase = 2.0 * math.pi * uniform_doubles(seed, _GUST_STREAM, k.size)
    n = int(round(GUST_PERIOD * GUST_MAX_FREQUENCY * GUST_SAMPLES_PER_PERIOD))
    spectrum = np.zeros(n // 2 + 1, complex)
    spectrum[k] = 0.5 * n * amplitude * np.exp(1j * phase)
    return np.fft.irfft(spectrum, n), GUST_PERIOD / n


@dataclass(frozen=True)
class Wind:
    """A run's wind: ``simulate(lift, ..., wind=Wind(...))``.

    ``speed``: the 1-hour mean wind speed at 10 m above the sea [m/s]; the mean at the
    windage centre's height (above the still water at the lift's static start) from
    ``profile`` ("npd", default, or a power-law exponent; module docstring).
    ``direction`` [rad]: where the wind blows to, as the waves' heading (0 towards +x of E,
    pi/2 towards +y: a wind from starboard on a ship heading +x).
    ``area`` [m^2]: the projected lateral windage area, upright; ``centre`` (3,): the
    centre of that area in hull coordinates (those of ``RigidBody.cog``).
    ``coefficient``: the drag (shape) coefficient C_w, default 1.0.
    ``gust``: None (steady), "npd" or "api" (the spectra of the module docstring), with
    ``seed`` (a whole number >= 0) required: the series of :func:`gust_series`.

    The force: ``1/2 rho_air C_w A cos(phi) |w| w`` with w the lateral relative wind at
    the centre (the wind minus the centre's velocity, along the ship's horizontal
    beam direction), rho_air = ``constants.RHO_AIR``; the projected area shrinks as the
    cosine of the heel and the centre turns with the ship (docs/conventions.md, "Wind
    and cross-flow drag"). The longitudinal windage (surge) is left out. The wind acts
    from the run's start: the static start does not include it. Without a lateral
    resistance of the hull (``TandemLift(..., drag=CrossFlowDrag(...))``) a steady wind
    drives the ship sideways for ever.
    """

    speed: float
    direction: float
    area: float
    centre: tuple
    coefficient: float = 1.0
    gust: str | None = None
    seed: int | None = None
    profile: str | float = "npd"

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "speed", finite_scalar("Wind speed", self.speed, nonnegative=True))
        set_(self, "direction", finite_scalar("Wind direction", self.direction))
        set_(self, "area", finite_scalar("Wind area", self.area, nonnegative=True))
        set_(self, "coefficient", finite_scalar("Wind coefficient", self.coefficient, nonnegative=True))
        set_(self, "centre", tuple(float(v) for v in finite_array("Wind centre", self.centre, (3,))))
        if self.gust is not None and self.gust not in GUSTS:
            raise InputError(f"Wind gust must be None (a steady wind), 'npd' or 'api', got {self.gust!r}")
        if self.gust is not None:
            if self.seed is None:
                raise InputError(f"Wind(gust={self.gust!r}) needs a seed (a whole number >= 0): the gust's phases "
                                 "come from it")
            set_(self, "seed", whole_number("Wind seed", self.seed, minimum=0))
        elif self.seed is not None:
            raise InputError("Wind seed is given without a gust: give gust='npd' or 'api', or leave out the seed")
        mean_speed(self.speed, 10.0, self.profile)  # the profile checked

    def height(self, lift) -> float:
        """The centre's height above the still water [m] at ``lift``'s static start."""
        from ..model.state import SHIP_QUATERNION, state_slice

        if lift.ship.cog is None:
            raise InputError("ship.cog is needed with wind: give the ship's COG in hull coordinates (those of the "
                             "wind's centre)")
        state = lift.static_state()
        w, x, y, z = state.vector[SHIP_QUATERNION]
        row = np.array([2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)])  # R_ES's z row
        return float(state.vector[state_slice(state.phase, "ship_position")][2]
                     + row @ (np.asarray(self.centre) - lift.ship.cog))

    def force_model(self, lift) -> _core.Wind:
        """The lol-core force of this wind on ``lift``'s ship."""
        z = self.height(lift)
        try:
            u = float(mean_speed(self.speed, z, self.profile))
        except InputError as exc:
            raise InputError(f"{exc} (the Wind centre {list(self.centre)} is {z:.3g} m above the water)") from None
        gust, dt = (np.zeros(0), 0.0) if self.gust is None else gust_series(self.gust, self.speed, z,
                                                                              int(self.seed or 0), self.profile)
        return _core.Wind(u, self.direction, self.area, self.coefficient, RHO_AIR,
                          np.asarray(self.centre) - lift.ship.cog, gust, dt)
