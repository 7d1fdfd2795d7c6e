"""The built-in demo: the synthetic heavy-lift ship (lossofload.demo.ship) in the
dissertation's tandem lift (docs/model.md, "Test case"), assembled into a loading condition:
the 1200 t load on the two crane tips swung to port, counter-ballast for upright and
level, KG such that the IMO area ratio A2/A1 is 1.00 (sheltered waters) with A2 ending
at the downflooding angle of the demo's openings (`OPENINGS`) or the angle of vanishing
stability, whichever is nearer, order-14 passive radiation, and Ikeda roll damping with
the demo bilge keels.

Downflooding openings (`OPENINGS`, hull coordinates)
---------------------------------------------------
The seed gives no openings of its ship; these are where a heavy-lift ship of its size
has openings that cannot be closed weathertight, which is what counts for phi_f (IS
Code 2008, 2.3.2; hatch covers, doors and air pipes with automatic closures are
weathertight and do not count):

* hold ventilators at the fore and aft ends of the hatch coaming, both sides: heads
  4.6 m above the deck (16.70 m), 11.0 m off the centre line, at x = 35 and 115 m. A
  ventilator in position 1 whose coaming rises more than 4.5 m above the deck needs no
  closing appliance (ICLL Regulation 19(3)), so it is usually left without one;
* engine-room ventilators on the aft casing, both sides: heads 5.0 m above the deck,
  7.0 m off the centre line, at x = 12 m (the engine needs their air at sea).

After the loss the ship heels to starboard (positive heel); the starboard forward hold
ventilator is the first to flood, at phi_f = 52.1 deg (phi_v 57.3 deg), so A2 ends
there, and the A2/A1 = 1.00 condition has KG 0.03 m lower than with A2 to phi_v.
"""
from __future__ import annotations

import functools
import json
import math
import warnings
from dataclasses import replace
from importlib import resources

import numpy as np

from ..model.bodies import RigidBody
from ..model.damping import RollDamping
from .condition_file import DemoDataWarning as DemoDataWarning

LOAD_MASS = 1.2e6  # kg
LOAD_RADII = (1.50, 4.05, 4.24)  # m
EYES = ((6.32, 0.0, 2.92), (-6.32, 0.0, 2.92))  # load axes from the load COG: first to fail, remaining
CRANE_TIPS = ((68.66, 31.22, 51.05), (56.02, 31.22, 51.05))  # hull coordinates (from AP, CL, BL)
HOOK_LENGTH = 14.89  # m
ROLL_RADIUS = 12.43  # m, ship's roll radius of gyration
PITCH_RADIUS_FRACTION = 0.25  # pitch and yaw radii of gyration / Lpp (a usual value)
DAMPING_AMPLITUDE = math.radians(15.0)  # roll amplitude for Ikeda's equivalent linear d44
DELAY = 6.6  # s, the validated delay time of the model tests
# downflooding points (hull coordinates, m): hold ventilators fore and aft, both sides;
# engine-room ventilators aft, both sides (module docstring)
OPENINGS = ((35.0, -11.0, 21.3), (115.0, -11.0, 21.3), (35.0, 11.0, 21.3), (115.0, 11.0, 21.3),
            (12.0, -7.0, 21.7), (12.0, 7.0, 21.7))
# the demo's elastic hoist (module docstring): EA per part [N], parts of wire, the
# remaining hook's breaking load [N], the crane tips' stiffness [N/m] in ship axes
ROPE_EA = 1.27e8
ROPE_FALLS = 16
ROPE_BREAKING_LOAD = 16 * 1.98e6
TIP_STIFFNESS = (6e6, 6e6, 1.2e7)
KG_BRACKET = (6.0, 16.0)  # m, where the KG search for A2/A1 = 1.00 looks


