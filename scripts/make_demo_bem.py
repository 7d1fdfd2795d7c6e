"""Six-DOF radiation coefficients of the demo ship (Capytaine), package data of lossofload.

Writes python/lossofload/demo/data/demo_ship_bem.nc (NetCDF3, readable with scipy alone):
added mass and radiation damping, 6 x 6, at omega = 0.05 .. 3.00 rad/s (step 0.05) and
omega = inf, of the demo hull (lossofload.demo.ship) upright at its design draught
9.00 m, deep water, sea water (1025 kg/m^3, g = 9.80665 m/s^2).

Frame: Capytaine's, z = 0 on the design waterline, x and y as hull coordinates (x from
AP, y to port); the mesh is the hull translated by -9.00 m in z (attribute
``mesh_z_shift`` = 9.0 turns Capytaine's z into hull coordinates). The rotation centre
(reference point of the moments and rotations) is the hull's reference point, midship
on the centre line at the waterline: (74.69, 0, 0) here, (74.69, 0, 9.00) in hull
coordinates. lossofload.demo.ship.demo_hydrodata() returns it in hull coordinates.

The package's lossofload.bem.capytaine does the same solve (its default for
HullParticulars.demo() at g = 9.80665 is this mesh and these settings; tests/test_bem_capytaine.py
checks that it reproduces the shipped files); this script keeps the shipped file's layout.

Mesh: the same parametric generator as the hydrostatic mesh at a coarser resolution
(stations every 4.5 m in the midbody, 3 m at the ends), the whole closed hull with the
pontoon, clipped at the waterline by Capytaine, plus a lid on the waterplane (inside
the hull and the pontoon) against irregular frequencies -- the first one of the ship's
interior problem lies near 1.2 rad/s, inside the range. No symmetry is used (the
pontoon breaks it). With --coarse a second, coarser mesh (about half the panels) is
solved too and the change of every diagonal A_ii, B_ii (relative to the element's
maximum over frequency) and of A_inf is printed and stored in the attributes.

Frequencies: a step of 0.05 rad/s resolves memory to 2 pi / 0.05 = 125 s; 3 rad/s is
where the damping of every DOF has fallen to a few per cent of its peak or less.

    python scripts/make_demo_bem.py [--out python/lossofload/demo/data] [--coarse]
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from _bem_netcdf import write_netcdf3
from lossofload.bem import capytaine_body, capytaine_dataset, mesh_change
from lossofload.demo import ship as demo_ship
from lossofload.hydrostatics.hull import Hull
from lossofload.io.bem import read_capytaine

RHO, G = demo_ship.RHO, 9.80665
OMEGA = np.round(np.arange(1, 61) * 0.05, 10)  # 0.05 .. 3.00 rad/s
MESHES = {
    "fine": demo_ship.Resolution(dx_mid=4.5, dx_end=3.0, n_bottom=4, n_bilge=4, dz_side=1.5, n_deck=2,
                                 n_pontoon_y=4),
    "coarse": demo_ship.Resolution(dx_mid=7.5, dx_end=4.5, n_bottom=3, n_bilge=3, dz_side=2.25, n_deck=2,
                                   n_pontoon_y=3),
}


def make_body(level: str):
    """The demo hull at ``level``'s resolution as Capytaine's body (lossofload.bem.capytaine_body:
    clipped at the design waterline, with its lid, about the reference point)."""
    params = demo_ship.demo_parameters()
    hull = demo_ship.make_demo_hull(params, MESHES[level])
    body, immersed, lid = capytaine_body(Hull(hull.vertices, hull.faces, hull.reference_point,
                                              name=f"demo_ship_{level}"), params.draught)
    centre = tuple(float(c) for c in hull.reference_point - np.array([0.0, 0.0, params.draught]))
    return body, immersed.nb_faces, lid.nb_faces, centre


def solve(level: str):
    body, n_hull, n_lid, centre = make_body(level)
    ds = capytaine_dataset(body, OMEGA, (), rho=RHO, g=G)
    dt = ds.attrs["solve_seconds"]
    print(f"{level}: {n_hull} hull + {n_lid} lid panels, solved in {dt:.0f} s", flush=True)
    return ds, n_hull, n_lid, dt, centre


def read(ds, centre):
    """The dataset as lossofload reads it, about the reference point in hull coordinates."""
    return read_capytaine(ds, reference_point=np.asarray(centre) + np.array([0.0, 0.0, demo_ship.DRAUGHT]))


def main() -> None:
    import capytaine as cpt

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="python/lossofload/demo/data")
    parser.add_argument("--coarse", action="store_true", help="also solve a coarser mesh and report the change")
    args = parser.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    cpt.set_logging("ERROR")

    ds, n_hull, n_lid, dt, centre = solve("fine")
    attrs = {"mesh_hull_panels": n_hull, "mesh_lid_panels": n_lid, "solve_seconds": round(dt, 1)}
    if args.coarse:
        dc, nc_hull, nc_lid, dtc, _ = solve("coarse")
        # lossofload.bem.mesh_change: per element over its scale's maximum over frequency;
        # stored here for the diagonal, per DOF
        full = mesh_change(read(ds, centre), read(dc, centre))
        change = {}
        for k, dof in enumerate(full["dofs"]):
            ca, cb, ci = full["A"][k][k], full["B"][k][k], full["A_inf"][k][k]
            change[dof] = {"A": round(ca, 4), "B": round(cb, 4), "A_inf": round(ci, 4)}
            print(f"coarse vs fine, {dof}: max |dA| / max A {ca:.3f}, max |dB| / max B {cb:.3f}, "
                  f"A_inf {ci:.3f}")
        attrs.update({"coarse_mesh_hull_panels": nc_hull, "coarse_mesh_lid_panels": nc_lid,
                      "coarse_solve_seconds": round(dtc, 1), "coarse_vs_fine_change": json.dumps(change)})
    ds.attrs.update(attrs)
    ds.attrs["case"] = ("lossofload demo ship, upright at 9.00 m, deep water, sea water; "
                        "Capytaine frame z = 0 on the design waterline")
    ds.attrs["mesh_z_shift"] = 9.0
    ds.attrs["rotation_center"] = np.asarray(centre, float)  # Capytaine frame
    ds.attrs["script"] = "scripts/make_demo_bem.py"
    path = write_netcdf3(ds, out / demo_ship.BEM_FILE, keep=["added_mass", "radiation_damping"])
    print("wrote", path)


if __name__ == "__main__":
    main()
