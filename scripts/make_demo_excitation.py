"""First-order wave excitation of the demo ship (Capytaine), package data of lossofload.

Writes python/lossofload/demo/data/demo_ship_excitation.nc (NetCDF3, readable with scipy
alone): the excitation (Froude-Krylov plus diffraction, summed to keep the package data
small) of all six rigid DOFs at the wave headings 0, 45, .., 315 deg (the direction the
waves travel to, in hull axes: 0 forward, waves from astern; 90 deg towards port, waves from
starboard), and the radiation coefficients of the same solve, of the demo hull upright at
9.00 m, deep water, sea water. Everything else is that of scripts/make_demo_bem.py
(``make_body("fine")``): the same mesh, lid, rotation centre (74.69, 0, 0) in Capytaine's
frame (z = 0 on the design waterline; attribute ``mesh_z_shift`` = 9.0), rho, g and
frequencies (0.05 .. 3.00 rad/s step 0.05, and omega = inf for A_inf, where the excitation
is NaN). The radiation repeats demo_ship_bem.nc, which is left as it is (the shipped
radiation fit is keyed by its bytes); it is here because a HydroData holds radiation and
excitation together.

Headings: the full circle, 8 of them, because the pontoon on the starboard side breaks the
port-starboard symmetry that would give 225 .. 315 deg from 135 .. 45 deg; the Haskind
relation integrates |X|^2 over the whole circle. With --quadrature the headings are also
solved every 15 deg at a few frequencies and the error of the 8-point rule against the
24-point one is printed and stored (attribute ``haskind_quadrature_error``).

Capytaine's ``wave_direction`` is the direction the waves travel to, in the mesh's axes
(here hull axes), its incident elevation ``cos(omega t)`` at (0, 0) of the mesh, the aft
perpendicular: lossofload's read_capytaine conjugates the force and moves the phase to the
reference point (docs/conventions.md, "Hydrodynamic data").

    python scripts/make_demo_excitation.py [--out python/lossofload/demo/data] [--quadrature]
"""
from __future__ import annotations

import numpy as np
from _bem_excitation import CIRCLE_8, add_heading_quadrature_error, parse_args, solve
from _bem_netcdf import write_netcdf3
from lossofload.demo import ship as demo_ship
from make_demo_bem import OMEGA, RHO, G, make_body

QUADRATURE_OMEGA = np.array([0.3, 0.5, 0.7, 0.9])


def main() -> None:
    out, quadrature = parse_args(__doc__, "python/lossofload/demo/data")
    body, n_hull, n_lid, centre = make_body("fine")
    ds, seconds = solve(body, OMEGA, CIRCLE_8, rho=RHO, g=G)
    print(f"{n_hull} hull + {n_lid} lid panels, {OMEGA.size} frequencies x (6 DOFs + {CIRCLE_8.size} headings) "
          f"solved in {seconds:.0f} s", flush=True)
    if quadrature:
        add_heading_quadrature_error(ds, body, QUADRATURE_OMEGA, rho=RHO, g=G)
    ds.attrs.update({"mesh_hull_panels": n_hull, "mesh_lid_panels": n_lid, "solve_seconds": round(seconds, 1),
                     "waterplane_area_mesh": float(body.waterplane_area),
                     "case": ("lossofload demo ship, upright at 9.00 m, deep water, sea water; "
                              "Capytaine frame z = 0 on the design waterline"),
                     "mesh_z_shift": 9.0, "rotation_center": np.asarray(centre, float),  # Capytaine frame
                     "script": "scripts/make_demo_excitation.py"})
    path = write_netcdf3(ds, out / demo_ship.EXCITATION_FILE,
                         keep=["added_mass", "radiation_damping", "excitation_force"])
    print("wrote", path, f"({path.stat().st_size / 1e3:.0f} kB)")


if __name__ == "__main__":
    main()
