"""lossofload: dynamic stability of heavy-lift ships during the loss of a tandem load.

Ship and load form a multibody system joined by the remaining crane rope after the
first rope fails; the second fails after a delay. lol-core (Rust) integrates the
fully non-linear equations of motion. Conventions: docs/conventions.md.
"""
from ._core import __version__
from .bodies import RigidBody
from .damping import RollDamping
from .lift import COORDINATES, SeedState, State, TandemLift
from .linear import LinearHydrostatics
from .simulation import SimulationError, simulate, simulate_many
from .convolution import ConvolutionRadiation
from .equilibrium import Equilibrium, Linearization, equilibrium, linearize, righting_lever
from .hull import Hull, MeshRepairWarning
from .hydrostatic_table import HydrostaticTable, TableRangeError
from .hydrostatics import HydrostaticState, hydrostatics, hydrostatics_pose
from . import criteria, demo, demo_ship, ikeda
from .ikeda import BilgeKeel, demo_bilge_keels, ikeda_roll_damping
from .studies import (compare_configurations, gm_threshold, load_yaw, monte_carlo, sweep_configurations,
                      sweep_delay)
from .hydrodata import (DOF_NAMES, HydroData, HydroDataWarning, read_capytaine, read_nemoh, read_wamit,
                        read_wamit_hst, write_wamit)
from .radiation import (ElementFit, PassivityError, RadiationModel, RadiationWarning, RetardationFunctions,
                        check_ogilvie, enforce_passivity, estimate_added_mass_inf, fit_radiation, real_state_space,
                        retardation_functions, write_hydrodyn_ss)

__all__ = [
    "__version__",
    "ConvolutionRadiation",
    "Equilibrium",
    "Hull",
    "HydrostaticState",
    "HydrostaticTable",
    "Linearization",
    "MeshRepairWarning",
    "TableRangeError",
    "equilibrium",
    "hydrostatics",
    "hydrostatics_pose",
    "linearize",
    "righting_lever",
    "DOF_NAMES",
    "ElementFit",
    "HydroData",
    "HydroDataWarning",
    "PassivityError",
    "RadiationModel",
    "RadiationWarning",
    "RetardationFunctions",
    "check_ogilvie",
    "enforce_passivity",
    "estimate_added_mass_inf",
    "fit_radiation",
    "read_capytaine",
    "read_nemoh",
    "read_wamit",
    "read_wamit_hst",
    "real_state_space",
    "retardation_functions",
    "write_hydrodyn_ss",
    "write_wamit",
    "COORDINATES",
    "LinearHydrostatics",
    "RigidBody",
    "RollDamping",
    "SeedState",
    "SimulationError",
    "State",
    "TandemLift",
    "simulate",
    "simulate_many",
    "sweep_delay",
    "sweep_configurations",
    "compare_configurations",
    "monte_carlo",
    "load_yaw",
    "gm_threshold",
    "criteria",
    "demo",
    "demo_ship",
    "ikeda",
    "BilgeKeel",
    "demo_bilge_keels",
    "ikeda_roll_damping",
]
