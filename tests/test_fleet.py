"""lossofload.fleet: the whole chain per ship (table, BEM data, fit, loading condition,
Ikeda, sweep, energy split, verdicts), Froude similarity of that chain, the demo ship
as a member, the store and the command (docs/fleet.md)."""
import dataclasses
import math
import warnings

import lossofload as lol
import numpy as np
import pytest
from lossofload import demo, fleet

pytestmark = pytest.mark.filterwarnings("ignore")  # the demo data's known BEM and table notes


@pytest.fixture(scope="module")
def demo_result():
    return fleet.assess(fleet.demo_member(), fleet.FleetSettings(delay_step=0.5))


@pytest.mark.slow
def test_the_demo_ship_as_a_member_reproduces_the_demo(demo_result):
    """The member runs the chain from the demo's table, BEM fit and lift: its KG search,
    GM, area ratio, Ikeda d44 and worst case over the delays are those of
    demo_condition() and sweep_delay of demo_lift() (docs/model.md, tests/test_demo.py)."""
    ds = demo_result
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lc = demo.demo_condition()
    assert float(ds.kg) == pytest.approx(lc.kg, abs=1e-4)
    assert float(ds.gm) == pytest.approx(lc.gm, abs=1e-4)
    assert float(ds.area_ratio) == pytest.approx(1.0, abs=1e-4) and float(ds.area_ratio) >= 1.0
    assert float(ds.roll_damping) == pytest.approx(lc.ikeda.d44, rel=1e-4)
    delays = 0.5 * np.arange(int(ds.n_delays))
    sweep = lol.sweep_delay(lc.lift, delays, 60.0, 0.01)
    assert np.degrees(float(ds.roll_max)) == pytest.approx(np.degrees(sweep.roll_max.max().item()), abs=0.01)
    assert float(ds.delay_of_roll_max) == delays[int(sweep.roll_max.argmax())]
    # the delays span one roll period: 2 pi sqrt((m k^2 + A44) / (M g GM))
    m = lc.lift.ship.mass
    a44 = float(demo.ship.demo_radiation().added_mass_inf[3, 3])
    period = 2 * np.pi * np.sqrt((m * demo.ROLL_RADIUS**2 + a44) / ((m + demo.LOAD_MASS) * 9.81 * lc.gm))
    assert float(ds.roll_period) == pytest.approx(period, rel=1e-9)
    assert delays[-1] <= period < delays[-1] + 0.5


@pytest.mark.slow
def test_the_energy_at_phi_max_adds_up_and_the_lever_arm_roll_is_the_area_ratio_limit(demo_result):
    """After the second failure the ship is alone: its kinetic and potential energy plus
    what radiation and viscous damping took out is its energy at the failure (to the
    table's interpolation, < 1 %); at A2/A1 = 1 the lever-arm curve's energy balance ends
    at phi_limit (phi_f here)."""
    ds = demo_result
    total = sum(float(ds[k]) for k in ("energy_kinetic", "energy_potential", "energy_radiation_dissipated",
                                       "energy_viscous_dissipated"))
    assert total == pytest.approx(1.0, abs=0.01)
    assert all(float(ds[k]) > 0 for k in ("energy_radiation_dissipated", "energy_viscous_dissipated"))
    assert float(ds.roll_lever_arm) == pytest.approx(float(ds.phi_f), abs=1e-4)
    # the allowed angle of DNV GL (1): min(phi_f - 3 deg, phi_v - 7 deg)
    allowed = min(float(ds.phi_f) - math.radians(3), float(ds.phi_v) - math.radians(7))
    assert float(ds.roll_allowed) == pytest.approx(allowed, abs=1e-12)
    assert bool(ds.passed_dynamic_roll) == (float(ds.roll_max) <= allowed)


def test_the_demo_lift_carried_to_the_demo_ship_is_the_demo_lift():
    """Lift.like_demo's rules give the demo's lift back at the demo's particulars, and on
    another ship the same heeling moment per displacement x beam."""
    from lossofload.demo import ship

    d0 = fleet.Lift.demo()
    same = fleet.Lift.like_demo(ship.LPP, ship.BEAM, ship.DEPTH, ship.DISPLACEMENT)
    for f in dataclasses.fields(d0):
        np.testing.assert_allclose(np.asarray(getattr(same, f.name), float), np.asarray(getattr(d0, f.name), float),
                                   rtol=1e-12, err_msg=f.name)
    other = fleet.Lift.like_demo(120.0, 32.0, 12.0, 18.0e6)

    def moment_fraction(lift, beam, displacement):
        return lift.load_mass * lift.crane_tips[0][1] / (displacement * beam)

    assert moment_fraction(other, 32.0, 18.0e6) == pytest.approx(moment_fraction(d0, ship.BEAM, ship.DISPLACEMENT))
    # vertical ropes: the eyes as far apart along the load as the tips
    assert other.eyes[0][0] - other.eyes[1][0] == pytest.approx(other.crane_tips[0][0] - other.crane_tips[1][0])


