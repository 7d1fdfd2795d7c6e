"""lossofload: dynamic stability of heavy-lift ships during the loss of a tandem load.

Ship and load form a multibody system joined by the remaining crane rope after the
first rope fails; the second fails after a delay. lol-core (Rust) integrates the
fully non-linear equations of motion. Conventions: docs/conventions.md.
"""
import typing as _typing

from . import _lazy
from ._core import __version__
from .errors import InputError, LossOfLoadError, PassivityError, SimulationError, TableRangeError

if _typing.TYPE_CHECKING:
    from . import bem, constants, demo, hulls, waves, wind
    from .demo import ship as demo_ship
    from .hydrostatics import (
        Equilibrium,
        Hull,
        HydrostaticState,
        HydrostaticTable,
        Linearization,
        MeshRepairWarning,
        MeshWarning,
        hydrostatics,
        hydrostatics_pose,
        linearize,
        righting_lever,
    )
    from .hydrostatics.equilibrium import equilibrium
    from .io import case, read_capytaine, read_nemoh, read_wamit, read_wamit_hst, write_wamit
    from .io.bem import read_hams
    from .model import (
        COORDINATES,
        LinearHydrostatics,
        Phase,
        RigidBody,
        RollDamping,
        SeedState,
        Simulator,
        State,
        Support,
        TandemLift,
        simulate,
        simulate_many,
    )
    from .model.drag import CrossFlowDrag
    from .model.rope import Rope
    from .radiation import (
        DOF_NAMES,
        ConvolutionRadiation,
        ElementFit,
        HydroData,
        HydroDataWarning,
        RadiationModel,
        RadiationWarning,
        RetardationFunctions,
        check_ogilvie,
        enforce_passivity,
        estimate_added_mass_inf,
        fit_radiation,
        real_state_space,
        retardation_functions,
        write_hydrodyn_ss,
    )
    from .stability import criteria, ikeda, loading
    from .stability.ikeda import BilgeKeel, demo_bilge_keels, ikeda_roll_damping
    from .studies import compare_configurations, gm_threshold, load_yaw, sweep_configurations, sweep_delay
    from .studies.monte_carlo import exceedance, monte_carlo, monte_carlo_sample
    from .studies.sweep import sweep_breaking_load
    from .waves import (
        IrregularWave,
        Jonswap,
        PiersonMoskowitz,
        RegularWave,
        TabulatedSpectrum,
        WaveWarning,
        wave_number,
    )
    from .waves.rao import rao
    from .wind import Wind

if _typing.TYPE_CHECKING:  # the fleet study (docs/fleet.md)
    from . import fleet

# the BEM solves (Capytaine, an optional extra) and the parametric hulls: imported at their first use
_SOURCES_BEM = {"bem": "module:.bem", "hulls": "module:.hulls"}

# the fleet study (docs/fleet.md): imported at its first use
_SOURCES_FLEET = {"fleet": "module:.fleet"}

# everything else is imported at its first use (lossofload._lazy): `import lossofload`
# and `lossofload --help` do not load xarray, SciPy or the fitting code
_SOURCES = {
    **{name: f"module:.{name}" for name in ("constants", "demo", "model", "io", "radiation", "stability", "studies",
                                             "plot", "results", "cli", "waves")},
    "demo_ship": "module:.demo.ship", "case": "module:.io.case", "criteria": "module:.stability.criteria",
    "ikeda": "module:.stability.ikeda", "loading": "module:.stability.loading",
    **dict.fromkeys(["Equilibrium", "Hull", "HydrostaticState", "HydrostaticTable", "Linearization",
                     "MeshRepairWarning", "MeshWarning", "equilibrium", "hydrostatics", "hydrostatics_pose",
                     "linearize", "righting_lever"], ".hydrostatics"),
    **dict.fromkeys(["read_capytaine", "read_hams", "read_nemoh", "read_wamit", "read_wamit_hst", "write_wamit"],
                    ".io.bem"),
    **dict.fromkeys(["COORDINATES", "LinearHydrostatics", "Phase", "RigidBody", "RollDamping", "SeedState",
                     "Simulator", "State", "Support", "TandemLift", "simulate", "simulate_many"], ".model"),
    "Rope": ".model.rope",
    **dict.fromkeys(["DOF_NAMES", "ConvolutionRadiation", "ElementFit", "HydroData", "HydroDataWarning",
                     "RadiationModel", "RadiationWarning", "RetardationFunctions", "check_ogilvie",
                     "enforce_passivity", "estimate_added_mass_inf", "fit_radiation", "real_state_space",
                     "retardation_functions", "write_hydrodyn_ss"], ".radiation"),
    **dict.fromkeys(["BilgeKeel", "demo_bilge_keels", "ikeda_roll_damping"], ".stability.ikeda"),
    **dict.fromkeys(["compare_configurations", "gm_threshold", "load_yaw", "monte_carlo", "sweep_configurations",
                     "sweep_delay"], ".studies"),
    "sweep_breaking_load": ".studies.sweep",
    **dict.fromkeys(["IrregularWave", "Jonswap", "PiersonMoskowitz", "RegularWave", "TabulatedSpectrum", "WaveWarning",
                     "wave_number"], ".waves"),
    "rao": ".waves.rao",
    **_SOURCES_BEM,
    # the Monte Carlo's exceedance and the rerun of one of its samples
    **dict.fromkeys(["exceedance", "monte_carlo_sample"], ".studies"),
    # wind and the hull's lateral resistance
    "wind": "module:.wind", "Wind": ".wind", "CrossFlowDrag": ".model.drag",
    **_SOURCES_FLEET,
}
__getattr__, __dir__ = _lazy.attach(__name__, _SOURCES, shadowed=("hydrostatics",))

__all__ = [
    "constants",
    "InputError",
    "LossOfLoadError",
    "__version__",
    "ConvolutionRadiation",
    "Equilibrium",
    "Hull",
    "HydrostaticState",
    "HydrostaticTable",
    "Linearization",
    "MeshRepairWarning",
    "MeshWarning",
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
    "read_hams",
    "read_nemoh",
    "read_wamit",
    "read_wamit_hst",
    "real_state_space",
    "retardation_functions",
    "write_hydrodyn_ss",
    "write_wamit",
    "COORDINATES",
    "Phase",
    "Support",
    "LinearHydrostatics",
    "RigidBody",
    "Rope",
    "RollDamping",
    "SeedState",
    "SimulationError",
    "State",
    "TandemLift",
    "simulate",
    "simulate_many",
    "Simulator",
    "sweep_delay",
    "sweep_breaking_load",
    "sweep_configurations",
    "compare_configurations",
    "monte_carlo",
    "load_yaw",
    "gm_threshold",
    "case",
    "criteria",
    "loading",
    "demo",
    "demo_ship",
    "ikeda",
    "BilgeKeel",
    "demo_bilge_keels",
    "ikeda_roll_damping",
    "waves",
    "RegularWave",
    "IrregularWave",
    "Jonswap",
    "PiersonMoskowitz",
    "TabulatedSpectrum",
    "WaveWarning",
    "wave_number",
    "rao",
    # the BEM solves and the parametric hulls
    "bem",
    "hulls",
    "exceedance",
    "monte_carlo_sample",
    # wind and the hull's lateral resistance
    "wind",
    "Wind",
    "CrossFlowDrag",
    # the fleet study
    "fleet",
]
