"""First-order wave excitation of a floating vertical cylinder (Capytaine), written in every
format lossofload reads, for the excitation readers' tests (tests/data/):

    cylinder_excitation.nc                      Capytaine dataset, NetCDF3, complex values split
                                                along a ``complex`` dimension (separate_complex_values)
    cylinder_excitation_wamit/cylinder.1, .3    Capytaine's own WAMIT exporter (export_to_wamit)
    cylinder_excitation_nemoh/results/RadiationCoefficients.tec, ExcitationForce.tec
                                                Capytaine's own Nemoh exporter
                                                (write_dataset_as_tecplot_files)
    cylinder_excitation_hams/Input/ControlFile.in, Output/Wamit_format/Buoy.1, Buoy.3
                                                written by this script the way HAMS writes them
                                                (not a HAMS run; see ``write_hams``)

The case: radius 1 m, draught 1 m, deep water, sea water (rho 1025 kg/m^3, g 9.81 m/s^2), all six
rigid-body DOFs about (0, 0, 0) on the waterplane; omega = 0.1, 0.5, 1, 1.5, 2, 3 rad/s (k r from
0.001 to 0.92); headings 0, 45 and 90 deg (the direction the waves travel to). Coarse mesh:
n_theta = 24 around, 6 rings over the draught and on the bottom, and a lid (against irregular
frequencies), a few hundred panels, a few seconds.

Run (needs the optional extra ``bem``: ``pip install capytaine``):

    python scripts/make_cylinder_excitation_bem.py [--out tests/data]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from _bem_netcdf import write_netcdf3

RADIUS = 1.0  # m
DRAUGHT = 1.0  # m
RHO = 1025.0
G = 9.81
OMEGA = np.array([0.1, 0.5, 1.0, 1.5, 2.0, 3.0])
HEADINGS = np.radians([0.0, 45.0, 90.0])
N_THETA, N_Z, N_R = 24, 6, 6


def make_body():
    import capytaine as cpt

    hull = cpt.mesh_vertical_cylinder(length=2 * DRAUGHT, radius=RADIUS, center=(0.0, 0.0, 0.0),
                                      resolution=(N_R, N_THETA, 2 * N_Z)).immersed_part()
    lid = cpt.mesh_disk(radius=RADIUS, center=(0.0, 0.0, 0.0), normal=(0.0, 0.0, 1.0), resolution=(N_R, N_THETA))
    body = cpt.FloatingBody(mesh=hull, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=(0.0, 0.0, 0.0)),
                            center_of_mass=(0.0, 0.0, -DRAUGHT / 2), name="cylinder_r1_d1")
    return body, hull.nb_faces, lid.nb_faces


def solve():
    import capytaine as cpt
    import xarray as xr

    body, n_hull, n_lid = make_body()
    test_matrix = xr.Dataset(coords={"omega": OMEGA, "wave_direction": HEADINGS,
                                     "radiating_dof": list(body.dofs), "water_depth": [np.inf],
                                     "rho": [RHO], "g": [G]})
    ds = cpt.BEMSolver().fill_dataset(test_matrix, body, progress_bar=False)
    ds.attrs.update(case=f"floating vertical cylinder r {RADIUS} m, draught {DRAUGHT} m, deep water",
                    mesh_hull_panels=n_hull, mesh_lid_panels=n_lid, mesh_n_theta=N_THETA,
                    waterplane_area_mesh=float(body.waterplane_area),
                    script="scripts/make_cylinder_excitation_bem.py")
    return ds


def write_hams(ds, folder: Path) -> None:
    """A HAMS case folder holding these data as HAMS writes them (Output_frequency_type 3, omega).

    Buoy.1: PotentWavForce.f90 RFORCE, ``OUFR I J A/rho B/(rho omega)``, FORMAT(ES14.6,2I6,2ES14.6).
    Buoy.3: EFORCE, ``OUFR BETA[deg] I MOD PHS NREL NIMG``, FORMAT(2ES14.6,I6,4ES14.6), with
    NREL + i NIMG = i EXFC / (rho g A): EXFC is HAMS's force in exp(-i omega t) for its incident
    potential divided by i (PatclVelct.f90 VINP returns Capytaine's potential / CI), EXFC =
    -i F_capytaine, so the file holds F_capytaine / (rho g), in Capytaine's convention."""
    (folder / "Input").mkdir(parents=True, exist_ok=True)
    (folder / "Output" / "Wamit_format").mkdir(parents=True, exist_ok=True)
    (folder / "Input" / "ControlFile.in").write_text(
        "   --------------HAMS Control file---------------\n\n"
        "   Waterdepth  -1.0D0\n\n"
        "   #Start Definition of Wave Frequencies\n"
        "    0_inf_frequency_limits      0\n"
        "    Input_frequency_type        3\n"
        "    Output_frequency_type       3\n"
        f"    Number_of_frequencies      {OMEGA.size}\n"
        "    " + " ".join(f"{w:.6f}D0" for w in OMEGA) + "\n"
        "   #End Definition of Wave Frequencies\n\n"
        "   #Start Definition of Wave Headings\n"
        f"    Number_of_headings         {HEADINGS.size}\n"
        "    " + " ".join(f"{np.degrees(b):.3f}D0" for b in HEADINGS) + "\n"
        "   #End Definition of Wave Headings\n\n"
        "    Reference_body_center   0.000   0.000   0.000\n"
        "    Reference_body_length   1.D0\n"
        "    If_remove_irr_freq      1\n"
        "    Number of threads       1\n\n"
        "   ----------End HAMS Control file---------------\n")
    dofs = [str(d) for d in ds.influenced_dof.values]
    lines1, lines3 = [], []
    excitation = (ds["Froude_Krylov_force"] + ds["diffraction_force"])
    for w in OMEGA:
        for i, di in enumerate(dofs):
            for j, dj in enumerate(dofs):
                a = float(ds["added_mass"].sel(omega=w, influenced_dof=di, radiating_dof=dj))
                b = float(ds["radiation_damping"].sel(omega=w, influenced_dof=di, radiating_dof=dj))
                lines1.append(f"{w:14.6E}{i + 1:6d}{j + 1:6d}{a / RHO:14.6E}{b / (RHO * w):14.6E}")
        for beta in HEADINGS:
            for i, di in enumerate(dofs):
                f = complex(excitation.sel(omega=w, wave_direction=beta, influenced_dof=di)) / (RHO * G)
                lines3.append(f"{w:14.6E}{np.degrees(beta):14.6E}{i + 1:6d}{abs(f):14.6E}"
                              f"{np.degrees(np.angle(f)):14.6E}{f.real:14.6E}{f.imag:14.6E}")
    (folder / "Output" / "Wamit_format" / "Buoy.1").write_text("\n".join(lines1) + "\n")
    (folder / "Output" / "Wamit_format" / "Buoy.3").write_text("\n".join(lines3) + "\n")


def main() -> None:
    import capytaine as cpt
    from capytaine.io import legacy, wamit

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="tests/data", help="output folder")
    out = Path(parser.parse_args().out)
    cpt.set_logging("ERROR")
    ds = solve()
    write_netcdf3(ds, out / "cylinder_excitation.nc")
    wamit_dir = out / "cylinder_excitation_wamit"
    wamit_dir.mkdir(parents=True, exist_ok=True)
    wamit.export_to_wamit(ds, str(wamit_dir / "cylinder"), exports=("1", "3"))
    nemoh_dir = out / "cylinder_excitation_nemoh" / "results"
    nemoh_dir.mkdir(parents=True, exist_ok=True)
    legacy.write_dataset_as_tecplot_files(str(nemoh_dir), ds)
    write_hams(ds, out / "cylinder_excitation_hams")
    print("wrote", out, "| panels hull + lid:", ds.attrs["mesh_hull_panels"], "+", ds.attrs["mesh_lid_panels"])


if __name__ == "__main__":
    main()
