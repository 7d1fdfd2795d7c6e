"""Benchmark of the exact hydrostatics and the table (issues 3, 13). Not part of the tests.

    python benches/bench_hydrostatics.py [--subdivisions 5] [--table 41,72,21]

Prints poses per second of the clipped-mesh integration (all poses distinct, and many
heaves per attitude as in a table build), the table build time, and the cost of one
table lookup. Each timing is printed beside a correctness check (sphere volume
against its closed form, table against direct integration). Then the demo ship's
table grid (25 x 240 x 11 poses, 12,056 faces), lol-core against the former NumPy
kernel (benches/_numpy_clipping.py) side by side, medians of alternating runs."""
import argparse
import os
import statistics
import sys
import time

import numpy as np
from lossofload.hydrostatics.exact import hydrostatics, rotation_heel_trim
from lossofload.hydrostatics.hull import Hull
from lossofload.hydrostatics.table import HydrostaticTable


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--subdivisions", type=int, default=5, help="icosphere level (5: 20480 faces)")
    ap.add_argument("--table", default="41,72,21", help="nz,nheel,ntrim")
    ap.add_argument("--repeat", type=int, default=3, help="alternating runs of the demo grid (median)")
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
    table = HydrostaticTable.from_hull(hull, z=(-9.0, 9.0, nz), n_heel=nh, trim=(-0.2, 0.2, nt))
    dt = time.perf_counter() - t
    poses = nz * nh * nt
    print(f"table {nz} x {nh} x {nt} = {poses} poses: build {dt:.2f} s, {poses / dt:8.0f} poses/s "
          f"(lol-core, {os.cpu_count()} cores)")

    m = 20000
    zq, hq, tq = rng.uniform(-8, 8, m), rng.uniform(-np.pi, np.pi, m), rng.uniform(-0.19, 0.19, m)
    t = time.perf_counter()
    w = table.evaluate(zq, hq, tq)
    dt = time.perf_counter() - t
    print(f"table lookup (vectorised over {m}): {dt / m * 1e9:.0f} ns per pose")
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
    demo_grid(args.repeat)


def demo_poses(hull, table):
    """The kernel's inputs for every pose of ``table``'s grid: points, rotations, shifts."""
    hh, tt = np.meshgrid(table.heel, table.trim, indexing="ij")
    rot = np.repeat(rotation_heel_trim(hh.reshape(-1), tt.reshape(-1)), len(table.z), axis=0)
    trans = np.zeros((rot.shape[0], 3))
    trans[:, 2] = np.tile(table.z, hh.size)
    return hull.vertices - hull.reference_point, rot, trans


def demo_grid(repeat):
    """The demo ship's table grid: lol-core against the former NumPy kernel."""
    sys.path.insert(0, os.path.dirname(__file__))
    from _numpy_clipping import integrate as numpy_integrate
    from lossofload.demo import ship as demo_ship
    from lossofload.hydrostatics.exact import integrate as core_integrate

    hull, ref = demo_ship.demo_hull(), demo_ship.demo_table()
    pts, rot, trans = demo_poses(hull, ref)
    times = {"lol-core": [], "NumPy": []}
    out = {}
    for _ in range(repeat):
        for name, f in (("lol-core", core_integrate), ("NumPy", numpy_integrate)):
            t0 = time.perf_counter()
            out[name] = f(pts, hull.faces, rot, trans)
            times[name].append(time.perf_counter() - t0)
    core, base = (statistics.median(times[k]) for k in ("lol-core", "NumPy"))
    diff = np.max(np.abs(out["lol-core"] - out["NumPy"]) / np.maximum(np.abs(out["NumPy"]).max(1, keepdims=True), 1))
    print(f"demo grid {len(ref.z)} x {len(ref.heel)} x {len(ref.trim)} = {rot.shape[0]} poses, {hull.n_faces} faces: "
          f"lol-core {core:.2f} s ({os.cpu_count()} cores), NumPy kernel {base:.2f} s (1 core): {base / core:.1f}x; "
          f"runs {', '.join(f'{t:.2f}' for t in times['lol-core'])} / "
          f"{', '.join(f'{t:.2f}' for t in times['NumPy'])} s")
    print(f"check: the two kernels agree to {diff:.1e} of each integral's range")


if __name__ == "__main__":
    main()
