"""HydrostaticTable: layout, C1 scheme, range errors, storage, and accuracy against the
exact integration at random off-grid poses.

The accuracy test uses a box barge, whose sharp bilges and deck edges make it a harder
case for a smooth interpolant than a ship hull."""
import numpy as np
import pytest
from lossofload.errors import InputError
from lossofload.hydrostatics.exact import hydrostatics
from lossofload.hydrostatics.hull import Hull
from lossofload.hydrostatics.table import HydrostaticTable, TableRangeError

L, B, D, T, KG = 120.0, 20.0, 12.0, 5.0, 6.0
Z_EQ = KG - T  # reference point (midship, CL, KG) above water when upright


@pytest.fixture(scope="module")
def barge():
    return Hull.box(L, B, D, reference_point=(L / 2, 0.0, KG), divisions=2)


@pytest.fixture(scope="module")
def table(barge):
    return HydrostaticTable.from_hull(barge, z=(Z_EQ - 6, Z_EQ + 6, 33), n_heel=72, trim=(-0.1, 0.1, 9))


@pytest.fixture(scope="module")
def fine_table(barge):
    """Half the spacings of ``table``."""
    return HydrostaticTable.from_hull(barge, z=(Z_EQ - 6, Z_EQ + 6, 65), n_heel=144, trim=(-0.1, 0.1, 17))


def synthetic(z, heel, trim):
    """Cubic in z and trim (reproduced exactly by not-a-knot splines), constant in heel."""
    f = (1 + z - 0.3 * z ** 2 + 0.05 * z ** 3) * (2 - trim + 4 * trim ** 3)
    return np.stack([f, 2 * f, -f], -1)


def synthetic_table(periodic_part=None):
    z = np.linspace(-2, 3, 6)
    heel = -np.pi + 2 * np.pi * np.arange(16) / 16
    trim = np.linspace(-0.3, 0.2, 5)
    zz, hh, tt = np.meshgrid(z, heel, trim, indexing="ij")
    w = synthetic(zz, hh, tt)
    if periodic_part is not None:
        w = w + periodic_part(hh)[..., None]
    return HydrostaticTable(z, heel, trim, w)


def test_scheme_reproduces_cubics_exactly():
    tab = synthetic_table()
    rng = np.random.default_rng(3)
    z, h, t = rng.uniform(-2, 3, 200), rng.uniform(-7, 7, 200), rng.uniform(-0.3, 0.2, 200)
    np.testing.assert_allclose(tab.evaluate(z, h, t), synthetic(z, h, t), rtol=1e-12, atol=1e-12)


def test_heel_is_periodic_and_c1_across_the_seam():
    tab = synthetic_table(lambda h: np.sin(h) + 0.5 * np.cos(2 * h))
    z, t = 0.4, -0.05
    seam = np.pi
    e = 1e-7
    left = tab.evaluate(z, seam - e, t)
    right = tab.evaluate(z, seam + e, t)
    np.testing.assert_allclose(left, right, atol=1e-6)
    np.testing.assert_allclose(tab.evaluate(z, 0.3, t), tab.evaluate(z, 0.3 + 4 * np.pi, t), rtol=1e-13)
    # slopes on both sides of a node and of the seam agree (C1)
    for x in (seam, tab.heel[5]):
        d_left = (tab.evaluate(z, x - e, t) - tab.evaluate(z, x - 2 * e, t)) / e
        d_right = (tab.evaluate(z, x + 2 * e, t) - tab.evaluate(z, x + e, t)) / e
        np.testing.assert_allclose(d_left, d_right, rtol=1e-4, atol=1e-4)
    # the periodic spline of sin(h) on 16 nodes: error well below a per cent
    h = np.linspace(-np.pi, np.pi, 101)
    exact = synthetic(z, h, t) + (np.sin(h) + 0.5 * np.cos(2 * h))[:, None]
    assert np.max(np.abs(tab.evaluate(z, h, t) - exact)) < 5e-3


