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
import time
from pathlib import Path

import numpy as np
import xarray as xr
from _bem_netcdf import write_netcdf3
from lossofload.demo import ship as demo_ship

RHO, G = demo_ship.RHO, 9.80665
OMEGA = np.round(np.arange(1, 61) * 0.05, 10)  # 0.05 .. 3.00 rad/s
MESHES = {
    "fine": demo_ship.Resolution(dx_mid=4.5, dx_end=3.0, n_bottom=4, n_bilge=4, dz_side=1.5, n_deck=2,
                                 n_pontoon_y=4),
    "coarse": demo_ship.Resolution(dx_mid=7.5, dx_end=4.5, n_bottom=3, n_bilge=3, dz_side=2.25, n_deck=2,
                                   n_pontoon_y=3),
}


def make_body(level: str):
    import capytaine as cpt

    params = demo_ship.demo_parameters()
    hull = demo_ship.make_demo_hull(params, MESHES[level])
    vertices = np.array(hull.vertices) - np.array([0.0, 0.0, params.draught])
    mesh = cpt.Mesh(vertices=vertices, faces=np.array(hull.faces), name=f"demo_ship_{level}")
    immersed = mesh.immersed_part()
    lid = immersed.generate_lid(z=0.0)
    centre = tuple(float(c) for c in hull.reference_point - np.array([0.0, 0.0, params.draught]))
    body = cpt.FloatingBody(mesh=immersed, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=centre),
                            center_of_mass=centre, name=f"demo_ship_{level}")
    return body, immersed.nb_faces, lid.nb_faces, centre


def solve(level: str):
    import capytaine as cpt

    body, n_hull, n_lid, centre = make_body(level)
    test_matrix = xr.Dataset(coords={
        "omega": np.concatenate([OMEGA, [np.inf]]),
        "radiating_dof": list(body.dofs),
        "water_depth": [np.inf], "rho": [RHO], "g": [G],
    })
    t0 = time.perf_counter()
    ds = cpt.BEMSolver().fill_dataset(test_matrix, body, progress_bar=False)
    dt = time.perf_counter() - t0
    print(f"{level}: {n_hull} hull + {n_lid} lid panels, solved in {dt:.0f} s", flush=True)
    return ds, n_hull, n_lid, dt, centre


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
        a, b = ds["added_mass"], ds["radiation_damping"]
        ac, bc = dc["added_mass"], dc["radiation_damping"]
        finite = np.isfinite(ds["omega"].values)
        change = {}
        for dof in ds["radiating_dof"].values:
            sel = dict(radiating_dof=dof, influenced_dof=dof)
            af, bf = a.sel(sel).values[finite], b.sel(sel).values[finite]
            ca = float(np.max(np.abs(ac.sel(sel).values[finite] - af)) / np.max(np.abs(af)))
            cb = float(np.max(np.abs(bc.sel(sel).values[finite] - bf)) / np.max(np.abs(bf)))
            ci = float(abs(ac.sel(sel).values[~finite][0] - a.sel(sel).values[~finite][0])
                       / abs(a.sel(sel).values[~finite][0]))
            change[str(dof)] = {"A": round(ca, 4), "B": round(cb, 4), "A_inf": round(ci, 4)}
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
