"""The linear dispersion relation of gravity waves: the wave number k of a circular
frequency omega, in deep water (``omega^2 = g k``) or on a finite depth h
(``omega^2 = g k tanh(k h)``). docs/conventions.md, "Waves and excitation"."""
from __future__ import annotations

import numpy as np

from .._validate import finite_scalar, float_array
from ..constants import GRAVITY
from ..errors import InputError, SimulationError

#: Newton iterations of the finite-depth solve at the most (it takes 3 to 5).
MAX_NEWTON_ITERATIONS = 50


def positive_frequencies(name: str, omega) -> np.ndarray:
    """``omega`` as a float array of positive, finite circular frequencies [rad/s]."""
    w = float_array(f"{name} [rad/s]", omega)
    if not np.all(np.isfinite(w)) or np.any(w <= 0.0):
        raise InputError(f"{name} must be positive and finite [rad/s], got {omega!r}")
    return w


def optional_depth(depth) -> float | None:
    """The water depth [m], positive and finite, or ``None`` for deep water."""
    if depth is None:
        return None
    return finite_scalar("depth [m] (None for deep water)", depth, positive=True)


def wave_number(omega, depth: float | None = None, gravity: float = GRAVITY) -> np.ndarray:
    """Wave number k [rad/m] of the circular frequencies ``omega`` [rad/s].

    ``depth=None`` (default): deep water, ``k = omega^2 / g``. A finite ``depth`` h [m]:
    the root of ``omega^2 = g k tanh(k h)``, by Newton's method on ``x tanh x = y``
    (x = k h, y = omega^2 h / g; the left side increases with x) from Eckart's
    approximation ``x0 = y / sqrt(tanh y)``, within 5 % of the root. Each iterate is kept
    in the bracket ``max(y, sqrt(y)) <= x <= (y + sqrt(y^2 + 4 y)) / 2`` (from
    ``x / (1 + x) <= tanh x <= min(1, x)``); 3 to 5 steps reach the last bits, and the
    iteration is bounded at ``MAX_NEWTON_ITERATIONS``.
    """
    w = positive_frequencies("omega", omega)
    g = finite_scalar("gravity [m/s^2]", gravity, positive=True)
    h = optional_depth(depth)
    k_deep = w * w / g
    if h is None:
        return k_deep
    y = k_deep * h
    lower = np.maximum(y, np.sqrt(y))
    upper = 0.5 * (y + np.sqrt(y * y + 4.0 * y))
    x = np.clip(y / np.sqrt(np.tanh(y)), lower, upper)
    for _ in range(MAX_NEWTON_ITERATIONS):
        t = np.tanh(x)
        step = (x * t - y) / (t + x * (1.0 - t * t))
        x = np.clip(x - step, lower, upper)
        if np.all(np.abs(step) <= 4.0 * np.finfo(float).eps * x):
            return x / h
    raise SimulationError(f"the finite-depth dispersion relation did not converge in {MAX_NEWTON_ITERATIONS} "
                          f"Newton steps (depth = {h:g} m, omega = {w!r})")


__all__ = ["wave_number", "MAX_NEWTON_ITERATIONS"]