@pytest.mark.slow
def test_nodes_are_reproduced_and_gradient_is_consistent(table):
    i, j, k = 7, 13, 3
    np.testing.assert_allclose(table.evaluate(table.z[i], table.heel[j], table.trim[k]),
                               table.wrench[i, j, k], rtol=1e-12, atol=1e-6)
    rng = np.random.default_rng(5)
    z, h, t = Z_EQ + rng.uniform(-1, 1, 5), rng.uniform(-3, 3, 5), rng.uniform(-0.05, 0.05, 5)
    w, grad = table.evaluate(z, h, t, gradient=True)
    steps = (1e-5, 1e-6, 1e-6)
    for c, s in enumerate(steps):
        args_p = [z, h, t]
        args_m = [z, h, t]
        args_p[c] = args_p[c] + s
        args_m[c] = args_m[c] - s
        fd = (table.evaluate(*args_p) - table.evaluate(*args_m)) / (2 * s)
        np.testing.assert_allclose(grad[..., c], fd, rtol=1e-5, atol=1e-6 * np.abs(w).max())


def test_out_of_range_raises_with_the_value(table):
    with pytest.raises(TableRangeError, match=r"heave z = 12.50* m of the reference point is outside"):
        table.evaluate(12.5, 0.0, 0.0)
    with pytest.raises(TableRangeError, match=r"trim = 0.20* rad \(11.459 deg\)"):
        table.evaluate(Z_EQ, 0.0, 0.2)
    with pytest.raises(InputError):
        table.evaluate(Z_EQ, np.nan, 0.0)
    # heel never goes out of range
    np.testing.assert_allclose(table.evaluate(Z_EQ, 3 * np.pi, 0.0), table.evaluate(Z_EQ, np.pi, 0.0))


def test_netcdf_round_trip(table, tmp_path):
    p = tmp_path / "table.nc"
    table.save(p)
    back = HydrostaticTable.load(p)
    np.testing.assert_array_equal(back.hermite, table.hermite)
    np.testing.assert_array_equal(back.reference_point, table.reference_point)
    x = (Z_EQ + 0.3, 0.7, 0.01)
    np.testing.assert_array_equal(back.evaluate(*x), table.evaluate(*x))
    np.testing.assert_array_equal(back.evaluate_potential(*x), table.evaluate_potential(*x))
    ds = table.to_dataset()
    assert ds["wrench"].dims == ("z", "heel", "trim", "component")
    assert list(ds["component"].values) == ["fz", "mx", "my"]


@pytest.mark.parametrize("writer", ["h5netcdf", "netcdf3", "scipy"])
def test_a_saved_table_loads_whichever_writer_wrote_it(table, tmp_path, writer):
    """``load`` reads the format the file is in (the default writer is h5netcdf when it is
    installed, as in the test extras, where SciPy's reader cannot read the file)."""
    if writer == "h5netcdf":
        pytest.importorskip("h5netcdf")
    p = tmp_path / f"{writer}.nc"
    table.save(p, engine=writer)
    back = HydrostaticTable.load(p)
    np.testing.assert_array_equal(back.hermite, table.hermite)
    np.testing.assert_array_equal(back.potential_hermite, table.potential_hermite)
    np.testing.assert_array_equal(back.reference_point, table.reference_point)


def test_a_file_that_cannot_be_read_is_refused_with_the_way_out(table, tmp_path, monkeypatch):
    from lossofload.io import netcdf

    p = tmp_path / "h5.nc"
    pytest.importorskip("h5netcdf")
    table.save(p, engine="h5netcdf")
    monkeypatch.setattr(netcdf, "_installed", lambda *modules: False)
    with pytest.raises(InputError, match=r"NetCDF4 \(HDF5\) file.*lossofload\[netcdf\]"):
        HydrostaticTable.load(p)
    junk = tmp_path / "junk.nc"
    junk.write_bytes(b"not a table")
    with pytest.raises(InputError, match="junk.nc: not a NetCDF file"):
        HydrostaticTable.load(junk)


def test_grid_validation():
    with pytest.raises(InputError, match="uniform"):
        HydrostaticTable([0, 1, 3, 4], -np.pi + np.arange(4) * np.pi / 2, [0, 1, 2, 3], np.zeros((4, 4, 4, 3)))
    with pytest.raises(InputError, match="heel grid"):
        HydrostaticTable([0, 1, 2, 3], np.linspace(-np.pi, np.pi, 4), [0, 1, 2, 3], np.zeros((4, 4, 4, 3)))


