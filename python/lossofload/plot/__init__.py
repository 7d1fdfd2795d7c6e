"""Plots (matplotlib, optional extra ``plot``): simulation results (:mod:`.results`),
studies (:mod:`.studies`), fleets (:mod:`.fleet`), radiation fits (:mod:`.radiation`) and RAOs (:mod:`.rao`).
Each is imported at its first use (lossofload._lazy), and matplotlib only when a figure is drawn."""
import typing as _typing

from .. import _lazy

if _typing.TYPE_CHECKING:
    from ..results import energy_split
    from .fleet import plot_fleet
    from .radiation import plot_damping, plot_fit, plot_kernel
    from .rao import plot_rao
    from .results import plot_energies, plot_roll, plot_rope_tension
    from .studies import (
        plot_configuration_map,
        plot_configurations,
        plot_delay_sweep,
        plot_exceedance,
        plot_gm_threshold,
    )

__getattr__, __dir__ = _lazy.attach(__name__, {
    **dict.fromkeys(["plot_damping", "plot_fit", "plot_kernel"], ".radiation"),
    "plot_rao": ".rao",
    "plot_fleet": ".fleet",
    "energy_split": "..results",  # computed there; kept here for the figures' callers
    **dict.fromkeys(["plot_energies", "plot_roll", "plot_rope_tension"], ".results"),
    **dict.fromkeys(["plot_configuration_map", "plot_configurations", "plot_delay_sweep", "plot_exceedance",
                     "plot_gm_threshold"], ".studies"),
})

__all__ = ["energy_split", "plot_energies", "plot_roll", "plot_rope_tension", "plot_configuration_map",
           "plot_configurations", "plot_delay_sweep", "plot_exceedance", "plot_gm_threshold", "plot_damping",
           "plot_fit", "plot_kernel", "plot_rao",
           "plot_fleet"]
