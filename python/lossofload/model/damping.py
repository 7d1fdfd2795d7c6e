"""Viscous roll damping of the ship (dissertation eq. 2.115)."""
from __future__ import annotations

from .. import _core
from .._validate import finite_scalar


class RollDamping:
    """A roll moment in ship axes, ``n_x = -(linear p + quadratic |p| p)`` with p the
    roll rate [rad/s]: ``linear`` d44 [N m s/rad] (eq. 2.115), ``quadratic``
    [N m s^2/rad^2]. Take d44 from Ikeda's method without its wave part
    (``lossofload.stability.ikeda``), since the radiation model carries the wave damping."""

    def __init__(self, linear: float = 0.0, quadratic: float = 0.0) -> None:
        self.linear = finite_scalar("linear roll damping", linear)
        self.quadratic = finite_scalar("quadratic roll damping", quadratic)
        self._core = _core.RollDamping(self.linear, self.quadratic)  # lol-core's rule: both >= 0

    def __reduce__(self):
        return (type(self), (self.linear, self.quadratic))

    def __repr__(self) -> str:
        return f"RollDamping(linear={self.linear:g}, quadratic={self.quadratic:g})"
