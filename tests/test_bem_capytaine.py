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
scripts/make_demo_bem.py and make_demo_excitation.py.
"""
from __future__ import annotations

import math
import time
import warnings

import numpy as np
import pytest

pytest.importorskip("capytaine")

from lossofload import bem  # noqa: E402
from lossofload.bem import solver  # noqa: E402
from lossofload.hulls.parametric import HullParticulars  # noqa: E402
from lossofload.hydrostatics.hull import Hull  # noqa: E402
from lossofload.radiation.hydrodata import HydroDataWarning  # noqa: E402
from test_excitation import haskind_error  # noqa: E402

RADIUS = 5.0


@pytest.fixture(autouse=True)
def own_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("LOSSOFLOAD_CACHE_DIR", str(tmp_path / "cache"))


#: the hemisphere's centre, off the mesh's origin, so that the excitation's phase is moved
#: from Capytaine's reference (the wave at (0, 0) of the mesh) to the reference point
CENTRE = (20.0, 10.0, 0.0)


@pytest.fixture(scope="module")
def hemisphere(tmp_path_factory):
    """A sphere of radius 5 m centred on its waterline z = 0 (1280 faces, 640 wetted),
    about its centre, at three frequencies and four headings."""
    import os

    old = os.environ.get("LOSSOFLOAD_CACHE_DIR")
    os.environ["LOSSOFLOAD_CACHE_DIR"] = str(tmp_path_factory.mktemp("cache"))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", HydroDataWarning)  # couplings asymmetric at the mesh's resolution
            hull = Hull.sphere(RADIUS, centre=CENTRE, reference_point=CENTRE, subdivisions=3, name="hemisphere")
            return bem.capytaine(hull, waterline=0.0, frequencies=[0.6, 1.0, 1.4],
                                 headings=np.radians([0.0, 90.0, 180.0, 270.0]), n_jobs=1, n_threads=None)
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
    np.testing.assert_array_equal(hemisphere.reference_point, CENTRE)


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
def test_the_long_wave_excitation_has_the_package_phase_at_the_reference_point(hemisphere):
    """Package convention (docs/conventions.md): a wave of elevation cos(omega t) at the
    reference point's plan position. In long waves (k R = 0.18 at 0.6 rad/s) the heave
    force is in phase with the elevation there, rho g A_wp - omega^2 (rho V + A_33) to
    first order in k R (its magnitude within 3 %), and the surge force (heading 0) and
    sway force (90 deg) lead it by a quarter period, the water's acceleration: X = +i |X|.
    Capytaine's own phase (at the mesh's origin, 20 m and 10 m away, k x = 0.73 and
    0.37 rad) or its sign of time (X = -i |X|) are off by far more than the 0.1 rad
    allowed."""
    x = hemisphere.excitation[0]  # 0.6 rad/s: (headings, DOFs)
    assert np.abs(np.angle(x[:, 2])).max() < 0.1
    assert np.angle(x[0, 0]) == pytest.approx(np.pi / 2, abs=0.1)
    assert np.angle(x[1, 1]) == pytest.approx(np.pi / 2, abs=0.1)
    rho, g, w = hemisphere.rho, hemisphere.g, hemisphere.omega[0]
    long_wave = rho * g * math.pi * RADIUS ** 2 - w ** 2 * (rho * 2 / 3 * math.pi * RADIUS ** 3
                                                            + hemisphere.added_mass[0, 2, 2])
    assert np.abs(x[:, 2]) == pytest.approx(long_wave, rel=0.03)


@pytest.mark.slow
def test_a_second_call_is_read_from_the_cache_and_a_changed_setting_is_not(monkeypatch):
    """The cache returns the same data without Capytaine; another frequency, rho, or
    cache=False solve again. The box's heave natural frequency (1.28 .. 1.81 rad/s, with
    and without added mass) lies beyond 1.6 rad/s, and its 3.3 m panels are coarse for
    3 rad/s (wavelength 6.8 m): both are warned about."""
    calls = []
    real = solver._solve

    def counting(*args, **kwargs):
        calls.append(1)
        return real(*args, **kwargs)

    monkeypatch.setattr(solver, "_solve", counting)
    hull = Hull.box(10.0, 6.0, 6.0, reference_point=(5.0, 0.0, 3.0), divisions=3, name="box")
    kw = dict(waterline=3.0, frequencies=[0.8, 1.6], headings=[0.0])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)  # the coarse box's couplings
        with pytest.warns(bem.BEMWarning, match=r"the heave natural frequency \(about 1.28 .. 1.81 rad/s"):
            first = bem.capytaine(hull, **kw)
        t0 = time.perf_counter()
        with pytest.warns(bem.BEMWarning):
            second = bem.capytaine(hull, **kw)
        print(f"\ncache hit in {time.perf_counter() - t0:.3f} s, solve {first.attrs['solve_seconds']:.2f} s")
        assert len(calls) == 1
        np.testing.assert_array_equal(first.added_mass, second.added_mass)
        np.testing.assert_array_equal(first.added_mass_inf, second.added_mass_inf)
        np.testing.assert_array_equal(first.excitation, second.excitation)
        assert second.attrs["cache_file"] == first.attrs["cache_file"]
        assert second.attrs["settings"]["omega"] == [0.8, 1.6]
        with pytest.warns(bem.BEMWarning, match=r"largest panel \(radius .* is coarse for omega >= 3 rad/s"):
            bem.capytaine(hull, **{**kw, "frequencies": [0.8, 1.6, 3.0]})
        assert len(calls) == 2
        with pytest.warns(bem.BEMWarning):
            bem.capytaine(hull, **kw, rho=1000.0)
        assert len(calls) == 3
        with pytest.warns(bem.BEMWarning):
            bem.capytaine(hull, **kw, cache=False)
        assert len(calls) == 4


@pytest.mark.slow
def test_a_port_starboard_symmetric_hull_has_no_symmetric_antisymmetric_coupling():
    """A parametric hull without a pontoon is port-starboard symmetric: surge, heave and
    pitch do not couple with sway, roll and yaw (0.009 of the elements' scale measured,
    the triangulation being not quite mirror-symmetric; 2 % allowed, which a reference
    point 1 m off the centre line exceeds: 0.35 in heave-roll), while surge-pitch and
    sway-roll do (0.89 and 0.56 here); A is symmetric to 2 % before symmetrisation. The
    coarser mesh's change is reported in attrs."""
    p = HullParticulars(100.0, 20.0, 10.0, 5.0, fullness=2.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)
        hydro = bem.capytaine(p, panel_size=8.0, frequencies=[0.6, 1.1, 1.6], headings=(), convergence=True)
    a = hydro.added_mass
    scale = np.max(np.abs(np.diagonal(a, axis1=1, axis2=2)), axis=0)
    rel = np.max(np.abs(a), axis=0) / np.sqrt(np.outer(scale, scale))
    symmetric, antisymmetric = [0, 2, 4], [1, 3, 5]
    print(f"\nlargest symmetric-antisymmetric coupling {rel[np.ix_(symmetric, antisymmetric)].max():.4f}")
    assert rel[np.ix_(symmetric, antisymmetric)].max() < 0.02
    print(f"surge-pitch {rel[0, 4]:.2f}, sway-roll {rel[1, 3]:.2f}")
    assert rel[0, 4] > 0.5 and rel[1, 3] > 0.5
    assert float(hydro.quality()["added_mass_asymmetry"].max()) < 0.02
    change = hydro.attrs["convergence"]
    assert change["coarse_mesh_hull_panels"] < hydro.attrs["mesh_hull_panels"]
    assert np.shape(change["A"]) == (6, 6) and 0 < change["A_diagonal_max"] < 0.5
    assert 0 < change["A_inf_diagonal_max"] < 0.5


