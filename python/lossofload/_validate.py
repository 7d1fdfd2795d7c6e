"""Input checks shared by the user-facing classes: each error names the input."""
from __future__ import annotations

import math
import os
from collections.abc import Iterable
from pathlib import Path

import numpy as np

from .errors import InputError


def float_array(name: str, value) -> np.ndarray:
    """``value`` as a new float array, or an InputError naming it (bools are refused:
    True as a number is a mistake)."""
    if isinstance(value, (bool, np.bool_)) or (isinstance(value, np.ndarray) and value.dtype == bool):
        raise InputError(f"{name} must be numeric, got {value!r}")
    try:
        return np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be numeric, got {value!r}") from exc


def finite_array(name: str, value, shape: tuple[int, ...]) -> np.ndarray:
    a = float_array(name, value)
    if a.shape != shape:
        raise InputError(f"{name} must have shape {shape}, got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise InputError(f"{name} contains NaN or infinite values")
    return a


def _not_bool(name: str, value) -> None:
    # True and False are ints to Python; as a mass or a time they are a mistake
    if isinstance(value, (bool, np.bool_)):
        raise InputError(f"{name} must be a number, got {value!r}")


def as_float(name: str, value) -> float:
    """``value`` as a float, naming the input if it is not a number. No rule beyond that:
    for run inputs lol-core checks the rules (one rule, one place)."""
    _not_bool(name, value)
    try:
        return float(value)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{name} must be a number, got {value!r}") from exc


def whole_number(name: str, value, *, minimum: int) -> int:
    """A whole number >= minimum (not a bool, not None), or an InputError naming it."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise InputError(f"{name} must be a whole number, got {value!r}")
    if value < minimum:
        raise InputError(f"{name} must be >= {minimum}, got {value}")
    return int(value)


def finite_scalar(name: str, value, *, positive: bool = False, nonnegative: bool = False) -> float:
    _not_bool(name, value)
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


def number(name: str, value, *, units: str = "", alternative: str = "") -> float:
    """``value`` as a float, or an InputError naming it; text and bools are refused
    (``"1e8"`` is not a number). No rule beyond that: for inputs whose rule is lol-core's.
    ``units`` and ``alternative`` as in :func:`finite_number`."""
    v = None
    if not isinstance(value, (bool, np.bool_, str, bytes)):
        try:
            v = float(value)
        except (TypeError, ValueError):
            v = None
    if v is None:
        unit = f" [{units}]" if units else ""
        raise InputError(f"{name} must be a number{unit}{f' or {alternative}' if alternative else ''}, "
                         f"got {value!r}")
    return v


def finite_number(name: str, value, *, positive: bool = False, nonnegative: bool = False, units: str = "",
                  alternative: str = "") -> float:
    """``value`` as a finite float (> 0 with ``positive``, >= 0 with ``nonnegative``),
    for the inputs of a class or formula whose error states the whole rule at once:
    "Rope breaking_duration must be finite and >= 0 [s], got -1.0". Unlike
    :func:`finite_scalar`, text is refused too (``"1e8"`` is not a number). ``units``
    are named in brackets; ``alternative`` is what else the input may be (``"None"``),
    which the caller handles."""
    unit = f" [{units}]" if units else ""
    v = number(name, value, units=units, alternative=alternative)
    rule = "positive and finite" if positive else "finite and >= 0" if nonnegative else "finite"
    if not math.isfinite(v) or (positive and v <= 0.0) or (nonnegative and v < 0.0):
        raise InputError(f"{name} must be {rule}{unit}{f' (or {alternative})' if alternative else ''}, got {v!r}")
    return v


def finite_values(name: str, values, *, positive: bool = False, nonnegative: bool = False,
                  hint: str = "") -> np.ndarray:
    """``values``, one number or a sequence of numbers, as a 1-D float array (one number:
    length 1), each as :func:`finite_scalar` has it; an error names the element
    (``delays[1]``) and ends with ``hint``. An empty sequence is refused."""
    if isinstance(values, np.ndarray) and values.ndim > 1:
        raise InputError(f"{name} must be one number or a 1-D sequence of numbers, got shape {values.shape}")
    single = isinstance(values, (str, bytes)) or not isinstance(values, Iterable) or (
        isinstance(values, np.ndarray) and values.ndim == 0)
    items = [values] if single else list(values)
    if not items:
        raise InputError(f"{name} is empty{hint}")
    try:
        return np.array([finite_scalar(name if single else f"{name}[{i}]", v, positive=positive,
                                       nonnegative=nonnegative) for i, v in enumerate(items)], dtype=float)
    except InputError as exc:
        raise InputError(f"{exc}{hint}") from None


def delay_times(delays) -> np.ndarray:
    """The delays [s] of many runs (``delays``: one number or a sequence): finite, >= 0."""
    return finite_values("delays", delays, nonnegative=True,
                         hint=" (a delay is the time of the second failure [s]; one at or after the end of the run "
                              "means that the remaining rope does not fail within it)")


def writable_file(name: str, path, way_out: str = "choose another path") -> Path:
    """``path`` as a file to be written, checked before any computation, so that no result
    is lost at the end: not a folder, in a folder that exists and is writable."""
    try:
        path = Path(os.fspath(path))
    except TypeError:
        raise InputError(f"{name} must be a file path, got {path!r}") from None
    if path.is_dir():
        raise InputError(f"{name} {path} is a folder: give a file name")
    folder = path.parent
    if not folder.is_dir():
        raise InputError(f"{name} {path}: the folder {folder} does not exist: create it or {way_out}")
    if not os.access(folder, os.W_OK):
        raise InputError(f"{name} {path}: the folder {folder} is not writable: {way_out}")
    return path


def text_of(path, what: str) -> str:
    """The text of the file ``path`` (a ``what``: "WAMIT .1 file", "case file", ...),
    or an InputError that names the file and says what is wrong: missing, a folder,
    unreadable, or not text (a binary or garbage file)."""
    path = os.fspath(path)
    if os.path.isdir(path):
        raise InputError(f"{what} {path} is a folder, not a file")
    try:
        with open(path, "rb") as fh:
            raw = fh.read()
    except FileNotFoundError:
        raise InputError(f"{what} {path} not found") from None
    except OSError as exc:
        raise InputError(f"{what} {path} cannot be read: {exc.strerror}") from None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{what} {path} is not a text file (byte {exc.start} is not UTF-8 text): "
                         "is it the right file?") from None
