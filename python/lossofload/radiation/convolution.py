"""The convolution baseline of the radiation memory force: the retardation function
sampled at the time step over a stated memory length, integrated by the trapezoidal
rule in lol-core. It is what the state-space model replaces (and is measured against,
benches/bench_radiation.py); prefer :func:`lossofload.radiation.fit_radiation`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validate import finite_array, finite_scalar
from ..errors import InputError


@dataclass(frozen=True)
class ConvolutionRadiation:
    """``kernel[m] = K(m dt)`` of shape (n_memory + 1, n, n) for the DOFs ``dofs``
    (names from surge..yaw), ``added_mass_inf`` (n, n) and the data's
    ``reference_point``; memory length ``n_memory * dt``."""

    kernel: np.ndarray
    dt: float
    dofs: tuple[str, ...]
    added_mass_inf: np.ndarray
    reference_point: np.ndarray

    def __post_init__(self) -> None:
        n = len(self.dofs)
        k = np.asarray(self.kernel, dtype=float)
        if k.ndim != 3 or k.shape[1:] != (n, n) or k.shape[0] < 2:
            raise InputError(f"kernel must have shape (n_lags >= 2, {n}, {n}), got {k.shape}")
        object.__setattr__(self, "kernel", finite_array("kernel", k, k.shape))
        object.__setattr__(self, "dt", finite_scalar("dt", self.dt, positive=True))
        object.__setattr__(self, "added_mass_inf", finite_array("added_mass_inf", self.added_mass_inf, (n, n)))
        object.__setattr__(self, "reference_point", finite_array("reference_point", self.reference_point, (3,)))

    @property
    def memory(self) -> float:
        """Memory length [s]."""
        return (self.kernel.shape[0] - 1) * self.dt

    @classmethod
    def from_hydro(cls, hydro, dt: float, memory: float, kernel=None) -> ConvolutionRadiation:
        """Sample the retardation functions of ``hydro`` (a HydroData with A_inf) at
        ``dt`` over ``memory`` seconds."""
        from .retardation import retardation_functions

        if hydro.added_mass_inf is None:
            raise InputError(f"{hydro.source}: the convolution needs added_mass_inf")
        dt = finite_scalar("dt", dt, positive=True)
        memory = finite_scalar("memory", memory, positive=True)
        kernel = retardation_functions(hydro) if kernel is None else kernel
        lags = np.arange(int(round(memory / dt)) + 1) * dt
        return cls(kernel.at(lags), dt, tuple(hydro.dofs), hydro.added_mass_inf,
                   getattr(hydro, "reference_point", np.zeros(3)))
