"""Hydrostatics of a hull mesh: the checked mesh (`Hull`), exact clipped integration
(:mod:`.exact`), the interpolated table for simulation (:mod:`.table`) and the free-floating
equilibrium and its linearisation (:mod:`.equilibrium`); docs/hydrostatics.md.

Note: the functions `hydrostatics` and `equilibrium` shadow the submodules of the same
name as attributes; import from the submodules with ``from ... import``."""
from .equilibrium import Equilibrium, Linearization, equilibrium, linearize, righting_lever
from .exact import GRAVITY, RHO_SEAWATER, HydrostaticState, hydrostatics, hydrostatics_pose, rotation_heel_trim
from .hull import Hull, MeshRepairWarning, MeshWarning
from .table import HydrostaticTable, TableRangeError

__all__ = ["Hull", "MeshRepairWarning", "MeshWarning", "GRAVITY", "RHO_SEAWATER", "HydrostaticState", "hydrostatics",
           "hydrostatics_pose", "rotation_heel_trim", "HydrostaticTable", "TableRangeError", "Equilibrium",
           "Linearization", "equilibrium", "linearize", "righting_lever"]
