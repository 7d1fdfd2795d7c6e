"""Latency of Ctrl-C (SIGINT) in long lol-core calls (issue 14): the time from the signal
to the KeyboardInterrupt in Python, for a single-call delay sweep and a long simulation
of the demo lift. Not part of the tests.

    python benches/bench_interrupt.py [--repeat 5]
"""
from __future__ import annotations

import argparse
import os
import signal
import statistics
import threading
import time
import warnings

import lossofload as lol
import numpy as np


def latency(call, after: float) -> float:
    fired: list[float] = []

    def fire():
        time.sleep(after)
        fired.append(time.perf_counter())
        os.kill(os.getpid(), signal.SIGINT)

    # a shell starts background jobs with SIGINT ignored: the signal would then never arrive
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    threading.Thread(target=fire, daemon=True).start()
    try:
        call()
    except KeyboardInterrupt:
        return time.perf_counter() - fired[0]
    finally:
        signal.signal(signal.SIGINT, previous)
    raise RuntimeError("the call ended before the signal: make it longer")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lift = lol.demo.demo_lift()
        calls = {
            "sweep of 40,000 delays (2 threads)":
                lambda: lol.sweep_delay(lift, np.linspace(0.0, 30.0, 40000), 60.0, 0.01, early_stop=False),
            "one simulation of 5e5 s at dt 0.01 (recording every 100th step)":
                lambda: lol.simulate(lift, delay=6.6, duration=5e5, dt=0.01, output_every=100),
        }
        for name, call in calls.items():
            times = [latency(call, 0.5) for _ in range(args.repeat)]
            print(f"{name}: SIGINT to KeyboardInterrupt median {statistics.median(times) * 1e3:.1f} ms, "
                  f"max {max(times) * 1e3:.1f} ms over {args.repeat}")


if __name__ == "__main__":
    main()
