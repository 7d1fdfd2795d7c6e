"""The ``lossofload`` command line."""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path
from typing import Any

from .errors import LossOfLoadError

#: Runs per chunk of a study with --results: each chunk is saved when done.
RESULTS_CHUNK = 64
#: The figures ``lossofload demo --plots`` writes beside demo.nc.
DEMO_FIGURES = ("roll.png", "rope_tension.png", "energies.png", "lever_arms.png")


def _demo(args: argparse.Namespace) -> int:
    if args.sea:
        return _demo_sea(args)
    import numpy as np

    from . import demo, simulate
    from .io.netcdf import to_netcdf

    def step(text):
        print(f"[{time.perf_counter() - t_start:6.1f} s] {text}", flush=True)

    out = _writable(Path(args.out) / "demo.nc").parent  # checked before any computation
    if args.plots:
        _plots_available()

    t_start = time.perf_counter()
    print("lossofload demo: the synthetic heavy-lift ship (Lpp 149.38 m, B 27.50 m, 23300 t with the load) in the")
    print("dissertation's tandem lift: 1200 t load, suspended length 14.89 m, cranes to port; the first rope fails")
    print(f"at t = 0, the second at t = {args.delay:g} s. Non-linear hydrostatics, order-14 radiation, Ikeda damping.")
    step("the loading condition (counter-ballast, KG for A2/A1 = 1.00 with the downflooding openings, lever arms, "
         "Ikeda) and the radiation model, as shipped in lossofload/demo/data ...")
    import warnings

    with warnings.catch_warnings():
        # the demo data's known warnings (fit, Ikeda's clipped parameters) are documented in
        # lossofload/demo/data/README.md; a stale shipped file (DemoDataWarning) and a cache
        # that cannot be written (CacheWarning) are said
        from ._cache import CacheWarning

        warnings.simplefilter("ignore")
        warnings.simplefilter("always", demo.DemoDataWarning)
        warnings.simplefilter("always", CacheWarning)
        lc = demo.demo_condition()
    step(str(lc))
    print(f"  GM like for like with the dissertation's Table 3.3 (KM - KG of the 23,300 t at the ship's KG, free "
          f"trim): {lc.gm_upright:.2f} m at KG {lc.kg:.2f} m; dissertation: 4.49 m at KG 11.61 m. With the load's "
          f"weight at the crane tips, where it acts until the ropes fail: GM {lc.gm:.2f} m")
    flood = lc.report.h2.attrs.get("downflooding_opening", -1)
    if flood >= 0:
        print(f"  downflooding angle phi_f {np.degrees(lc.report.phi_f):.1f} deg (opening {flood}: "
              f"{tuple(float(v) for v in lc.openings[flood])} m, lossofload.demo.OPENINGS)")
    step(f"Ikeda roll damping d44 = {lc.ikeda.d44:.4g} N m s/rad at 15 deg and the natural roll frequency")
    step(f"simulating {args.duration:g} s at dt = {args.dt:g} s ...")
    from concurrent.futures import ThreadPoolExecutor

    from . import _core

    # the elastic runs of _demo_elastic in a second thread meanwhile (lol-core runs without
    # the GIL, so on two cores the three runs take about the time of two), when they are
    # short enough not to watch for Ctrl-C: a long run watches the one process-wide stop
    # request, which two runs at once would share
    pool = ThreadPoolExecutor(1) if args.duration / args.dt < _core.INTERRUPTIBLE_STEPS else None
    try:
        elastic = pool.submit(_elastic_runs, args) if pool is not None else None
        t0 = time.perf_counter()
        res = simulate(lc.lift, delay=args.delay, duration=args.duration, dt=args.dt)
        step(f"done in {(time.perf_counter() - t0) * 1e3:.0f} ms")
        report = _demo_rigid_summary(args, lc, res)
        _demo_elastic(args, res, elastic.result() if elastic is not None else _elastic_runs(args))
    finally:
        if pool is not None:
            pool.shutdown(wait=True, cancel_futures=True)
    # NetCDF3 by lossofload's writer (lossofload.io.netcdf3: the file xarray writes through
    # SciPy, without importing SciPy): the result's float64, int32 and text variables are
    # held exactly (tests/test_demo.py reads it back), and it is written in a tenth of
    # h5netcdf's time for its 29 variables (benches/bench_demo.py)
    to_netcdf(res, out / "demo.nc", engine="netcdf3")
    written = ["demo.nc"]
    if args.plots:
        # matplotlib is imported here and only here: the demo without --plots never loads it
        from .plot.results import plot_energies, plot_roll, plot_rope_tension

        plot_roll(res, out / "roll.png")
        plot_rope_tension(res, out / "rope_tension.png")
        plot_energies(res, out / "energies.png")
        ax = report.plot()
        ax.figure.savefig(out / "lever_arms.png", dpi=120)
        written += list(DEMO_FIGURES)
    step(f"written to {out}/: {', '.join(written)}")
    if not args.plots:
        print(f"  the figures ({', '.join(DEMO_FIGURES)}): lossofload demo --plots (needs matplotlib: "
              "pip install 'lossofload[plot]')")
    return 0


#: ``lossofload demo --sea``: the sea state (beam seas, travelling to starboard), the
#: number of samples, the study's seed and the delay's distribution (uniform over 0-10 s).
DEMO_SEA_HS, DEMO_SEA_TP, DEMO_SEA_HEADING_DEG = 1.5, 8.0, -90.0
DEMO_SEA_SAMPLES, DEMO_SEA_SEED, DEMO_SEA_DELAYS = 1000, 1, (0.0, 10.0)
#: ... its wind (1-hour mean at 10 m [m/s], beam, towards starboard, NPD gusts) and the
#: window of the first failure [s] (uniform: after the waves' ramp and the start's transient,
#: over several wave groups; docs/exposed_waters.md)
DEMO_SEA_WIND, DEMO_SEA_FIRST_FAILURE = 15.0, (30.0, 60.0)
#: The figure ``lossofload demo --sea --plots`` writes beside demo_sea.nc.
DEMO_SEA_FIGURE = "exceedance.png"


