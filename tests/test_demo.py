"""The built-in demo: the loading condition, the outcome in kind with the
dissertation, the energy audit, and the command line."""
import warnings

import lossofload as lol
import numpy as np
import pytest
import xarray as xr
from lossofload import demo
from lossofload.cli import main
from scipy.spatial.transform import Rotation


@pytest.fixture(scope="module")
def condition():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return demo.demo_condition()


@pytest.mark.slow
def test_the_shipped_condition_is_what_a_fresh_computation_gives(condition):
    """demo_condition() takes KG, counter-ballast, lever-arm report, GMs and Ikeda's d44
    from data/demo_condition.npz: its key must be today's (else the package computes
    them again, slowly) and its numbers what today's code computes from scratch (else
    run scripts/make_demo_condition.py)."""
    from importlib import resources

    from lossofload.demo import condition_file
    from lossofload.demo import ship as demo_ship

    with resources.as_file(demo_ship.data_path(condition_file.CONDITION_FILE)) as path:
        assert condition_file.load(path, demo.condition_key()) is not None, "stale: run scripts/make_demo_condition.py"
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fresh = demo.demo_condition(search_kg=True)
    assert fresh is not condition
    assert condition.kg == pytest.approx(fresh.kg, abs=1e-4)  # m
    np.testing.assert_allclose(condition.cog, fresh.cog, rtol=0, atol=1e-4)  # m: the counter-ballast
    assert condition.gm == pytest.approx(fresh.gm, abs=1e-4) and condition.gm_upright == pytest.approx(
        fresh.gm_upright, abs=1e-4)
    assert condition.ikeda.d44 == pytest.approx(fresh.ikeda.d44, rel=1e-6)
    a, b = condition.report, fresh.report
    for angle in ("phi1", "phi2", "phi_f", "phi_v", "phi_limit", "phi_c", "phi_x", "phi_start"):
        assert getattr(a, angle) == pytest.approx(getattr(b, angle), abs=1e-6), angle  # rad
    for area in ("A1", "A2", "A1_tandem"):
        assert getattr(a, area) == pytest.approx(getattr(b, area), abs=1e-6), area  # m rad
    assert [(r.name, r.passed) for r in a.results] == [(r.name, r.passed) for r in b.results]
    np.testing.assert_allclose([r.value for r in a.results], [r.value for r in b.results], rtol=1e-5, atol=1e-9)
    for curve in ("h1", "h2"):
        x, y = getattr(a, curve), getattr(b, curve)
        np.testing.assert_allclose(x.righting_lever, y.righting_lever, rtol=0, atol=1e-5)  # m
        assert x.attrs.keys() == y.attrs.keys()
    assert fresh.report.ratio == pytest.approx(1.0, abs=1e-4)


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::RuntimeWarning")  # the search's known stiffness asymmetry, as in the fixture
def test_a_stale_shipped_condition_is_computed_again_and_said(monkeypatch):
    """A shipped file whose key does not match its inputs is never used: the condition is
    computed (the KG search) and a DemoDataWarning says so."""
    monkeypatch.setattr(demo, "condition_key", lambda: "not the key of the shipped file")
    demo._demo_condition.cache_clear()
    try:
        with pytest.warns(demo.DemoDataWarning, match="make_demo_condition.py"):
            lc = demo.demo_condition(damping=False)
        assert lc.report.ratio == pytest.approx(1.0, abs=1e-4) and lc.report.ratio >= 1.0
    finally:
        demo._demo_condition.cache_clear()


def test_loading_condition_is_upright_level_and_meets_the_area_ratio(condition):
    roll, pitch, _ = _angles(condition.lift.static_state().vector[3:7])
    assert abs(np.degrees(roll)) < 0.01 and abs(np.degrees(pitch)) < 0.01
    assert condition.report.ratio == pytest.approx(1.0, abs=2e-4) and condition.report.ratio >= 1.0
    assert condition.gm > 0
    # the counter-ballast lies to starboard, the load to port
    assert condition.cog[1] < 0 < demo.CRANE_TIPS[0][1]


def test_synchronous_loss_gives_phi_max_of_the_order_of_the_seed(condition):
    res = lol.simulate(condition.lift, delay=0.0, duration=40.0, dt=0.01)
    phi_max = np.degrees(res.ship_attitude.sel(angle="roll").max().item())
    assert 20.0 < phi_max < 45.0, phi_max  # seed: about 32 deg


def test_delayed_loss_peaks_5_to_10_s_after_td_and_settles_at_phi2(condition):
    res = lol.simulate(condition.lift, delay=6.6, duration=300.0, dt=0.01, output_every=10)
    roll = res.ship_attitude.sel(angle="roll").values
    t = res.time.values
    assert 5.0 <= t[np.argmax(roll)] - 6.6 <= 10.0
    assert np.degrees(np.abs(roll[-200:] - condition.report.phi2)).max() < 0.1