@pytest.mark.slow
def test_the_lid_removes_the_irregular_frequency_of_a_box():
    """A 10 x 10 m box at 5 m draught: the interior Dirichlet problem's first eigenvalue,
    k = pi sqrt(1/L^2 + 1/B^2), omega^2 = g k coth(k T), is 2.112 rad/s. Without a lid
    the heave added mass jumps there (its deviation from the line through its neighbours
    0.65 of its range, the damping negative); with the lid the curve is smooth (0.004)."""
    k = math.pi * math.sqrt(2) / 10.0
    irregular = math.sqrt(9.81 * k / math.tanh(k * 5.0))
    hull = Hull.box(10.0, 10.0, 8.0, reference_point=(5.0, 0.0, 5.0), divisions=4, name="box")
    omega = np.round(np.arange(1.95, 2.26, 0.03), 4)
    spikes = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)
        warnings.simplefilter("ignore", bem.BEMWarning)
        for lid in (False, True):
            hydro = bem.capytaine(hull, waterline=5.0, frequencies=omega, headings=(), lid=lid)
            spikes[lid] = hydro.quality()["added_mass_spike"].values[:, 2, 2]
    worst = int(np.nanargmax(spikes[False]))
    print(f"\nirregular frequency {irregular:.3f} rad/s; spike without lid {np.nanmax(spikes[False]):.3f} at "
          f"{omega[worst]} rad/s, with lid {np.nanmax(spikes[True]):.4f}")
    assert abs(omega[worst] - irregular) < 0.03
    assert np.nanmax(spikes[False]) > 0.2
    assert np.nanmax(spikes[True]) < 0.02