def _demo_sea(args: argparse.Namespace) -> int:
    """The demo lift in a stated sea state: a Monte Carlo over the delay and the sea's
    realisations, the probability of exceeding the dynamic-roll limit with its bounds."""
    import math
    import warnings

    import scipy.stats

    from . import demo
    from .demo.ship import demo_excitation
    from .io.netcdf import to_netcdf
    from .studies.monte_carlo import exceedance, monte_carlo
    from .waves import IrregularWave, Jonswap

    out = _writable(Path(args.out) / "demo_sea.nc").parent  # checked before any computation
    if args.plots:
        _plots_available()
    t_start = time.perf_counter()
    with warnings.catch_warnings():
        # the demo data's known warnings: lossofload/demo/data/README.md
        warnings.simplefilter("ignore")
        lc = demo.demo_condition()
        data = demo_excitation()
    lift = lc.lift.replace(excitation=data, drag=demo.demo_drag())
    band = (float(data.omega[0]), float(data.omega[-1]))
    sea = IrregularWave(Jonswap(DEMO_SEA_HS, DEMO_SEA_TP), heading=math.radians(DEMO_SEA_HEADING_DEG),
                        omega_range=band, gravity=data.g)
    wind = demo.demo_wind(lift, DEMO_SEA_WIND, gust="npd")
    lo, width = DEMO_SEA_DELAYS[0], DEMO_SEA_DELAYS[1] - DEMO_SEA_DELAYS[0]
    f_lo, f_hi = DEMO_SEA_FIRST_FAILURE
    n, seed = DEMO_SEA_SAMPLES, DEMO_SEA_SEED
    print("lossofload demo --sea: the demo ship's tandem lift (lossofload demo) in exposed waters, where Table 1.1")
    print("allows no dynamic-roll criterion: the probability that the loss of load rolls the ship past the limit.")
    print(f"  sea: {sea.spectrum!r}, beam seas travelling to starboard (heading {DEMO_SEA_HEADING_DEG:g} deg), "
          f"{sea.n_components} components within the excitation data's {band[0]:g}-{band[1]:g} rad/s "
          f"({sea.energy_outside(*band):.2%} of the spectrum's energy outside)")
    print(f"  wind: {DEMO_SEA_WIND:g} m/s beam towards starboard with NPD gusts on {demo.WINDAGE_AREA:g} m^2 of "
          f"windage {demo.WINDAGE_HEIGHT:g} m above the base line; the hull's cross-flow drag C_D "
          f"{demo.DRAG_COEFFICIENT:g}")
    print(f"  {n} samples (seed {seed}): the first rope fails uniformly over {f_lo:g}-{f_hi:g} s (the load on both "
          f"ropes until then), the second a delay uniform over {lo:g}-{lo + width:g} s later; each sample its own "
          f"realisation of the sea and the gusts; {args.duration:g} s after the first failure at dt = {args.dt:g} s")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # the early stop is off in waves (said in the result)
        res = monte_carlo(lift, scipy.stats.uniform(lo, width), n, seed, None, args.dt, waves=sea, wind=wind,
                          first_failure_distribution=scipy.stats.uniform(f_lo, f_hi - f_lo),
                          duration_after_failure=args.duration, criteria=lc.report)
    print(exceedance(res).report())
    print(f"  phi_max over the samples: median {math.degrees(float(res.roll_max.median())):.2f} deg, largest "
          f"{math.degrees(float(res.roll_max.max())):.2f} deg; capsized in {int(res.capsized.sum())}")
    to_netcdf(res, out / "demo_sea.nc")
    written = ["demo_sea.nc"]
    if args.plots:
        from .plot.studies import plot_exceedance

        plot_exceedance(res, out / DEMO_SEA_FIGURE)
        written.append(DEMO_SEA_FIGURE)
    print(f"[{time.perf_counter() - t_start:6.1f} s] written to {out}/: {', '.join(written)}")
    return 0


def _plots_available() -> None:
    """--plots needs matplotlib: say so before any computation, not after it."""
    import importlib.util

    from .errors import InputError

    if importlib.util.find_spec("matplotlib") is None:
        raise InputError("--plots needs matplotlib, which is not installed: pip install 'lossofload[plot]', or run "
                         "the demo without --plots")


def _demo_rigid_summary(args: argparse.Namespace, lc, res):
    """The demo's printed answer for the rigid ropes (the dissertation's case); returns the
    criteria report with the simulated phi_max."""
    import numpy as np

    from .results import energy_split

    roll = np.degrees(res.ship_attitude.sel(angle="roll").values)
    i = int(np.argmax(roll))
    t = res.time.values
    print(f"  roll at the second failure phi(td): {np.degrees(res.attrs.get('roll_at_delay', np.nan)):8.2f} deg")
    print(f"  peak roll phi_max:                  {roll[i]:8.2f} deg at t = {t[i]:.2f} s "
          f"({t[i] - args.delay:.2f} s after td)")
    print(f"  peak rope tension:                  {float(res.rope_tension.max()) / 1e6:8.3f} MN "
          f"(load weight {lc.lift.load.mass * lc.lift.gravity / 1e6:.3f} MN)")
    print(f"  final heel:                         {roll[-1]:8.2f} deg (phi2 of the lever-arm curve "
          f"{np.degrees(lc.report.phi2):.2f} deg)")
    split = energy_split(res)
    e0 = split.attrs["reference_energy"]
    parts = ", ".join(f"{str(name).replace('_', ' ')} {float(split[name][i]) / e0:.0%}" for name in split.data_vars)
    print(f"  ship energy at phi_max, of its energy at td: {parts}")
    report = lc.report.with_phi_max(float(np.radians(roll[i])))
    print(report)
    return report


