"""Benchmark of the exact hydrostatics and the table (issue 3). Not part of the tests.

    python benches/bench_hydrostatics.py [--subdivisions 5] [--table 41,72,21]

Prints poses per second of the clipped-mesh integration (all poses distinct, and many
heaves per attitude as in a table build), the table build time, and the cost of one
NumPy table lookup. Each timing is printed beside a correctness check (sphere volume
against its closed form, table against direct integration)."""
import argparse
import time

import numpy as np
from lossofload.hydrostatics.exact import hydrostatics, rotation_heel_trim
from lossofload.hydrostatics.hull import Hull
from lossofload.hydrostatics.table import HydrostaticTable


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--subdivisions", type=int, default=5, help="icosphere level (5: 20480 faces)")
    ap.add_argument("--table", default="41,72,21", help="nz,nheel,ntrim")
    ap.add_argument("--workers", type=int, default=1, help="threads for the table build")
    args = ap.parse_args()
    r = 10.0
    hull = Hull.sphere(r, subdivisions=args.subdivisions, reference_point=(0.0, 0.0, 2.0))
    print(f"hull: {hull.n_faces} faces")
    rng = np.random.default_rng(0)

    n = 400
    z, heel, trim = rng.uniform(-8, 8, n), rng.uniform(-np.pi, np.pi, n), rng.uniform(-0.2, 0.2, n)
    hydrostatics(hull, z[:4], heel[:4], trim[:4])
    t = time.perf_counter()
    s = hydrostatics(hull, z, heel, trim)
    dt = time.perf_counter() - t
    print(f"distinct poses: {n / dt:8.0f} poses/s   ({dt / n * 1e3:.2f} ms each)")

    nz, nh, nt = (int(x) for x in args.table.split(","))
    t = time.perf_counter()
    table = HydrostaticTable.from_hull(hull, z=(-9.0, 9.0, nz), n_heel=nh, trim=(-0.2, 0.2, nt),
                                       workers=args.workers)
    dt = time.perf_counter() - t
    poses = nz * nh * nt
    print(f"table {nz} x {nh} x {nt} = {poses} poses: build {dt:.2f} s, {poses / dt:8.0f} poses/s "
          f"({args.workers} thread(s))")

    m = 20000
    zq, hq, tq = rng.uniform(-8, 8, m), rng.uniform(-np.pi, np.pi, m), rng.uniform(-0.19, 0.19, m)
    t = time.perf_counter()
    w = table.evaluate(zq, hq, tq)
    dt = time.perf_counter() - t
    print(f"NumPy table lookup (vectorised over {m}): {dt / m * 1e9:.0f} ns per pose")
    exact = hydrostatics(hull, zq[:500], hq[:500], tq[:500], rho=table.rho, g=table.g)
    f0 = table.rho * table.g * hull.volume
    err = np.abs(w[:500, 0] - exact.buoyancy).max() / f0
    print(f"check: table buoyancy error at 500 random poses {err:.2e} of the full-sphere buoyancy")
    # the sphere's centre is 2 m below the reference point: its height in the pose
    centre_z = z + np.einsum("...ij,j->...i", rotation_heel_trim(heel, trim), -hull.reference_point)[..., 2]
    h = np.clip(r - centre_z, 0, 2 * r)  # height of the immersed cap
    cap = np.pi * h * h * (3 * r - h) / 3
    error = np.max(np.abs(s.volume - cap) / (4 / 3 * np.pi * r ** 3))
    print(f"check: sphere cap volume, max relative error {error:.2e} of the sphere volume")


if __name__ == "__main__":
    main()
