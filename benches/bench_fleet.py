"""A 12-ship family through the whole chain (lossofload.fleet.run_fleet), cold: no fleet
store and an empty BEM cache, so every ship's BEM solve, table, radiation fit, KG search,
Ikeda damping and delay sweep runs. Prints the wall time, the BEM's share, each ship's
times and the machine's load before and after (benches/fleet.md has the measurements).

    python benches/bench_fleet.py [--executor threads|serial] [--panels 16] [--frequencies 30]

The ships: the six of examples/fleet/fleet.toml and six more of other beam, length,
draught and block coefficient (``VARIANTS``), with that file's settings (a coarse BEM
mesh). Not part of the test gate.
"""
from __future__ import annotations

import argparse
import dataclasses
import os
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
FAMILY = ROOT / "examples" / "fleet" / "fleet.toml"
#: (name, the family member it starts from, the particulars it changes)
VARIANTS = (("demo-narrow", "demo-bare", {"beam": 25.0, "block_coefficient": 0.58}),
            ("demo-broad", "demo-bare", {"beam": 30.0}),
            ("short-bare", "demo-bare", {"lpp": 130.0, "beam": 25.0, "depth": 15.0, "draught": 8.0}),
            ("long-bare", "demo-bare", {"lpp": 165.0, "beam": 29.0, "depth": 17.5, "draught": 9.5}),
            ("wide-full", "wide", {"block_coefficient": 0.68}),
            ("large-fine", "large", {"block_coefficient": 0.60}))


def family(panels: float, frequencies: int):
    from lossofload import fleet
    from lossofload.fleet.fleet_file import read_fleet

    members, settings, _ = read_fleet(FAMILY)
    by_name = {m.name: m for m in members}
    for name, base, change in VARIANTS:
        p = dataclasses.replace(by_name[base].hull_particulars, **change)
        members.append(fleet.ParametricMember(name, p))
    return members, dataclasses.replace(settings, bem_panels=panels, bem_frequencies=frequencies)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--executor", choices=("threads", "serial"), default="threads")
    ap.add_argument("--panels", type=float, default=16.0, help="BEM panels along Lpp (default 16)")
    ap.add_argument("--frequencies", type=int, default=30, help="BEM frequencies (default 30)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as cache:
        os.environ["LOSSOFLOAD_CACHE_DIR"] = cache  # an empty BEM cache: every ship is solved
        from lossofload import fleet

        members, settings = family(args.panels, args.frequencies)
        load = os.getloadavg()
        print(f"{len(members)} ships, {args.executor}, {os.cpu_count()} cores, load before "
              f"{load[0]:.2f} {load[1]:.2f} {load[2]:.2f}; BEM {args.panels:g} panels along Lpp, "
              f"{args.frequencies} frequencies; radiation order {settings.order}, delay step {settings.delay_step} s")
        t0 = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            ds = fleet.run_fleet(members, settings, executor=None if args.executor == "serial" else "threads",
                                 progress=True)
        wall = time.perf_counter() - t0
    load = os.getloadavg()
    bem, sweep, rest = (float(ds[v].sum()) for v in ("bem_time", "sweep_time", "evaluate_time"))
    print(f"wall {wall:.1f} s ({wall / 60:.2f} min); summed over the ships: BEM {bem:.1f} s, the rest of the chain "
          f"{rest:.1f} s (of it the sweeps {sweep:.1f} s): the BEM's share {bem / (bem + rest):.0%}; load after "
          f"{load[0]:.2f} {load[1]:.2f} {load[2]:.2f}")
    for name in ds.ship.values:
        s = ds.sel(ship=name)
        print(f"  {str(name):<12} BEM {float(s.bem_time):6.1f} s  rest {float(s.evaluate_time):6.1f} s  "
              f"sweep {float(s.sweep_time):6.1f} s  "
              f"phi_max {np.degrees(float(s.roll_max)):6.2f} deg  allowed {np.degrees(float(s.roll_allowed)):6.2f}")


if __name__ == "__main__":
    main()
