"""Monte Carlo throughput in waves on the demo ship, beside the calm Monte Carlo:

- sea: ``lol.monte_carlo(lift, delays, n, ..., waves=sea)``, every sample its own
  realisation of a beam JONSWAP (Hs 1.5 m, Tp 8 s, 200 components within the demo
  excitation data's band): per chunk of samples, Python builds their wave forces
  (``IrregularWave.with_seed`` and ``model/sea.py``'s coefficients) while lol-core runs
  the chunk before (``System.sample_forces``, over rayon's threads);
- calm: the same delays in calm water without the early stop (the same simulated time
  per sample: the fair baseline), and with it (the calm study as it runs by default).

    python benches/bench_monte_carlo_sea.py [--n 256] [--repeat 2] [--duration 105] [--dt 0.01]

Each timing runs in a child process under RAYON_NUM_THREADS=1 and =2 (rayon's pool is
fixed once per process), alternating, ``--repeat`` times; the table shows medians.
Samples per CPU-second use the child's process CPU time (all threads,
time.process_time) around the call; wall time is perf_counter. 2-thread efficiency =
T1 / (2 T2) on wall time. In waves the Python thread that builds the next chunk's
forces runs beside lol-core's, so even "1 thread" uses up to two cores (cores column).
The build cost per sample is timed apart (one thread, no run). Targets (task): >= 50
sea samples per CPU-second, >= 90 % efficiency on 2 threads. Checks: identical
outcomes on 1 and 2 threads. Not part of the test gate: the machine is shared and noisy.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import subprocess
import sys
import time
import warnings

import lossofload as lol
import lossofload.demo.ship
import numpy as np
import scipy.stats as st

CASES = ("sea", "calm, no early stop", "calm")


def _lift_and_sea():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lift = lol.demo.demo_lift()
        data = lol.demo.ship.demo_excitation()
    lift = lift.replace(excitation=data)
    sea = lol.IrregularWave(lol.Jonswap(1.5, 8.0), heading=-math.pi / 2, omega_range=(data.omega[0], data.omega[-1]),
                            gravity=data.g)
    return lift, sea


def child(n: int, duration: float, dt: float, seed: int) -> dict:
    from lossofload.studies.monte_carlo import _sea_forces

    lift, sea = _lift_and_sea()
    delay = st.uniform(0.0, 10.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        # warm-up: first calls (system build, barrier, thread pool start) are not timed
        lol.monte_carlo(lift, delay, 2, seed, 1.0, dt, waves=sea)
        lol.monte_carlo(lift, delay, 2, seed, 1.0, dt)
        out = {"load": os.getloadavg()[0]}
        c0 = time.process_time()
        _sea_forces(lift, sea, "mean", np.arange(64))
        out["build_ms"] = (time.process_time() - c0) / 64 * 1e3
        for case in CASES:
            kw = {"waves": sea} if case == "sea" else {"early_stop": case == "calm"}
            c0, t0 = time.process_time(), time.perf_counter()
            mc = lol.monte_carlo(lift, delay, n, seed, duration, dt, **kw)
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            out[case] = {"wall": wall, "cpu": cpu, "sum": repr(float(mc.roll_max.sum())),
                         "capsized": int(mc.capsized.sum())}
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=256, help="samples per case")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--duration", type=float, default=105.0)
    ap.add_argument("--dt", type=float, default=0.01)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(child(args.n, args.duration, args.dt, args.seed)))
        return
    print(f"demo ship; n = {args.n} samples per case, delay ~ U(0, 10) s, the first failure at t = 0, runs of "
          f"{args.duration:g} s at dt = {args.dt:g} s; sea: beam JONSWAP Hs 1.5 m, Tp 8 s, 200 components; "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at start")
    runs: dict[str, list[dict]] = {"1": [], "2": []}
    for _ in range(args.repeat):
        for threads in ("1", "2"):
            env = dict(os.environ, RAYON_NUM_THREADS=threads)
            cmd = [sys.executable, __file__, "--child", "--n", str(args.n), "--duration", str(args.duration),
                   "--dt", str(args.dt), "--seed", str(args.seed)]
            res = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
            runs[threads].append(json.loads(res.stdout.strip().splitlines()[-1]))

    def med(threads, case, key):
        return statistics.median(r[case][key] for r in runs[threads])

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
    print(f"building one sample's wave force (Python, 200 components): {build:.1f} ms CPU")
    print("per-run median of the children's load average: "
          + ", ".join(f"{t} thread(s) {statistics.median(r['load'] for r in runs[t]):.2f}" for t in runs))
    eff, rate1, rate2 = summary["sea"]
    print(f"\ntarget >= 50 sea samples per CPU-second: {rate1:.0f} (1 thread), {rate2:.0f} (2 threads): "
          f"{'met' if min(rate1, rate2) >= 50 else 'NOT met'}")
    print(f"target >= 90 % efficiency on 2 threads (sea): {eff:.0%}: {'met' if eff >= 0.9 else 'NOT met'}")


if __name__ == "__main__":
    main()
