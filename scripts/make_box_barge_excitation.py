"""Radiation and first-order wave excitation of a full-scale box barge (Capytaine), for the tests.

Writes tests/data/box_barge_excitation.nc (NetCDF3, readable with scipy alone) and the
barge's closed hull mesh tests/data/box_barge_hull.gdf (with the deck; for a hydrostatic
table through ``lossofload.Hull.from_file(path, waterline=0.0)``).

The case: a box 60 m long, 20 m wide, 4 m draught, its deck 3 m above the water, deep water,
sea water (1025 kg/m^3, g 9.81 m/s^2); all six rigid DOFs about the centre of the waterplane
(0, 0, 0), where the axes have their origin (z up, z = 0 on the calm water); omega = 0.2 ..
2.0 rad/s in steps of 0.075 (25 frequencies) and omega = inf; headings 0, 45, 90, 135,
180 deg (the direction the waves travel to: 0 towards +x, 90 deg towards +y). The box's two
reflection symmetries give the other half of the circle (|X(-beta)| = |X(beta)|).

Mesh: Capytaine's parallelepiped with its two reflection symmetries (the solver uses them),
3 m panels along x, 2.5 m across, 1 m in z (20 x 8 x 7 on the whole box: 712 panels, 384 of
them wetted), clipped at z = 0, plus a lid on the waterplane (120 panels) against irregular
frequencies (the first of the box's interior problem, omega^2 = g k coth(k T) with k = pi
sqrt(1/L^2 + 1/B^2), is 1.68 rad/s). Coarse on purpose (half a minute): at 2 rad/s the wave
is 15 m long, five panels. Capytaine's direct formulation (``METHOD``). With --quadrature
the headings are also solved every 15 deg at a few frequencies and the error of the
8-heading rule the tests' Haskind integral uses is printed and stored (attribute
``haskind_quadrature_error``).

    python scripts/make_box_barge_excitation.py [--out tests/data] [--quadrature]
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from _bem_excitation import add_heading_quadrature_error, parse_args, solve
from _bem_netcdf import write_netcdf3

LENGTH, BEAM, DRAUGHT, FREEBOARD = 60.0, 20.0, 4.0, 3.0  # m
RHO, G = 1025.0, 9.81
RESOLUTION = (20, 8, 7)  # panels along x, y and z (over draught + freeboard)
OMEGA = np.round(np.linspace(0.2, 2.0, 25), 10)
HEADINGS = np.radians([0.0, 45.0, 90.0, 135.0, 180.0])
QUADRATURE_OMEGA = np.array([0.5, 0.65, 0.8, 1.0])
# Green's identity for the potential: on this box's sharp edges Capytaine's default source
# formulation misses the Haskind relation by 3-5 % in heave and 11-14 % in roll below
# 0.8 rad/s, on this mesh and on one with 3.7 times the panels alike
METHOD = "direct"


def make_body():
    import capytaine as cpt

    depth = DRAUGHT + FREEBOARD
    box = cpt.mesh_parallelepiped(size=(LENGTH, BEAM, depth), center=(0.0, 0.0, FREEBOARD - depth / 2),
                                  resolution=RESOLUTION, reflection_symmetry=True, name="box_barge")
    hull = box.immersed_part()
    lid = hull.generate_lid(z=0.0)
    body = cpt.FloatingBody(mesh=hull, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, 0.0)),
                            center_of_mass=(0.0, 0.0, 0.0), name="box_barge_60x20x4")
    return body, box, hull.nb_faces, lid.nb_faces


def write_hull(box, path: Path) -> Path:
    """The closed box (with the deck) as triangles, outward by the right-hand rule."""
    from lossofload.io.mesh import write_gdf_mesh

    merged = box.merged()
    quads = np.asarray(merged.faces)
    triangles = np.concatenate([quads[:, [0, 1, 2]], quads[:, [0, 2, 3]]])
    write_gdf_mesh(path, np.asarray(merged.vertices), triangles, grav=G,
                   header=f"box barge {LENGTH:g} x {BEAM:g} m, draught {DRAUGHT:g} m, deck at z = {FREEBOARD:g} m")
    return path


def main() -> None:
    out, quadrature = parse_args(__doc__, "tests/data")
    body, box, n_hull, n_lid = make_body()
    ds, seconds = solve(body, OMEGA, HEADINGS, rho=RHO, g=G, method=METHOD)
    print(f"{n_hull} hull + {n_lid} lid panels, solved in {seconds:.0f} s")
    if quadrature:
        add_heading_quadrature_error(ds, body, QUADRATURE_OMEGA, rho=RHO, g=G, method=METHOD)
    ds.attrs.update({"method": METHOD, "mesh_resolution_nx_ny_nz": json.dumps(list(RESOLUTION)),
                     "mesh_hull_panels": n_hull, "mesh_lid_panels": n_lid,
                     "waterplane_area_mesh": float(body.waterplane_area),
                     "case": (f"box barge {LENGTH:g} m x {BEAM:g} m x {DRAUGHT:g} m draught, freeboard "
                              f"{FREEBOARD:g} m, deep water, sea water"),
                     "script": "scripts/make_box_barge_excitation.py"})
    path = write_netcdf3(ds, out / "box_barge_excitation.nc",
                         keep=["added_mass", "radiation_damping", "Froude_Krylov_force", "diffraction_force",
                               "rotation_center"])
    print("wrote", path, f"({path.stat().st_size / 1e3:.0f} kB)")
    print("wrote", write_hull(box, out / "box_barge_hull.gdf"))


if __name__ == "__main__":
    main()