def table_errors(hull, table, n=3000, seed=0):
    """Max errors at random off-grid poses near the floating range, relative to the
    displacement force and to the maximum righting (roll) and trimming (pitch) moments."""
    rng = np.random.default_rng(seed)
    z = rng.uniform(Z_EQ - 3, Z_EQ + 3, n)
    heel = rng.uniform(-np.pi, np.pi, n)
    trim = rng.uniform(-0.05, 0.05, n)
    s = hydrostatics(hull, z, heel, trim, rho=table.rho, g=table.g)
    exact = np.stack([s.buoyancy, s.moment[:, 0], s.moment[:, 1]], -1)
    err = np.abs(table.evaluate(z, heel, trim) - exact).max(0)
    f0 = table.rho * table.g * L * B * T
    sweep = hydrostatics(hull, Z_EQ, np.linspace(0, np.pi, 361), rho=table.rho, g=table.g)
    m_roll = np.abs(sweep.moment[:, 0]).max()
    m_pitch = np.abs(exact[:, 2]).max()
    return err[0] / f0, err[1] / m_roll, err[2] / m_pitch


@pytest.mark.slow
def test_table_against_direct_integration_and_error_falls_with_resolution(barge, table, fine_table):
    """Measured (seed 0, 3000 poses, |z - z_eq| < 3 m, all heels, |trim| < 2.9 deg):
    33 x 72 x 9 (0.375 m, 5 deg, 1.43 deg): 1.5e-3, 5.2e-3, 6.3e-3;
    65 x 144 x 17 (half the spacings):       4.9e-4, 7.3e-4, 2.2e-3;
    129 x 288 x 33:                          3.4e-5, 1.5e-4, 1.6e-4.
    The largest errors sit where a bilge or deck edge crosses the water (the box's
    wrench is only C1 there)."""
    e_coarse = table_errors(barge, table)
    e_fine = table_errors(barge, fine_table)
    print("\nbox barge table errors (force/displacement, roll/max righting, pitch/max):")
    print("  33 x 72 x 9   :", [f"{e:.2e}" for e in e_coarse])
    print("  65 x 144 x 17 :", [f"{e:.2e}" for e in e_fine])
    # the table's required accuracy (0.5 %) at spacings of 0.1875 m, 2.5 deg, 0.72 deg
    assert max(e_fine) < 5e-3
    # halving every spacing divides the error by at least 2.5
    assert all(c / f > 2.5 for c, f in zip(e_coarse, e_fine))


def test_default_heave_range_spans_dry_to_submerged(barge):
    tab = HydrostaticTable.from_hull(barge, n_heel=8, trim=(-0.05, 0.05, 4), n_z=9)
    full = tab.rho * tab.g * L * B * D
    np.testing.assert_allclose(tab.wrench[0, :, :, 0], full, rtol=1e-12)  # submerged at every attitude
    np.testing.assert_allclose(tab.wrench[-1, :, :, 0], 0.0, atol=1e-9 * full)  # dry at every attitude
    # and no narrower: at the ends some attitude just touches the water plane
    below, above = tab.z[0] + 1e-6, tab.z[-1] - 1e-6
    hh, tt = np.meshgrid(tab.heel, tab.trim, indexing="ij")
    assert hydrostatics(barge, below, hh, tt).volume.min() < L * B * D
    assert hydrostatics(barge, above, hh, tt).volume.max() > 0


def test_righting_lever_from_the_table_follows_the_exact_curve(barge, table):
    from lossofload.hydrostatics.equilibrium import righting_lever

    mass = table.rho * L * B * T
    heel = np.radians(np.arange(0.0, 181.0, 7.5))
    exact = righting_lever(barge, mass, (L / 2, 0.0, KG), heel=heel, rho=table.rho, g=table.g)
    tab = righting_lever(table, mass, (L / 2, 0.0, KG), heel=heel)
    gz_max = float(exact["righting_lever"].max())
    err = np.abs(tab["righting_lever"].values - exact["righting_lever"].values).max()
    assert err < 5e-3 * gz_max  # measured 2.8e-3 at 33 x 72 x 9
    assert tab.attrs["angle_of_vanishing_stability"] == pytest.approx(
        exact.attrs["angle_of_vanishing_stability"], abs=np.radians(0.5))