def test_energy_audit_closes_over_the_demo_run(condition):
    res = lol.simulate(condition.lift, delay=6.6, duration=60.0, dt=0.01)
    i = int(np.searchsorted(res.time.values, 6.6))
    after = res.isel(time=slice(i, None))
    ship = (after.kinetic_energy_ship + after.potential_energy_ship - after.radiation_work
            - after.viscous_work).values
    energy_at_td = float(after.kinetic_energy_ship[0] + after.potential_energy_ship[0]
                         - res.potential_energy_ship.min())
    assert np.abs(ship - ship[0]).max() < 1e-3 * energy_at_td
    # and something is dissipated: radiation and viscous damping both take energy out
    assert after.radiation_work[-1] < after.radiation_work[0] and after.viscous_work[-1] < after.viscous_work[0]


@pytest.mark.slow
def test_lossofload_demo_writes_results_and_draws_figures_only_when_asked(tmp_path, capsys):
    assert main(["demo", "--out", str(tmp_path), "--duration", "30"]) == 0
    text = capsys.readouterr().out
    for piece in ("peak roll phi_max", "phi(td)", "peak rope tension", "final heel", "ship energy at phi_max",
                  "IMO area ratio (sheltered)", "lossofload demo --plots"):
        assert piece in text
    with xr.open_dataset(tmp_path / "demo.nc") as saved:
        assert saved.attrs["delay"] == 6.6 and "radiation_work" in saved
        # the whole result, as simulate gives it (NetCDF3 holds every variable exactly)
        xr.testing.assert_identical(saved.load(), lol.simulate(demo.demo_lift(), delay=6.6, duration=30.0, dt=0.01))
    assert not list(tmp_path.glob("*.png"))
    pytest.importorskip("matplotlib")
    assert main(["demo", "--out", str(tmp_path), "--duration", "30", "--plots"]) == 0
    assert "lossofload demo --plots" not in capsys.readouterr().out
    for name in ("roll.png", "rope_tension.png", "energies.png", "lever_arms.png"):
        assert (tmp_path / name).stat().st_size > 10_000


def test_the_demo_report_with_phi_max_is_that_of_assess(condition):
    """The demo prints the shipped report with the simulated phi_max (with_phi_max): the
    same verdicts and numbers as assessing the curves again with it."""
    from lossofload.stability.criteria import assess

    r = condition.report
    for phi_max in (np.radians(39.45), np.radians(52.0), -np.radians(10.0)):
        a = r.with_phi_max(phi_max)
        b = assess(r.h1, r.h2, phi1=r.phi1, phi_c=r.phi_c, phi_max=phi_max)
        assert a.phi_max == b.phi_max == phi_max
        assert [(x.name, x.passed, x.detail) for x in a.results] == [(x.name, x.passed, x.detail) for x in b.results]
        np.testing.assert_allclose([x.margin for x in a.results], [x.margin for x in b.results], rtol=1e-9)
    failing = r.with_phi_max(np.radians(52.0)).results
    assert any(x.passed is False for x in failing if x.criterion.kind == "dynamic_roll")


def _angles(q):
    """Roll, pitch, yaw of a quaternion [w, x, y, z] (z-y'-x'', DIN ISO 8855), by scipy."""
    w, x, y, z = q
    yaw, pitch, roll = Rotation.from_quat([x, y, z, w]).as_euler("ZYX")
    return roll, pitch, yaw


@pytest.mark.slow
def test_demo_openings_set_phi_f_where_the_exact_hull_immerses_them(condition):
    """phi_f of the demo's report (from the table) against the exact hull: heeled to
    phi_f, with heave and trim free (exact integration of the mesh), the ship after the
    loss has the first opening at the water and every other one above it."""
    from lossofload.demo import ship as demo_ship
    from lossofload.hydrostatics.equilibrium import righting_lever

    r = condition.report
    assert r.phi2 < r.phi_f < r.phi_v  # the openings, not phi_v, end A2
    assert r.phi_limit == r.phi_f
    ship = condition.lift.ship
    exact = righting_lever(demo_ship.demo_hull(), ship.mass, ship.cog, [r.phi_f, r.phi_f + 1e-3],
                           openings=demo.OPENINGS, rho=demo_ship.RHO, g=condition.lift.gravity)
    heights = exact["opening_height"].values[0]
    first = int(r.h2.attrs["downflooding_opening"])
    assert first == int(np.argmin(heights))
    assert heights[first] == pytest.approx(0.0, abs=0.01)  # m; 0.01 m of height is 0.02 deg of heel here
    assert np.all(np.delete(heights, first) > 0.5)