def _elastic_runs(args: argparse.Namespace) -> list[tuple[str, Any]]:
    """The demo's two elastic runs (lossofload.demo.demo_elastic_lift): the second rope
    failing at td, and failing by tension; (label, result) each."""
    from . import demo, simulate

    return [(label, simulate(demo.demo_elastic_lift(breaking), delay=args.delay, duration=args.duration, dt=args.dt))
            for label, breaking in ((f"elastic, second rope fails at td = {args.delay:g} s", None),
                                    (f"elastic, fails by tension above {demo.ROPE_BREAKING_LOAD / 1e6:.1f} MN or "
                                     "at td", demo.ROPE_BREAKING_LOAD))]


def _demo_elastic(args: argparse.Namespace, rigid, elastic: list[tuple[str, Any]]) -> None:
    """The demo's rigid ropes beside an elastic hoist with compliant crane tips
    (lossofload.demo.demo_elastic_lift: the wire, falls and E assumed are stated there);
    ``elastic``: `_elastic_runs`."""
    import numpy as np

    from . import demo

    print(f"Elastic ropes: {demo.ROPE_FALLS} falls of a 52 mm wire, EA {demo.ROPE_EA:.3g} N per part, "
          f"crane tips {demo.TIP_STIFFNESS[2]:.2g} N/m vertical, {demo.TIP_STIFFNESS[0]:.2g} N/m horizontal "
          "(lossofload.demo)")
    rows = [("rigid ropes and cranes (the dissertation)", rigid), *elastic]
    print(f"  {'':48s}{'peak tension':>14s}{'phi_max':>11s}{'second failure':>16s}{'its tension':>13s}")
    for label, r in rows:
        tension = float(np.nanmax(r.rope_tensions.values if "rope_tensions" in r else r.rope_tension.values))
        phi = float(np.degrees(r.ship_attitude.sel(angle="roll").max()))
        t_f, t_t = r.attrs.get("failure_time", np.nan), r.attrs.get("rope_tension_at_delay", np.nan)
        print(f"  {label:48s}{tension / 1e6:11.1f} MN{phi:7.2f} deg{t_f:14.2f} s{t_t / 1e6:10.1f} MN")
    print("  The elastic hoist and the crane tips soften the snap of the remaining rope when the first fails; with "
          "its breaking load the\n  remaining rope fails in that snap, long before td, and the ship rolls less far.")


def _simulate(args: argparse.Namespace) -> int:
    import warnings

    import numpy as np

    from . import simulate
    from .io.case import load_case
    from .io.netcdf import to_netcdf

    lift, kwargs, output = load_case(args.case)
    out = Path(args.out) if args.out else output
    if out is not None:
        out = _writable(out)
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        # said below, in the words of the case file (which has no capsize angle to change)
        warnings.filterwarnings("ignore", "the ship capsized", UserWarning)
        res = simulate(lift, **kwargs)
    roll = np.degrees(res.ship_attitude.sel(angle="roll").values)
    i = int(np.argmax(np.abs(roll)))
    print(f"{args.case}: simulated {kwargs['duration']:g} s at dt = {kwargs['dt']:g} s in "
          f"{(time.perf_counter() - t0) * 1e3:.1f} ms")
    if "waves" in kwargs:
        print(f"  in waves: {kwargs['waves']!r} (wave_phase {kwargs['wave_phase']!r})")
    if "roll_at_delay" in res.attrs:
        print(f"  roll at the second failure phi(td): {np.degrees(res.attrs['roll_at_delay']):8.2f} deg")
    print(f"  peak roll phi_max:                  {roll[i]:8.2f} deg at t = {float(res.time[i]):.2f} s")
    print(f"  peak rope tension:                  {float(res.rope_tension.max()) / 1e6:8.3f} MN")
    if lift.elastic:
        tensions = res.rope_tensions
        print(f"  peak tension first / remaining:     {float(tensions.sel(rope='first').max()) / 1e6:8.3f} / "
              f"{float(tensions.sel(rope='remaining').max()) / 1e6:.3f} MN; remaining rope slack "
              f"{float(res.rope_slack.sel(rope='remaining').mean()):.0%} of the time")
        print(f"  largest tip deflection:             {float(np.abs(res.tip_deflection).max()):8.3f} m")
    t_f = res.attrs.get("failure_time", np.nan)
    if np.isfinite(t_f):
        by = " (by tension)" if kwargs["delay"] is None or t_f < kwargs["delay"] - 1e-9 else ""
        print(f"  second failure at t = {t_f:.2f} s{by}, tension {res.attrs['rope_tension_at_delay'] / 1e6:.3f} MN")
    print(f"  final roll:                         {roll[-1]:8.2f} deg")
    if res.attrs.get("capsized"):
        print(f"  CAPSIZED: |roll| reached {np.degrees(res.attrs['capsize_angle']):g} deg at "
              f"t = {res.attrs['capsize_time']:.2f} s; the run ends there")
    if res.attrs.get("ended_early"):
        print(f"  the run ended early at t = {res.attrs['end_time']:.2f} s: {res.attrs['ended_early']}")
    if out is not None:
        to_netcdf(res, out)
        print(f"  result written to {out}")
    return 0


def _criteria(args: argparse.Namespace) -> int:
    """lossofload criteria CASE.toml: the Table 1.1 report of the loading condition, no simulation."""
    from .io.case import read_case
    from .stability.loading import lift_criteria

    case = read_case(args.case)
    out = _writable(args.out) if args.out else None
    report = lift_criteria(case.lift, openings=case.openings)
    print(f"{args.case}: loss-of-load criteria of the loading condition (no simulation)")
    print(f"  GM with the load at the crane tips {case.lift.metacentric_height():.3f} m, "
          f"ship alone after the loss {case.lift.metacentric_height('ship_alone'):.3f} m")
    if case.openings is None:
        print("  no [ship] openings: phi_f is not known and A2 runs to phi_v (give the downflooding points)")
    else:
        print(f"  {len(case.openings)} openings ([ship] openings); phi_f is the first immersion beyond phi2")
    print(report)
    if out is not None:
        from .io.netcdf import to_netcdf

        to_netcdf(report.to_dataset(), out)
        print(f"  report written to {out}")
    return 0


