"""Bit-identity of two builds of lol-core on the demo: run once to save, again to compare.

    python scripts/compare_builds.py save before.npz      # with one build importable
    python scripts/compare_builds.py compare before.npz   # with the other

Runs the demo lift's `simulate` (rigid ropes, 40 s, delay 6.6 s, with the states),
an elastic-rope run, a `Simulator` stepped in pieces, a `sweep_delay` over 50 delays
with the early stop, a `monte_carlo` of 40 samples over the delay and the hook length,
a `sweep_configurations` map and a `sweep_breaking_load`, and saves every array of every
result. `compare` reruns them and checks each array with `np.array_equal` (NaNs equal),
listing every one that differs; its exit status is 1 when any does.
"""
import sys

import lossofload as lol
import numpy as np
import scipy.stats


def _arrays(prefix: str, ds) -> dict[str, np.ndarray]:
    out = {f"{prefix}/{name}": np.asarray(var.values) for name, var in ds.variables.items()}
    return {k: v for k, v in out.items() if v.dtype.kind in "fcbiu"}


def results() -> dict[str, np.ndarray]:
    lift = lol.demo.demo_lift()
    out: dict[str, np.ndarray] = {}
    out |= _arrays("simulate", lol.simulate(lift, 6.6, 40.0, 0.01, save_states=True))
    elastic = lol.demo.demo_elastic_lift()
    out |= _arrays("elastic", lol.simulate(elastic, 6.6, 20.0, 0.005))
    sim = lol.Simulator(lift, 0.01, delay=6.6)
    for n in (1, 999, 3000):
        sim.step(n)
        state = sim.state
        out[f"simulator/{n}/vector"] = np.asarray(state.vector)
        out[f"simulator/{n}/extra"] = np.asarray(state.extra)
    delays = np.linspace(0.0, 20.0, 50)
    out |= _arrays("sweep", lol.sweep_delay(lift, delays, 40.0, 0.01, early_stop=True))
    out |= _arrays("sweep_full", lol.sweep_delay(lift, delays[::10], 30.0, 0.01, early_stop=False))
    mc = lol.monte_carlo(lift, scipy.stats.uniform(0.0, 20.0), 40, 7, 30.0, 0.01,
                         inputs={"hook_length": scipy.stats.uniform(20.0, 10.0)})
    out |= _arrays("monte_carlo", mc)
    out |= _arrays("configurations", lol.sweep_configurations(lift, [20.0, 28.0], [0.0, 0.1], [3.0, 9.0], 20.0, 0.01))
    out |= _arrays("breaking", lol.sweep_breaking_load(elastic, [None, 3.0e7, 2.0e7], 15.0, 0.005, delay=6.6))
    return out


def main(argv: list[str]) -> int:
    if len(argv) != 3 or argv[1] not in ("save", "compare"):
        print(__doc__)
        return 2
    got = results()
    if argv[1] == "save":
        np.savez(argv[2], **got)
        print(f"saved {len(got)} arrays to {argv[2]}")
        return 0
    saved = dict(np.load(argv[2]))
    differ = sorted(set(saved) ^ set(got))
    differ += [k for k in sorted(set(saved) & set(got)) if not np.array_equal(saved[k], got[k], equal_nan=True)]
    for k in differ:
        print(f"differs: {k}")
    print(f"{len(saved)} arrays saved, {len(got)} now, {len(differ)} differ")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
