"""End-to-end timing of lossofload.simulate, and lol-core against the NumPy reference
of the dissertation's formulation, side by side in one run.

    python benches/bench_simulate.py

Prints the wall time of a 40 s simulation at dt = 0.01 s (median of repeats), the
time per simulated second, the per-step time of lol-core and of the NumPy reference
on the same coupled motion, and their ratio, with a correctness check beside each
timing. Not part of the test gate: the machine is shared and noisy.
"""
from __future__ import annotations

import sys
from pathlib import Path

import lossofload as lol
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import timed  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import cases  # noqa: E402
from reference_dissertation import DissertationModel  # noqa: E402


def main() -> None:
    lift = cases.dissertation_lift()
    duration, dt = 40.0, 0.01
    t_sim, res = timed(lambda: lol.simulate(lift, delay=cases.DELAY, duration=duration, dt=dt), 21)
    e = res.total_energy.values
    print(f"simulate, 40 s at dt = 0.01 s (4000 RK4 steps, output every step): {t_sim * 1e3:.2f} ms "
          f"= {t_sim / duration * 1e3:.3f} ms per simulated second "
          f"[check: energy drift {np.abs(e - e[0]).max() / abs(e[0]):.1e}]")

    delays = np.linspace(0.0, 10.0, 64)
    t_many, many = timed(lambda: lol.simulate_many(lift, delays, duration=duration, dt=dt, output_every=10), 3)
    print(f"simulate_many, 64 delays x 40 s: {t_many:.3f} s = {t_many / 64 * 1e3:.2f} ms per run "
          f"[check: {int(np.isfinite(many.ship_attitude).all())} all finite]")

    # lol-core vs the NumPy reference on the same coupled motion (no failure)
    n_ref = 100
    seed = lol.SeedState(np.r_[0, 0, 0.1, 0.05, 0.01, 0, 0.1, -0.1, 0.1, np.arctan2(6.32, 2.92), 0.1], np.zeros(11))
    ref_model = DissertationModel.from_lift(lift)
    t_ref, ref = timed(lambda: ref_model.simulate(seed.y, seed.ydot, dt, n_ref), 3)
    n_core = 4000
    t_core, ours = timed(lambda: lol.simulate(lift, delay=None, duration=n_core * dt, dt=dt, initial=seed), 21)
    err = np.abs(ours.generalized_coordinates.values[: n_ref + 1] - ref[:, :11]).max()
    per_ref, per_core = t_ref / n_ref, t_core / n_core
    print(f"coupled RK4 step: lol-core {per_core * 1e6:.2f} us (through simulate, with output), "
          f"NumPy reference {per_ref * 1e3:.2f} ms; ratio {per_ref / per_core:,.0f}x "
          f"[check: max coordinate difference over {n_ref} steps {err:.1e}]")


if __name__ == "__main__":
    main()
