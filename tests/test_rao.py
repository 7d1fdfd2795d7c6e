"""Response amplitude operators of the free ship (`lol.rao`): a one-DOF closed form, the
long-wave limits of a freely floating cylinder, Capytaine's own RAO of the same data, the rest
heel of an off-centre COG by the wall-sided formula, the command line, and bad inputs.

Conventions (docs/conventions.md, "Response amplitude operators"): the motion of the ship COG
is ``Re(a xi e^{i omega t})`` for the wave ``a cos(omega t)`` at the wave frame's origin."""
from __future__ import annotations

import math
import warnings
from pathlib import Path

import lossofload as lol
import numpy as np
import pytest
import xarray as xr
from lossofload.cli import main
from lossofload.errors import InputError
from lossofload.radiation.hydrodata import HydroData, HydroDataWarning, rigid_transfer

DATA = Path(__file__).parent / "data"
RHO, G = 1025.0, 9.81
COG = np.array([0.0, 0.0, -0.5])  # the cylinder's centre of mass (= its centre of buoyancy)
LOAD = lol.RigidBody(1.0, 0.1 * np.eye(3))
TIPS = [[0.5, 0.0, 2.0], [-0.5, 0.0, 2.0]]
EYES = [[0.5, 0.0, 0.0], [-0.5, 0.0, 0.0]]


def lift_of(ship, hydrostatics, **kw):
    return lol.TandemLift(ship, LOAD, TIPS, EYES, 1.0, hydrostatics=hydrostatics, **kw)


@pytest.fixture(scope="module")
def capytaine():
    """The cylinder's data (radius 1 m, draught 1 m, six DOFs about (0, 0, 0), tests/data), as
    the package reads them and as Capytaine wrote them."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)
        hydro = lol.read_capytaine(DATA / "cylinder_excitation.nc", estimate_inf=False)
    with xr.open_dataset(DATA / "cylinder_excitation.nc") as ds:
        return hydro, ds.load()


def inertia_about_cog(ds):
    """Capytaine's rigid-body inertia about its rotation centre (0, 0, 0), moved to the COG."""
    m = float(ds.disp_mass)
    return ds.inertia_matrix.values[3:, 3:] - m * (COG @ COG * np.eye(3) - np.outer(COG, COG))


def test_one_dof_closed_form_at_and_between_the_data_frequencies():
    """Heave alone, and roll alone with the viscous d44: xi = X / (-omega^2 (m + A) + i omega B + C),
    with A, B, X linear in omega between the data's points. Near resonance, so that the sign of the
    damping term (a conjugated convention) changes the phase by tens of degrees."""
    m, i44, k33, k44 = 2.0e4, 3.0e4, 4.0e5, 2.0e5
    omega = np.array([2.0, 3.0, 5.0])
    a = np.array([1.2e4, 1.0e4, 0.9e4])
    b = np.array([3.0e4, 2.5e4, 1.0e4])
    x = np.array([3.0e5 * np.exp(0.3j), 2.0e5 * np.exp(-0.7j), 1.0e5 * np.exp(1.9j)])[:, None, None]
    ship = lol.RigidBody(m, np.diag([i44, 5e4, 5e4]), cog=(1.0, 2.0, 3.0))
    lin = lol.LinearHydrostatics(np.diag([k33, k44, 1e6]), m * G, z_ref=-1.0)
    w = np.array([2.0, 2.5, 3.0, 4.2, 5.0])
    s = np.interp(w, omega, np.arange(3.0))  # where w lies on the grid
    lo = np.minimum(s.astype(int), 1)
    frac = s - lo

    def lin_interp(v):
        return (1 - frac) * v[lo] + frac * v[lo + 1]

    for dof, mass, k, d44 in (("Heave", m, k33, 0.0), ("Roll", i44, k44, 7.0e3)):
        hydro = HydroData(omega=omega, added_mass=a[:, None, None], radiation_damping=b[:, None, None],
                          added_mass_inf=np.array([[0.8e4]]), dofs=(dof,), reference_point=(1.0, 2.0, 3.0),
                          excitation=x, headings=[0.4])
        damping = lol.RollDamping(linear=d44) if d44 else None
        ds = lol.rao(lift_of(ship, lin, damping=damping), w, 0.4, hydro=hydro)
        expected = lin_interp(x[:, 0, 0]) / (-w ** 2 * (mass + lin_interp(a)) + 1j * w * (lin_interp(b) + d44) + k)
        got = ds.rao.sel(heading=0.4, dof=dof.lower()).values
        np.testing.assert_allclose(got, expected, rtol=1e-12)
        np.testing.assert_allclose(ds.rao_phase.sel(heading=0.4, dof=dof.lower()).values, np.angle(expected),
                                   atol=1e-12)
        assert abs(np.degrees(np.angle(expected[1]) - np.angle(np.conj(expected[1])))) > 20.0
        others = ds.rao.sel(heading=0.4).drop_sel(dof=dof.lower()).values
        assert np.abs(others).max() <= 1e-12 * np.abs(got).max()
    assert ds.attrs["rest_heel"] == 0.0 and ds.attrs["roll_damping_linear"] == 7.0e3
    assert list(ds.dof_units.values) == ["m/m", "m/m", "m/m", "rad/m", "rad/m", "rad/m"]