def _check(args: argparse.Namespace) -> int:
    """lossofload check CASE.toml: read and check every file; report data quality, the
    loading condition and what would run. Exit 0 only if nothing failed."""
    import warnings

    from .io.case import read_case

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        case = read_case(args.case)
        lines = _check_report(case)
    print(f"{args.case}: read and checked")
    for file in case.files[1:]:
        print(f"  file {file}")
    for line in lines:
        print(line)
    seen = set()
    for w in caught:
        text = f"{w.category.__name__}: {w.message}"
        if text not in seen:
            seen.add(text)
            print(f"  warning: {text}")
    print(f"  {len(seen)} warnings; no errors")
    return 0


def _check_report(case) -> list[str]:
    import numpy as np

    from .hydrostatics.table import HydrostaticTable

    lift = case.lift
    out = [f"  ship {lift.ship.mass / 1e3:.1f} t, load {lift.load.mass / 1e3:.1f} t on two ropes of "
           f"{lift.hook_length:g} m; hydrostatics: {type(lift.hydrostatics).__name__}"]
    if case.hydro_data is not None:
        h = case.hydro_data
        out.append(f"  BEM data {h.source}: {h.n_dofs} DOFs ({', '.join(h.dofs)}), {h.omega.size} frequencies "
                   f"{h.omega[0]:.3g} .. {h.omega[-1]:.3g} rad/s, rho {h.rho:g} kg/m^3, reference point "
                   f"({', '.join(f'{v:g}' for v in h.reference_point)}) m")
        quality = h.quality()
        out.extend(_quality_lines(h, quality))
    else:
        quality = None
    out.extend(_excitation_lines(case, quality))
    out.extend(_wind_lines(case))
    model = lift.radiation
    if model is not None and hasattr(model, "elements"):
        worst = max(model.elements, key=lambda e: e.damping_error)
        worst_a = max(model.elements, key=lambda e: e.added_mass_error)
        out.append(f"  radiation fit: {len(model.elements)} elements, {model.n_states} states, passive: "
                   f"{model.is_passive()}; worst damping error {worst.damping_error:.1%} of its peak "
                   f"(element {model.dofs[worst.influenced]}-{model.dofs[worst.radiating]}), worst added-mass "
                   f"error {worst_a.added_mass_error:.1%} (element "
                   f"{model.dofs[worst_a.influenced]}-{model.dofs[worst_a.radiating]})")
    heel, trim, _ = lift.static_state().ship_attitude()
    tensions = lift.static_rope_tensions
    out.append(f"  static start: heel {np.degrees(heel):.3f} deg, trim {np.degrees(trim):.3f} deg; rope tensions "
               f"{tensions[0] / 1e6:.4g} and {tensions[1] / 1e6:.4g} MN (load weight "
               f"{lift.load.mass * lift.gravity / 1e6:.4g} MN)")
    out.append(f"  GM with the load at the crane tips {lift.metacentric_height():.3f} m; ship alone after the loss "
               f"{lift.metacentric_height('ship_alone'):.3f} m")
    if isinstance(lift.hydrostatics, HydrostaticTable) and lift.ship.cog is not None:
        from .stability.loading import lift_criteria

        r = lift_criteria(lift, openings=case.openings)
        out.append(f"  criteria: phi1 {np.degrees(r.phi1):.2f} deg, phi2 {np.degrees(r.phi2):.2f} deg, phi_f "
                   f"{np.degrees(r.phi_f):.2f} deg, phi_v {np.degrees(r.phi_v):.2f} deg, A2/A1 {r.ratio:.3f} "
                   "(lossofload criteria for the full report)")
    run = case.run
    if lift.elastic:
        omega, dt_max = lift.axial_mode()
        first, remaining = lift.ropes
        breaking = "" if remaining.breaking_load is None else f", breaking load {remaining.breaking_load / 1e6:.4g} MN"
        out.append(f"  elastic ropes: EA {first.ea:.4g} N x {first.falls} falls over {lift.hook_length:g} m"
                   f"{breaking}; axial mode {omega:.3g} rad/s, RK4 needs dt <= {dt_max:.3g} s (dt = {run['dt']:g} s "
                   f"uses {run['dt'] / dt_max:.0%} of it)")
    steps = int(round(run["duration"] / run["dt"]))
    t1 = run.get("first_failure", 0.0)
    delay = "never" if run["delay"] is None else f"at t = {t1 + run['delay']:g} s"
    first = f"{t1:g} s (the load on both ropes until then)" if t1 > 0 else "0"
    out.append(f"  simulate: first rope fails at t = {first}, the second {delay}; {run['duration']:g} s at "
               f"dt = {run['dt']:g} s ({steps} steps)")
    st = case.study
    if "delays" in st:
        d = np.asarray(st["delays"])
        out.append(f"  sweep: {d.size} delays {d.min():g} .. {d.max():g} s")
    if "distribution" in st:
        out.append(f"  monte-carlo: {st.get('n', '?')} samples of scipy.stats.{st['distribution']}"
                   f"{tuple(st.get('distribution_args', ()))}")
    for key, file in case.outputs.items():
        folder = file.parent
        ok = folder.is_dir() and os.access(folder, os.W_OK)
        out.append(f"  output {key}: {file}" + ("" if ok else "  (folder missing or not writable: it will fail)"))
    return out


