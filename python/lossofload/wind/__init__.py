"""Wind on the ship: the mean wind profile, the gust spectra (NPD, API) and their time
series, and :class:`Wind`, a run's wind (``simulate(..., wind=)``). Conventions:
docs/conventions.md, "Wind and cross-flow drag"; the force is lol-core's ``forces::wind``.
"""
from .wind import (
                   GUST_MAX_FREQUENCY,
                   GUST_PERIOD,
                   GUST_SAMPLES_PER_PERIOD,
                   GUSTS,
                   PROFILES,
                   Wind,
                   api_spectrum,
                   gust_series,
                   mean_speed,
                   npd_spectrum,
)

__all__ = ["Wind", "mean_speed", "npd_spectrum", "api_spectrum", "gust_series", "GUSTS", "PROFILES", "GUST_PERIOD",
           "GUST_MAX_FREQUENCY", "GUST_SAMPLES_PER_PERIOD"]
