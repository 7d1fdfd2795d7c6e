"""Built-in cases: the dissertation's test case (Chapter 3; docs/model.md, "Test case").

Until the demo ship of its own hull exists, the ship is a rigid body with the
particulars of the test case and linear hydrostatics (GM 4.5 m). It is a stand-in:
linear hydrostatics cannot capsize a ship (dissertation Section 1.2, Fig. 4.8).
"""
from __future__ import annotations

import numpy as np
from lossofload.model.bodies import RigidBody
from lossofload.model.lift import TandemLift
from lossofload.model.linear import LinearHydrostatics

SHIP_MASS = 2.21e7  # kg, without the 1200 t load (23300 t displacement in all)
SHIP_INERTIA = np.diag([3.4e9, 3.3e10, 3.3e10])  # kg m^2; roll radius of gyration 12.4 m
LOAD_MASS = 1.2e6  # kg
LOAD_RADII_OF_GYRATION = np.array([1.50, 4.05, 4.24])  # m
CRANE_TIPS = np.array([[-3.34, 32.92, 41.58], [-15.98, 32.92, 41.58]])  # ship axes from COG; aft crane first
EYES = np.array([[6.32, 0.0, 2.92], [-6.32, 0.0, 2.92]])  # load axes from load COG
HOOK_LENGTH = 14.89  # m
LINEAR_STIFFNESS = np.diag([3.3e7, 1.03e9, 4.6e10])  # heave N/m, roll N m/rad (GM 4.5 m), pitch N m/rad
DELAY = 6.6  # s, the validated delay time of the model tests


def counter_ballast_refs(crane_tips, load_weight: float, stiffness) -> dict[str, float]:
    """``roll_ref`` and ``pitch_ref`` of a :class:`LinearHydrostatics` whose moments
    balance ``load_weight`` [N] shared equally by the two crane tips when the ship is
    upright and on even keel (counter-ballast)."""
    tips = np.asarray(crane_tips, dtype=float)
    k = np.asarray(stiffness, dtype=float)
    # load moment about the ship COG, E axes at zero heel: r x [0, 0, -W]
    moment = np.cross(tips, [0.0, 0.0, -load_weight / len(tips)]).sum(axis=0)
    refs = np.linalg.solve(k[1:, 1:], -moment[:2])
    return {"roll_ref": float(refs[0]), "pitch_ref": float(refs[1])}


def dissertation_lift(*, gravity: float = 9.81, hydrostatics: bool = True, upright: bool = True,
                   **overrides) -> TandemLift:
    """The dissertation's test case as a :class:`TandemLift`.

    ``upright=True`` sets the linear hydrostatics' reference angles so that the ship
    floats upright with the load on both tips, as counter-ballast makes it do in the
    dissertation; ``hydrostatics=False`` leaves the ship in free space (for tests).
    ``overrides`` replace any other TandemLift argument.
    """
    ship = RigidBody(mass=SHIP_MASS, inertia=SHIP_INERTIA)
    load = RigidBody(mass=LOAD_MASS, inertia=LOAD_MASS * np.diag(LOAD_RADII_OF_GYRATION) ** 2)
    hydro = None
    if hydrostatics:
        refs = counter_ballast_refs(CRANE_TIPS, LOAD_MASS * gravity, LINEAR_STIFFNESS) if upright else {}
        hydro = LinearHydrostatics(stiffness=LINEAR_STIFFNESS, buoyancy=(SHIP_MASS + LOAD_MASS) * gravity,
                                   z_ref=0.0, **refs)
    args = dict(crane_tips=CRANE_TIPS, eyes=EYES, hook_length=HOOK_LENGTH, hydrostatics=hydro, gravity=gravity)
    args.update(overrides)
    return TandemLift(ship, load, **args)
