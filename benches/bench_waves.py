"""The step cost of a run in waves: the demo's free step in calm water, with the wave
excitation of 200 components at the mean position (the block-cached sum) and in the
displaced mode (a direct sum at every stage), side by side in one run, alternating, the
median of the repeats. The cylinder's excitation data (tests/data) stand in for the demo
ship's: the cost does not depend on the values, and in beam seas every DOF is active.
Not part of the tests.

    python benches/bench_waves.py [--steps 6000] [--repeat 7]
"""
from __future__ import annotations

import argparse
import statistics
import time
import warnings
from dataclasses import replace
from pathlib import Path

import lossofload as lol
import numpy as np
from lossofload.io.bem import read_capytaine
from lossofload.waves import IrregularWave, Jonswap

DATA = Path(__file__).resolve().parents[1] / "tests" / "data" / "cylinder_excitation.nc"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=6000)
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lift = lol.demo.demo_lift()
        data = read_capytaine(DATA)
    lift = lift.replace(excitation=replace(data, reference_point=np.asarray(lift.ship.cog, float)))
    sea = IrregularWave(Jonswap(2.0, 9.0), heading=np.pi / 2, n_components=200, omega_range=(0.3, 2.0))
    # the free phase from the start: the second failure at t = 0
    cases = {"calm": {}, "waves, mean position": {"waves": sea},
             "waves, displaced": {"waves": sea, "wave_phase": "displaced"}}
    times: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(args.repeat):
        for name, kw in cases.items():
            sim = lol.Simulator(lift, 0.01, delay=0.0, **kw)
            sim.step(1)
            t0 = time.perf_counter()
            sim.step(args.steps)
            times[name].append((time.perf_counter() - t0) / args.steps)
    calm = statistics.median(times["calm"])
    print(f"demo free step, {args.steps} steps, median of {args.repeat}, 200 components:")
    for name, t in times.items():
        m = statistics.median(t)
        print(f"  {name:22s} {m * 1e6:7.3f} us/step  {m / calm:5.2f}x calm")


if __name__ == "__main__":
    main()
