"""Plot of a fleet study (matplotlib, the ``plot`` extra): each ship's phi_max against
the allowed dynamic roll and against the roll by the lever-arm curve alone."""
from __future__ import annotations

import numpy as np
import xarray as xr

from .figures import finish, pyplot


def plot_fleet(fleet: xr.Dataset, path=None):
    """Two panels, one point per ship, labelled: phi_max over the allowed dynamic roll
    min(phi_f - 3, phi_v - 7) deg, and over the largest roll the lever-arm curve alone
    predicts (the energy balance of the area ratio, from phi1; the tandem start as an
    open marker). Points under the diagonal have margin."""
    plt = pyplot()
    names = [str(n) for n in fleet.ship.values]
    pmax = np.degrees(fleet.roll_max.values)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.8))
    for a, (var, label) in zip(axes, (("roll_allowed", r"allowed dynamic roll / deg"),
                                      ("roll_lever_arm", r"roll by the lever-arm curve alone / deg"))):
        x = np.degrees(fleet[var].values)
        a.plot(x, pmax, "o", label="from phi1" if var == "roll_lever_arm" else None)
        if var == "roll_lever_arm" and "roll_lever_arm_tandem" in fleet:
            a.plot(np.degrees(fleet.roll_lever_arm_tandem.values), pmax, "o", mfc="none", color="C1",
                   label="from phi_start (tandem)")
            a.legend(loc="upper left")
        for xi, yi, n in zip(x, pmax, names):
            a.annotate(n, (xi, yi), textcoords="offset points", xytext=(4, 4), fontsize=8)
        finite = np.concatenate([x[np.isfinite(x)], pmax[np.isfinite(pmax)]])
        if finite.size:
            lo, hi = float(finite.min()) - 2.0, float(finite.max()) + 2.0
            a.plot([lo, hi], [lo, hi], "k:", lw=1)
        a.set(xlabel=label, ylabel=r"$\varphi_{max}$ / deg")
        a.grid(alpha=0.3)
    axes[0].set_title("simulated worst case against the allowed angle")
    axes[1].set_title("simulated worst case against the lever-arm curve")
    return finish(fig, path)
