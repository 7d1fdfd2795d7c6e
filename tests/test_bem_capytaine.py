"""lossofload.bem.capytaine against analytic and published values, and its cache.

References: the floating hemisphere's heave added mass at infinite frequency, exactly half
its displaced mass (at omega -> inf the free surface is a node of the potential, phi = 0,
so the hemisphere's flow is half that of the whole sphere moving in unbounded fluid, whose
added mass is half the sphere's displaced mass; Hulme 1982, J. Fluid Mech. 121, "The wave
forces acting on a floating hemisphere undergoing forced periodic oscillations", the
infinite-frequency limit of its table); Newman's Haskind relation between the excitation
and the radiation damping in deep water, B_jj = k / (8 pi rho g c_g) int_0^2pi |X_j|^2 dbeta
(tests/test_excitation.py's ``haskind_error``), which a wrong phase reference or a wrong
normalisation of the excitation breaks; and the shipped demo data of
scripts/make_demo_bem.py.
"""
from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest

pytest.importorskip("capytaine")

from lossofload import bem  # noqa: E402
from lossofload.bem import solver  # noqa: E402
from lossofload.hulls.parametric import HullParticulars, Resolution  # noqa: E402
from lossofload.hydrostatics.hull import Hull  # noqa: E402
from lossofload.radiation.hydrodata import HydroDataWarning  # noqa: E402
from test_excitation import haskind_error  # noqa: E402

RADIUS = 5.0


@pytest.fixture(autouse=True)
def own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("LOSSOFLOAD_CACHE_DIR", str(tmp_path / "cache"))


def hemisphere_hull():
    """A sphere of radius 5 m centred on its waterline z = 0: 1280 faces, 640 wetted."""
    return Hull.sphere(RADIUS, subdivisions=3, name="hemisphere")


@pytest.fixture(scope="module")
def hemisphere(tmp_path_factory):
    import os

    old = os.environ.get("LOSSOFLOAD_CACHE_DIR")
    os.environ["LOSSOFLOAD_CACHE_DIR"] = str(tmp_path_factory.mktemp("cache"))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", bem.BEMWarning)  # the frequencies are chosen here
            return bem.capytaine(hemisphere_hull(), waterline=0.0, frequencies=[0.6, 1.0, 1.4],
                                 headings=np.radians([0.0, 90.0, 180.0, 270.0]), n_jobs=1)
    finally:
        if old is None:
            del os.environ["LOSSOFLOAD_CACHE_DIR"]
        else:
            os.environ["LOSSOFLOAD_CACHE_DIR"] = old


@pytest.mark.slow
def test_hemisphere_heave_added_mass_at_infinite_frequency_is_half_its_displaced_mass(hemisphere):
    """Analytic 0.5 (module docstring); the inscribed polyhedral mesh displaces 1.5 % less
    than the sphere and Capytaine's lid and panels add their error: 3 % allowed (a wrong
    rho, reference, or a missing lid's spike are off by more)."""
    ratio = hemisphere.added_mass_inf[2, 2] / (hemisphere.rho * 2 / 3 * math.pi * RADIUS ** 3)
    print(f"\nhemisphere A33(inf) / (rho 2/3 pi R^3) = {ratio:.4f} (analytic 0.5)")
    assert ratio == pytest.approx(0.5, rel=0.03)
    assert hemisphere.rho == 1025.0 and hemisphere.g == 9.81
    np.testing.assert_array_equal(hemisphere.reference_point, [0.0, 0.0, 0.0])


