"""Non-linear hydrostatics from a hull table in the time loop: the
static start against the exact hull's equilibrium, GM against KB + BM - KG,
small-amplitude roll against the analytic GM, range errors, and a capsize through the
full circle of heel."""
import lossofload as lol
import numpy as np
import pytest
from lossofload.errors import InputError
from lossofload.hydrostatics.equilibrium import equilibrium
from lossofload.hydrostatics.hull import Hull
from lossofload.hydrostatics.table import HydrostaticTable

L, B, D, T = 120.0, 20.0, 12.0, 5.0
RHO = 1025.0
ROLL_RADIUS = 8.0


def barge_lift(kg=6.0, load_fraction=0.01, cog_y=0.0, z_span=8.0, n_heel=144):
    hull = Hull.box(L, B, D, reference_point=(L / 2, 0.0, kg), divisions=2)
    table = HydrostaticTable.from_hull(hull, z=(kg - T - z_span, kg - T + z_span, int(8 * z_span) + 1),
                                       n_heel=n_heel, trim=(-0.1, 0.1, 9))
    m_total = RHO * L * B * T
    m_load = load_fraction * m_total
    ms = m_total - m_load
    ship = lol.RigidBody(ms, ms * np.diag([ROLL_RADIUS, 30.0, 30.0]) ** 2, cog=(L / 2, cog_y, kg))
    load = lol.RigidBody(m_load, m_load * np.eye(3))
    lift = lol.TandemLift(ship, load, crane_tips=[[5, 10 - cog_y, 20], [-5, 10 - cog_y, 20]],
                          eyes=[[5, 0, 1], [-5, 0, 1]], hook_length=5.0, hydrostatics=table, gravity=table.g)
    return lift, table, hull


@pytest.fixture(scope="module")
def barge():
    return barge_lift()


@pytest.mark.slow
def test_static_start_matches_the_equilibrium_of_the_exact_hull(barge):
    """lol-core's static start (table) against the free-floating equilibrium of the exact
    hull with the rope tensions as point loads at the tips: the table's interpolation
    error is what is left (measured 2.3e-8 m in heave)."""
    lift, table, hull = barge
    s = lift.static_state()
    roll = lol_roll(s)
    tips_hull = lift.ship.cog + lift.crane_tips
    loads = [(p, t) for p, t in zip(tips_hull, lift.static_rope_tensions)]
    exact = equilibrium(hull, lift.ship.mass, lift.ship.cog, loads)
    assert s.vector[2] == pytest.approx(exact.z_cog, abs=1e-7)
    assert roll == pytest.approx(exact.heel, abs=2e-4)


def lol_roll(state):
    from scipy.spatial.transform import Rotation
    return Rotation.from_quat(state.vector[3:7], scalar_first=True).as_euler("ZYX")[2]


def test_small_roll_period_matches_the_analytic_metacentric_height(barge):
    lift, table, _ = barge
    res = lol.simulate(lift, delay=0.0, duration=60.0, dt=0.01)
    roll = res.ship_attitude.sel(angle="roll").values
    t = res.time.values
    up = np.flatnonzero((roll[:-1] < 0) & (roll[1:] >= 0))
    crossings = t[up] - roll[up] * 0.01 / (roll[up + 1] - roll[up])  # linear interpolation
    period = np.diff(crossings).mean()
    # Box barge without the load: draught T', KB = T'/2, BM = B^2 / (12 T')
    draught = lift.ship.mass / (RHO * L * B)
    gm = draught / 2 + B**2 / (12 * draught) - lift.ship.cog[2]
    expected = 2 * np.pi * ROLL_RADIUS / np.sqrt(table.g * gm)
    assert 0.5 < np.degrees(np.abs(roll).max()) < 3.0  # small amplitude: linear theory holds
    assert period == pytest.approx(expected, rel=2e-3), (period, expected)


