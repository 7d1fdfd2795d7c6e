"""Monte Carlo throughput in exposed waters on the demo ship, beside the calm Monte Carlo:

- exposed: ``lol.monte_carlo(lift, delays, n, ..., waves=sea, wind=wind,
  first_failure_distribution=U(30, 60 s), duration=None, duration_after_failure=60)``:
  every sample its own realisation of a beam JONSWAP (Hs 1.5 m, Tp 8 s, 200 components
  within the demo excitation data's band) and of the NPD gusts of a 15 m/s beam wind,
  the demo's cross-flow drag (``lossofload.demo.demo_drag``), its first failure uniform
  over 30-60 s (the two-rope phase before it) and 60 s after it (about 105 s simulated
  per sample): per chunk of samples, Python builds their forces (``IrregularWave.with_seed``,
  ``model/sea.py``'s coefficients, the gust series), then lol-core runs the chunk
  (``System.sample_forces``, over rayon's threads);
- sea: the same sea alone, the first failure at t = 0, 105 s per sample (the case
  benches/monte_carlo_sea.md measured before the exposed-waters Monte Carlo);
- calm: the delays in calm water without the early stop over 105 s (the same simulated
  time per sample: the fair baseline), and with it (the calm study as it runs by default).

    python benches/bench_monte_carlo_sea.py [--n 256] [--repeat 2] [--after 60] [--dt 0.01]

Each timing runs in a child process under RAYON_NUM_THREADS=1 and =2 (rayon's pool is
fixed once per process), alternating, ``--repeat`` times; the table shows medians.
Samples per CPU-second use the child's process CPU time (all threads,
time.process_time) around the call; wall time is perf_counter. 2-thread efficiency =
T1 / (2 T2) on wall time. The build cost per sample is timed apart (one thread, no
run). Targets (task): >= 50 sea samples per CPU-second, >= 90 % efficiency on 2
threads. Checks: identical outcomes on 1 and 2 threads. Not part of the test gate: the
machine is shared and noisy.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import time
import warnings
from pathlib import Path

import lossofload as lol
import lossofload.demo.ship
import numpy as np
import scipy.stats as st

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import median_of, thread_runs  # noqa: E402

CASES = ("exposed", "sea", "calm, no early stop", "calm")


def _lift_sea_wind():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lift = lol.demo.demo_lift()
        data = lol.demo.ship.demo_excitation()
    lift = lift.replace(excitation=data, drag=lol.demo.demo_drag())
    sea = lol.IrregularWave(lol.Jonswap(1.5, 8.0), heading=-math.pi / 2, omega_range=(data.omega[0], data.omega[-1]),
                            gravity=data.g)
    return lift, sea, lol.demo.demo_wind(lift, 15.0, gust="npd")


def child(n: int, after: float, dt: float, seed: int) -> dict:
    from lossofload.studies.monte_carlo import _sample_force_models

    lift, sea, wind = _lift_sea_wind()
    delay, first = st.uniform(0.0, 10.0), st.uniform(30.0, 30.0)
    calm_duration = 45.0 + after  # the sea samples' mean length
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # warm-up: first calls (system build, barrier, thread pool start) are not timed
        lol.monte_carlo(lift, delay, 2, seed, None, dt, waves=sea, wind=wind, first_failure_distribution=first,
                        duration_after_failure=1.0)
        lol.monte_carlo(lift, delay, 2, seed, 1.0, dt)
        out = {"load": os.getloadavg()[0]}
        c0 = time.process_time()
        _sample_force_models(lift, sea, wind, "mean", 64, np.arange(64), np.arange(64))
        out["build_ms"] = (time.process_time() - c0) / 64 * 1e3
        for case in CASES:
            if case == "exposed":
                kw = {"waves": sea, "wind": wind, "first_failure_distribution": first, "duration_after_failure": after}
                duration = None
            elif case == "sea":
                kw, duration = {"waves": sea}, calm_duration
            else:
                kw, duration = {"early_stop": case == "calm"}, calm_duration
            c0, t0 = time.process_time(), time.perf_counter()
            mc = lol.monte_carlo(lift, delay, n, seed, duration, dt, **kw)
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            out[case] = {"wall": wall, "cpu": cpu, "sum": repr(float(mc.roll_max.sum())),
                         "capsized": int(mc.capsized.sum()), "load": os.getloadavg()[0]}
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=256, help="samples per case")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--after", type=float, default=60.0, help="seconds simulated after the first failure")
    ap.add_argument("--dt", type=float, default=0.01)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(child(args.n, args.after, args.dt, args.seed)))
        return
    print(f"demo ship; n = {args.n} samples per case, delay ~ U(0, 10) s; sea: beam JONSWAP Hs 1.5 m, Tp 8 s, 200 "
          f"components, wind 15 m/s beam with NPD gusts, the demo's cross-flow drag, the first failure ~ U(30, 60) s "
          f"and {args.after:g} s after it; calm: {45 + args.after:g} s from the start; dt = {args.dt:g} s; "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at start")
    runs = thread_runs(__file__, ["--n", str(args.n), "--after", str(args.after), "--dt", str(args.dt),
                                  "--seed", str(args.seed)], args.repeat)

    def med(threads, case, key):
        return median_of(runs, threads, case, key)

    print(f"\n{'case':20s} {'threads':>7s} {'wall [s]':>9s} {'CPU [s]':>8s} {'samples/CPU-s':>14s} "
          f"{'samples/wall-s':>15s} {'cores':>6s}")
    summary = {}
    for case in CASES:
        for threads in ("1", "2"):
            wall, cpu = med(threads, case, "wall"), med(threads, case, "cpu")
            print(f"{case:20s} {threads:>7s} {wall:9.2f} {cpu:8.2f} {args.n / cpu:14.1f} {args.n / wall:15.1f} "
                  f"{cpu / wall:6.2f}")
        eff = med("1", case, "wall") / (2 * med("2", case, "wall"))
        same = len({r[case]["sum"] for t in runs for r in runs[t]}) == 1
        summary[case] = (eff, args.n / med("1", case, "cpu"), args.n / med("2", case, "cpu"))
        print(f"{'':20s} 2-thread efficiency T1/(2 T2) {eff:.0%} [check: identical outcomes on 1 and 2 threads "
              f"{same}; {runs['1'][0][case]['capsized']}/{args.n} capsized]")
    build = statistics.median(r["build_ms"] for t in runs for r in runs[t])
    print(f"building one sample's forces (Python: 200 wave components, the gust series): {build:.2f} ms CPU")
    print("per-run median of the children's load average: "
          + ", ".join(f"{t} thread(s) {statistics.median(r['load'] for r in runs[t]):.2f}" for t in runs))
    for case in ("exposed", "sea"):
        eff, rate1, rate2 = summary[case]
        print(f"\n{case}: target >= 50 samples per CPU-second: {rate1:.0f} (1 thread), {rate2:.0f} (2 threads): "
              f"{'met' if min(rate1, rate2) >= 50 else 'NOT met'}; target >= 90 % efficiency on 2 threads: "
              f"{eff:.0%}: {'met' if eff >= 0.9 else 'NOT met'}")


if __name__ == "__main__":
    main()
