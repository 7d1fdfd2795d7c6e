"""Physical constants, one home for the whole package (docs/conventions.md, "Units").

The dissertation (Hatecke 2016) and its test case use g = 9.81 m/s^2 and sea water of
1025 kg/m^3; every default in lossofload is one of these. A file that states other
values (a BEM file's g and rho) keeps its own, and a model built from it says so.
"""
from __future__ import annotations

#: Acceleration of gravity [m/s^2], as in the dissertation.
GRAVITY = 9.81
#: Density of sea water [kg/m^3].
RHO_SEAWATER = 1025.0

#: Density of air [kg/m^3] (the ISO standard atmosphere at sea level, 15 deg C), for the wind force.
RHO_AIR = 1.225

__all__ = ["GRAVITY", "RHO_SEAWATER", "RHO_AIR"]
