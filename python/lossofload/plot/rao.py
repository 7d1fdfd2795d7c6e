"""Plots of response amplitude operators (:func:`lossofload.rao`): amplitude and phase
over frequency, one line per heading.

Needs matplotlib (the optional extra ``plot``). Draws into a new figure and returns it, so
that the caller decides saving.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import xarray as xr

from .figures import pyplot


def plot_rao(ds: xr.Dataset, dofs: Sequence[str] = ("heave", "roll", "pitch")):
    """|RAO| (top row; angles in deg/m) and its phase lead over the wave [deg] (bottom
    row) of each DOF in ``dofs`` over omega, one line per heading. Returns the Figure."""
    plt = pyplot()
    fig, axes = plt.subplots(2, len(dofs), figsize=(4 * len(dofs), 6), sharex=True, squeeze=False)
    for c, dof in enumerate(dofs):
        value = ds.rao.sel(dof=dof)
        angle = str(ds.dof_units.sel(dof=dof).values).startswith("rad")
        scale = np.degrees(1.0) if angle else 1.0
        for beta in ds.heading.values:
            v = value.sel(heading=beta).values
            label = f"heading {np.degrees(beta):.4g} deg"
            axes[0, c].plot(ds.omega, np.abs(v) * scale, ".-", label=label)
            axes[1, c].plot(ds.omega, np.degrees(np.angle(v)), ".-", label=label)
        axes[0, c].set_title(dof)
        axes[0, c].set_ylabel(f"|RAO| [{'deg/m' if angle else 'm/m'}]")
        axes[1, c].set_ylabel("phase [deg]")
        axes[1, c].set_xlabel("omega [rad/s]")
        axes[1, c].set_ylim(-180, 180)
    axes[0, 0].legend()
    fig.tight_layout()
    return fig
