"""Rigid bodies: mass and inertia tensor about the COG in body axes (kg, kg m^2)."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validate import finite_array, finite_scalar
from ..errors import InputError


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
        mass = finite_scalar("mass", mass, positive=True)
        inertia = finite_array("inertia", inertia, (3, 3))
        scale = np.abs(inertia).max()
        if not np.allclose(inertia, inertia.T, rtol=0.0, atol=1e-9 * scale):
            raise InputError(f"inertia must be symmetric, got\n{inertia}")
        eig = np.linalg.eigvalsh(inertia) if scale > 0 else np.zeros(3)
        if scale == 0 or eig.min() <= 1e-12 * scale:
            raise InputError(f"inertia must be positive definite, its eigenvalues are {eig}")
        a, b, c = eig
        if a + b < c * (1 - 1e-9):
            raise InputError(f"inertia has principal moments {eig} that violate the triangle inequality")
        inertia.setflags(write=False)
        object.__setattr__(self, "mass", mass)
        object.__setattr__(self, "inertia", inertia)
        if cog is not None:
            cog = finite_array("cog", cog, (3,))
            cog.setflags(write=False)
        object.__setattr__(self, "cog", cog)