@pytest.mark.slow
def test_leaving_the_table_stops_the_run_naming_time_and_value():
    # A ship that capsizes on a table whose heave range ends before the capsized draught
    lift, _, _ = barge_lift(kg=8.0, load_fraction=0.08, cog_y=-0.8, z_span=8.0)
    message = r"at t = \d+\.\d+ s, hydrostatic table: heave z = -5\.\d+ m of the reference point is outside the table"
    with pytest.raises(lol.SimulationError, match=message):
        lol.simulate(lift, delay=0.0, duration=60.0, dt=0.01, capsize_angle=None, keep_partial=False)
    # by default the run ends there with what it computed, saying why
    with pytest.warns(RuntimeWarning, match="the run ended early at t = .* outside the table"):
        res = lol.simulate(lift, delay=0.0, duration=60.0, dt=0.01, capsize_angle=None)
    assert "outside the table range" in res.attrs["ended_early"] and res.attrs["capsized"] == 0
    assert res.attrs["end_time"] < 60.0 and np.all(np.isfinite(res.ship_attitude.values))
    assert np.degrees(np.abs(res.ship_attitude.sel(angle="roll")).max()) > 90.0  # it had capsized by then


@pytest.mark.slow
def test_a_capsize_ends_the_run_there_by_default_as_in_the_sweep():
    # simulate flags the capsize and stops there, as the sweep of the same run does, at
    # the same time
    lift, _, _ = barge_lift(kg=8.0, load_fraction=0.08, cog_y=-0.8, z_span=8.0)
    # the run is cut short by a default, so it is said, with the way to run on
    with pytest.warns(UserWarning, match=r"the ship capsized: \|roll\| reached 90 deg at t = \d+\.\d+ s, where the "
                                         r"run stopped \(it was to end at t = 60 s\); give capsize_angle=None") as said:
        res = lol.simulate(lift, delay=0.0, duration=60.0, dt=0.01)
    assert any(f"t = {res.attrs['capsize_time']:.3f} s" in str(w.message) for w in said)
    roll = np.abs(res.ship_attitude.sel(angle="roll").values)
    assert res.attrs["capsized"] == 1 and res.attrs["ended_early"] == ""
    assert np.degrees(roll[-1]) >= 90.0 and np.all(np.degrees(roll[:-1]) < 90.0)
    assert res.attrs["capsize_time"] == float(res.time[-1]) == res.attrs["end_time"]
    sweep = lol.sweep_delay(lift, [0.0], 60.0, 0.01)
    assert bool(sweep.capsized.values[0]) and float(sweep.end_time.values[0]) == res.attrs["capsize_time"]
    assert np.degrees(float(sweep.roll_max.values[0])) == pytest.approx(90.0)


@pytest.mark.slow
def test_a_counter_ballasted_barge_capsizes_through_the_full_circle():
    lift, _, _ = barge_lift(kg=8.0, load_fraction=0.08, cog_y=-0.8, z_span=14.0)
    res = lol.simulate(lift, delay=0.0, duration=60.0, dt=0.01, capsize_angle=None)  # run through
    roll = np.unwrap(res.ship_attitude.sel(angle="roll").values)
    assert -30.0 < np.degrees(roll[0]) < 0.0  # heeled towards the load (port) at the start
    # released, it rolls over to starboard through upside down (180 deg)
    assert np.degrees(roll).max() > 200.0
    # Undamped and conservative, it swings back but never beyond where it started.
    assert np.degrees(roll).min() > np.degrees(roll[0]) - 1.0


@pytest.mark.slow
def test_hull_table_needs_the_ship_cog():
    _, table, _ = barge_lift()
    ship = lol.RigidBody(1e7, 1e9 * np.eye(3))
    with pytest.raises(InputError, match="ship.cog is needed"):
        lol.TandemLift(ship, lol.RigidBody(1e5, 1e5 * np.eye(3)), [[5, 10, 20], [-5, 10, 20]],
                       [[5, 0, 1], [-5, 0, 1]], 5.0, hydrostatics=table, gravity=table.g)


@pytest.mark.slow
@pytest.mark.parametrize("args", [{}, dict(kg=8.0, load_fraction=0.08, cog_y=-0.8, z_span=14.0)],
                         ids=["small roll", "capsize"])
def test_energy_is_conserved_with_the_tabulated_potential(args):
    # The table carries U = -rho g int z dV; the interpolated wrench and U agree to the
    # interpolation error, which bounds the drift (the helper measured 9e-6 of the
    # potential change along an 80 deg path at a similar resolution).
    lift, table, _ = barge_lift(**args)
    res = lol.simulate(lift, delay=0.0, duration=60.0, dt=0.01)
    e = res.total_energy.values
    assert np.abs(e - e[0]).max() < 2e-4 * res.kinetic_energy_ship.max()


