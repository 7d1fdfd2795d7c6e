"""Loading condition of a tandem lift: the load on the two crane tips,
the ship's COG in plan set so that ship and load float upright on even keel
(counter-ballast), and its KG set so that the IMO area ratio A2/A1 takes a target
value (1.00 for sheltered waters), the way the dissertation chose its test condition.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .. import _core
from .._validate import as_float, finite_array, finite_scalar
from ..errors import InputError
from ..model.bodies import RigidBody
from ..model.lift import TandemLift, load_cog_plan

if TYPE_CHECKING:
    from .criteria import CriteriaReport


@dataclass(frozen=True)
class LoadingCondition:
    """The lift, the ship COG (hull coordinates), KG [m], GM [m], the criteria report of
    the condition (``lossofload.stability.criteria``) and the openings it used.

    Two GMs, both with heave and trim free (docs/conventions.md, "GM of a loading
    condition"): ``gm``, the GM of the static start, with the suspended load's weight
    acting at the crane tips (what the ship has when the ropes fail); ``gm_upright``,
    KM - KG of the whole displacement (ship and load) with its centre of gravity at
    the ship's KG, upright over the centre of buoyancy: the hydrostatic GM of a
    stability booklet that ignores where the load hangs, the reading of the
    dissertation's Table 3.3 (GM 4.49 m at KG 11.61 m, displacement 23,300 t). The
    two differ by about m_load (z_tip - KG) / (m_ship + m_load)."""

    lift: TandemLift
    cog: np.ndarray
    kg: float
    gm: float
    report: CriteriaReport
    gm_upright: float = float("nan")
    openings: np.ndarray | None = None

    def __str__(self) -> str:
        return (f"loading condition: ship COG ({self.cog[0]:.3f}, {self.cog[1]:.3f}, {self.cog[2]:.3f}) m, "
                f"KG {self.kg:.3f} m, GM {self.gm:.3f} m with the load at the crane tips "
                f"({self.gm_upright:.3f} m with it at KG), A2/A1 {self.report.ratio:.3f}")


def _level_buoyancy_centre(table, weight: float) -> tuple[float, np.ndarray]:
    """Heave of the reference point and the plan position (hull coordinates) of the
    centre of buoyancy when floating level (heel = trim = 0) with buoyancy = weight."""
    z = table.level_heave(weight)
    fz, mx, my = table.evaluate(z, 0.0, 0.0)
    # M = (r_B - r_ref) x (0, 0, F): mx = dy F, my = -dx F
    return z, np.asarray(table.reference_point, float)[:2] + np.array([-my / fz, mx / fz])


def loading_condition(table, ship_mass: float, ship_radii_of_gyration, load: RigidBody, crane_tips_hull, eyes,
                      hook_length: float, *, kg: float | None = None, target_ratio: float = 1.0,
                      kg_bracket=(5.0, 20.0), openings=None, radiation=None, damping=None) -> LoadingCondition:
    """Builds the tandem-lift loading condition on a hull's :class:`HydrostaticTable`.

    ``crane_tips_hull`` (2, 3): ``[first to fail, remaining]`` in hull coordinates;
    ``eyes`` in load axes. The ship COG's x and y put the centre of gravity of ship
    plus load above the level-keel centre of buoyancy (upright, no trim). Its height:
    ``kg`` if given, else the KG at which A2/A1 = ``target_ratio`` (brentq in
    ``kg_bracket``). The ship's inertia comes from ``ship_radii_of_gyration`` (3).
    """
    ms = as_float("ship_mass", ship_mass)
    _core.check_mass("ship_mass", ms)  # lol-core's rule of a body's mass
    radii = finite_array("ship_radii_of_gyration", ship_radii_of_gyration, (3,))
    tips = finite_array("crane_tips_hull", crane_tips_hull, (2, 3))
    eyes = finite_array("eyes", eyes, (2, 3))
    if openings is not None:
        openings = _points("openings", openings)
    if abs(eyes[0, 2] - eyes[1, 2]) > 1e-9:
        raise InputError("the loading condition builder needs both eyes at one height")
    g = table.g
    m = ms + load.mass
    _, plan_b = _level_buoyancy_centre(table, m * g)
    plan_g = (m * plan_b - load.mass * load_cog_plan(tips, eyes)) / ms

    def condition(kg_value: float) -> tuple[TandemLift, np.ndarray]:
        cog = np.array([plan_g[0], plan_g[1], kg_value])
        return condition_lift(table, ms, radii, load, tips, eyes, hook_length, cog, radiation=radiation,
                              damping=damping), cog

    @functools.cache  # the search revisits its ends and its result
    def report(kg_value: float) -> CriteriaReport:
        return lift_criteria(condition(kg_value)[0], openings=openings)

    if kg is None:
        from scipy.optimize import brentq

        lo, hi = (finite_scalar("kg_bracket", v) for v in kg_bracket)
        f = lambda k: report(k).ratio - target_ratio  # noqa: E731
        if np.sign(f(lo)) == np.sign(f(hi)):
            raise InputError(f"A2/A1 = {target_ratio} is not bracketed by KG in [{lo}, {hi}] m "
                             f"(ratios {f(lo) + target_ratio:.3f}, {f(hi) + target_ratio:.3f})")
        kg = brentq(f, lo, hi, xtol=1e-5)
        # stay on the side that meets the target (the ratio falls as KG rises)
        for _ in range(20):
            if f(kg) >= 0:
                break
            kg -= 1e-5
    kg = finite_scalar("kg", kg)
    lift, cog = condition(kg)
    gm = lift.metacentric_height()
    if not gm > 0:
        raise InputError(f"at KG = {kg:.3f} m the ship is unstable upright with the load (GM = {gm:.3f} m): "
                         "no tandem lift starts from there")
    # KM - KG of the whole displacement upright: ship and load as one body at (B plan, KG)
    whole = RigidBody(m, ms * np.diag(radii) ** 2, cog=np.array([plan_b[0], plan_b[1], kg]))
    gm_upright = lift.replace(ship=whole, crane_tips=tips - whole.cog).metacentric_height("ship_alone")
    return LoadingCondition(lift=lift, cog=cog, kg=kg, gm=gm, report=report(kg), gm_upright=gm_upright,
                            openings=openings)


def condition_lift(table, ship_mass: float, ship_radii_of_gyration, load: RigidBody, crane_tips_hull, eyes,
                   hook_length: float, cog, *, radiation=None, damping=None) -> TandemLift:
    """The lift of a loading condition whose ship COG ``cog`` (hull coordinates) is known,
    e.g. from :func:`loading_condition` (``LoadingCondition.cog``): the ship's inertia from
    its radii of gyration, the crane tips relative to the COG, on the hull's table."""
    cog = np.asarray(cog, float)
    ship = RigidBody(ship_mass, ship_mass * np.diag(np.asarray(ship_radii_of_gyration, float)) ** 2, cog=cog)
    return TandemLift(ship, load, np.asarray(crane_tips_hull, float) - cog, eyes, hook_length, hydrostatics=table,
                      gravity=table.g, radiation=radiation, damping=damping)


def _points(name: str, value) -> np.ndarray:
    """(k, 3) finite points; one point may be given as (3,)."""
    try:
        a = np.atleast_2d(np.array(value, dtype=float))
    except (TypeError, ValueError):
        raise InputError(f"{name} must be a list of [x, y, z] points, got {value!r}") from None
    if a.ndim != 2 or a.shape[1] != 3 or a.shape[0] == 0:
        raise InputError(f"{name} must be a list of [x, y, z] points (shape (k, 3)), got shape {a.shape}")
    return finite_array(name, a, a.shape)


def lift_criteria(lift: TandemLift, *, openings=None, phi_max: float | None = None, heel=None,
                  monte_carlo=None) -> CriteriaReport:
    """The loss-of-load criteria report (Table 1.1, with the tandem adjustment) of a
    lift's loading condition, without a simulation: the ship (mass, COG) on the lift's
    hull table, the load as vertical point loads at the crane tips with the static
    rope tensions, the remaining tip for phi_c. ``openings`` (k, 3): downflooding
    points in hull coordinates (phi_f); ``phi_max``, ``heel``: as in
    :func:`lossofload.stability.criteria.loss_of_load`. ``monte_carlo``: the outcomes of
    a :func:`lossofload.monte_carlo` of this lift (in the exposed waters' sea state):
    the report then holds the direct assessment (``report.direct``), the probability of
    exceeding its dynamic-roll limit."""
    from ..hydrostatics.table import HydrostaticTable
    from .criteria import loss_of_load

    if not isinstance(lift.hydrostatics, HydrostaticTable):
        raise InputError("the criteria need the lever-arm curves of a hull: give the lift a HydrostaticTable (case "
                         f"file: [hydrostatics] kind = 'table' or 'hull'), not {type(lift.hydrostatics).__name__}")
    if lift.ship.cog is None:
        raise InputError("the criteria need the ship's COG in hull coordinates (RigidBody cog=; case file: [ship] cog)")
    if openings is not None:
        openings = _points("openings", openings)
    cog = np.asarray(lift.ship.cog, float)
    tips = cog + np.asarray(lift.crane_tips, float)
    hook = [(tip, float(t)) for tip, t in zip(tips, lift.static_rope_tensions)]
    report = loss_of_load(lift.hydrostatics, lift.ship.mass, cog, hook, remaining_tip=tips[1], openings=openings,
                          phi_max=phi_max, heel=heel)
    return report if monte_carlo is None else report.with_direct_assessment(monte_carlo)


# ---------------------------------------------------------------- roll period and Ikeda
# What the demo and lossofload.fleet share: one home for the roll inertia, the natural
# roll frequency and Ikeda's damping of a loading condition.


def draught_and_volume(table, mass: float) -> tuple[float, float]:
    """Draught [m] (of the table's reference point height above the base line) and
    displaced volume [m^3] of ``mass`` [kg] floating level on ``table``."""
    z = table.level_heave(mass * table.g)
    ref_height = float(table.reference_point[2])  # reference point height above the base line
    return ref_height - z, mass / table.rho


def roll_added_mass(radiation) -> float:
    """A44 at infinite frequency [kg m^2] of a radiation model (about its reference point)."""
    dofs = [str(d).lower() for d in radiation.dofs]
    i = dofs.index("roll")
    return float(radiation.added_mass_inf[i, i])


def natural_roll_frequency(condition: LoadingCondition, radiation, ship_mass: float, roll_radius: float) -> float:
    """The ship's natural roll frequency after the loss [rad/s]:
    ``sqrt(m g GM / (m k^2 + A44_inf))`` with GM of the ship alone (heave and trim free,
    ``Support.SHIP_ALONE``), ``m`` the ship's mass, ``k`` its roll radius of gyration and
    A44_inf that of the radiation model (0 without one)."""
    from ..model.state import Support

    gm = condition.lift.metacentric_height(Support.SHIP_ALONE)
    added = 0.0 if radiation is None else roll_added_mass(radiation)
    i44 = ship_mass * roll_radius**2 + added
    return math.sqrt(ship_mass * condition.lift.gravity * gm / i44)


def condition_ikeda(condition: LoadingCondition, table, radiation, ship_mass: float, *, length_pp: float,
                    beam: float, bilge_radius: float, roll_radius: float, roll_amplitude: float, bilge_keels):
    """Ikeda's roll damping (``stability.ikeda``, clipped to its validity range with a
    warning) of the ship of ``condition`` after the loss, at its natural roll frequency
    (:func:`natural_roll_frequency`) and ``roll_amplitude`` [rad]: draught and Cb from the
    table at the ship's mass, Cm of a rectangular midship section with bilge radius
    ``bilge_radius``, KG from the condition."""
    from .ikeda import ikeda_roll_damping

    draught, volume = draught_and_volume(table, ship_mass)
    frequency = natural_roll_frequency(condition, radiation, ship_mass, roll_radius)
    cb = volume / (length_pp * beam * draught)
    cm = 1.0 - (4.0 - math.pi) * bilge_radius**2 / (4.0 * beam / 2 * draught)
    return ikeda_roll_damping(length_pp=length_pp, beam=beam, draught=draught, block_coefficient=cb,
                              midship_coefficient=cm, kg=float(condition.cog[2]), roll_amplitude=roll_amplitude,
                              frequency=frequency, bilge_keels=bilge_keels, clip=True)
