"""Rigid bodies: mass and inertia tensor about the COG in body axes (kg, kg m^2)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _core
from .._validate import finite_array, finite_scalar


@dataclass(frozen=True, init=False)
class RigidBody:
    """A rigid body: ``mass`` [kg] and ``inertia`` [kg m^2], a 3x3 symmetric positive
    definite tensor about the body's COG in its own axes (see docs/conventions.md).

    ``cog`` [m], optional: where the COG lies in the body's own reference coordinates
    (for a ship: hull coordinates, the frame of its mesh and hydrostatic table). A ship
    whose hydrostatics come from a hull needs it; axes are parallel to body axes.
    """

    mass: float
    inertia: np.ndarray
    cog: np.ndarray | None

    def __init__(self, mass: float, inertia, cog=None) -> None:
        mass = finite_scalar("mass", mass)
        inertia = finite_array("inertia", inertia, (3, 3))
        # lol-core's one rule for a rigid body (positive mass, symmetric positive definite
        # inertia with physical principal moments), checked here at once
        _core.check_rigid_body("", mass, inertia)
        inertia.setflags(write=False)
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "inertia", inertia)
        if cog is not None:
            cog = finite_array("cog", cog, (3,))
            cog.setflags(write=False)
        object.__setattr__(self, "cog", cog)