def test_box_barge_from_5_deg_heel_conserves_energy_to_the_interpolation_error(barge):
    lift, table, _ = barge
    draught = lift.ship.mass / (RHO * L * B)
    y = np.zeros(11)
    y[2] = lift.ship.cog[2] - draught  # COG height at the upright equilibrium without the load
    y[3] = np.radians(5.0)
    res = lol.simulate(lift, delay=0.0, duration=60.0, dt=0.01, initial=lol.SeedState(y, np.zeros(11)))
    roll = np.degrees(res.ship_attitude.sel(angle="roll").values)
    assert roll.max() == pytest.approx(5.0, abs=0.05) and roll.min() == pytest.approx(-5.0, abs=0.1)
    e = res.total_energy.values
    exchanged = res.kinetic_energy_ship.max()
    # 65 x 144 x 9 nodes here; the drift is the mismatch of interpolated wrench and potential
    assert np.abs(e - e[0]).max() < 1e-4 * exchanged  # measured 1.4e-5


@pytest.mark.slow
def test_gm_of_a_box_barge_is_km_minus_kg_with_the_load_at_the_tips():
    """lol-core's GM (TandemLift.metacentric_height) against the box's KB + BM: the ship
    alone floats at 0.99 T; with the load hanging from the tips (20 m above the ship COG)
    the load's weight acts there (docs/conventions.md, "GM of a loading condition").
    Centred tips keep the barge upright, so the wall-sided formulas are exact."""
    lift, _, _ = barge_lift()
    lift = lift.replace(crane_tips=[[5, 0, 20], [-5, 0, 20]])
    kg = 6.0
    fraction = 0.01
    t_alone = (1 - fraction) * T
    gm_alone = t_alone / 2 + B**2 / (12 * t_alone) - kg
    gm_lift = T / 2 + B**2 / (12 * T) - kg - fraction * 20.0
    # measured 4.4e-6 m and 4.2e-6 m (the table's interpolation and the differences)
    assert lift.metacentric_height(lol.Support.SHIP_ALONE) == pytest.approx(gm_alone, abs=2e-5)
    assert lift.metacentric_height() == pytest.approx(gm_lift, abs=2e-5)
    # a wrong sign of the load's upsetting moment would be off by 0.4 m
    assert abs(gm_lift - (gm_alone - fraction * 20.0)) > 0.01


def test_the_readme_own_ship_recipe_runs_with_the_defaults():
    """The README's recipe: a table from a hull and a TandemLift, both with their default
    gravity (lossofload.constants.GRAVITY), float and run; the ship floats at the box's
    draught m / (rho L B), an analytic check of the level-floating start."""
    length, beam, depth, kg = 60.0, 12.0, 8.0, 4.0
    hull = lol.Hull.box(length, beam, depth, reference_point=(length / 2, 0.0, kg))
    table = lol.HydrostaticTable.from_hull(hull, z=(-4.0, 2.0, 13), n_heel=36, trim=(-0.05, 0.05, 5))
    m_ship, m_load = 2.0e6, 5.0e4
    ship = lol.RigidBody(m_ship, m_ship * np.diag([4.0, 15.0, 15.0]) ** 2, cog=(length / 2, 0.0, kg))
    load = lol.RigidBody(m_load, m_load * np.eye(3))
    lift = lol.TandemLift(ship, load, crane_tips=[[3, 0, 12], [-3, 0, 12]], eyes=[[3, 0, 1], [-3, 0, 1]],
                          hook_length=4.0, hydrostatics=table)
    assert lift.gravity == table.g == lol.constants.GRAVITY
    draught = (m_ship + m_load) / (lol.constants.RHO_SEAWATER * length * beam)
    z_cog = lift.static_state().vector[2]
    assert z_cog == pytest.approx(kg - draught, abs=1e-6)
    res = lol.simulate(lift, delay=1.0, duration=2.0, dt=0.01)
    assert bool(res.phase[-1] == 1)
