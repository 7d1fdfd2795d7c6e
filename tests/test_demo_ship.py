"""The demo heavy-lift ship and its package data: the hull, its mesh and table files.

References: the particulars of the dissertation's test case (docs/model.md, "Test case";
Tables 3.2, 3.3 of the dissertation), the exact hydrostatics of the mesh for the table, an
independent mesh library (trimesh) for closedness and orientation, and the parametric
generator for the committed mesh. ``pytest -s`` prints the measured numbers.
"""
import time
from dataclasses import replace
from importlib import resources

import numpy as np
import pytest
from lossofload.constants import GRAVITY
from lossofload.demo import ship as demo_ship
from lossofload.hydrostatics.equilibrium import equilibrium, linearize, righting_lever
from lossofload.hydrostatics.exact import hydrostatics
from lossofload.radiation.hydrodata import DOF_NAMES
from passivity_reference import assert_certificate_agrees

KG = 11.61  # m, Table 3.3, with the load
GM_DISSERTATION = 4.49  # m, free trim


@pytest.fixture(scope="module")
def hull():
    return demo_ship.demo_hull()


@pytest.fixture(scope="module")
def upright(hull):
    # the reference point lies on the design waterline: z = 0 is the design draught
    return hydrostatics(hull, 0.0, rho=demo_ship.RHO)


@pytest.fixture(scope="module")
def cog(hull, upright):
    """Ship COG (hull coordinates) of an upright, untrimmed ship at KG 11.61 m: above the
    centre of buoyancy (the pontoon puts it 0.8 m to starboard of the centre line)."""
    cob = upright.centre_of_buoyancy + hull.reference_point
    return np.array([cob[0], cob[1], KG])


def test_displacement_at_design_draught_is_23300_t(upright):
    displacement = float(upright.volume) * demo_ship.RHO
    print(f"\ndisplacement at 9.00 m: {displacement / 1e3:.3f} t")
    assert abs(displacement / demo_ship.DISPLACEMENT - 1) < 0.005


def test_main_particulars(hull):
    lo, hi = hull.bounds
    x0, x1, width, z0, z1 = demo_ship.demo_parameters().pontoon
    assert hi[0] == pytest.approx(demo_ship.LPP, abs=1e-9)  # stem at FP
    assert lo[0] == pytest.approx(-4.0, abs=1e-9)  # transom aft of AP
    assert hi[1] == pytest.approx(demo_ship.BEAM / 2, abs=1e-9)  # port side: the hull
    assert lo[1] == pytest.approx(-demo_ship.BEAM / 2 - width, abs=1e-9)  # starboard: the pontoon
    assert (lo[2], hi[2]) == pytest.approx((0.0, demo_ship.DEPTH), abs=1e-9)
    # the design waterline runs from the AP to the FP (Lpp is measured on it)
    wl = hydrostatics(hull, 0.0, rho=demo_ship.RHO)
    half = hull.vertices[:, 1] >= 0  # port half: no pontoon
    near = np.abs(hull.vertices[:, 2] - 9.0) < 1.0
    xs = hull.vertices[half & near, 0]
    assert xs.max() == pytest.approx(demo_ship.LPP)
    assert float(wl.waterplane_area) > 0


@pytest.mark.slow
def test_mesh_is_closed_and_outward(hull):
    # Hull checks and repairs on construction; the committed mesh needs no repair at all
    assert all(v == 0 for k, v in hull.repairs.items()), hull.repairs
    assert hull.volume > 0
    # independently: trimesh's manifold and winding checks, and outward normals
    trimesh = pytest.importorskip("trimesh")
    mesh = trimesh.Trimesh(np.array(hull.vertices), np.array(hull.faces), process=False)
    assert mesh.is_watertight and mesh.is_winding_consistent
    assert mesh.volume == pytest.approx(hull.volume, rel=1e-12)
    assert mesh.volume > 0  # positive signed volume: normals point out
    # and locally: deck faces point up, bottom faces down, port side faces to port
    t = hull.triangles
    n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
    deck = np.all(t[:, :, 2] == demo_ship.DEPTH, axis=1)
    bottom = np.all(t[:, :, 2] == 0.0, axis=1)
    port = np.all(t[:, :, 1] == demo_ship.BEAM / 2, axis=1)
    assert deck.sum() > 100 and bottom.sum() > 100 and port.sum() > 100
    assert np.all(n[deck, 2] > 0) and np.all(n[bottom, 2] < 0) and np.all(n[port, 1] > 0)