def _quality_lines(hydro, q) -> list[str]:
    """The data-quality summary of BEM data (``q``: its HydroData.quality())."""
    import numpy as np

    dofs = list(hydro.dofs)
    out = []
    for name, label in (("added_mass", "A"), ("radiation_damping", "B")):
        asym = q[f"{name}_asymmetry"].values
        i, j = np.unravel_index(int(np.argmax(asym)), asym.shape)
        out.append(f"  data quality: {label} symmetric to {asym[i, j]:.2%} (worst ({dofs[i]}, {dofs[j]}) at omega = "
                   f"{float(q[f'{name}_asymmetry_omega'].values[i, j]):.4g} rad/s; symmetrised)")
        flags = q[f"{name}_spike_flag"].values
        for k, i, j in zip(*np.nonzero(flags)):
            if i <= j:
                out.append(f"  data quality: isolated spike in {label}({dofs[i]}, {dofs[j]}) at omega = "
                           f"{float(q.omega[k]):.4g} rad/s")
    bad = np.flatnonzero(~q["damping_psd"].values)
    if bad.size:
        w = ", ".join(f"{float(q.omega[k]):.4g}" for k in bad[:5])
        out.append(f"  data quality: B not positive semi-definite at {bad.size} frequencies (omega = {w} rad/s; "
                   f"smallest scaled eigenvalue {float(q['damping_min_eigenvalue'].min()):.3g}): the data are not "
                   "passive there")
    else:
        out.append(f"  data quality: B positive semi-definite at every frequency (smallest scaled eigenvalue "
                   f"{float(q['damping_min_eigenvalue'].min()):.3g})")
    tails = np.where(q["kernel_significant"].values, q["kernel_tail"].values, 0.0)
    slow = [(dofs[i], dofs[j]) for i, j in zip(*np.nonzero(~q["kernel_decayed"].values)) if i <= j]
    not_decayed = f"; not decayed: {', '.join(f'({a}, {b})' for a, b in slow)}" if slow else ""
    out.append(f"  data quality: significant retardation functions decay to {np.nanmax(tails):.2%} of their peak "
               f"within {q.attrs['kernel_t_max']:.3g} s{not_decayed}")
    return out


def _wind_lines(case) -> list[str]:
    """The [wind] (its mean speed at the windage centre's height) and the [drag] (its
    draught and centre) that the runs use."""
    from .wind import mean_speed

    lift, out = case.lift, []
    if case.wind is not None:
        w = case.wind
        z = w.height(lift)
        out.append(f"  wind: {w!r}; the centre {z:.3g} m above the water, mean speed there "
                   f"{float(mean_speed(w.speed, z, w.profile)):.3g} m/s")
    if lift.drag is not None:
        draught, centre = lift.drag.resolved(lift.ship, lift.load.mass, lift.hydrostatics, lift.gravity)
        out.append(f"  cross-flow drag: C_D {lift.drag.coefficient:g}, length {lift.drag.length:g} m, draught "
                   f"{draught:.3g} m, centre ({', '.join(f'{v:.3g}' for v in centre)}) hull coordinates, "
                   f"{lift.drag.strips} strips")
    elif case.wind is not None:
        out.append("  no [drag]: nothing resists the wind's sway (a steady wind drives the ship sideways for ever)")
    return out


def _excitation_lines(case, radiation_quality) -> list[str]:
    """The wave excitation of a case: whether its data hold one, its headings and
    frequencies, its largest values (HydroData.quality(); ``radiation_quality``: the
    [radiation] data's, None without them), whether [waves] uses it, and the fraction of
    a [waves] spectrum's energy outside its frequencies."""
    import numpy as np

    from .waves import ENERGY_OUTSIDE_THRESHOLD, IrregularWave

    data, q = case.hydro_data, radiation_quality
    if case.excitation is not None and case.excitation is not data:
        data, q = case.excitation, case.excitation.quality()
    if data is None or data.excitation is None:
        return ["  wave excitation: none in the data; the run is in calm water ([waves] needs BEM data with the "
                "excitation)"]
    heads = ", ".join(f"{np.degrees(b):g}" for b in data.headings)
    out = [f"  wave excitation {data.source}: headings {heads} deg (the direction the waves travel to), "
           f"{data.omega.size} frequencies {data.omega[0]:.3g} .. {data.omega[-1]:.3g} rad/s"]
    rotations = {"roll", "pitch", "yaw"}
    largest = ", ".join(f"{d} {v:.3g} {'N m/m' if str(d).lower() in rotations else 'N/m'}"
                        for d, v in zip(data.dofs, q["excitation_max"].values))
    out.append(f"  data quality: largest excitation per metre of wave amplitude over frequency and heading: {largest}")
    waves = case.waves
    if waves is None:
        out.append("  no [waves]: the run is in calm water (the excitation data are not used)")
        return out
    omega = waves.components()[0]
    out.append(f"  waves: {waves!r}, wave_phase {case.run['wave_phase']!r}; {omega.size} components "
               f"{omega.min():.3g} .. {omega.max():.3g} rad/s")
    if isinstance(waves, IrregularWave):
        lo, hi = float(data.omega[0]), float(data.omega[-1])
        fraction = waves.energy_outside(lo, hi)
        above = (f": above {ENERGY_OUTSIDE_THRESHOLD:.0%}, the excitation of that energy is missing (see the warning)"
                 if fraction > ENERGY_OUTSIDE_THRESHOLD else "")
        out.append(f"  waves: {fraction:.2%} of the spectrum's energy (m0) lies outside the excitation data's "
                   f"frequencies [{lo:.3g}, {hi:.3g}] rad/s{above}")
    return out


