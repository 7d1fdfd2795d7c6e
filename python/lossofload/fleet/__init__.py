"""A family of heavy-lift ships, each from its hull to its worst-case loss of load
(docs/fleet.md): is the area-ratio criterion A2/A1 as conservative for other ships as
for the demo's?

* members (:mod:`.members`): :class:`ParametricMember` (hull particulars, the lift
  scaled from the demo's), :class:`DataMember` (a mesh and BEM data; :func:`demo_member`),
  :class:`CaseMember` (a user's case file); ``.scaled(lam)``: Froude scaling;
* one ship (:mod:`.chain`): :func:`assess` with :class:`FleetSettings`;
* a fleet (:mod:`.study`): :func:`run_fleet` on an executor with a store on disk;
* a fleet file (:mod:`.fleet_file`): :func:`read_fleet` of ``lossofload fleet FLEET.toml``.
"""
from __future__ import annotations

import typing as _typing

from .. import _lazy

if _typing.TYPE_CHECKING:
    from .chain import FleetSettings, Prepared, assess, evaluate, prepare, roll_period
    from .fleet_file import read_fleet
    from .members import CaseMember, DataMember, Lift, ParametricMember, Particulars, demo_member, froude_hydrodata
    from .study import COUNTS, run_fleet, ship_key

_SOURCES = {
    **dict.fromkeys(["FleetSettings", "Prepared", "assess", "evaluate", "prepare", "roll_period"], ".chain"),
    "read_fleet": ".fleet_file",
    **dict.fromkeys(["CaseMember", "DataMember", "Lift", "ParametricMember", "Particulars", "demo_member",
                     "froude_hydrodata"], ".members"),
    **dict.fromkeys(["COUNTS", "run_fleet", "ship_key"], ".study"),
}
__getattr__, __dir__ = _lazy.attach(__name__, _SOURCES)

__all__ = ["COUNTS", "CaseMember", "DataMember", "FleetSettings", "Lift", "ParametricMember", "Particulars",
           "Prepared", "assess", "demo_member", "evaluate", "froude_hydrodata", "prepare", "read_fleet",
           "roll_period", "run_fleet", "ship_key"]