@pytest.mark.slow
@pytest.mark.subprocess
def test_importing_lossofload_bem_does_not_import_capytaine():
    import subprocess
    import sys

    code = ("import sys, lossofload, lossofload.bem, lossofload.hulls; lossofload.bem.capytaine; "
            "print('capytaine' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


@pytest.mark.slow
def test_the_package_reproduces_the_shipped_demo_data_at_the_scripts_settings():
    """The demo's particulars at the default BEM panel size are the mesh of
    scripts/make_demo_bem.py and make_demo_excitation.py (1956 hull and 377 lid panels),
    solved at their settings (g = 9.80665 m/s^2, the eight headings): A, B, A_inf and the
    excitation at two of the shipped frequencies agree with the shipped files to 1e-6 of
    each element's scale (the same solve; only the floating-point order may differ)."""
    from lossofload.demo.ship import demo_excitation

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)  # the shipped data's own couplings
        shipped = demo_excitation()
        got = bem.capytaine(HullParticulars.demo(), frequencies=[0.5, 1.0], g=9.80665, headings=shipped.headings)
    assert (got.attrs["mesh_hull_panels"], got.attrs["mesh_lid_panels"]) == (1956, 377)
    pick = np.searchsorted(shipped.omega, [0.5, 1.0])
    for name in ("added_mass", "radiation_damping"):
        ref = getattr(shipped, name)
        scale = np.max(np.abs(np.diagonal(ref, axis1=1, axis2=2)), axis=0)
        np.testing.assert_allclose(getattr(got, name), ref[pick], rtol=0, atol=1e-6 * scale.min())
    scale = np.abs(np.diagonal(shipped.added_mass_inf)).min()
    np.testing.assert_allclose(got.added_mass_inf, shipped.added_mass_inf, rtol=0, atol=1e-6 * scale)
    x_scale = np.max(np.abs(shipped.excitation), axis=(0, 1))
    np.testing.assert_allclose(np.abs(got.excitation - shipped.excitation[pick]) / x_scale, 0.0, atol=1e-6)


@pytest.mark.slow
def test_a_froude_scaled_ship_has_froude_scaled_data():
    """A ship ``lam`` = 2.5 times as large (its mesh exactly the original's times lam) at
    the frequencies over sqrt(lam): A scales as lam^(3 + r), B as lam^(2.5 + r), A_inf as
    A, r the number of rotational indices, the excitation as lam^(2 + r). Capytaine is
    dimensionally consistent and its Green function tabulated in k R and k z, so the data
    agree to rounding (1e-15 measured; 1e-9 allowed); the default frequencies of the
    larger ship are the smaller one's over sqrt(lam)."""
    from lossofload.hulls.parametric import Pontoon

    lam = 2.5
    ship = HullParticulars(60.0, 12.0, 6.0, 3.0, fullness=2.0, pontoon=Pontoon(21.0, 30.0, 4.0, 1.5))
    omega = np.array([0.7, 1.2])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)
        warnings.simplefilter("ignore", bem.BEMWarning)
        small = bem.capytaine(ship, panel_size=8.0, frequencies=omega, headings=[0.0, np.pi / 2])
        large = bem.capytaine(ship.scaled(lam), panel_size=8.0 * lam, frequencies=omega / math.sqrt(lam),
                              headings=[0.0, np.pi / 2])
    rotational = np.array([0, 0, 0, 1, 1, 1])
    power = 3 + rotational[:, None] + rotational[None, :]
    for name, extra in (("added_mass", 0.0), ("radiation_damping", -0.5)):
        ref = getattr(small, name)
        scale = np.max(np.abs(np.diagonal(ref, axis1=1, axis2=2)), axis=0)
        error = np.abs(getattr(large, name) / lam ** (power + extra) - ref) / np.sqrt(np.outer(scale, scale))
        assert error.max() < 1e-9, name
    scale = np.abs(np.diagonal(small.added_mass_inf))
    error = np.abs(large.added_mass_inf / lam ** power - small.added_mass_inf) / np.sqrt(np.outer(scale, scale))
    assert error.max() < 1e-9
    x_scale = np.max(np.abs(small.excitation), axis=(0, 1))
    assert np.max(np.abs(large.excitation / lam ** (2 + rotational) - small.excitation) / x_scale) < 1e-9
    np.testing.assert_allclose(bem.default_frequencies(150.0 * lam), bem.default_frequencies(150.0) / math.sqrt(lam),
                               rtol=1e-14)