@pytest.mark.slow
def test_froude_similarity_of_the_whole_chain():
    """A small coarse ship and its 1:4 model, each through the whole chain (mesh, BEM
    solve with the lid, radiation fit, table, KG search, sweep; times and the BEM frequencies
    x 1/2), without viscous damping (Ikeda's friction follows Reynolds, not Froude): the
    same phi_max within 0.05 deg, the time of phi_max halved to a model step. The two BEM
    results agree to 4e-14 once scaled, and the fit, its passivity enforcement included,
    must keep that (a decision of the enforcement on a sign of round-off moved phi_max by
    0.08 deg)."""
    pytest.importorskip("capytaine")
    from lossofload.hulls import HullParticulars

    lam = 0.25
    ship = fleet.ParametricMember("small", HullParticulars(60.0, 12.0, 7.0, 3.6, block_coefficient=0.62))
    settings = fleet.FleetSettings(viscous=False, delay_step=2.0, duration=25.0, dt=0.02, order=6, bem_panels=10,
                                   bem_frequencies=20, nonpassive="drop")
    full = fleet.assess(ship, settings)
    model = fleet.assess(ship.scaled(lam), settings.scaled(lam))
    assert abs(np.degrees(float(model.roll_max) - float(full.roll_max))) < 0.05
    assert abs(float(model.time_of_roll_max) - math.sqrt(lam) * float(full.time_of_roll_max)) <= \
        settings.scaled(lam).dt + 1e-9
    assert float(model.kg) == pytest.approx(lam * float(full.kg), rel=1e-4)
    assert float(model.displacement) == pytest.approx(lam**3 * float(full.displacement), rel=1e-9)
    assert float(model.roll_period) == pytest.approx(math.sqrt(lam) * float(full.roll_period), rel=1e-4)


@pytest.mark.slow
def test_froude_similarity_of_the_chain_on_scaled_demo_data():
    """The demo ship and its 1:4 model made by scaling its mesh and BEM data
    (froude_hydrodata), the table integrated and the radiation fitted again: the same
    phi_max within 0.05 deg, the time of phi_max halved to a model step."""
    lam = 0.25
    settings = fleet.FleetSettings(viscous=False, delay_step=4.0, duration=30.0, order=6)
    ship = fleet.assess(fleet.demo_member().scaled(1.0), settings)
    model = fleet.assess(fleet.demo_member().scaled(lam), settings.scaled(lam))
    assert abs(np.degrees(float(model.roll_max) - float(ship.roll_max))) < 0.05
    assert abs(float(model.time_of_roll_max) - math.sqrt(lam) * float(ship.time_of_roll_max)) <= \
        settings.scaled(lam).dt + 1e-9


def test_froude_scaled_bem_data_keep_the_non_dimensional_coefficients():
    """A_ij / (rho L^(3 + r_i + r_j)) and B_ij / (rho L^(3 + r_i + r_j) sqrt(g / L)) at
    omega sqrt(L / g) are scale-free (r = 1 for a rotation): the scaled data have them."""
    hd = demo.ship.demo_hydrodata()
    lam = 1 / 20
    m = fleet.froude_hydrodata(hd, lam)
    np.testing.assert_allclose(m.omega * math.sqrt(lam), hd.omega, rtol=1e-14)
    for i, j in ((2, 2), (3, 3), (1, 3), (0, 4)):
        p = 3 + (i >= 3) + (j >= 3)
        np.testing.assert_allclose(m.added_mass[:, i, j], hd.added_mass[:, i, j] * lam**p, rtol=1e-12)
        np.testing.assert_allclose(m.radiation_damping[:, i, j], hd.radiation_damping[:, i, j] * lam**(p - 0.5),
                                   rtol=1e-12)
    np.testing.assert_allclose(m.reference_point, lam * np.asarray(hd.reference_point), rtol=1e-14)


@pytest.mark.slow
def test_the_store_reruns_only_what_changed(tmp_path):
    """A second run finds every ship in the store (no BEM, no sweep); a changed input
    reruns that ship alone; threads give the serial run's numbers."""
    base = fleet.demo_member("a")
    other = dataclasses.replace(base, name="b", lift=dataclasses.replace(base.lift, hook_length=12.0))
    settings = fleet.FleetSettings(delay_step=3.0, duration=40.0)
    before = dict(fleet.COUNTS)
    first = fleet.run_fleet([base, other], settings, store=tmp_path, executor="threads")
    assert fleet.COUNTS["bem"] - before.get("bem", 0) == 2 and fleet.COUNTS["sweep"] - before.get("sweep", 0) == 2
    assert not first.from_store.values.any()
    before = dict(fleet.COUNTS)
    second = fleet.run_fleet([base, other], settings, store=tmp_path)
    assert fleet.COUNTS == before and second.from_store.values.all()
    np.testing.assert_array_equal(second.roll_max.values, first.roll_max.values)
    changed = dataclasses.replace(other, lift=dataclasses.replace(other.lift, hook_length=13.0))
    third = fleet.run_fleet([base, changed], settings, store=tmp_path)
    assert fleet.COUNTS["sweep"] - before["sweep"] == 1 and fleet.COUNTS["bem"] - before["bem"] == 1
    assert third.from_store.values.tolist() == [True, False]
    assert float(third.roll_max.sel(ship="b")) != float(first.roll_max.sel(ship="b"))


