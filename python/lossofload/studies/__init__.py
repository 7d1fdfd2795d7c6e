"""Studies over many runs: delay-time sweeps (dissertation Figs. 4.1, 4.2), lifting
configurations (Figs. 4.4, 4.5), Monte Carlo over the delay, and the GM threshold
(Fig. 4.8).

The coupled phase before the second failure is the same for every delay: lol-core
integrates it once and branches each run off it at its delay, then runs the branches
in parallel threads. Each outcome equals that of a full ``simulate`` with that delay.
"""
from .configurations import compare_configurations, configuration_tips, load_yaw, sweep_configurations
from .gm import gm_threshold
from .monte_carlo import Exceedance, exceedance, monte_carlo, monte_carlo_sample
from .sweep import sweep_delay

__all__ = ["sweep_delay", "compare_configurations", "configuration_tips", "load_yaw", "sweep_configurations",
           "monte_carlo", "gm_threshold",
           "exceedance", "Exceedance", "monte_carlo_sample"]
