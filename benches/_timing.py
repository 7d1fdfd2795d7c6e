"""Timing helper of the benchmark scripts: the median wall time of repeated calls."""
from __future__ import annotations

import statistics
import time


def timed(f, repeat=3):
    """(median seconds, last result) of ``repeat`` calls of ``f()``."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def thread_runs(script: str, child_args: list[str], repeat: int) -> dict[str, list[dict]]:
    """The JSON line a ``script --child`` process prints (its last line), from ``repeat``
    processes each under ``RAYON_NUM_THREADS`` = 1 and 2, alternating: {"1": [...], "2": [...]}."""
    import json
    import os
    import subprocess
    import sys

    runs: dict[str, list[dict]] = {"1": [], "2": []}
    for _ in range(repeat):
        for threads in ("1", "2"):
            env = dict(os.environ, RAYON_NUM_THREADS=threads)
            res = subprocess.run([sys.executable, script, "--child", *child_args], env=env, capture_output=True,
                                 text=True, check=True)
            runs[threads].append(json.loads(res.stdout.strip().splitlines()[-1]))
    return runs


def median_of(runs: dict[str, list[dict]], threads: str, case: str, key: str) -> float:
    """The median of ``key`` of ``case`` over the runs on ``threads`` threads."""
    return statistics.median(r[case][key] for r in runs[threads])
