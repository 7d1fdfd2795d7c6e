"""Studies at scale (issue 6), side by side in one run:

(a) one demo run, 60 s at dt = 0.01 s;
(b) a 1000-delay sweep with branching and early stopping, with branching only (the
    median of two each), and as independent full runs (simulate_many, outputs every 100th step);
(c) parallel efficiency of the branched sweep on 2 threads (RAYON_NUM_THREADS; best of two);
(d) the same sweep with the convolution radiation baseline (a subset, scaled);
(e) the NumPy reference of the coupled phase (tests/reference_dissertation.py), per step.

    python benches/bench_studies.py [--case demo|test-case] [--delays 1000]

The demo ship (order-14 radiation, table hydrostatics, Ikeda damping) is used when its
data are installed; otherwise the dissertation's test case with linear hydrostatics.
Every timing has a check beside it. Not part of the test gate.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

import lossofload as lol
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import timed  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def make_lift(case: str):
    if case == "demo":
        from lossofload import demo

        return demo.demo_lift(), "demo ship (order-14 radiation, table hydrostatics, Ikeda damping)"
    sys.path.insert(0, str(ROOT / "tests"))
    import cases

    return cases.dissertation_lift().replace(damping=lol.RollDamping(6e8, 2e9)), "test case, linear hydrostatics"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--case", default="auto")
    ap.add_argument("--delays", type=int, default=1000)
    ap.add_argument("--child", default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    case = args.case
    if case == "auto":
        try:
            from lossofload import demo

            demo.demo_lift()
            case = "demo"
        except Exception:
            case = "test-case"
    lift, name = make_lift(case)
    delays = np.linspace(0.0, 30.0, args.delays)
    duration, dt = 60.0, 0.01
    if args.child == "sweep":  # (c): one timing under the caller's RAYON_NUM_THREADS
        t, sw = timed(lambda: lol.sweep_delay(lift, delays, duration, dt), 1)
        print(f"{t} {float(sw.roll_max.sum())!r}")
        return
    print(f"case: {name}; {args.delays} delays in 0..30 s; runs of {duration:g} s at dt = {dt:g} s")
    t_a, res = timed(lambda: lol.simulate(lift, delay=6.6, duration=duration, dt=dt), 5)
    phi_max = np.degrees(float(res.ship_attitude.sel(angle="roll").max()))
    print(f"(a) single run: {t_a * 1e3:.1f} ms [check: phi_max {phi_max:.2f} deg]")
    t_b, fast = timed(lambda: lol.sweep_delay(lift, delays, duration, dt), 2)
    t_b2, full = timed(lambda: lol.sweep_delay(lift, delays, duration, dt, early_stop=False), 2)
    sub = delays[:: max(1, len(delays) // 50)]
    t_b3, many = timed(lambda: lol.simulate_many(lift, sub, duration, dt, output_every=100), 1)
    scale = len(delays) / len(sub)
    same = float(np.abs(fast.roll_max - full.roll_max).max())
    print(f"(b) sweep, branching + early stop: {t_b:.2f} s; branching only: {t_b2:.2f} s; independent runs: "
          f"{t_b3 * scale:.2f} s (scaled from {len(sub)}) "
          f"[check: early stop changes phi_max by {np.degrees(same):.1e} deg]")
    times: dict[str, tuple[float, str]] = {}
    for _ in range(2):  # the best of two, alternating, against the shared machine's noise
        for n in ("1", "2"):
            env = dict(os.environ, RAYON_NUM_THREADS=n)
            out = subprocess.run([sys.executable, __file__, "--case", case, "--delays", str(args.delays), "--child",
                                  "sweep"], env=env, capture_output=True, text=True, check=True).stdout.split()
            if n not in times or float(out[0]) < times[n][0]:
                times[n] = (float(out[0]), out[1])
    eff = times["1"][0] / (2 * times["2"][0])
    print(f"(c) branched sweep: 1 thread {times['1'][0]:.2f} s, 2 threads {times['2'][0]:.2f} s, parallel "
          f"efficiency {eff:.0%} [check: identical sums {times['1'][1] == times['2'][1]}]")
    if lift.radiation is not None and hasattr(lift.radiation, "state_arrays"):
        from lossofload.demo import ship as demo_ship
        from lossofload.radiation.convolution import ConvolutionRadiation

        conv = ConvolutionRadiation.from_hydro(demo_ship.demo_hydrodata(), dt=dt, memory=30.0)
        lift_c = lift.replace(radiation=conv)
        few = delays[:: max(1, len(delays) // 10)]
        t_d, cv = timed(lambda: lol.sweep_delay(lift_c, few, duration, dt, early_stop=False), 1)
        ss = lol.sweep_delay(lift, few, duration, dt, early_stop=False)
        t_d_full = t_d * len(delays) / len(few)
        print(f"(d) convolution sweep: {t_d_full:.1f} s (scaled from {len(few)}), /(b) = {t_d_full / t_b2:.0f}x "
              f"[check: phi_max differs by {np.degrees(float(np.abs(cv.roll_max - ss.roll_max).max())):.3f} deg]")
    else:
        print("(d) convolution: needs a case with radiation (the demo ship)")
    sys.path.insert(0, str(ROOT / "tests"))
    from reference_dissertation import DissertationModel

    seed = lol.SeedState(np.r_[0, 0, 0.1, 0.05, 0.01, 0, 0.1, -0.1, 0.1, np.arctan2(6.32, 2.92), 0.1], np.zeros(11))
    import cases

    ref_lift = cases.dissertation_lift()
    model = DissertationModel.from_lift(ref_lift)
    t_e, ref = timed(lambda: model.simulate(seed.y, seed.ydot, dt, 100), 1)
    t_core, ours = timed(lambda: lol.simulate(ref_lift, None, 40.0, dt, initial=seed), 5)
    err = float(np.abs(ours.generalized_coordinates.values[:101] - ref[:, :11]).max())
    print(f"(e) coupled phase per RK4 step: NumPy reference {t_e / 100 * 1e3:.2f} ms, lol-core "
          f"{t_core / 4000 * 1e6:.2f} us: {t_e / 100 / (t_core / 4000):,.0f}x [check: coordinates agree to {err:.1e}]")


if __name__ == "__main__":
    main()