@pytest.mark.slow
def test_ctrl_c_leaves_the_finished_ships_in_the_store(tmp_path):
    base = fleet.demo_member("a")
    other = dataclasses.replace(base, name="b", lift=dataclasses.replace(base.lift, hook_length=12.0))
    settings = fleet.FleetSettings(delay_step=3.0, duration=40.0)

    def interrupt(done, total, name, ds):
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        fleet.run_fleet([base, other], settings, store=tmp_path, progress=interrupt)
    assert len(list(tmp_path.glob("ship-*.nc"))) == 1
    again = fleet.run_fleet([base, other], settings, store=tmp_path)
    assert again.from_store.values.tolist() == [True, False]


@pytest.mark.slow
def test_the_fleet_command_prints_the_table_and_draws_the_figure(tmp_path, capsys):
    pytest.importorskip("matplotlib")
    from lossofload.cli import main

    (tmp_path / "fleet.toml").write_text('[settings]\ndelay_step = 3.0\nduration = 40.0\nstore = "store"\n\n'
                                         '[[member]]\nname = "demo"\ndemo = true\n')
    assert main(["fleet", str(tmp_path / "fleet.toml"), "--out", str(tmp_path / "fleet.nc"), "--plots"]) == 0
    out = capsys.readouterr().out
    assert "phi_max" in out and "A2/A1 ok" in out and (tmp_path / "fleet.png").stat().st_size > 10_000
    with lol.io.netcdf.open_netcdf(tmp_path / "fleet.nc") as ds:
        assert ds.roll_max.attrs["units"] == "rad" and ds.sizes["ship"] == 1
    assert main(["fleet", str(tmp_path / "fleet.toml")]) == 0
    assert "from the store" in capsys.readouterr().out


@pytest.mark.slow
def test_a_case_file_is_a_member(tmp_path):
    """The crane barge of docs/own_ship.md as a member, its KG kept: the condition, the
    criteria and the damping are the case file's; its energy at phi_max adds up; a copy of
    the case with another [damping] has another key."""
    from pathlib import Path

    from lossofload.io.case import read_case
    from lossofload.stability.loading import lift_criteria

    path = Path(__file__).resolve().parents[1] / "examples" / "crane_barge" / "case.toml"
    member = fleet.CaseMember("barge", path, keep_kg=True)
    ds = fleet.assess(member, fleet.FleetSettings(delay_step=2.0, duration=40.0))
    case = read_case(path)
    assert float(ds.kg) == pytest.approx(8.0, abs=1e-12)
    assert float(ds.area_ratio) == pytest.approx(lift_criteria(case.lift, openings=case.openings).ratio, rel=1e-12)
    assert float(ds.roll_damping) == 2.5e8
    total = sum(float(ds[k]) for k in ("energy_kinetic", "energy_potential", "energy_radiation_dissipated",
                                       "energy_viscous_dissipated"))
    assert total == pytest.approx(1.0, abs=0.02)
    for f in path.parent.iterdir():
        (tmp_path / f.name).write_bytes(f.read_bytes())
    (tmp_path / "case.toml").write_text(path.read_text().replace("linear = 2.5e8", "linear = 2.6e8"))
    settings = fleet.FleetSettings()
    assert fleet.ship_key(fleet.CaseMember("barge", tmp_path / "case.toml", keep_kg=True), settings) != \
        fleet.ship_key(member, settings)


@pytest.mark.slow
def test_a_dask_client_gives_the_serial_fleet():
    """Each ship's BEM and sweep as tasks on a Dask client (in-process workers): the same
    outcomes, bit for bit, as the ships one after the other."""
    distributed = pytest.importorskip("distributed")
    base = fleet.demo_member("a")
    other = dataclasses.replace(base, name="b", lift=dataclasses.replace(base.lift, hook_length=12.0))
    settings = fleet.FleetSettings(delay_step=3.0, duration=40.0)
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2, dashboard_address=None) as client:
        on_dask = fleet.run_fleet([base, other], settings, executor=client)
    serial = fleet.run_fleet([base, other], settings)
    np.testing.assert_array_equal(on_dask.roll_max.values, serial.roll_max.values)
    np.testing.assert_array_equal(on_dask.kg.values, serial.kg.values)