def condition_key() -> str:
    """What the shipped demo condition (``data/demo_condition.npz``) depends on: the
    SHA-256 of the table and mesh files, of the radiation fit's data key (BEM file and
    order 14) and of every constant of this module that enters it. The code that
    computes it is checked by tests/test_demo.py (shipped against fresh)."""
    from .. import _cache
    from ..stability.ikeda import demo_bilge_keels
    from . import ship as demo_ship

    constants = {"LOAD_MASS": LOAD_MASS, "LOAD_RADII": LOAD_RADII, "EYES": EYES, "CRANE_TIPS": CRANE_TIPS,
                 "HOOK_LENGTH": HOOK_LENGTH, "ROLL_RADIUS": ROLL_RADIUS,
                 "PITCH_RADIUS_FRACTION": PITCH_RADIUS_FRACTION, "DAMPING_AMPLITUDE": DAMPING_AMPLITUDE,
                 "OPENINGS": OPENINGS, "KG_BRACKET": KG_BRACKET, "DISPLACEMENT": demo_ship.DISPLACEMENT,
                 "LPP": demo_ship.LPP, "bilge_keels": repr(demo_bilge_keels(demo_ship.LPP))}
    return _cache.key_of(demo_ship.data_path(demo_ship.TABLE_FILE).read_bytes(),
                         demo_ship.data_path(demo_ship.MESH_FILE).read_bytes(),
                         demo_ship.radiation_data_key(demo_ship.RADIATION_ORDER), json.dumps(constants))


def demo_condition(order: int = 14, damping: bool = True, search_kg: bool = False):
    """The demo loading condition (:class:`lossofload.stability.loading.LoadingCondition`,
    with its Ikeda damping as ``.ikeda``), built at the first call and cached. Its KG
    (A2/A1 = 1.00), counter-ballast, lever-arm curves, criteria report, GMs and Ikeda
    damping come from ``data/demo_condition.npz`` while its key matches
    (:func:`condition_key`); otherwise, or with ``search_kg``, they are computed (the KG
    search takes a few seconds), with a :class:`DemoDataWarning` for a stale file. Any
    ``order`` but the shipped 14 fits its radiation model and computes its Ikeda damping."""
    return _demo_condition(int(order), bool(damping), bool(search_kg))


def _shipped_condition():
    """The shipped condition's values, or None (with a DemoDataWarning) when stale."""
    from . import condition_file
    from . import ship as demo_ship

    with resources.as_file(demo_ship.data_path(condition_file.CONDITION_FILE)) as path:
        data = condition_file.load(path, condition_key())
    if data is None:
        warnings.warn(f"lossofload/demo/data/{condition_file.CONDITION_FILE} does not match its inputs (the demo "
                      "data or constants changed): the loading condition is computed instead (KG search, lever "
                      "arms, Ikeda; a few seconds); regenerate it with scripts/make_demo_condition.py",
                      condition_file.DemoDataWarning, stacklevel=4)
    return data


@functools.cache  # one entry per (order, damping, search_kg), however they are passed
def _demo_condition(order: int, damping: bool, search_kg: bool):
    from ..stability.loading import LoadingCondition, condition_lift, loading_condition
    from . import ship as demo_ship

    table = demo_ship.demo_table()
    radiation = demo_ship.demo_radiation(order)
    load = RigidBody(LOAD_MASS, LOAD_MASS * np.diag(LOAD_RADII) ** 2)
    ship_mass = demo_ship.DISPLACEMENT - LOAD_MASS
    lpp = demo_ship.LPP
    radii = (ROLL_RADIUS, PITCH_RADIUS_FRACTION * lpp, PITCH_RADIUS_FRACTION * lpp)
    shipped = None if search_kg else _shipped_condition()
    if shipped is None:
        lc = loading_condition(table, ship_mass, radii, load, np.array(CRANE_TIPS), np.array(EYES), HOOK_LENGTH,
                               kg=None, kg_bracket=KG_BRACKET, openings=OPENINGS, radiation=radiation)
    else:
        lift = condition_lift(table, ship_mass, radii, load, CRANE_TIPS, EYES, HOOK_LENGTH, shipped["cog"],
                              radiation=radiation)
        lc = LoadingCondition(lift=lift, cog=shipped["cog"], kg=shipped["kg"], gm=shipped["gm"],
                              report=shipped["report"], gm_upright=shipped["gm_upright"],
                              openings=shipped["openings"])
    if not damping:
        return lc
    if shipped is not None and order == demo_ship.RADIATION_ORDER:
        ikeda = shipped["ikeda"]
    else:
        ikeda = _ikeda(lc, table, radiation, ship_mass)
    out = replace(lc, lift=lc.lift.replace(damping=RollDamping(linear=ikeda.d44)))
    object.__setattr__(out, "ikeda", ikeda)
    return out


