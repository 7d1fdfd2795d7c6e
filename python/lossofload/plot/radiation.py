"""Plots of retardation functions and damping against their state-space fits (Figs. 2.5, 2.6).

Needs matplotlib (the optional extra ``plot``). Every function draws into a given
``Axes`` (or makes one) and returns it, so that the caller decides layout and saving.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..radiation.hydrodata import HydroData
from ..radiation.model import RadiationModel
from ..radiation.retardation import RetardationFunctions
from .figures import pyplot


def _label(model: RadiationModel, i: int, j: int) -> str:
    e = model.element(i, j)
    return "dropped" if e is None else f"order {e.order}"


def plot_kernel(kernel: RetardationFunctions, models: Sequence[RadiationModel] = (), element=(0, 0), *,
                t_max: float | None = None, ax=None):
    """K_ij(t) from the BEM damping and from each model's impulse response."""
    plt = pyplot()
    ax = ax or plt.subplots()[1]
    i, j = element
    t = np.linspace(0.0, t_max or kernel.time[-1], 1001)
    ax.plot(t, kernel.at(t)[:, i, j], "k", lw=2, label="from B(omega)")
    for model in models:
        ax.plot(t, model.impulse_response(t)[:, i, j], "--", label=_label(model, i, j))
    ax.set_xlabel("t [s]")
    ax.set_ylabel(f"K {kernel.dofs[i]}-{kernel.dofs[j]}")
    ax.legend()
    return ax


def plot_damping(hydro: HydroData, models: Sequence[RadiationModel] = (), element=(0, 0), *,
                 omega_max: float | None = None, ax=None):
    """B_ij(omega) from the BEM (points) and Re H_ij of each model (lines)."""
    plt = pyplot()
    ax = ax or plt.subplots()[1]
    i, j = element
    w = np.linspace(1e-3, omega_max or 1.2 * hydro.omega[-1], 1001)
    ax.plot(hydro.omega, hydro.radiation_damping[:, i, j], "k.", label="BEM")
    for model in models:
        ax.plot(w, model.damping(w)[:, i, j], label=_label(model, i, j))
    ax.set_xlabel("omega [rad/s]")
    ax.set_ylabel(f"B {hydro.dofs[i]}-{hydro.dofs[j]}")
    ax.legend()
    return ax


def plot_fit(hydro: HydroData, kernel: RetardationFunctions, model: RadiationModel, elements=None):
    """One row per element (default: every fitted element with i <= j): K(t) and B(omega)."""
    plt = pyplot()
    if elements is None:
        elements = [(e.influenced, e.radiating) for e in model.elements if e.influenced <= e.radiating]
    fig, axes = plt.subplots(len(elements), 2, figsize=(10, 2.6 * len(elements)), squeeze=False)
    for row, element in zip(axes, elements):
        plot_kernel(kernel, [model], element, ax=row[0])
        plot_damping(hydro, [model], element, ax=row[1])
    fig.tight_layout()
    return fig