def test_potential_is_the_potential_of_the_wrench(barge):
    """U = -rho g int_V z dV: -dU/dz = fz, -dU/dheel = cos(trim) mx, -dU/dtrim = my,
    checked by central differences of the exact integration at random poses."""
    from lossofload.hydrostatics.exact import raw_integrals

    rho, g = 1025.0, 9.81  # the table's defaults (lossofload.constants)
    rng = np.random.default_rng(2)
    z, h, t = Z_EQ + rng.uniform(-2, 2, 6), rng.uniform(-3, 3, 6), rng.uniform(-0.08, 0.08, 6)

    def u(zz, hh, tt):
        return -rho * g * raw_integrals(barge, zz, hh, tt)[3]

    s = hydrostatics(barge, z, h, t, rho=rho, g=g)
    e = 1e-6
    np.testing.assert_allclose(-(u(z + e, h, t) - u(z - e, h, t)) / (2 * e), s.buoyancy, rtol=1e-7)
    np.testing.assert_allclose(-(u(z, h + e, t) - u(z, h - e, t)) / (2 * e), np.cos(t) * s.moment[:, 0],
                               rtol=1e-6, atol=1e-7 * s.buoyancy.max())
    np.testing.assert_allclose(-(u(z, h, t + e) - u(z, h, t - e)) / (2 * e), s.moment[:, 1], rtol=1e-7)


def test_energy_consistency_of_the_interpolated_wrench(table, fine_table):
    """The work of the interpolated wrench along a path (heel 0 -> 80 deg, rising 1 m,
    trimming 1.7 deg) against the change of the potential: what a simulation with table
    hydrostatics can lose or gain. Measured: 1.4e-4 (33 x 72 x 9), 8.9e-6 (65 x 144 x 17)
    of the potential change."""
    s = np.linspace(0.0, 1.0, 4001)
    zp, hp, tp = Z_EQ + s, np.radians(80.0) * s, 0.03 * s
    mismatch = []
    for tab in (table, fine_table):
        w = tab.evaluate(zp, hp, tp)
        q = np.stack([w[:, 0], np.cos(tp) * w[:, 1], w[:, 2]], -1)  # generalized forces
        rate = np.stack([np.ones_like(s), np.full_like(s, np.radians(80.0)), np.full_like(s, 0.03)], -1)
        work = np.trapezoid((q * rate).sum(-1), s)
        du = tab.evaluate_potential(zp[-1], hp[-1], tp[-1]) - tab.evaluate_potential(zp[0], hp[0], tp[0])
        mismatch.append(abs(work + du) / abs(du))
    print("\nenergy mismatch of the interpolated wrench (33x72x9, 65x144x17):", [f"{m:.1e}" for m in mismatch])
    assert mismatch[0] < 1e-3
    assert mismatch[1] < mismatch[0] / 4


def test_one_rule_for_the_grid_two_heave_and_trim_nodes_suffice():
    """lol-core needs 2 heave and 2 trim nodes (and 4 heel nodes); the Python build uses the
    same rule: with 2 nodes the spline is the linear interpolant, exact for a wrench linear
    in z, and fewer nodes are refused by the core, naming the table."""
    z, trim = np.array([-1.0, 1.0]), np.array([-0.1, 0.1])
    heel = -np.pi + 2 * np.pi * np.arange(8) / 8
    w = np.zeros((2, 8, 2, 3))
    w[..., 0] = (3.0 - z)[:, None, None] * 1e6  # fz linear in z
    t = HydrostaticTable(z, heel, trim, w)
    assert t.evaluate(0.25, 0.3, 0.05)[0] == pytest.approx(2.75e6, rel=1e-12)
    with pytest.raises(InputError, match="at least 2"):
        HydrostaticTable(z[:1], heel, trim, w[:1])


def test_the_node_slopes_are_those_of_scipys_not_a_knot_spline():
    """The table's node derivatives along heave and trim: the slopes of the not-a-knot
    cubic spline (on 2 and 3 nodes the interpolating polynomial), our linear system
    against SciPy's make_interp_spline, and exact for a cubic."""
    from lossofload.hydrostatics.table import _derivative_operator
    from scipy.interpolate import make_interp_spline

    for n in (2, 3, 4, 5, 6, 11, 25, 41):
        x = np.linspace(-4.0, 5.0, n)
        ref = make_interp_spline(x, np.eye(n), k=min(3, n - 1), axis=0).derivative()(x)
        assert np.abs(_derivative_operator(x, False) - ref).max() <= 1e-13 * np.abs(ref).max(), n
    x = np.linspace(-1.0, 2.0, 9)
    f = 2 * x**3 - x**2 + 0.5 * x - 3
    np.testing.assert_allclose(_derivative_operator(x, False) @ f, 6 * x**2 - 2 * x + 0.5, rtol=0, atol=1e-12)
