"""Input checks shared by the user-facing classes: each error names the input."""
from __future__ import annotations

import numpy as np

from .errors import InputError


def finite_array(name: str, value, shape: tuple[int, ...]) -> np.ndarray:
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be numeric, got {value!r}") from exc
    if a.shape != shape:
        raise InputError(f"{name} must have shape {shape}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InputError(f"{name} contains NaN or infinite values")
    return a


def as_float(name: str, value) -> float:
    """``value`` as a float, naming the input if it is not a number. No rule beyond that:
    for run inputs lol-core checks the rules (one rule, one place)."""
    try:
        return float(value)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a number, got {value!r}") from exc


def finite_scalar(name: str, value, *, positive: bool = False, nonnegative: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a number, got {value!r}") from exc
    if not np.isfinite(v):
        raise InputError(f"{name} must be finite, got {v}")
    if positive and v <= 0.0:
        raise InputError(f"{name} must be positive, got {v}")
    if nonnegative and v < 0.0:
        raise InputError(f"{name} must be >= 0, got {v}")
    return v
