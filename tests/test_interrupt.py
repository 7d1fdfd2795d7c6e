"""Ctrl-C: SIGINT stops a long lol-core call (the core looks for a
stop request every 1024 steps of every run) and raises KeyboardInterrupt; the CLI keeps
the completed outcomes in its results file, and the resumed sweep is bit for bit the
uninterrupted one. The latency is measured in benches/bench_interrupt.py."""
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
import test_case_file
import xarray as xr
from lossofload.cli import main

pytestmark = [pytest.mark.skipif(os.name != "posix", reason="SIGINT to a child process"), pytest.mark.slow,
              pytest.mark.subprocess]

LONG_SWEEP = textwrap.dedent("""
    import time, warnings
    warnings.simplefilter("ignore")
    import numpy as np, lossofload as lol
    lift = lol.demo.demo_lift()
    print("ready", flush=True)
    t0 = time.perf_counter()
    try:
        lol.sweep_delay(lift, np.linspace(0.0, 30.0, 40000), 60.0, 0.01, early_stop=False)
        print("finished", flush=True)
    except KeyboardInterrupt:
        print(f"interrupted after {time.perf_counter() - t0:.2f} s", flush=True)
""")


def _default_sigint():
    # a shell starts background jobs with SIGINT ignored, and Python keeps an ignored
    # SIGINT ignored: tests run as `.ci/run &` would then never see the interrupt
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _child(code_or_args, **kw):
    args = [sys.executable, "-c", code_or_args] if isinstance(code_or_args, str) else code_or_args
    return subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_default_sigint, **kw)


def test_sigint_stops_a_single_call_sweep():
    # 40,000 delays of the demo take minutes; the interrupt comes one second into it
    child = _child(LONG_SWEEP)
    assert child.stdout.readline().strip() == "ready"
    time.sleep(1.0)
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=60)
    assert "interrupted after" in out, (out, err)
    assert float(out.split("after")[1].split()[0]) < 30.0  # far from the minutes of the whole sweep


def test_sigint_mid_sweep_then_resume_is_bit_identical(tmp_path):
    text = test_case_file.CASE.replace("duration = 10.0", "duration = 20.0") + \
        "\n[study]\ndelay_range = [0.0, 15.0, 0.005]\n"
    case = tmp_path / "case.toml"
    case.write_text(text)
    results = tmp_path / "sweep.npz"
    child = _child([sys.executable, "-m", "lossofload.cli", "sweep", str(case), "--results", str(results),
                    "--out", str(tmp_path / "part.nc")])
    deadline = time.time() + 120
    while not results.exists() and child.poll() is None and time.time() < deadline:
        time.sleep(0.02)
    assert child.poll() is None, "the sweep ended before it could be interrupted"
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=60)
    assert child.returncode == 130, (out, err)
    assert f"the completed outcomes are in {results}" in err and "Traceback" not in err
    with np.load(results) as saved:
        done = saved["done"]
    assert 0 < done.sum() < done.size  # stopped mid-sweep, something kept
    assert main(["sweep", str(case), "--results", str(results), "--out", str(tmp_path / "resumed.nc")]) == 0
    assert main(["sweep", str(case), "--out", str(tmp_path / "whole.nc")]) == 0
    with xr.open_dataset(tmp_path / "resumed.nc") as a, xr.open_dataset(tmp_path / "whole.nc") as b:
        for name in ("roll_max", "time_of_roll_max", "peak_rope_tension", "end_time"):
            np.testing.assert_array_equal(a[name].values, b[name].values)
