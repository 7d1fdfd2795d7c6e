"""Plots (matplotlib, optional extra ``plot``): simulation results (:mod:`.results`),
studies (:mod:`.studies`) and radiation fits (:mod:`.radiation`)."""
from .radiation import plot_damping, plot_fit, plot_kernel
from .results import energy_split, plot_energies, plot_roll, plot_rope_tension
from .studies import plot_configuration_map, plot_configurations, plot_delay_sweep, plot_exceedance, plot_gm_threshold

__all__ = ["energy_split", "plot_energies", "plot_roll", "plot_rope_tension", "plot_configuration_map",
           "plot_configurations", "plot_delay_sweep", "plot_exceedance", "plot_gm_threshold", "plot_damping",
           "plot_fit", "plot_kernel"]
