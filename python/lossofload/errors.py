"""The package's one exception hierarchy, raised alike from Python and from lol-core
(the binding raises these classes).

- :class:`LossOfLoadError`: the root; catch it to catch every error of the package's
  own making. (An argument of the wrong Python type still raises ``TypeError``.)
- :class:`InputError` (also a ``ValueError``): an input that can never work; the
  message names the input and the way out.
- :class:`TableRangeError` (an :class:`InputError`): a pose outside a hydrostatic
  table's heave or trim range, when evaluating the table. A *run* that leaves the
  table raises :class:`SimulationError` naming the time and the table.
- :class:`SimulationError` (also a ``RuntimeError``): a run or solve that could not go
  on (a force model out of range, a non-finite state, a solve that hit its bound).
- :class:`PassivityError` (also a ``RuntimeError``): radiation data or a fit that
  cannot be made passive.
"""
from __future__ import annotations


class LossOfLoadError(Exception):
    """Root of every exception lossofload raises."""


class InputError(LossOfLoadError, ValueError):
    """An input that can never be valid: the message names it and the way out."""


class TableRangeError(InputError):
    """A pose outside a hydrostatic table's heave or trim range."""


class SimulationError(LossOfLoadError, RuntimeError):
    """A simulation or solve that could not go on."""


class PassivityError(LossOfLoadError, RuntimeError):
    """Radiation data or a fit that cannot be made passive."""


__all__ = ["LossOfLoadError", "InputError", "TableRangeError", "SimulationError", "PassivityError"]