def cylinder_lift(ds, hydrostatics=None):
    """The cylinder floating freely: its mass rho V of the 24-gon prism, Capytaine's inertia, and
    the exact hydrostatics of the same 24-gon (lol.Hull) linearised, unless given."""
    hull = lol.Hull.vertical_cylinder(1.0, 2.0, centre=(0.0, 0.0, -1.0), segments=24)
    mass = RHO * hull.volume / 2
    np.testing.assert_allclose(mass, float(ds.disp_mass), rtol=1e-9)
    if hydrostatics is None:
        hydrostatics = lol.LinearHydrostatics.from_hull(hull, mass, COG, rho=RHO, g=G)
    return lift_of(lol.RigidBody(mass, inertia_about_cog(ds), cog=COG), hydrostatics)


def test_long_waves_the_floating_cylinder_follows_the_surface(capytaine):
    """omega = 0.1 rad/s (k r = 0.001): heave -> 1 in phase with the wave; surge -> the particles'
    orbit, -i cos(beta) (displacement a sin(omega t) for waves to +x); pitch -> the slope: a wave
    to +x tilts the surface by d eta/dx = a k sin(omega t) (up towards the bow), and positive
    pitch puts the bow down, so pitch -> -a k sin(omega t) cos(beta), RAO i k cos(beta); roll ->
    d eta/dy (port up, positive roll), RAO -i k sin(beta). Measured: heave within 1e-6 of 1, pitch and
    roll 0.9978 of the slope (the coarse mesh's excitation against the exact 24-gon stiffness)."""
    hydro, ds = capytaine
    out = lol.rao(cylinder_lift(ds), [0.1, 0.5], None, hydro=hydro)
    beta = out.heading.values
    k = lol.wave_number(0.1)
    first = out.rao.sel(omega=0.1)
    np.testing.assert_allclose(first.sel(dof="heave").values, 1.0, atol=1e-4)
    np.testing.assert_allclose(first.sel(dof="surge").values, -1j * np.cos(beta), atol=2e-3)
    np.testing.assert_allclose(first.sel(dof="sway").values, -1j * np.sin(beta), atol=2e-3)
    np.testing.assert_allclose(first.sel(dof="pitch").values, 1j * k * np.cos(beta), rtol=0, atol=0.01 * k)
    np.testing.assert_allclose(first.sel(dof="roll").values, -1j * k * np.sin(beta), rtol=0, atol=0.01 * k)
    # the limit is approached: farther off at 0.5 rad/s
    assert abs(complex(out.rao.sel(omega=0.5, heading=0.0, dof="heave")) - 1) > 10 * abs(complex(
        first.sel(heading=0.0, dof="heave")) - 1)
    assert out.attrs["hydrostatics"] == "linear" and abs(out.attrs["rest_heel"]) < 1e-12