@pytest.mark.slow
def test_committed_mesh_is_the_generator_output(hull):
    """The mesh file is data, the generator is the source: they must agree."""
    made = demo_ship.make_demo_hull(demo_ship.demo_parameters())
    np.testing.assert_allclose(made.vertices, hull.vertices, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(made.faces, hull.faces)
    np.testing.assert_array_equal(made.reference_point, demo_ship.REFERENCE_POINT)


@pytest.mark.slow
def test_fullness_is_the_root_of_the_displacement_equation():
    """The committed fullness exponent is the root that solve_fullness finds: the volume
    at design draught crosses the target between fullness -+ 1e-6 (fuller is heavier)."""
    p = demo_ship.demo_parameters()
    target = demo_ship.DISPLACEMENT / demo_ship.RHO
    vol = [float(hydrostatics(demo_ship.make_demo_hull(replace(p, fullness=p.fullness + d)), 0.0).volume)
           for d in (-1e-6, 1e-6)]
    assert vol[0] < target < vol[1]


def test_form_coefficients_and_stability_are_plausible(hull, upright, cog):
    p = demo_ship.demo_parameters()
    bare = hydrostatics(demo_ship.make_demo_hull(replace(p, pontoon=None)), 0.0, rho=demo_ship.RHO)
    lbt = demo_ship.LPP * demo_ship.BEAM * demo_ship.DRAUGHT
    cb, cb_total = float(bare.volume) / lbt, float(upright.volume) / lbt
    cwp = float(bare.waterplane_area) / (demo_ship.LPP * demo_ship.BEAM)
    kb = float(upright.centre_of_buoyancy[2]) + demo_ship.DRAUGHT
    bm = float(upright.transverse_metacentric_radius)
    kb_bare = float(bare.centre_of_buoyancy[2]) + demo_ship.DRAUGHT
    gm_bare = kb_bare + float(bare.transverse_metacentric_radius) - KG
    lcb = float(upright.centre_of_buoyancy[0]) + demo_ship.REFERENCE_POINT[0]
    # GM from the stiffness (z, roll, pitch) about the COG: heave free (the COG lies off the
    # centre line, over the centre of buoyancy, not over the waterplane centroid, so fixed
    # heave would add rho g A (y_F - y_G)^2), then heave and trim free (the dissertation's)
    lin = linearize(hull, demo_ship.DISPLACEMENT, cog)
    k = lin.stiffness

    def schur(free):
        return k[1, 1] - k[1, free] @ np.linalg.solve(k[np.ix_(free, free)], k[free, 1])

    weight = demo_ship.DISPLACEMENT * GRAVITY  # linearize's default g
    gm_fixed, gm_free = schur([0]) / weight, schur([0, 2]) / weight
    print(f"\nCb hull {cb:.4f} (with pontoon {cb_total:.4f}), Cwp hull {cwp:.3f}, LCB {lcb:.2f} m from AP, "
          f"KB {kb:.3f} m, BM {bm:.3f} m, KM {kb + bm:.3f} m; GM at KG {KG}: {gm_fixed:.3f} m fixed trim, "
          f"{gm_free:.3f} m free trim (dissertation {GM_DISSERTATION} m); without the pontoon "
          f"{gm_bare:.3f} m")
    assert 0.53 < cb < 0.65  # a fine multi-purpose / heavy-lift hull
    assert 0.65 < cwp < 0.85
    assert 0.52 < kb / demo_ship.DRAUGHT < 0.58  # KB/T of ship forms
    assert 0.4 * demo_ship.LPP < lcb < 0.55 * demo_ship.LPP
    assert kb + bm == pytest.approx(KG + gm_fixed, abs=1e-3)  # KM = KB + BM
    assert 3.5 < gm_free < 5.5  # of the order of the dissertation's 4.49 m
    assert gm_free <= gm_fixed + 1e-9  # freeing trim never adds stiffness
    assert gm_bare < gm_free - 2.0  # the pontoon is what makes the ship stiff enough


@pytest.fixture(scope="module")
def gz(hull, cog):
    return righting_lever(hull, demo_ship.DISPLACEMENT, cog, np.radians(np.arange(0.0, 91.0, 5.0)))


def test_lever_arm_curve_is_that_of_a_stable_ship(gz):
    vanish = gz.attrs["angle_of_vanishing_stability_deg"]
    heel_at_max = float(np.degrees(gz.heel.values[np.argmax(gz.righting_lever.values)]))
    print(f"\nGZ max {float(gz.righting_lever.max()):.3f} m at {heel_at_max:.0f} deg, vanishing at {vanish:.1f} deg")
    assert abs(gz.attrs["equilibrium_heel_deg"]) < 1e-6
    assert 40 < vanish < 90
    assert float(gz.righting_lever.max()) > 1.0


# ---------------------------------------------------------------------- table
@pytest.fixture(scope="module")
def table():
    t0 = time.perf_counter()
    tab = demo_ship.demo_table()
    print(f"\ntable loaded in {time.perf_counter() - t0:.2f} s: {tab}")
    return tab


def test_table_matches_exact_integration_at_random_poses(table, hull, gz):
    rng = np.random.default_rng(5)  # not the seed of the script's own measurement
    n = 400
    z = rng.uniform(table.z[0], table.z[-1], n)
    heel = rng.uniform(-np.pi, np.pi, n)
    trim = rng.uniform(table.trim[0], table.trim[-1], n)
    exact = hydrostatics(hull, z, heel, trim, rho=table.rho, g=table.g)
    w = table.evaluate(z, heel, trim)
    weight = demo_ship.DISPLACEMENT * table.g
    max_moment = weight * float(gz.righting_lever.max())
    e_f = np.max(np.abs(w[:, 0] - exact.buoyancy)) / weight
    e_mx = np.max(np.abs(w[:, 1] - exact.moment[:, 0])) / max_moment
    e_my = np.max(np.abs(w[:, 2] - exact.moment[:, 1])) / np.max(np.abs(exact.moment[:, 1]))
    print(f"\ntable error at {n} random poses: fz {e_f:.2e} of the displacement force, mx {e_mx:.2e} "
          f"of the max righting moment, my {e_my:.2e} of the max trimming moment")
    assert e_f < 5e-3 and e_mx < 5e-3 and e_my < 5e-3


def test_table_covers_free_floating_at_every_heel(table, hull, cog):
    """Heave and trim of the free-floating ship over the full circle stay inside the grid,
    with room for motions; equilibrium and GM from the table match the exact ones."""
    heel = np.radians(np.arange(-180.0, 180.0, 10.0))
    gz_t = righting_lever(table, demo_ship.DISPLACEMENT, cog, heel)
    gz_e = righting_lever(hull, demo_ship.DISPLACEMENT, cog, heel, rho=demo_ship.RHO)
    z, trim = gz_t.z.values, gz_t.trim.values
    assert table.z[0] + 2.0 < z.min() and z.max() < table.z[-1] - 2.0
    assert table.trim[0] + 0.02 < trim.min() and trim.max() < table.trim[-1] - 0.02
    err = np.max(np.abs(gz_t.righting_lever.values - gz_e.righting_lever.values))
    print(f"\nGZ over the full circle, table vs exact: max difference {err * 1e3:.1f} mm "
          f"(GZ max {float(np.max(np.abs(gz_e.righting_lever))):.2f} m)")
    assert err < 5e-3 * float(np.max(np.abs(gz_e.righting_lever)))
    eq = equilibrium(table, demo_ship.DISPLACEMENT, cog)
    assert abs(eq.z) < 1e-3 and abs(eq.heel) < 1e-4 and abs(eq.trim) < 1e-4
    assert table.potential is not None  # the energy audit needs it


# ---------------------------------------------------------------------- BEM
@pytest.fixture(scope="module")
def hydro():
    return demo_ship.demo_hydrodata()


def test_bem_data_load_and_are_finite_and_symmetric(hydro):
    assert hydro.dofs == DOF_NAMES
    assert hydro.rho == demo_ship.RHO and np.isinf(hydro.water_depth)
    np.testing.assert_allclose(hydro.reference_point, demo_ship.REFERENCE_POINT, atol=1e-12)
    assert hydro.omega[0] <= 0.05 + 1e-9 and hydro.omega[-1] >= 3.0 - 1e-9
    assert np.all(np.diff(hydro.omega) > 0) and len(hydro.omega) >= 50
    a_inf = hydro.added_mass_inf
    assert a_inf is not None
    for m in (hydro.added_mass, hydro.radiation_damping, a_inf[None]):
        assert np.all(np.isfinite(m))
        scale = np.sqrt(np.abs(np.einsum("...ii->...i", m))[..., :, None]
                        * np.abs(np.einsum("...ii->...i", m))[..., None, :])
        assert np.max(np.abs(m - np.swapaxes(m, -1, -2)) / (scale + 1e-30)) < 0.05
    # physical: positive diagonal damping and infinite-frequency added mass
    diag_b = np.einsum("wii->wi", hydro.radiation_damping)
    assert np.all(diag_b >= -1e-3 * diag_b.max(0))
    assert np.all(np.diag(a_inf) > 0)
    assert np.all(np.linalg.eigvalsh(0.5 * (a_inf + a_inf.T)) > -1e-6 * np.abs(a_inf).max())


def test_bem_magnitudes_are_those_of_this_ship(hydro, upright):
    """Heave added mass and roll/heave damping peaks of the right order for the hull."""
    mass = float(upright.volume) * demo_ship.RHO
    a33_inf = hydro.added_mass_inf[2, 2]
    assert 0.4 * mass < a33_inf < 2.0 * mass
    b33 = hydro.radiation_damping[:, 2, 2]
    w_peak = hydro.omega[np.argmax(b33)]
    b44 = hydro.radiation_damping[:, 3, 3]
    print(f"\nA33_inf / m = {a33_inf / mass:.2f}; B33 peaks at {w_peak:.2f} rad/s, B44 at "
          f"{hydro.omega[np.argmax(b44)]:.2f} rad/s; B33(3 rad/s) / max = {b33[-1] / b33.max():.3f}")
    assert 0.3 < w_peak < 2.0
    assert b33[-1] < 0.1 * b33.max()  # the range reaches the tail


def test_natural_roll_period_is_that_of_a_stiff_heavy_lift_ship(hydro, cog):
    """Roll period from GM 4.48 m, the test case's roll radius of gyration 12.43 m and the
    BEM roll added mass about the COG at the period's frequency (fixed point)."""
    mass, radius = demo_ship.DISPLACEMENT, 12.43
    at_cog = hydro.transferred(cog)
    stiffness = mass * 9.80665 * 4.48
    omega = 0.5
    for _ in range(20):
        a44 = np.interp(omega, at_cog.omega, at_cog.added_mass[:, 3, 3])
        omega = np.sqrt(stiffness / (mass * radius ** 2 + a44))
    print(f"\nnatural roll period {2 * np.pi / omega:.2f} s (A44 / I44 = {a44 / (mass * radius ** 2):.2f})")
    assert 9.0 < 2 * np.pi / omega < 18.0
    assert 0.05 < a44 / (mass * radius ** 2) < 0.5


def test_order_14_fit_is_passive(hydro):
    t0 = time.perf_counter()
    model = demo_ship.demo_radiation(14)
    dt = time.perf_counter() - t0
    margin = float(min(np.min(model.min_eigenvalue()), model.asymptotic_margin()))
    worst = max(r["damping_error"] for r in model.fit_report() if r["element"][0] == r["element"][1])
    print(f"\norder-14 fit: {dt:.2f} s, {model.n_states} states, passivity margin {margin:.3g}, "
          f"worst diagonal damping error {worst:.3f}")
    assert assert_certificate_agrees(model).passive  # the shipped fit, as loaded: proven (is_passive)
    assert worst < 0.05
    assert demo_ship.demo_radiation(14) is model  # cached


def test_package_data_are_small():
    total = 0
    from lossofload.demo.condition_file import CONDITION_FILE

    for name in (demo_ship.MESH_FILE, demo_ship.TABLE_FILE, demo_ship.BEM_FILE, demo_ship.EXCITATION_FILE,
                 demo_ship.RADIATION_FILE, CONDITION_FILE):
        path = demo_ship.data_path(name)
        with resources.as_file(path) as p:
            total += p.stat().st_size
    print(f"\npackage data: {total / 1e6:.2f} MB")
    assert total < 5e6


@pytest.mark.slow
def test_the_shipped_radiation_fit_is_what_a_fresh_fit_gives():
    """demo_radiation(14) loads data/demo_ship_radiation.npz instead of fitting: it must be
    the fit of the shipped BEM data by today's code (else run scripts/make_demo_radiation.py).

    Checked against what the artefact must satisfy, not against the bits one NumPy or SciPy
    produces (the refinement's least squares round differently from release to release):
    the input key; every element's stated errors are its errors against the shipped data;
    a fresh fit differs from it by less than a thousandth of those errors, so the two are
    the same fit at the accuracy either claims (a change of the fitting code moves a fit
    by a fraction of its error, far above this); and the shipped model is passive."""
    import warnings

    from lossofload.radiation.fit import fit_radiation
    from lossofload.radiation.model import load_model
    from lossofload.radiation.refine import ElementData

    with resources.as_file(demo_ship.data_path(demo_ship.RADIATION_FILE)) as path:
        shipped, extra = load_model(path)
    assert extra["data_key"] == demo_ship.radiation_data_key(demo_ship.RADIATION_ORDER)
    hydro = demo_ship.demo_hydrodata()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fresh = fit_radiation(hydro, order=demo_ship.RADIATION_ORDER)
    assert demo_ship.demo_radiation(14) is not fresh and demo_ship.demo_radiation(14).n_states == fresh.n_states
    a_inf_scale = np.max(np.abs(np.diag(fresh.added_mass_inf)))
    np.testing.assert_allclose(shipped.added_mass_inf, fresh.added_mass_inf, rtol=0, atol=1e-12 * a_inf_scale)
    assert len(shipped.elements) == len(fresh.elements)
    for a, b in zip(shipped.elements, fresh.elements):
        assert (a.influenced, a.radiating, list(a.origin)) == (b.influenced, b.radiating, list(b.origin))
        i, j = a.influenced, a.radiating
        # the kernel samples do not enter the two errors checked here
        data = ElementData(hydro.omega, hydro.radiation_damping[:, i, j],
                           hydro.added_mass[:, i, j] - fresh.added_mass_inf[i, j], [0.0], [1.0])
        damping_error, added_mass_error, _ = data.errors(a.poles, a.residues, a.pair)
        assert damping_error == pytest.approx(a.damping_error, rel=1e-9)
        assert added_mass_error == pytest.approx(a.added_mass_error, rel=1e-9)
        b_peak, a_peak, _ = data.peaks
        h_a, h_b = a.transfer(hydro.omega), b.transfer(hydro.omega)
        assert np.max(np.abs(h_a.real - h_b.real)) < 1e-3 * a.damping_error * b_peak
        assert np.max(np.abs(h_a.imag - h_b.imag) / hydro.omega) < 1e-3 * a.added_mass_error * a_peak
        assert b.damping_error == pytest.approx(a.damping_error, rel=1e-3)
    assert shipped.is_passive()


def test_a_model_survives_save_and_load_bit_for_bit(tmp_path):
    from lossofload.radiation.model import load_model, save_model

    model = demo_ship.demo_radiation(14)
    save_model(model, tmp_path / "m.npz", note="x")
    back, extra = load_model(tmp_path / "m.npz")
    assert extra == {"note": "x"}
    for k, v in model.state_arrays().items():
        np.testing.assert_array_equal(back.state_arrays()[k], v)
    assert back.dofs == model.dofs and back.passivity_margin == model.passivity_margin