def _study(args: argparse.Namespace) -> int:
    """lossofload sweep | map | compare | gm-threshold | monte-carlo CASE.toml"""
    import numpy as np

    from . import studies
    from .io.case import CaseError, read_case
    from .io.netcdf import to_netcdf

    case = read_case(args.case)
    lift, run, outputs, opt = case.lift, case.run, case.outputs, case.study
    out = Path(args.out) if args.out else outputs.get("file")
    out = None if out is None else _writable(out)
    if "plot" in outputs:
        _writable(outputs["plot"])
    need = {"sweep": ["delays"], "breaking-load": ["breaking_loads"], "map": ["delays", "hook_lengths", "yaws"],
            "compare": ["delays", "hook_lengths", "yaws"], "gm-threshold": ["delays", "kgs"],
            "monte-carlo": ["n", "seed"]}[args.command]
    missing = [k for k in need if k not in opt]
    if missing:
        raise CaseError(f"[study] needs {', '.join(missing)} for lossofload {args.command}")
    if case.waves is not None and args.command not in ("sweep", "monte-carlo"):
        raise CaseError(f"lossofload {args.command} runs in calm water only ([waves] is read by simulate, sweep "
                        "and monte-carlo): leave out [waves]")
    if case.wind is not None and args.command not in ("sweep", "monte-carlo"):
        raise CaseError(f"lossofload {args.command} runs without wind ([wind] is read by simulate, sweep and "
                        "monte-carlo): leave out [wind]")
    sweep_kw: dict[str, Any] = {k: opt[k] for k in ("early_stop", "capsize_angle") if k in opt}
    if getattr(args, "results", None):
        # completed chunks go to the file as they finish; the same command resumes from it
        sweep_kw.update(results_file=_writable(args.results), chunk_size=RESULTS_CHUNK)
    duration, dt = run["duration"], run["dt"]
    t0 = time.perf_counter()
    plot = None
    if args.command == "sweep":
        sea = {k: run[k] for k in ("waves", "wave_phase", "wind", "first_failure") if k in run}
        res = studies.sweep_delay(lift, opt["delays"], duration, dt, **sweep_kw, **sea)
        k = int(np.argmax(res.roll_max.values))
        print(f"{res.sizes['delay']} delays: worst phi_max {np.degrees(res.roll_max[k]):.2f} deg at "
              f"td = {float(res.delay[k]):g} s; capsized in {int(res.capsized.sum())}")
        plot = "plot_delay_sweep"
    elif args.command == "breaking-load":
        from .studies.sweep import sweep_breaking_load

        if getattr(args, "results", None):
            raise CaseError("lossofload breaking-load runs in one call (no chunks to keep): leave out --results")
        res = sweep_breaking_load(lift, opt["breaking_loads"], duration, dt, delay=run["delay"],
                                          **{k: v for k, v in sweep_kw.items() if k in ("early_stop", "capsize_angle")})
        k = int(np.argmax(res.roll_max.values))
        print(f"{res.sizes['breaking_load']} breaking loads: worst phi_max {np.degrees(res.roll_max[k]):.2f} deg at "
              f"{float(res.breaking_load[k]) / 1e6:g} MN (second failure at t = {float(res.failure_time[k]):.2f} s); "
              f"capsized in {int(res.capsized.sum())}")
        plot = None
    elif args.command == "map":
        res = studies.sweep_configurations(lift, opt["hook_lengths"], opt["yaws"], opt["delays"], duration, dt,
                                           **sweep_kw)
        i, j = np.unravel_index(int(np.argmax(res.roll_max.values)), res.roll_max.shape)
        print(f"{res.roll_max.size} configurations: worst phi_max {np.degrees(res.roll_max.values[i, j]):.2f} deg "
              f"at l = {float(res.hook_length[i]):g} m, e0 = {np.degrees(float(res.yaw[j])):g} deg")
        plot = "plot_configuration_map"
    elif args.command == "compare":
        res = studies.compare_configurations(lift, opt["hook_lengths"], opt["yaws"], opt["delays"], duration, dt,
                                             **sweep_kw)
        for c in res.configuration.values:
            worst = res.roll_max.sel(configuration=c)
            print(f"{c}: worst phi_max {np.degrees(float(worst.max())):.2f} deg at "
                  f"td = {float(res.delay[int(np.argmax(worst.values))]):g} s")
        plot = "plot_configurations"
    elif args.command == "gm-threshold":
        ship, tips_hull = lift.ship, None
        if ship.cog is None:
            raise CaseError("[ship] cog is needed for lossofload gm-threshold (KG is varied)")
        tips_hull = ship.cog + lift.crane_tips
        from .model.bodies import RigidBody

        def make(kg):
            cog = np.array([ship.cog[0], ship.cog[1], kg])
            return lift.replace(ship=RigidBody(ship.mass, ship.inertia, cog=cog), crane_tips=tips_hull - cog)

        res = studies.gm_threshold(make, opt["kgs"], opt["delays"], duration, dt,
                                   tolerance=opt.get("tolerance", 0.01), **sweep_kw)
        print(f"GM_cap = {res.attrs['gm_cap']:.3f} m at KG = {res.attrs['kg_cap']:.3f} m")
        plot = "plot_gm_threshold"
    else:
        import scipy.stats

        def frozen(key: str):
            """[study] <key> and <key>_args as a frozen scipy.stats distribution, or None."""
            name = opt.get(key)
            if name is None:
                return None
            if not hasattr(scipy.stats, name):
                raise CaseError(f"[study] {key} {name!r} is not a scipy.stats distribution")
            args_ = [float(a) for a in opt.get(f"{key}_args", [])]
            try:
                dist = getattr(scipy.stats, name)(*args_)
                dist.rvs(size=1, random_state=0)  # a frozen distribution checks its shapes only when sampled
            except (TypeError, ValueError) as exc:
                raise CaseError(f"[study] {key}_args {args_} do not fit scipy.stats.{name}: "
                                f"{' '.join(str(exc).split())}") from None
            return dist

        dist, breaking = frozen("distribution"), frozen("breaking_load_distribution")
        if dist is None and breaking is None:
            raise CaseError("[study] needs distribution (of the delay) or breaking_load_distribution for "
                            "lossofload monte-carlo")
        exposed: dict[str, Any] = {k: run[k] for k in ("waves", "wave_phase", "wind") if k in run}
        # exposed waters: the first failure drawn per sample, each run duration_after_failure after it
        first = frozen("first_failure_distribution")
        if "first_failure" in run:
            raise CaseError("lossofload monte-carlo draws the first failure per sample: give [study] "
                            "first_failure_distribution (e.g. \"uniform\" with first_failure_distribution_args = "
                            "[30, 30]) instead of [run] first_failure")
        after = opt.get("duration_after_failure")
        if first is not None:
            exposed["first_failure_distribution"] = first
        if after is not None:
            exposed["duration_after_failure"], duration = after, None
            print(f"  each sample runs {after:g} s after its first failure ([run] duration is not used)")
        res = studies.monte_carlo(lift, dist, n=opt["n"], seed=opt["seed"], duration=duration, dt=dt,
                                  breaking_load_distribution=breaking, criteria=_case_criteria(case), **sweep_kw,
                                  **exposed)
        left_out = int(res.n_no_second_failure)
        print(f"{opt['n']} samples: P(capsize) = {float(res.capsize_probability):.4f} "
              f"[{float(res.capsize_probability_lower):.4f}, {float(res.capsize_probability_upper):.4f}]"
              + (f" over the {opt['n'] - left_out} whose delay is within the run" if left_out else ""))
        _print_exceedance(res)
        plot = "plot_exceedance"
    print(f"  in {time.perf_counter() - t0:.2f} s")
    if out is not None:
        to_netcdf(res, out)
        print(f"  result written to {out}")
    if "plot" in outputs and plot is not None:
        from .plot import studies as study_plots

        getattr(study_plots, plot)(res, outputs["plot"])
        print(f"  plot written to {outputs['plot']}")
    elif "plot" in outputs:
        print(f"  no plot for lossofload {args.command} ([output] plot ignored)")
    return 0