@pytest.mark.slow
def test_hemisphere_damping_and_excitation_obey_the_haskind_relation(hemisphere):
    """Surge, sway and heave: |X_1|^2 ~ cos^2 beta, |X_3|^2 constant, so the 4-heading
    trapezoidal rule integrates them exactly; within 5 % at the coarse mesh's resolution
    (a factor 2 in the excitation's normalisation is 300 %)."""
    power = np.abs(hemisphere.excitation) ** 2
    k = hemisphere.omega ** 2 / hemisphere.g
    haskind = k[:, None] * 2 * math.pi * power.mean(axis=1) / (8 * math.pi * hemisphere.rho * hemisphere.g
                                                                * (hemisphere.g / (2 * hemisphere.omega))[:, None])
    damping = np.einsum("wii->wi", hemisphere.radiation_damping)
    error = np.abs(haskind[:, :3] / damping[:, :3] - 1)
    print(f"\nhemisphere Haskind error surge, sway, heave: {error.max(axis=0).round(4)}")
    assert error.max() < 0.05
    heave, _ = haskind_error(hemisphere, power, 1.4, "hemisphere")
    assert heave < 0.05


@pytest.mark.slow
def test_a_second_call_is_read_from_the_cache_and_a_changed_setting_is_not(monkeypatch):
    calls = []
    real = solver._solve

    def counting(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(solver, "_solve", counting)
    hull = Hull.box(10.0, 6.0, 6.0, reference_point=(5.0, 0.0, 3.0), divisions=3, name="box")
    kw = dict(waterline=3.0, frequencies=[0.8, 1.6], headings=[0.0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bem.BEMWarning)
        first = bem.capytaine(hull, **kw)
        second = bem.capytaine(hull, **kw)
        assert len(calls) == 1
        np.testing.assert_array_equal(first.added_mass, second.added_mass)
        np.testing.assert_array_equal(first.excitation, second.excitation)
        assert second.attrs["cache_file"] == first.attrs["cache_file"]
        bem.capytaine(hull, **{**kw, "frequencies": [0.8, 1.7]})
        assert len(calls) == 2
        bem.capytaine(hull, **kw, rho=1000.0)
        assert len(calls) == 3
        bem.capytaine(hull, **kw, cache=False)
        assert len(calls) == 4


@pytest.mark.slow
def test_the_coarse_demo_mesh_reproduces_the_shipped_data_within_the_recorded_mesh_change():
    """scripts/make_demo_bem.py's coarse mesh (Resolution as there) through the package:
    its A and B at a few frequencies, and A_inf, differ from the shipped fine-mesh data
    by no more than the script recorded between the two meshes (``coarse_vs_fine_change``,
    per DOF, relative to the element's maximum over frequency), plus 1 %."""
    from lossofload.demo.ship import BEM_FILE, data_path, demo_hydrodata
    from lossofload.io.netcdf3 import read_netcdf3

    coarse = Resolution(dx_mid=7.5, dx_end=4.5, n_bottom=3, n_bilge=3, dz_side=2.25, n_deck=2, n_pontoon_y=3)
    hull = HullParticulars.demo().hull(coarse)
    shipped = demo_hydrodata()
    omega = shipped.omega[[5, 11, 17, 23]]  # 0.3, 0.6, 0.9, 1.2 rad/s
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bem.BEMWarning)
        warnings.simplefilter("ignore", HydroDataWarning)
        got = bem.capytaine(hull, waterline=9.0, frequencies=omega, headings=(), g=9.80665)
    recorded = json.loads(read_netcdf3(data_path(BEM_FILE)).attrs["coarse_vs_fine_change"])
    pick = np.searchsorted(shipped.omega, omega)
    for i, dof in enumerate(shipped.dofs):
        for name, mine, ref in (("A", got.added_mass, shipped.added_mass),
                                ("B", got.radiation_damping, shipped.radiation_damping)):
            scale = np.max(np.abs(ref[:, i, i]))
            change = np.max(np.abs(mine[:, i, i] - ref[pick, i, i])) / scale
            assert change <= recorded[dof][name] + 0.01, (dof, name, change, recorded[dof][name])
        change = abs(got.added_mass_inf[i, i] - shipped.added_mass_inf[i, i]) / abs(shipped.added_mass_inf[i, i])
        assert change <= recorded[dof]["A_inf"] + 0.01, (dof, "A_inf", change)
