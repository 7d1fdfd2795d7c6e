"""The quadratic cross-flow drag of the underwater hull in sway and yaw: the ship's
lateral resistance (docs/conventions.md, "Wind and cross-flow drag"; lol-core's
``forces::drag``)."""
from __future__ import annotations

import numpy as np

from .. import _core
from .._validate import finite_array, finite_scalar, whole_number
from ..constants import RHO_SEAWATER
from ..errors import InputError

#: The default number of strips along the length.
DEFAULT_STRIPS = 20


class CrossFlowDrag:
    """Quadratic cross-flow drag: ``TandemLift(..., drag=CrossFlowDrag(...))``.

    Per unit length ``dF = -1/2 rho C_D T cos(phi) |v(x)| v(x)``, horizontal along the
    ship's beam direction in plan, ``v(x)`` the velocity along it (relative to still
    water) of the hull's point at the station x and the centre's height: sway, plus x
    times the yaw rate, plus the roll rate's part at that depth. The lateral plane is a
    rectangle of ``length`` L and draught T centred at ``centre`` whose projection
    shrinks as the cosine of the heel and whose centre turns with the ship (the wind's
    rule, docs/conventions.md, "Wind and cross-flow drag"); integrated by the midpoint
    rule on ``strips`` strips (default 20), whose moments give the yaw moment (the same
    integral) and the roll moment of the force at the centre's height. Its power is
    never positive.

    ``coefficient``: C_D; ``length`` [m]: the lateral plane's length (e.g. the waterline
    length); ``draught`` [m]: default the hull's base line's depth at the lift's level
    floating with the load (a HydrostaticTable: hull coordinates with z from the base
    line); with LinearHydrostatics it must be given. ``centre`` (3,) hull coordinates:
    default ``(ship.cog x, 0, draught / 2)``, half the draught below the waterline at the
    middle of the lateral plane. ``rho`` [kg/m^3] default sea water.

    The potential-flow radiation damping of sway vanishes at zero frequency, so without
    this drag a steady wind accelerates the ship sideways for ever.
    """

    def __init__(self, coefficient: float, centre=None, *, length: float, draught: float | None = None,
                 strips: int = DEFAULT_STRIPS, rho: float = RHO_SEAWATER) -> None:
        self.coefficient = finite_scalar("CrossFlowDrag coefficient", coefficient, nonnegative=True)
        self.length = finite_scalar("CrossFlowDrag length", length, positive=True)
        self.draught = None if draught is None else finite_scalar("CrossFlowDrag draught", draught, positive=True)
        self.centre = None if centre is None else tuple(float(v) for v in finite_array("CrossFlowDrag centre",
                                                                                       centre, (3,)))
        self.strips = whole_number("CrossFlowDrag strips", strips, minimum=1)
        self.rho = finite_scalar("CrossFlowDrag rho", rho, positive=True)

    def _key(self) -> tuple:
        return (self.coefficient, self.centre, self.length, self.draught, self.strips, self.rho)

    def __eq__(self, other) -> bool:
        return isinstance(other, CrossFlowDrag) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def __repr__(self) -> str:
        return (f"CrossFlowDrag(coefficient={self.coefficient!r}, centre={self.centre!r}, length={self.length!r}, "
                f"draught={self.draught!r}, strips={self.strips}, rho={self.rho!r})")

    def resolved(self, ship, load_mass: float, hydrostatics, gravity: float) -> tuple[float, np.ndarray]:
        """The draught [m] and the centre (hull coordinates) this drag uses on the ship."""
        from ..hydrostatics.table import HydrostaticTable

        draught = self.draught
        if draught is None:
            if not isinstance(hydrostatics, HydrostaticTable):
                raise InputError("CrossFlowDrag needs draught= with hydrostatics other than a HydrostaticTable (the "
                                 "table's level floating gives the default)")
            above = hydrostatics.level_heave((ship.mass + load_mass) * gravity)
            draught = float(hydrostatics.reference_point[2] - above)
            if draught <= 0.0:
                raise InputError(f"the hull's base line (hull z = 0) floats {-draught:.3g} m above the water: give "
                                 "CrossFlowDrag(..., draught=) for a hull whose z is not from its base line")
        centre = np.array([ship.cog[0], 0.0, 0.5 * draught]) if self.centre is None else np.asarray(self.centre)
        return draught, centre

    def force_model(self, ship, load_mass: float, hydrostatics, gravity: float) -> _core.CrossFlowDrag:
        """The lol-core force on ``ship`` (``ship.cog`` in hull coordinates needed)."""
        if ship.cog is None:
            raise InputError("ship.cog is needed with a CrossFlowDrag: give the ship's COG in hull coordinates")
        draught, centre = self.resolved(ship, load_mass, hydrostatics, gravity)
        return _core.CrossFlowDrag(self.rho, self.coefficient, draught, self.length, self.strips,
                                   np.asarray(centre, float) - ship.cog)


__all__ = ["CrossFlowDrag", "DEFAULT_STRIPS"]