def test_against_capytaines_own_rao(capytaine):
    """capytaine.post_pro.rao of the same A, B, X (the package's symmetrised data, written back in
    Capytaine's convention by HydroData.to_dataset) with Capytaine's own inertia and hydrostatic
    stiffness about its rotation centre (0, 0, 0): its motion there is ours at the COG moved by
    rigid kinematics (u_O = T u_G), conjugated (Capytaine's e^{-i omega t}). Rotation about the COG
    and about O, 0.5 m above it, have the same stiffness here (the offset is vertical, the extra
    displacement horizontal). Agreement to 1e-15 measured; 1e-6 allowed."""
    rao_module = pytest.importorskip("capytaine.post_pro.rao", reason="capytaine (extra bem) is not installed")
    hydro, ds = capytaine
    k = ds.hydrostatic_stiffness.values[2:5, 2:5]
    m = float(ds.disp_mass)
    lift = cylinder_lift(ds, lol.LinearHydrostatics(k, m * G, z_ref=COG[2]))
    ours = lol.rao(lift, None, None, hydro=hydro)
    theirs_ds = hydro.to_dataset()
    theirs_ds["inertia_matrix"] = ds.inertia_matrix
    theirs_ds["hydrostatic_stiffness"] = ds.hydrostatic_stiffness
    theirs = rao_module.rao(theirs_ds).transpose("omega", "wave_direction", "radiating_dof")
    np.testing.assert_allclose(theirs.wave_direction.values, ours.heading.values)
    at_o = np.einsum("ij,whj->whi", rigid_transfer((0.0, 0.0, 0.0), COG), ours.rao.values)
    expected = np.conj(theirs.values)
    scale = np.abs(expected).max(axis=(0, 1))
    significant = scale > 1e-9 * scale.max()  # yaw of the axisymmetric body is round-off
    assert significant.sum() == 5
    err = np.abs(at_o - expected).max(axis=(0, 1))[significant] / scale[significant]
    assert err.max() < 1e-6, err


def test_rest_heel_of_an_off_centre_cog_is_the_wall_sided_one(capytaine):
    """A HydrostaticTable of the 24-gon cylinder with the COG 0.03 m to port and 0.1 m below the
    centre of buoyancy: the ship alone rests heeled to port (negative roll) at the wall-sided
    formula's tan(phi) (GM + BM / 2 tan^2 phi) = -y_G, with BM = I_wp / V of the regular polygon,
    I_wp = n R^4 sin(2 pi / n) (2 + cos(2 pi / n)) / 24; the COG's height follows by rotating it
    about the unchanged waterline centre. Measured within 1e-8 rad."""
    hydro, ds = capytaine
    hull = lol.Hull.vertical_cylinder(1.0, 2.0, centre=(0.0, 0.0, -1.0), segments=24)
    table = lol.HydrostaticTable.from_hull(hull, n_heel=72, trim=(-0.2, 0.2, 9), n_z=21, rho=RHO, g=G)
    y_g, z_g = 0.03, -0.6
    volume = hull.volume / 2
    ship = lol.RigidBody(RHO * volume, np.diag([1000.0, 1000.0, 1500.0]), cog=(0.0, y_g, z_g))
    out = lol.rao(lift_of(ship, table), [0.5], 0.0, hydro=hydro)
    n = 24
    bm = n * math.sin(2 * math.pi / n) * (2 + math.cos(2 * math.pi / n)) / 24 / volume
    gm = -0.5 - z_g + bm
    from scipy.optimize import brentq

    phi = -brentq(lambda p: math.tan(p) * (gm + bm / 2 * math.tan(p) ** 2) - y_g, 0.0, 0.5)
    assert math.degrees(phi) == pytest.approx(-4.926, abs=1e-3)
    assert out.attrs["rest_heel"] == pytest.approx(phi, abs=1e-6)
    assert out.attrs["rest_trim"] == pytest.approx(0.0, abs=1e-9)
    assert out.attrs["rest_z_cog"] == pytest.approx(y_g * math.sin(phi) + z_g * math.cos(phi), abs=1e-6)
    assert out.attrs["hydrostatics"] == "table"


