"""A crane rope: the dissertation's rigid rod, or an elastic force element that can fail
by tension. The formulas (hook stiffness ``falls * ea / hook_length``, one-sided
tension, damping, the crane tip in series) live in lol-core (``lol_core::rope``);
docs/conventions.md, "Elastic ropes and crane tips", states them.
"""
from __future__ import annotations

import numbers
from dataclasses import dataclass

from .. import _core
from .._validate import number
from ..errors import InputError


@dataclass(frozen=True)
class Rope:
    """One crane rope (hook) of the tandem lift.

    ``ea`` [N]: axial stiffness EA of one part of the wire; ``None`` (default): a rigid
    rod, the dissertation's constrained model. ``falls``: the number of parts between
    the tip's sheaves and the hook block; the hook's stiffness is
    ``falls * ea / hook_length``. ``damping`` [N s/m]: axial damping of the hook (elastic
    ropes only; it never pulls a slack rope). ``breaking_load`` [N]: the remaining
    rope fails when its tension has exceeded it for ``breaking_duration`` [s] (checked
    at the end of each time step); ``None``: never by tension. The first rope fails at
    t = 0 whatever its breaking load.
    """

    ea: float | None = None
    falls: int = 1
    damping: float = 0.0
    breaking_load: float | None = None
    breaking_duration: float = 0.0

    def __post_init__(self) -> None:
        ea = None if self.ea is None else number("Rope ea", self.ea, units="N", alternative="None")
        falls = self.falls
        if isinstance(falls, bool) or not isinstance(falls, numbers.Integral):
            raise InputError(f"Rope falls must be a whole number >= 1 (parts of wire to the hook), got {falls!r}")
        damping = number("Rope damping", self.damping, units="N s/m")
        breaking_load = None if self.breaking_load is None else number(
            "Rope breaking_load", self.breaking_load, units="N", alternative="None")
        breaking_duration = number("Rope breaking_duration", self.breaking_duration, units="s")
        # lol-core's one rule for a rope (lol_core::model::Rope::checked)
        _core.check_rope(ea, int(falls), damping, breaking_load, breaking_duration)
        for name, value in (("ea", ea), ("falls", int(falls)), ("damping", damping),
                            ("breaking_load", breaking_load), ("breaking_duration", breaking_duration)):
            object.__setattr__(self, name, value)

    @property
    def elastic(self) -> bool:
        """Whether the rope is an elastic force element (``ea`` given)."""
        return self.ea is not None

    def _core_tuple(self) -> tuple[float | None, int, float, float | None, float]:
        return (self.ea, self.falls, self.damping, self.breaking_load, self.breaking_duration)


#: The default: the dissertation's rigid rod that never fails by tension.
RIGID = Rope()
