"""The demo loading condition, shipped with the package so that `lossofload demo`
searches and fits nothing at run time.

Writes python/lossofload/demo/data/demo_condition.npz (lossofload.demo.condition_file):
the condition computed from scratch, `demo_condition(search_kg=True)` (KG for
A2/A1 = 1.00 with the openings by brentq, the counter-ballast, the lever-arm curves and
criteria report, GM, Ikeda's damping at order 14), with its input key
`lossofload.demo.condition_key()`; the package uses the file only while the key
matches. tests/test_demo.py checks that the file is what a fresh computation gives, so
a change of the code cannot leave it stale either: run this script again then.

    python scripts/make_demo_condition.py
"""
from __future__ import annotations

import warnings
from pathlib import Path

from lossofload import demo
from lossofload.demo import condition_file

OUT = Path(__file__).resolve().parents[1] / "python" / "lossofload" / "demo" / "data" / condition_file.CONDITION_FILE


def main() -> None:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # Ikeda's clipped parameters: demo/data/README.md
        lc = demo.demo_condition(search_kg=True)
    condition_file.save(OUT, lc, demo.condition_key())
    print(f"wrote {OUT} ({OUT.stat().st_size / 1e3:.0f} kB): KG {lc.kg:.6f} m, A2/A1 {lc.report.ratio:.6f}, "
          f"d44 {lc.ikeda.d44:.6g} N m s/rad")


if __name__ == "__main__":
    main()