#: The levels [deg] of the exceedance table that ``lossofload monte-carlo`` prints (and
#: the dynamic-roll limit, where the case gives it).
EXCEEDANCE_LEVELS_DEG = tuple(range(5, 91, 5))


def _case_criteria(case):
    """The criteria report of a case's loading condition for the Monte Carlo's
    dynamic-roll limit (None, said, where the lift has no hull table or no COG)."""
    from .errors import InputError
    from .stability.loading import lift_criteria

    try:
        return lift_criteria(case.lift, openings=case.openings)
    except InputError as exc:
        print(f"  no dynamic-roll limit: {exc}")
        return None


def _print_exceedance(res) -> None:
    """The exceedance table of a Monte Carlo (levels, P, bounds, k, n) and, with the
    dynamic-roll limit, the direct assessment."""
    import math

    import numpy as np

    from .studies.monte_carlo import exceedance

    limit = float(res.attrs.get("dynamic_roll_limit", math.nan))
    levels = np.radians(EXCEEDANCE_LEVELS_DEG)
    if math.isfinite(limit):
        levels = np.sort(np.append(levels, limit))
    ex = exceedance(res, level=levels, confidence=float(res.attrs["confidence"]))
    print(ex)
    if math.isfinite(limit):
        print(ex.report())


def _rao(args: argparse.Namespace) -> int:
    """lossofload rao CASE.toml: the free ship's RAOs from the case's BEM data (the
    excitation of [waves], else its [radiation] file with excitation), printed and
    optionally plotted."""
    import math

    from .errors import InputError
    from .io.case import read_case
    from .waves.rao import rao, rao_table

    if args.plot:
        import importlib.util

        if importlib.util.find_spec("matplotlib") is None:
            raise InputError("--plot needs matplotlib, which is not installed: pip install 'lossofload[plot]', or "
                             "leave out --plot")
    plot = _writable(args.plot) if args.plot else None
    case = read_case(args.case)
    # the excitation of [waves] where the case gives one (its own file or the [radiation] one)
    hydro = case.excitation if case.excitation is not None else case.hydro_data
    if hydro is None:
        raise InputError(f"{args.case}: no BEM data: the RAO needs the [radiation] file (with the excitation) of "
                         "the ship, or [waves] excitation = \"file\"")
    ds = rao(case.lift, None, None, hydro=hydro, radiation=args.radiation)
    print(f"{args.case}: RAOs of the free ship (the ship alone after the loss of the load) at rest, heel "
          f"{math.degrees(ds.attrs['rest_heel']):.3f} deg, trim {math.degrees(ds.attrs['rest_trim']):.3f} deg; "
          f"A, B from the {ds.attrs['radiation']}")
    print("  motion Re(a RAO e^{i omega t}) for the wave a cos(omega t) at the ship COG's plan position; phase: "
          "the lead over the wave")
    for line in rao_table(ds):
        print(line)
    if plot is not None:
        from .plot.rao import plot_rao

        plot_rao(ds).savefig(plot)
        print(f"  figure written to {plot}")
    return 0