def test_cli_prints_and_plots_the_cylinder(tmp_path, capsys, capytaine):
    """`lossofload rao CASE.toml --plot FILE` on a case whose [radiation] file holds the excitation:
    the table's heave at 0.1 rad/s is 1 at phase 0, pitch in head seas leads by +90 deg."""
    pytest.importorskip("matplotlib")
    _, ds = capytaine
    lift = cylinder_lift(ds)
    k = np.diag(lift.hydrostatics.stiffness)
    inertia = inertia_about_cog(ds)
    (tmp_path / "case.toml").write_text(f"""
[ship]
mass = {lift.ship.mass!r}
inertia = {np.diag(inertia).tolist()}
cog = {COG.tolist()}
[load]
mass = 1.0
inertia = [0.1, 0.1, 0.1]
eyes = {EYES}
[cranes]
tips = {TIPS}
hook_length = 1.0
[hydrostatics]
kind = "linear"
stiffness = {k.tolist()}
buoyancy = {lift.hydrostatics.buoyancy!r}
z_ref = -0.5
[radiation]
file = "{(DATA / 'cylinder_excitation.nc').as_posix()}"
order = 4
[run]
duration = 1.0
dt = 0.01
""")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        code = main(["rao", str(tmp_path / "case.toml"), "--plot", str(tmp_path / "rao.png")])
    out = capsys.readouterr().out
    assert code == 0, out
    assert (tmp_path / "rao.png").stat().st_size > 1000
    assert "heel 0.000 deg" in out
    head = out.split("heading 0 deg")[1].splitlines()
    row = next(line for line in head if line.split() and line.split()[0] == "0.1")
    values = [float(v) for v in row.split()[1:]]  # heave, phase, roll, phase, pitch, phase
    assert values[0] == pytest.approx(1.0, abs=1e-4) and abs(values[1]) < 0.01
    assert values[4] == pytest.approx(math.degrees(lol.wave_number(0.1)), rel=0.01)
    assert values[5] == pytest.approx(90.0, abs=0.1)


def test_bad_inputs(capytaine):
    hydro, ds = capytaine
    lift = cylinder_lift(ds)
    with pytest.raises(InputError, match="hydro="):
        lol.rao(lift, 1.0)
    radiation_only = HydroData(omega=hydro.omega, added_mass=hydro.added_mass,
                               radiation_damping=hydro.radiation_damping, added_mass_inf=None, source="bem.nc")
    with pytest.raises(InputError, match="bem.nc: .*no excitation"):
        lol.rao(lift, 1.0, hydro=radiation_only)
    with pytest.raises(InputError, match=r"not one of .*45 deg.*give one of them"):
        lol.rao(lift, 1.0, 0.3, hydro=hydro)
    assert lol.rao(lift, 1.0, 2 * math.pi + math.pi / 4, hydro=hydro).heading.values[0] == pytest.approx(
        math.pi / 4)
    with pytest.raises(InputError, match=r"outside .* 0.1 .. 3 rad/s"):
        lol.rao(lift, [1.0, 3.5], hydro=hydro)
    for bad in (0.0, -1.0, math.nan):
        with pytest.raises(InputError, match="finite and positive"):
            lol.rao(lift, bad, hydro=hydro)
    with pytest.raises(InputError, match="radiation='data'"):
        lol.rao(lift, 1.0, hydro=hydro, radiation="model")
    with pytest.raises(InputError, match="'data'"):
        lol.rao(lift, 1.0, hydro=hydro, radiation="bem")
    with pytest.raises(InputError, match="hydrostatics"):
        lol.rao(lift.replace(hydrostatics=None), 1.0, hydro=hydro)
    with pytest.raises(InputError, match="ship.cog"):
        lol.rao(lift.replace(ship=lol.RigidBody(lift.ship.mass, lift.ship.inertia)), 1.0, hydro=hydro)
    with pytest.warns(UserWarning, match="quadratic roll damping"):
        lol.rao(lift.replace(damping=lol.RollDamping(10.0, 5.0)), 1.0, hydro=hydro)
