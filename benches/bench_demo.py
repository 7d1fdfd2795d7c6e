"""Whole-process time of `lossofload demo` (issue 13, item 3: at most 1.5 s) and of its
parts, side by side with the slower ways.

    python benches/bench_demo.py [--repeat 5]

Each row is the median wall time of ``--repeat`` fresh processes (the machine is shared
and noisy; not part of the test gate):

* the whole command: ``lossofload demo`` as found on PATH (what the user types; a
  pyenv shim adds its own start-up), and ``python -m lossofload.cli demo``; with the
  table in the user cache and with an empty one (cold: the spline node derivatives
  computed and written); with ``--plots`` (the four figures, matplotlib);
* the same in an environment without Dask, distributed and Pint, as ``pip install
  ".[plot]"`` installs it (they are hidden from the process: ``sys.modules[name] =
  None``): with them installed, xarray imports dask.array at the first Variable, Pint
  at the first index and dask.distributed in every ``to_netcdf``;
* ``lossofload --help`` and ``import lossofload``;
* the parts, in one process each: the libraries (NumPy, xarray and its first Dataset),
  lossofload's modules, the set-up (demo_condition), the three simulations, writing
  demo.nc (lossofload's NetCDF3 writer, as the demo; beside it SciPy's, with its
  import, and NetCDF4 by h5netcdf when installed, as lossofload.io.netcdf chooses) and
  the figures.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

HIDE_EXTRAS = "import sys\nfor _m in ('dask', 'distributed', 'pint'):\n    sys.modules[_m] = None\n"

PARTS = """
import json, sys, time
t = time.perf_counter
marks = [("start", t())]
import numpy as np
marks.append(("import numpy", t()))
import xarray as xr
xr.Dataset({"a": ("x", np.zeros(3))}, coords={"x": np.arange(3.0)})
marks.append(("import xarray, its first Dataset", t()))
import lossofload as lol
from lossofload import demo
from lossofload.io.netcdf import to_netcdf
from lossofload.plot.results import energy_split
import lossofload.model.simulation, lossofload.demo.ship, lossofload.stability.criteria
marks.append(("import lossofload's modules", t()))
lc = demo.demo_condition()
marks.append(("set-up: demo_condition (table, radiation, condition)", t()))
from concurrent.futures import ThreadPoolExecutor
with ThreadPoolExecutor(1) as pool:  # as the demo: the elastic runs in a second thread
    elastic = pool.submit(lambda: [lol.simulate(demo.demo_elastic_lift(b), delay=6.6, duration=60.0, dt=0.01)
                                   for b in (None, demo.ROPE_BREAKING_LOAD)])
    res = lol.simulate(lc.lift, delay=6.6, duration=60.0, dt=0.01)
    elastic.result()
energy_split(res)
marks.append(("3 simulations of 60 s (rigid; 2 elastic in a second thread)", t()))
to_netcdf(res, OUT + "/demo.nc", engine="netcdf3")
marks.append(("write demo.nc (NetCDF3, lossofload's writer, as the demo)", t()))
to_netcdf(res, OUT + "/demo3.nc", engine="scipy")
marks.append(("  beside it: NetCDF3 by SciPy's writer, its import included", t()))
to_netcdf(res, OUT + "/demo4.nc")
marks.append(("  beside it: NetCDF4 by the default writer (h5netcdf here)", t()))
if PLOTS:
    from lossofload.plot.results import plot_energies, plot_roll, plot_rope_tension
    plot_roll(res, OUT + "/roll.png"); plot_rope_tension(res, OUT + "/rope_tension.png")
    plot_energies(res, OUT + "/energies.png")
    lc.report.with_phi_max(0.7).plot().figure.savefig(OUT + "/lever_arms.png", dpi=120)
    marks.append(("--plots: the four figures", t()))
print(json.dumps([(name, b - a) for (_, a), (name, b) in zip(marks, marks[1:])]))
"""


def _env(cache: str, extras: bool) -> dict:
    env = dict(os.environ, LOSSOFLOAD_CACHE_DIR=cache)
    if not extras:
        # a sitecustomize that hides the optional packages, ahead of the inherited path
        hide = Path(cache).parent / "hide_extras"
        hide.mkdir(exist_ok=True)
        (hide / "sitecustomize.py").write_text(HIDE_EXTRAS)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (str(hide), env.get("PYTHONPATH", "")) if p)
    return env


def _wall(cmd: list[str], env: dict, repeat: int, before=None) -> float:
    times = []
    for _ in range(repeat):
        if before is not None:
            before()
        t0 = time.perf_counter()
        subprocess.run(cmd, env=env, check=True, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--baseline", metavar="PYTHONPATH", help="the python/ folder of an older checkout (e.g. "
                    "`git archive 4f8bc1e python | tar -x -C /tmp/base` and its _core*.so copied in): its "
                    "`python -m lossofload.cli demo` is timed beside this one")
    opts = ap.parse_args()
    n = opts.repeat
    work = Path(tempfile.mkdtemp(prefix="bench-demo-"))
    out, cache = str(work / "out"), str(work / "cache")
    py = [sys.executable, "-m", "lossofload.cli"]
    exe = shutil.which("lossofload")

    def cold():
        shutil.rmtree(cache, ignore_errors=True)

    rows = []
    for extras, label in ((True, "as installed here (Dask, Pint present)"), (False, "without Dask, distributed, Pint")):
        env = _env(cache, extras)
        subprocess.run(py + ["demo", "--out", out], env=env, check=True, stdout=subprocess.DEVNULL)  # warm cache
        if exe:
            rows.append((label, f"`{Path(exe).name} demo` (PATH: {exe})", _wall([exe, "demo", "--out", out], env, n)))
        rows.append((label, "`python -m lossofload.cli demo`", _wall(py + ["demo", "--out", out], env, n)))
        rows.append((label, "... --plots (the four figures)", _wall(py + ["demo", "--out", out, "--plots"], env, n)))
        rows.append((label, "... cold user cache (table spline computed, 19 MB written)",
                     _wall(py + ["demo", "--out", out], env, n, before=cold)))
        rows.append((label, "`python -m lossofload.cli --help`", _wall(py + ["--help"], env, n)))
        rows.append((label, "`python -c 'import lossofload'`", _wall([sys.executable, "-c", "import lossofload"],
                                                                     env, n)))
    if opts.baseline:
        env = dict(os.environ, PYTHONPATH=opts.baseline, LOSSOFLOAD_CACHE_DIR=cache)
        rows.append(("baseline " + opts.baseline, "`python -m lossofload.cli demo` (figures always drawn)",
                     _wall(py + ["demo", "--out", out], env, n)))
    print(f"lossofload demo, whole process, median of {n} (2-core shared machine):")
    for label, what, seconds in rows:
        print(f"  {label:40s} {what:62s} {seconds:6.2f} s")

    for extras, plots in ((True, False), (False, False), (True, True)):
        env = _env(cache, extras)
        code = textwrap.dedent(f"OUT = {out!r}\nPLOTS = {plots}\n") + PARTS
        runs = [json.loads(subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True,
                                          text=True).stdout.splitlines()[-1]) for _ in range(n)]
        print(f"parts, one process each, median of {n}: {'with' if extras else 'without'} Dask/Pint"
              f"{', --plots' if plots else ''}")
        for i, (name, _) in enumerate(runs[0]):
            print(f"  {name:58s} {statistics.median(r[i][1] for r in runs):6.3f} s")
        total = statistics.median(sum(s for name, s in r if not name.startswith("  ")) for r in runs)
        print(f"  {'total after the interpreter started (without the beside rows)':58s} {total:6.3f} s")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