def _fleet(args: argparse.Namespace) -> int:
    """lossofload fleet FLEET.toml: every member through the whole chain, the table, figures."""
    from .fleet.fleet_file import read_fleet
    from .fleet.study import fleet_table, run_fleet
    from .io.netcdf import to_netcdf

    if args.plots:
        _plots_available()
    members, settings, run = read_fleet(args.fleet)
    out = _writable(args.out) if args.out else None
    store = Path(args.store) if args.store else run["store"]
    print(f"fleet {args.fleet}: {len(members)} ships; store {store if store is not None else '(none)'}")
    t0 = time.perf_counter()
    ds = run_fleet(members, settings, store=store, executor=run["executor"], progress=True)
    for line in fleet_table(ds):
        print(line)
    print(f"  {time.perf_counter() - t0:.1f} s")
    if out is not None:
        to_netcdf(ds, out)
        print(f"  written to {out}")
    if args.plots:
        from .plot.fleet import plot_fleet

        figure = (out.with_suffix(".png") if out is not None else Path(args.fleet).with_suffix(".png"))
        plot_fleet(ds, figure)
        print(f"  figure written to {figure}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="lossofload", description="Dynamic stability of a heavy-lift ship "
                                     "during the loss of a tandem load.")
    sub = parser.add_subparsers(dest="command", required=True)
    demo = sub.add_parser("demo", help="run the built-in demo ship's tandem lift and print its outcome")
    demo.add_argument("--out", default="lossofload-demo", help="directory for the results (demo.nc) and figures "
                      "(default: %(default)s)")
    demo.add_argument("--plots", action="store_true", help=f"also draw the figures ({', '.join(DEMO_FIGURES)}; "
                      "needs matplotlib, the plot extra)")
    demo.add_argument("--delay", type=float, default=6.6, help="delay of the second failure [s] (default 6.6)")
    demo.add_argument("--duration", type=float, default=60.0, help="simulated time [s] (default 60)")
    demo.add_argument("--dt", type=float, default=0.01, help="time step [s] (default 0.01)")
    demo.add_argument("--sea", action="store_true", help=f"the lift in a stated sea state (beam JONSWAP Hs "
                      f"{DEMO_SEA_HS:g} m, Tp {DEMO_SEA_TP:g} s): a {DEMO_SEA_SAMPLES}-sample Monte Carlo over "
                      "the delay and the sea, the probability of exceeding the dynamic-roll limit")
    chk = sub.add_parser("check", help="read and check a case file and every file it names: data quality, the "
                         "loading condition, what would run (exit 0 only if nothing failed)")
    chk.add_argument("case", help="the case file")
    crit = sub.add_parser("criteria", help="the loss-of-load stability criteria (Table 1.1, with phi_f from [ship] "
                          "openings) of the case's loading condition, without a simulation")
    crit.add_argument("case", help="the case file")
    crit.add_argument("--out", default=None, help="write the report as NetCDF")
    sim = sub.add_parser("simulate", help="run a case file (TOML; see lossofload.io.case for every key)")
    sim.add_argument("case", help="the case file")
    sim.add_argument("--out", default=None, help="result file (NetCDF); overrides [output] file")
    for verb, text in (("sweep", "delay-time sweep (Figs. 4.1, 4.2)"),
                       ("breaking-load", "one run per breaking load of the remaining rope ([study] breaking_loads; "
                                         "elastic or rigid ropes): the tension decides when it fails"),
                       ("map", "crane-configuration map over suspended length and load yaw (Fig. 4.4)"),
                       ("compare", "configurations side by side: coupled roll and phi_max over the delay "
                                   "(Fig. 4.5; hook_lengths and yaws_deg in pairs)"),
                       ("gm-threshold", "phi_max over GM and the capsizing threshold (Fig. 4.8)"),
                       ("monte-carlo", "exceedance probabilities over random failure timings")):
        p = sub.add_parser(verb, help=f"{text}; options in the case file's [study] section")
        p.add_argument("case", help="the case file")
        p.add_argument("--out", default=None, help="result file (NetCDF); overrides [output] file")
        p.add_argument("--results", default=None, metavar="FILE",
                       help=f"keep completed outcomes in FILE (.npz, every {RESULTS_CHUNK} runs; map, compare and "
                            "gm-threshold keep FILE's stem.<part>.npz per sweep); run the same command again "
                            "after an interruption to resume")
    rao_cmd = sub.add_parser("rao", help="response amplitude operators of the free ship from the case's BEM data "
                             "([radiation] file with excitation): a table of heave, roll and pitch, and a figure")
    rao_cmd.add_argument("case", help="the case file")
    rao_cmd.add_argument("--plot", default=None, metavar="FILE", help="write the figure (needs matplotlib)")
    rao_cmd.add_argument("--radiation", choices=("data", "model"), default="data",
                         help="A and B from the BEM data (default) or the fitted radiation model the time domain "
                              "uses")
    fleet = sub.add_parser("fleet", help="a family of ships, each from its hull to its worst-case loss of load "
                           "(docs/fleet.md): the table of phi_max, the allowed roll and the lever-arm roll")
    fleet.add_argument("fleet", help="the fleet file (TOML: [settings] and [[member]] tables)")
    fleet.add_argument("--out", default=None, help="write the fleet's Dataset as NetCDF")
    fleet.add_argument("--store", default=None, metavar="DIR", help="keep each finished ship in DIR (overrides "
                       "[settings] store); a ship found there is not run again")
    fleet.add_argument("--plots", action="store_true", help="also draw phi_max against the allowed roll and the "
                       "lever-arm roll (needs matplotlib; beside --out, else beside the fleet file)")
    parser.add_argument("--debug", action="store_true", help="show the traceback of an error")
    args = parser.parse_args(argv)
    verbs = {"demo": _demo, "simulate": _simulate, "check": _check, "criteria": _criteria, "rao": _rao,
             "fleet": _fleet}
    import warnings

    # a warning is one line on stderr, like an error, not Python's file and line (--debug keeps them)
    formatwarning = warnings.formatwarning
    if not args.debug:
        warnings.formatwarning = _warning_line
    try:
        return verbs.get(args.command, _study)(args)
    except Exception as exc:
        if args.debug:
            raise
        code, text = _error(exc)
        print(f"lossofload: error: {text}", file=sys.stderr)
        return code
    except KeyboardInterrupt:
        results = getattr(args, "results", None)
        resume = f"; the completed outcomes are in {results}: run the same command to resume" if results else ""
        if args.command == "fleet":
            resume = "; the finished ships are in the store: run the same command to go on"
        print(f"lossofload: interrupted{resume}", file=sys.stderr)
        return 130
    finally:
        warnings.formatwarning = formatwarning


def _warning_line(message, category, filename, lineno, line=None) -> str:
    """A warning as the command prints it: one line with its kind."""
    text = " ".join(str(message).split())
    return f"lossofload: warning ({category.__name__}): {text}\n"


def _error(exc: Exception) -> tuple[int, str]:
    """Exit code and one-line message of an error: 2 for an input that can never work,
    1 for a run that could not go on (or a fault of lossofload's own: say so)."""
    text = " ".join(str(exc).split()) or type(exc).__name__
    if isinstance(exc, (ValueError, OSError)):  # InputError and CaseError are ValueErrors
        if isinstance(exc, OSError) and exc.filename is not None:
            text = f"{exc.filename}: {exc.strerror}"
        return 2, text
    if isinstance(exc, MemoryError):
        return 2, "not enough memory for this input: use fewer delays, samples or a shorter run"
    if isinstance(exc, LossOfLoadError):
        return 1, text
    return 1, (f"{type(exc).__name__}: {text} (a fault of lossofload, not of the input: please report it with "
               "the output of --debug)")


def _writable(path) -> Path:
    """An output path whose folder exists (created if missing) and is writable, checked
    before any computation, so that no result is lost at the end."""
    from ._validate import writable_file
    from .errors import InputError

    path = Path(path)
    if not path.is_dir():
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InputError(f"output folder {path.parent} cannot be created: {exc.strerror}") from None
    return writable_file("output", path, "choose another --out")


if __name__ == "__main__":
    sys.exit(main())
