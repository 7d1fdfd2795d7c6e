"""Monte Carlo throughput on the demo ship, side by side in one run:

- delay-only: ``lol.monte_carlo(lift, delays, n, ...)`` (one branched delay sweep: the
  coupled phase once, the branches over threads);
- over configurations: the same delays plus ``inputs={"hook_length": ..., "yaw": ...}``
  (each sample its own static start and coupled phase; one lol-core call over threads,
  ``System.sample_configurations``).

    python benches/bench_monte_carlo.py [--n 1000] [--repeat 2] [--duration 60] [--dt 0.01]

Each timing runs in a child process under RAYON_NUM_THREADS=1 and =2 (rayon's pool is
fixed once per process), alternating, ``--repeat`` times; the table shows medians.
Samples per CPU-second use the child's process CPU time (all threads, time.process_time)
around the call; wall time is perf_counter. 2-thread efficiency = T1 / (2 T2) on wall
time. Targets (issue): >= 100 configuration samples per CPU-second, >= 90 % efficiency
on 2 threads. Checks beside the timings: identical outcomes on 1 and 2 threads, and one
configuration sample against the sweep of its own lift. "cores" is CPU/wall of the
child (2.0 at best on 2 threads); "steal" is 1 - CPU/wall of the
1-thread child: CPU the child wanted but did not get (other processes on the machine).
Not part of the test gate: the machine is shared and noisy.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import time
import warnings
from pathlib import Path

import lossofload as lol
import numpy as np
import scipy.stats as st

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import median_of, thread_runs  # noqa: E402

CASES = ("delay", "configuration")


def distributions(lift):
    """The delay distribution (both cases) and the configuration inputs: the suspended
    length uniform within +-3 m of the demo's, the load yaw e0 uniform over 90..270 deg
    (from the inboard crane failing first, the worst case of Section 4.3, through the
    demo's 180 deg to the outboard crane first)."""
    delay = st.uniform(0.0, 10.0)
    inputs = {"hook_length": st.uniform(lift.hook_length - 3.0, 6.0), "yaw": st.uniform(np.pi / 2, np.pi)}
    return delay, inputs


def child(n: int, duration: float, dt: float, seed: int) -> dict:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lift = lol.demo.demo_lift()
    delay, inputs = distributions(lift)
    # warm-up: first calls (system build, thread pool start) are not timed
    lol.monte_carlo(lift, delay, 2, seed, 1.0, dt)
    lol.monte_carlo(lift, delay, 2, seed, 1.0, dt, inputs=inputs)
    out = {"load": os.getloadavg()[0]}
    for case in CASES:
        kw = {"inputs": inputs} if case == "configuration" else {}
        c0, t0 = time.process_time(), time.perf_counter()
        mc = lol.monte_carlo(lift, delay, n, seed, duration, dt, **kw)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        rec = {"wall": wall, "cpu": cpu, "sum": repr(float(mc.roll_max.sum())), "capsized": int(mc.capsized.sum())}
        if case == "configuration":  # check: one sample is the sweep of its own configuration
            from lossofload.studies.configurations import configuration_tips

            k = n // 2
            config = lift.replace(hook_length=float(mc.hook_length[k]),
                                  crane_tips=configuration_tips(lift, float(mc.yaw[k])))
            one = lol.sweep_delay(config, [float(mc.delay[k])], duration, dt)
            rec["check"] = abs(float(one.roll_max[0]) - float(mc.roll_max[k]))
        out[case] = rec
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=1000, help="samples per case")
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--dt", type=float, default=0.01)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(child(args.n, args.duration, args.dt, args.seed)))
        return
    print(f"demo ship; n = {args.n} samples per case, delay ~ U(0, 10) s, runs of {args.duration:g} s at "
          f"dt = {args.dt:g} s; configuration: hook length ~ U(l0 - 3, l0 + 3) m, load yaw ~ U(90, 270) deg; "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.2f} at start")
    runs = thread_runs(__file__, ["--n", str(args.n), "--duration", str(args.duration), "--dt", str(args.dt),
                                  "--seed", str(args.seed)], args.repeat)

    def med(threads, case, key):
        return median_of(runs, threads, case, key)

    print(f"\n{'case':14s} {'threads':>7s} {'wall [s]':>9s} {'CPU [s]':>8s} {'samples/CPU-s':>14s} "
          f"{'samples/wall-s':>15s} {'cores':>6s} {'steal':>6s}")
    summary = {}
    for case in CASES:
        for threads in ("1", "2"):
            wall, cpu = med(threads, case, "wall"), med(threads, case, "cpu")
            steal = max(0.0, 1.0 - med("1", case, "cpu") / med("1", case, "wall")) if threads == "1" else None
            print(f"{case:14s} {threads:>7s} {wall:9.2f} {cpu:8.2f} {args.n / cpu:14.1f} {args.n / wall:15.1f} "
                  f"{cpu / wall:6.2f} {'' if steal is None else f'{steal:6.0%}'}")
        eff = med("1", case, "wall") / (2 * med("2", case, "wall"))
        work = med("1", case, "cpu") / med("2", case, "cpu")
        same = len({r[case]["sum"] for t in runs for r in runs[t]}) == 1
        cores2 = med("2", case, "cpu") / med("2", case, "wall")
        if cores2 < 1.8:
            print(f"{'':14s} (the 2-thread child averaged {cores2:.2f} cores: other processes' load or a serial "
                  "part; CPU(1)/CPU(2) near 1 means the threads add no work)")
        summary[case] = (eff, work, same, args.n / med("1", case, "cpu"), args.n / med("2", case, "cpu"))
        capsized = runs["1"][0][case]["capsized"]
        print(f"{'':14s} 2-thread efficiency T1/(2 T2) {eff:.0%}; CPU(1)/CPU(2) {work:.2f} "
              f"[check: identical outcomes on 1 and 2 threads {same}; {capsized}/{args.n} capsized]")
    check = max(r["configuration"]["check"] for t in runs for r in runs[t])
    print(f"[check: a configuration sample against the sweep of its own lift: |d phi_max| = {check:.1e} rad]")
    print("per-run median of the children's load average: "
          + ", ".join(f"{t} thread(s) {statistics.median(r['load'] for r in runs[t]):.2f}" for t in runs))

    eff, _, _, rate1, rate2 = summary["configuration"]
    print(f"\ntarget >= 100 configuration samples per CPU-second: {rate1:.0f} (1 thread), {rate2:.0f} (2 threads): "
          f"{'met' if min(rate1, rate2) >= 100 else 'NOT met'}")
    print(f"target >= 90 % efficiency on 2 threads (configuration): {eff:.0%}: {'met' if eff >= 0.9 else 'NOT met'}"
          f" (delay-only: {summary['delay'][0]:.0%})")


if __name__ == "__main__":
    main()
