"""Plots of a simulation result (matplotlib, the optional ``plot`` extra): roll and
its phase diagram (dissertation Fig. 3.14), rope tension (Fig. 3.13) and the energy
split (Fig. 4.6; the split itself is :func:`lossofload.results.energy_split`). Each
function returns the matplotlib Figure and, given ``path``, saves it."""
from __future__ import annotations

import numpy as np
import xarray as xr

from ..results import energy_split  # re-exported: its home is lossofload.results
from .figures import finish, pyplot

__all__ = ["energy_split", "plot_energies", "plot_roll", "plot_rope_tension"]


def plot_roll(res: xr.Dataset, path=None):
    """Roll over time with the second failure marked, and the phase diagram (Fig. 3.14)."""
    plt = pyplot()
    roll = np.degrees(res.ship_attitude.sel(angle="roll").values)
    rate = np.degrees(res.ship_angular_velocity.sel(axis="x").values)
    t = res.time.values
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4), gridspec_kw={"width_ratios": [2, 1]})
    a.plot(t, roll, lw=1.2)
    td = res.attrs.get("delay", np.nan)
    if np.isfinite(td):
        a.axvline(td, color="0.5", ls="--", lw=0.8)
        a.annotate("$t_d$", (td, a.get_ylim()[0]), textcoords="offset points", xytext=(3, 3))
    a.set(xlabel="t / s", ylabel=r"$\varphi$ / deg", title="roll")
    a.grid(alpha=0.3)
    b.plot(roll, rate, lw=0.8)
    b.set(xlabel=r"$\varphi$ / deg", ylabel=r"$\dot\varphi$ / (deg/s)", title="phase diagram")
    b.grid(alpha=0.3)
    return finish(fig, path)


def plot_rope_tension(res: xr.Dataset, path=None):
    """Rope tension over the coupled phase, in tonnes-force as in Fig. 3.13."""
    plt = pyplot()
    coupled = res.where(res.phase == 0, drop=True)
    g = float(res.attrs.get("gravity", 9.81))
    fig, a = plt.subplots(figsize=(7, 3.5))
    a.plot(coupled.time.values, coupled.rope_tension.values / g / 1e3, lw=1.0)
    a.set(xlabel="t / s", ylabel=r"$|f_{L,c}| / g$ / t", title="rope tension")
    a.grid(alpha=0.3)
    return finish(fig, path)


def plot_energies(res: xr.Dataset, path=None):
    """Stacked energy split of the ship (Fig. 4.6), as fractions of its energy at t_d."""
    plt = pyplot()
    split = energy_split(res)
    t = res.time.values
    keep = t >= split.attrs["reference_time"]
    total0 = split.attrs["reference_energy"] or 1.0
    names = [n for n in ("kinetic", "potential", "radiation_dissipated", "viscous_dissipated") if n in split]
    fig, a = plt.subplots(figsize=(7, 3.5))
    a.stackplot(t[keep], *[split[n].values[keep] / total0 for n in names], labels=names, alpha=0.8)
    a.set(xlabel="t / s", ylabel="energy / energy at $t_d$", title="energy of the ship")
    a.legend(loc="upper right", fontsize=8)
    a.grid(alpha=0.3)
    return finish(fig, path)
