"""Shared by the excitation scripts: radiation and diffraction of one body in one pass of
Capytaine (lossofload.bem.capytaine_dataset), and the error of the heading quadrature that
the Haskind relation needs."""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from lossofload.bem import capytaine_dataset

#: the headings whose trapezoidal rule over the circle the tests use, 45 deg apart
CIRCLE_8 = np.radians(np.arange(0.0, 360.0, 45.0))


def solve(body, omega, headings, *, rho: float, g: float, with_inf: bool = True, method: str = "indirect"):
    """Radiation of every DOF of ``body`` at ``omega`` (and at omega = inf if ``with_inf``)
    and diffraction at ``omega`` x ``headings`` [rad], deep water, by Capytaine's ``method``
    (lossofload.bem.capytaine_dataset): Capytaine's dataset (the excitation NaN at
    omega = inf) and the seconds it took."""
    ds = capytaine_dataset(body, omega, headings, rho=rho, g=g, with_inf=with_inf, method=method)
    return ds, ds.attrs["solve_seconds"]


def parse_args(doc: str, out: str) -> tuple[Path, bool]:
    """The command line of an excitation script (``--out``, ``--quadrature``); the output
    folder, made; Capytaine's log quietened."""
    import capytaine as cpt

    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--out", default=out)
    parser.add_argument("--quadrature", action="store_true",
                        help="also solve every 15 deg at a few frequencies: the error of the 8-heading rule")
    args = parser.parse_args()
    folder = Path(args.out)
    folder.mkdir(parents=True, exist_ok=True)
    cpt.set_logging("ERROR")
    return folder, args.quadrature


def add_heading_quadrature_error(ds, body, omega, *, rho: float, g: float, n_dense: int = 24,
                                 method: str = "indirect") -> None:
    """The error of the 8-point trapezoidal rule (``CIRCLE_8``) for ``int_0^2pi |X_j|^2 dbeta``,
    the Haskind integral, against the ``n_dense``-point rule (a multiple of 8), at each of
    ``omega``, per DOF, the dense rule's integral the reference (the trapezoidal rule of a
    smooth periodic function converges exponentially): printed and stored in ``ds``'s
    attributes ``haskind_quadrature_omega`` and ``haskind_quadrature_error`` (JSON,
    ``{dof: [relative error at each omega]}``)."""
    import capytaine as cpt

    if n_dense % 8:
        raise ValueError(f"n_dense must be a multiple of 8, got {n_dense}")
    dense = np.arange(n_dense) * 2 * np.pi / n_dense
    problems = [cpt.DiffractionProblem(body=body, omega=float(w), wave_direction=float(b), water_depth=np.inf,
                                       rho=rho, g=g) for w in omega for b in dense]
    solved = cpt.assemble_dataset(cpt.BEMSolver().solve_all(sorted(problems), method=method, progress_bar=False))
    power = np.abs(solved["excitation_force"].transpose("omega", "wave_direction", "influenced_dof").values) ** 2
    full = power.mean(axis=1)  # 2 pi / n times the sum: the rule up to the common factor 2 pi
    coarse = power[:, :: n_dense // 8].mean(axis=1)
    rel = np.abs(coarse - full) / np.where(full > 0, full, np.inf)
    error = {str(dof): [round(float(v), 6) for v in rel[:, k]] for k, dof in enumerate(solved["influenced_dof"].values)}
    for dof, values in error.items():
        print(f"8-heading rule, {dof}: " + ", ".join(f"{e:.1e} at {w} rad/s" for w, e in zip(omega, values)))
    ds.attrs["haskind_quadrature_omega"] = np.asarray(omega, float)
    ds.attrs["haskind_quadrature_error"] = json.dumps(error)