def test_demo_gm_like_for_like_with_the_dissertation(condition):
    """gm_upright (KM - KG of the whole displacement, load at KG) and gm (load weight at
    the crane tips) differ by the load's lever: m_load (z_tip - KG) / M, to first order."""
    m_load, m = condition.lift.load.mass, condition.lift.load.mass + condition.lift.ship.mass
    z_tip = demo.CRANE_TIPS[0][2]
    assert condition.gm_upright - condition.gm == pytest.approx(m_load * (z_tip - condition.kg) / m, abs=0.01)
    # the dissertation's 4.49 m at KG 11.61 m: ours at our KG, shifted by the KG difference
    assert condition.gm_upright - (11.61 - condition.kg) == pytest.approx(4.49, abs=0.02)


def test_demo_elastic_hoist_softens_the_snap_and_breaks_by_tension_in_it():
    """The demo's elastic hoist (lossofload.demo docstring): its axial mode is the series
    stiffness of hook and tip over the load's mass; it lowers the rigid model's tension
    peak; with the breaking load the remaining rope fails where its tension first exceeds
    it, within one step, before the prescribed delay."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        rigid = lol.simulate(demo.demo_lift(), delay=demo.DELAY, duration=20.0, dt=0.01)
        elastic_lift = demo.demo_elastic_lift()
        elastic = lol.simulate(elastic_lift, delay=demo.DELAY, duration=20.0, dt=0.01)
        breaking = lol.simulate(demo.demo_elastic_lift(demo.ROPE_BREAKING_LOAD), delay=demo.DELAY, duration=20.0,
                                dt=0.01)
    k_hook = demo.ROPE_FALLS * demo.ROPE_EA / demo.HOOK_LENGTH
    k_series = 1.0 / (1.0 / k_hook + 1.0 / demo.TIP_STIFFNESS[2])  # hook and tip, vertical rope
    # the load's effective mass at the remaining eye along the vertical rope: translation
    # and pitch about its COG (lever 6.32 m); the ship adds a little more inverse mass
    eye = np.array(demo.EYES[1])
    lever = np.cross(eye, [0.0, 0.0, 1.0])
    inertia = demo.LOAD_MASS * np.diag(demo.LOAD_RADII) ** 2
    inverse_mass = 1.0 / demo.LOAD_MASS + lever @ np.linalg.solve(inertia, lever)
    omega_load = np.sqrt(k_series * inverse_mass)  # 5.62 rad/s; without the pitch 3.03
    omega = elastic_lift.axial_mode()[0]
    assert omega_load <= omega <= 1.1 * omega_load
    assert float(elastic.rope_tensions.max()) < 0.7 * float(rigid.rope_tension.max())
    t_f = breaking.attrs["failure_time"]
    assert 0.0 < t_f < demo.DELAY
    assert breaking.attrs["rope_tension_at_delay"] >= demo.ROPE_BREAKING_LOAD
    before = breaking.rope_tensions.sel(rope="remaining").where(breaking.time < t_f - 1e-9, drop=True)
    assert float(before.max()) < demo.ROPE_BREAKING_LOAD  # the first step end above it is the failure


@pytest.mark.slow
@pytest.mark.subprocess
def test_lossofload_demo_sea_prints_the_direct_assessment_of_its_monte_carlo(tmp_path):
    import math
    import subprocess
    import sys

    import xarray as xr

    done = subprocess.run([sys.executable, "-m", "lossofload.cli", "demo", "--sea", "--plots", "--out", str(tmp_path)],
                          capture_output=True, text=True, check=True)
    out = done.stdout
    assert "beam seas travelling to starboard" in out and "Jonswap(hs=1.5, tp=8.0, gamma=3.3)" in out
    assert ("1000 samples (seed 1): the first rope fails uniformly over 30-60 s (the load on both ropes until "
            "then), the second a delay uniform over 0-10 s later") in out
    assert "wind: 15 m/s beam towards starboard with NPD gusts" in out and "60 s after the first failure" in out
    with xr.open_dataset(tmp_path / "demo_sea.nc") as saved:
        ex = lol.exceedance(saved.load())
    limit = lol.demo.demo_condition().report.dynamic_roll_limit
    assert ex.dynamic_roll_limit == limit and ex.n == 1000 and "NPD gusts" in ex.wind
    assert "first failure: scipy.stats.uniform(30.0, 30.0)" in out
    assert (f"P(phi_max > {math.degrees(limit):.2f} deg = min(phi_f - 3, phi_v - 7) deg) = "
            f"{float(ex.probability):.4f}, 95% interval [{float(ex.lower):.4f}, {float(ex.upper):.4f}] "
            "(Clopper-Pearson): "
            f"{int(ex.exceedances)} of 1000 samples") in out
    assert "scipy.stats.uniform(0.0, 10.0)" in out
    assert (tmp_path / "exceedance.png").stat().st_size > 10_000