def _ikeda(lc, table, radiation, ship_mass: float):
    """Ikeda's damping of the demo ship at the natural roll frequency of the ship after
    the loss, 15 deg amplitude."""
    from ..stability.ikeda import demo_bilge_keels
    from ..stability.loading import condition_ikeda
    from . import ship as demo_ship

    p = demo_ship.demo_parameters()
    return condition_ikeda(lc, table, radiation, ship_mass, length_pp=demo_ship.LPP, beam=p.beam,
                           bilge_radius=p.bilge_radius, roll_radius=ROLL_RADIUS, roll_amplitude=DAMPING_AMPLITUDE,
                           bilge_keels=demo_bilge_keels(demo_ship.LPP))


def demo_lift(order: int = 14):
    """The demo's TandemLift."""
    return demo_condition(order).lift


def demo_elastic_lift(breaking_load: float | None = None, order: int = 14):
    """The demo lift with the elastic hoist and compliant crane tips of the module
    docstring; ``breaking_load`` [N] of the remaining hook (e.g. ``ROPE_BREAKING_LOAD``),
    None: it fails only at the given delay."""
    from ..model.rope import Rope

    tips = np.diag(TIP_STIFFNESS)
    return demo_lift(order).replace(ropes=[Rope(ea=ROPE_EA, falls=ROPE_FALLS),
                                           Rope(ea=ROPE_EA, falls=ROPE_FALLS, breaking_load=breaking_load)],
                                    tip_stiffness=[tips, tips])


def lift_at_kg(kg: float, order: int = 14):
    """The demo's loading condition with the ship's KG set to ``kg`` [m] (the COG's plan
    position and everything else as in :func:`demo_condition`): the ``make_lift`` of
    :func:`lossofload.gm_threshold` for the direct assessment of Fig. 4.8."""
    from ..stability.loading import loading_condition
    from . import ship as demo_ship

    base = demo_condition(order)
    lpp = demo_ship.LPP
    radii = (ROLL_RADIUS, PITCH_RADIUS_FRACTION * lpp, PITCH_RADIUS_FRACTION * lpp)
    lc = loading_condition(demo_ship.demo_table(), demo_ship.DISPLACEMENT - LOAD_MASS, radii, base.lift.load,
                           np.array(CRANE_TIPS), np.array(EYES), HOOK_LENGTH, kg=kg, openings=OPENINGS,
                           radiation=base.lift.radiation, damping=base.lift.damping)
    return lc.lift


# the demo's exposed waters: the ship's windage (a heavy-lift ship of its size with its
# cranes and the load up: a lateral area of 5000 m^2 whose centre lies 25 m above the
# base line at midship) and the cross-flow drag of its underwater hull (C_D 1.0 over the
# length between perpendiculars, the draught from the hydrostatic table)
WINDAGE_AREA = 5000.0  # m^2
WINDAGE_HEIGHT = 25.0  # m above the base line
DRAG_COEFFICIENT = 1.0


def demo_drag():
    """The demo ship's cross-flow drag (``TandemLift(..., drag=demo_drag())``): C_D
    ``DRAG_COEFFICIENT`` on the length between perpendiculars, the draught at the lift's
    level from the hydrostatic table."""
    from ..model.drag import CrossFlowDrag
    from . import ship as demo_ship

    return CrossFlowDrag(DRAG_COEFFICIENT, length=demo_ship.LPP)


def demo_wind(lift, speed: float, *, direction: float = -math.pi / 2, gust: str | None = "npd", seed: int = 0):
    """A wind of ``speed`` [m/s] (1-hour mean at 10 m) on the demo ship's windage
    (``WINDAGE_AREA`` centred ``WINDAGE_HEIGHT`` above the base line at the COG's x),
    blowing to ``direction`` (default -pi/2: a beam wind towards starboard, from the
    cranes' side to the side the ship heels to after the loss), with ``gust`` ("npd",
    "api" or None) and its ``seed``."""
    from ..wind import Wind

    cog = lift.ship.cog
    return Wind(speed, direction, WINDAGE_AREA, (float(cog[0]), 0.0, WINDAGE_HEIGHT), gust=gust,
                seed=seed if gust is not None else None)
