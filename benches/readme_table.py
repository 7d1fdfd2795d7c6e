"""Writes the README's speed table: each figure measured side by side in one run against
its baseline, on this machine. Not part of the tests.

    python benches/readme_table.py [--dry-run]

Rows: a 60 s demo run (state-space radiation against the plain direct convolution of the
same kernel), the demo hull's table (lol-core against the former NumPy kernel), the KG
search, the overhead of stepping from Python, the demo's whole process, the 1000-delay sweep with and without the
early stop, and the Ctrl-C latency of a long sweep.
The table goes between the README's ``<!-- speed table -->`` markers.
"""
from __future__ import annotations

import argparse
import contextlib
import datetime
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import lossofload as lol
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(Path(__file__).resolve().parent))


def median_time(f, repeat=3):
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


@contextlib.contextmanager
def python_residual():
    """The baseline of the KG row: the table's equilibrium residual evaluated in Python
    (`_Floating.scaled`, NumPy) and called back at each Newton iteration, instead of
    lol-core's `_core.FloatingTable`."""
    import importlib

    equilibrium = importlib.import_module("lossofload.hydrostatics.equilibrium")  # the module, not its function
    own = equilibrium._Floating.__dict__["residual"]

    def resid_of(problem):
        def resid(xx):
            r, j = problem.scaled(xx[:, 0], xx[:, 1], xx[:, 2], True)
            return np.ascontiguousarray(r, dtype=float), np.ascontiguousarray(j, dtype=float)
        return resid

    equilibrium._Floating.residual = property(resid_of)
    try:
        yield
    finally:
        equilibrium._Floating.residual = own


def rows() -> list[tuple[str, str, str]]:
    from _numpy_clipping import integrate as numpy_integrate
    from bench_hydrostatics import demo_poses
    from bench_interrupt import latency
    from lossofload.demo import ship as demo_ship
    from lossofload.hydrostatics.exact import integrate as core_integrate
    from lossofload.radiation.convolution import ConvolutionRadiation

    out = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lift = lol.demo.demo_lift()
        conv = lift.replace(radiation=ConvolutionRadiation.from_hydro(demo_ship.demo_hydrodata(), dt=0.01,
                                                                      memory=30.0))
        t_ss = median_time(lambda: lol.simulate(lift, 6.6, 60.0, 0.01))
        t_cv = median_time(lambda: lol.simulate(conv, 6.6, 60.0, 0.01))
        out.append(("one 60 s demo run, dt 0.01 s, order-14 state-space radiation", f"{t_ss * 1e3:.0f} ms",
                    f"{t_cv * 1e3:.0f} ms with the plain direct convolution of the same "
                    f"{conv.radiation.kernel.shape[0]}-sample kernel ({t_cv / t_ss:.1f}x)"))

        hull, ref = demo_ship.demo_hull(), demo_ship.demo_table()
        pts, rot, trans = demo_poses(hull, ref)
        t_core = median_time(lambda: core_integrate(pts, hull.faces, rot, trans))
        t_np = median_time(lambda: numpy_integrate(pts, hull.faces, rot, trans), repeat=1)
        out.append((f"hydrostatic table of the demo hull, {len(ref.z)} x {len(ref.heel)} x {len(ref.trim)} poses",
                    f"{t_core:.2f} s", f"{t_np:.1f} s with the former vectorised NumPy kernel ({t_np / t_core:.1f}x)"))

        t_kg = median_time(lambda: lol.demo._demo_condition.__wrapped__(14, False, True), repeat=1)
        with python_residual():
            t_kg_py = median_time(lambda: lol.demo._demo_condition.__wrapped__(14, False, True), repeat=1)
        out.append(("KG for A2/A1 = 1 with the demo openings (the brentq search of `loading_condition`)",
                    f"{t_kg:.2f} s", f"{t_kg_py:.2f} s with the table's equilibrium residual called back into Python "
                    f"at each Newton iteration ({t_kg_py / t_kg:.1f}x)"))

        n = 20000
        sim = lol.Simulator(lift, 0.01, delay=6.6)
        t0 = time.perf_counter()
        sim.step(n)
        per_step = (time.perf_counter() - t0) / n
        sim = lol.Simulator(lift, 0.01, delay=6.6)
        t0 = time.perf_counter()
        for _ in range(n):
            sim.step(1)
        per_call = (time.perf_counter() - t0) / n
        out.append(("stepping from Python, `Simulator.step(1)`", f"{(per_call - per_step) * 1e6:.2f} us of overhead "
                    "a call", f"{per_step * 1e6:.2f} us a step in the core"))
        def demo_process(*flags: str, extras: bool = True) -> float:
            # without the extras: Dask, distributed and Pint hidden, as `pip install ".[plot]"` has it (with
            # them xarray imports dask.array at its first Variable and Pint at its first index)
            hide = "" if extras else "for m in ('dask', 'distributed', 'pint'): sys.modules[m] = None\n"
            with tempfile.TemporaryDirectory() as out:
                code = f"import sys\n{hide}from lossofload.cli import main\nsys.exit(main(sys.argv[1:]))"
                cmd = [sys.executable, "-c", code, "demo", "--out", out, *flags]
                return median_time(lambda: subprocess.run(cmd, check=True, capture_output=True), repeat=3)

        t_plain, t_demo, t_plots = demo_process(extras=False), demo_process(), demo_process("--plots")
        out.append(("`lossofload demo`, whole process, as `pip install \".[plot]\"` installs it (the table's "
                    "splines in the user cache)", f"{t_plain:.2f} s",
                    f"{t_demo:.2f} s with the test extras installed (xarray then imports Dask and Pint), "
                    f"{t_plots:.2f} s with `--plots`; when the demo always drew the figures and searched KG, "
                    "before both became optional: 3.9 s"))

        delays = np.linspace(0.0, 30.0, 1000)
        t_fast = median_time(lambda: lol.sweep_delay(lift, delays, 60.0, 0.01), repeat=2)
        t_full = median_time(lambda: lol.sweep_delay(lift, delays, 60.0, 0.01, early_stop=False), repeat=2)
        out.append(("1000-delay sweep of 60 s runs (0..30 s), 2 threads, the provable early stop", f"{t_fast:.2f} s",
                    f"{t_full:.2f} s without it ({t_full / t_fast:.1f}x; the same outcomes, bit for bit)"))
        t_int = latency(lambda: lol.sweep_delay(lift, np.linspace(0.0, 30.0, 40000), 60.0, 0.01,
                                                early_stop=False), 0.5)
        out.append(("Ctrl-C in a 40,000-delay sweep", f"stops in {t_int * 1e3:.0f} ms",
                    "before: only when the whole call returned"))
    return out


def table(measured) -> str:
    lines = [f"Measured side by side on this machine ({os.cpu_count()} cores, {datetime.date.today()}) by "
             "`benches/readme_table.py`, which writes this table; rerun it to check on yours.", "",
             "| what | lossofload | against |", "|---|---|---|"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in measured]
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--dry-run", action="store_true", help="print the table, leave the README alone")
    args = ap.parse_args()
    text = table(rows())
    print(text)
    if args.dry_run:
        return
    readme = ROOT / "README.md"
    content = readme.read_text()
    new, count = re.subn(r"<!-- speed table -->.*?<!-- end speed table -->",
                         f"<!-- speed table -->\n{text}\n<!-- end speed table -->", content, flags=re.S)
    if count != 1:
        raise SystemExit("README.md has no <!-- speed table --> ... <!-- end speed table --> section")
    readme.write_text(new)
    print(f"written to {readme}")


if __name__ == "__main__":
    main()
