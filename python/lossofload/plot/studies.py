"""Plots of studies (matplotlib, the ``plot`` extra): delay sweeps (Figs. 4.1, 4.2),
the crane-configuration map (Fig. 4.4, polar), phi_max over GM (Fig. 4.8) and the
Monte Carlo exceedance curve. Each returns the Figure and saves it given ``path``."""
from __future__ import annotations

import numpy as np
import xarray as xr

from .figures import finish, pyplot


def plot_delay_sweep(sweep: xr.Dataset, path=None):
    """phi_max and phi(td) over the delay (Fig. 4.1) and phi_max against phi(td) (Fig. 4.2)."""
    plt = pyplot()
    td = sweep.delay.values
    pmax, ptd = np.degrees(sweep.roll_max.values), np.degrees(sweep.roll_at_delay.values)
    fig, (a, c) = plt.subplots(1, 2, figsize=(10, 4))
    a.plot(td, pmax, "o-", ms=3, label=r"$\varphi_{max}$")
    a.set(xlabel="$t_d$ / s", ylabel=r"$\varphi_{max}$ / deg")
    b = a.twinx()
    b.plot(td, ptd, "s--", ms=3, color="C1", label=r"$\varphi(t_d)$")
    b.set_ylabel(r"$\varphi(t_d)$ / deg")
    a.grid(alpha=0.3)
    c.plot(ptd, pmax, "o", ms=4)
    if td.size > 2 and np.ptp(ptd) > 0 and np.ptp(pmax) > 0:
        r = np.corrcoef(ptd, pmax)[0, 1]
        c.set_title(f"Pearson r = {r:.2f}")
    c.set(xlabel=r"$\varphi(t_d)$ / deg", ylabel=r"$\varphi_{max}$ / deg")
    c.grid(alpha=0.3)
    return finish(fig, path)


def plot_configuration_map(cmap: xr.Dataset, path=None):
    """Highest phi_max over suspended length (radius) and load yaw e0 (angle), Fig. 4.4."""
    plt = pyplot()
    fig = plt.figure(figsize=(6, 5.5))
    a = fig.add_subplot(projection="polar")
    a.set_theta_zero_location("N")
    yaw = cmap.yaw.values
    length = cmap.hook_length.values
    # close the circle for a full turn of yaw
    if yaw.size > 1 and np.isclose((yaw[-1] - yaw[0]) % (2 * np.pi) + (yaw[1] - yaw[0]), 2 * np.pi):
        yaw = np.append(yaw, yaw[0] + 2 * np.pi)
        values = np.concatenate([cmap.roll_max.values, cmap.roll_max.values[:, :1]], axis=1)
    else:
        values = cmap.roll_max.values
    mesh = a.pcolormesh(yaw, length, np.degrees(values), shading="gouraud", cmap="viridis")
    fig.colorbar(mesh, ax=a, label=r"$\varphi_{max}$ / deg", pad=0.1)
    a.set_title("suspended length / m over load yaw $e_0$")
    return finish(fig, path)


def plot_gm_threshold(gm: xr.Dataset, path=None):
    """phi_max over GM with the capsizing threshold, beside the linear model (Fig. 4.8)."""
    plt = pyplot()
    fig, a = plt.subplots(figsize=(7, 4))
    a.plot(gm.gm.values, np.degrees(gm.roll_max.values), "o-", label="non-linear hydrostatics")
    if "roll_max_linear" in gm:
        a.plot(gm.gm.values, np.degrees(gm.roll_max_linear.values), "s--", label="linear hydrostatics")
    if np.isfinite(gm.attrs.get("gm_cap", np.nan)):
        a.axvline(gm.attrs["gm_cap"], color="C3", lw=1, label=f"GM_cap = {gm.attrs['gm_cap']:.2f} m")
    a.set(xlabel="GM / m", ylabel=r"$\varphi_{max}$ / deg")
    a.legend()
    a.grid(alpha=0.3)
    return finish(fig, path)


def plot_exceedance(mc: xr.Dataset, path=None):
    """Monte Carlo: P(phi_max > phi) with its confidence band; the dynamic-roll limit
    marked where the study kept it (``monte_carlo(..., criteria=)``), the sea state in
    the title of a study in waves."""
    import math

    plt = pyplot()
    fig, a = plt.subplots(figsize=(7, 4))
    lv = np.degrees(mc.roll_level.values)
    a.fill_between(lv, mc.exceedance_lower.values, mc.exceedance_upper.values, alpha=0.3,
                   label=f"{mc.attrs['confidence']:.0%} interval")
    a.step(lv, mc.exceedance.values, where="post", label=f"n = {mc.attrs['n']}")
    limit = float(mc.attrs.get("dynamic_roll_limit", math.nan))
    if math.isfinite(limit):
        a.axvline(math.degrees(limit), color="tab:red", ls="--",
                  label=f"dynamic-roll limit {math.degrees(limit):.1f} deg")
    if mc.attrs.get("sea"):
        import textwrap

        a.set_title(textwrap.fill(str(mc.attrs["sea"]), 100), fontsize=8)
    a.set(xlabel=r"$\varphi$ / deg", ylabel=r"P($\varphi_{max} > \varphi$)", ylim=(0, 1.02))
    a.legend()
    a.grid(alpha=0.3)
    return finish(fig, path)


def plot_configurations(runs, path=None):
    """Fig. 4.5: for each configuration, the roll before the second failure (left) and
    phi_max over the delay (right). ``runs``: the Dataset of
    :func:`lossofload.compare_configurations`, or a dict mapping a label to
    ``(coupled_result, sweep)``."""
    import xarray as xr

    if isinstance(runs, xr.Dataset):
        ds = runs
        runs = {str(c): (ds.coupled_roll.sel(configuration=c), ds.roll_max.sel(configuration=c))
                for c in ds.configuration.values}
        curves = {k: ((ds.time.values, r.values), (ds.delay.values, m.values)) for k, (r, m) in runs.items()}
    else:
        curves = {k: ((res.time.values, res.ship_attitude.sel(angle="roll").values),
                      (sw.delay.values, sw.roll_max.values))
                  for k, (res, sw) in runs.items()}
    plt = pyplot()
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    for label, ((t, roll), (delay, roll_max)) in curves.items():
        a.plot(t, np.degrees(roll), label=label)
        b.plot(delay, np.degrees(roll_max), label=label)
    a.set(xlabel="t / s", ylabel=r"$\varphi$ / deg", title="roll before the second failure")
    b.set(xlabel="$t_d$ / s", ylabel=r"$\varphi_{max}$ / deg", title="maximum roll over the delay")
    for ax in (a, b):
        ax.grid(alpha=0.3)
        ax.legend()
    return finish(fig, path)
