"""The demo ship's order-14 radiation fit, shipped with the package so that `lossofload
demo` fits nothing at run time.

Writes python/lossofload/demo/data/demo_ship_radiation.npz: the model of
``fit_radiation(demo_hydrodata(), order=14)`` (lossofload.radiation.model.save_model)
with its storage function (`RadiationModel.storage_function`, a Riccati solve of about
15 s: the early stop of a sweep needs it), and its data key, the SHA-256 of the BEM file
and the order; the package uses the file only while the key matches.
tests/test_demo_ship.py checks that the file is what a fresh fit gives, so a change of
the fit cannot leave it stale: run this script again then.

    python scripts/make_demo_radiation.py [--storage-only]

``--storage-only`` keeps the shipped fit and (re)computes only its storage function.
"""
from __future__ import annotations

import sys
import warnings
from pathlib import Path

from lossofload.demo import ship as demo_ship
from lossofload.radiation.fit import fit_radiation
from lossofload.radiation.model import load_model, save_model

OUT = Path(__file__).resolve().parents[1] / "python" / "lossofload" / "demo" / "data" / demo_ship.RADIATION_FILE


def main() -> None:
    order = demo_ship.RADIATION_ORDER
    if "--storage-only" in sys.argv[1:]:
        model, _ = load_model(OUT)
        model.storage = None
    else:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the data's known warnings: demo/data/README.md
            model = fit_radiation(demo_ship.demo_hydrodata(), order=order)
    model.storage_function()
    save_model(model, OUT, data_key=demo_ship.radiation_data_key(order), order=str(order))
    print(f"wrote {OUT} ({OUT.stat().st_size / 1e3:.0f} kB): {len(model.elements)} elements, {model.n_states} states")


if __name__ == "__main__":
    main()
