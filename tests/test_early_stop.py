"""The provable early stop of a sweep and the energy held in the
radiation states (lossofload.radiation.storage, lol-core sweep.rs).

The claims, each tested against physics rather than against our other code:
- the storage function of a one-pole kernel is its residue (analytic), and a model
  that is not passive has none;
- along a damped run of the demo ship the ship's energy plus the stored energy never
  rises (the dissipation inequality), while without the stored energy it does;
- the ship's potential never falls below its floor at the present roll, and that floor
  is the area under the lever-arm curve, W int GZ (dynamic stability);
- on 200 random delays with capsizes the early stop leaves every outcome bit-identical.
"""
import warnings

import numpy as np
import pytest
from lossofload import demo, simulate, sweep_delay
from lossofload.demo import ship as demo_ship
from lossofload.errors import InputError
from lossofload.radiation.model import ElementFit, RadiationModel, load_model, save_model
from lossofload.radiation.storage import storage_function


def one_pole_model(pole: float, residue: float) -> RadiationModel:
    el = ElementFit(3, 3, np.array([pole + 0j]), np.array([residue + 0j]), np.array([False]),
                    np.array(["prony"], dtype=object))
    return RadiationModel(dofs=("surge", "sway", "heave", "roll", "pitch", "yaw"), elements=[el],
                          added_mass_inf=np.eye(6), reference_point=np.zeros(3), omega_check=np.linspace(0, 10, 11),
                          damping_scale=np.ones(6))


def test_the_storage_of_one_real_pole_is_its_residue():
    # K(t) = c exp(a t): x' = a x + v, mu = c x; V = c x^2 / 2 gives dV/dt = a c x^2 + v mu <= v mu
    for a, c in ((-0.5, 2.0), (-3.0, 0.25)):
        s = storage_function(one_pole_model(a, c))
        assert s.matrix.shape == (1, 1)
        assert s.matrix[0, 0] == pytest.approx(c, rel=1e-3)


def test_a_model_that_is_not_passive_has_no_storage_function():
    with pytest.raises(InputError, match="not passive"):
        storage_function(one_pole_model(-0.5, -2.0))  # Re H < 0: it gives energy to the ship


@pytest.mark.slow
def test_the_storage_function_satisfies_the_dissipation_inequality_for_any_input():
    # the shipped demo model: integrate x' = A x + B v for a random v(t) from rest;
    # V(T) - V(0) <= int v . mu + eps |v|^2 at every time
    from lossofload.radiation.realisation import real_realisation
    from scipy.linalg import expm

    model = demo_ship.demo_radiation()
    s = model.storage
    assert s is not None  # shipped with the fit
    a, b, c, coords = real_realisation(model)
    np.testing.assert_array_equal(coords, s.coordinates)
    rng = np.random.default_rng(4)
    h, n = 0.05, 400
    phi = expm(a * h)
    gamma = np.linalg.solve(a, (phi - np.eye(len(a))) @ b)  # zero-order hold
    x = np.zeros(len(a))
    supplied, worst = 0.0, -np.inf
    scale = np.sqrt(model.damping_scale)
    for _ in range(n):
        v = rng.normal(size=6) / scale  # comparable powers in all DOFs
        mu0 = c @ x
        x = phi @ x + gamma @ v
        supplied += h * 0.5 * (v @ mu0 + v @ (c @ x)) + h * float(s.epsilon @ v ** 2)
        worst = max(worst, (0.5 * x @ s.matrix @ x - supplied) / max(supplied, 1e-30))
    assert worst < 1e-2  # the trapezoidal supply: a wrong P misses by O(1)
    assert 0.5 * x @ s.matrix @ x > 0.1 * supplied  # and it does store energy, not nothing


def test_storage_function_survives_save_and_load(tmp_path):
    model = one_pole_model(-0.5, 2.0)
    model.storage_function()
    save_model(model, tmp_path / "m.npz")
    back, _ = load_model(tmp_path / "m.npz")
    assert back.storage is not None
    np.testing.assert_array_equal(back.storage.matrix, model.storage.matrix)
    np.testing.assert_array_equal(back.storage.epsilon, model.storage.epsilon)


def energies_of(lift, res, delay):
    """(t, E_mech, V, U, roll) after the second failure; E_mech = T + U - U_min."""
    u_min, _ = lift._system.roll_energy_floor([0.0])
    free = res.time.values > delay + 1e-9
    stored = lift._system.stored_energy(np.ascontiguousarray(res.force_model_states.values[free]))
    u = res.potential_energy_ship.values[free] - u_min
    e = res.kinetic_energy_ship.values[free] + u
    return res.time.values[free], e, stored, u, res.ship_attitude.sel(angle="roll").values[free]


@pytest.fixture(scope="module")
def demo_runs():
    lift = demo.demo_lift()
    return lift, {d: simulate(lift, delay=d, duration=40.0, dt=0.01, save_states=True) for d in (0.5, 6.6)}


@pytest.mark.slow
def test_ship_energy_plus_stored_energy_never_rises_after_the_failure(demo_runs):
    lift, runs = demo_runs
    for d, res in runs.items():
        _, e, stored, _, _ = energies_of(lift, res, d)
        total = e + stored
        rise = np.max(total - np.minimum.accumulate(total)) / total[0]
        assert rise < 1e-6, (d, rise)
        # the stored energy matters: without it the ship's energy rises by percents
        alone = np.max(e - np.minimum.accumulate(e)) / e[0]
        assert alone > 1e-3, (d, alone)
        assert total[-1] < 0.2 * total[0]  # and the damping does take energy out


def test_the_energy_audit_splits_radiation_into_stored_and_radiated_away(demo_runs):
    from lossofload.plot.results import energy_split

    _, runs = demo_runs
    res = runs[6.6]
    split = energy_split(res)
    after = res.time.values >= split.attrs["reference_time"]
    radiated = split.radiation_dissipated.values[after]
    # energy radiated away as waves never comes back: non-decreasing (to rounding)
    assert np.min(np.diff(radiated)) > -1e-9 * np.max(np.abs(radiated))
    # while the radiation work alone does give energy back (the states return it)
    work = -res.radiation_work.values[after]
    given_back = np.max(np.maximum.accumulate(work) - work)
    assert given_back > 1e-3 * np.max(np.abs(work)), given_back
    assert float(res.radiation_stored_energy.min()) >= 0.0


@pytest.mark.slow
def test_potential_never_falls_below_its_floor_at_the_present_roll(demo_runs):
    lift, runs = demo_runs
    rolls = np.radians(np.arange(-60.0, 60.01, 0.25))
    u_min, floor = lift._system.roll_energy_floor(list(rolls))
    assert np.all(np.isfinite(floor))
    for d, res in runs.items():
        _, _, _, u, roll = energies_of(lift, res, d)
        # linear interpolation of a convex floor lies above it: 1e-4 of the potential covers it
        gap = u - (np.interp(roll, rolls, floor) - u_min)
        assert gap.min() > -1e-4 * np.max(u), (d, gap.min())


@pytest.mark.slow
def test_the_stop_margin_covers_20_times_the_measured_energy_errors(demo_runs):
    # what the proof does not cover, measured: (a) how much the ship's energy budget
    # (T + U minus the work of radiation and damping) grows from any time t1 on, relative
    # to E + V at t1 (the table's potential interpolated apart from its wrench; RK4's part
    # is below it: the same at dt 0.005 .. 0.05), and (b) how far the potential falls below
    # its floor at the present roll, relative to E + V. The margin must hold 20 times both
    # (sweep.rs, STOP_MARGIN); 5.05e-4 and 1.26e-4 measured over dt and delays.
    from lossofload import _core

    lift, runs = demo_runs
    worst = budget_error(lift, runs)
    assert 20.0 * worst <= _core.STOP_MARGIN, (worst, _core.STOP_MARGIN)


def budget_error(lift, runs):
    """The largest growth of the ship's energy budget (T + U less the work of radiation and
    damping) from any time t1 on, over E + V at t1, and the largest fall of the potential
    below its floor at the present roll, over E + V, of the runs (delay: result)."""
    rolls = np.radians(np.arange(-60.0, 60.01, 0.25))
    u_min, floor = lift._system.roll_energy_floor(list(rolls))
    worst = 0.0
    for d, res in runs.items():
        _, e, stored, u, roll = energies_of(lift, res, d)
        free = res.time.values > d + 1e-9
        budget = e - sum(res[n].values for n in lift._work_names)[free]
        ev = e + stored
        grows = np.max((np.maximum.accumulate(budget[::-1])[::-1] - budget) / ev)
        below = np.max((np.interp(roll, rolls, floor) - u_min - u) / ev)
        assert grows > 1e-6  # the measurement sees the error it is meant to see
        worst = max(worst, grows + max(below, 0.0))
    return worst


@pytest.fixture(scope="module")
def coarse_lift():
    # the demo hull's table at the library's default heel spacing (every 5 deg, the demo's
    # is 1.5 deg) and fewer heave and trim nodes: its potential is interpolated further
    # apart from its wrench
    from lossofload.demo import ship as demo_ship
    from lossofload.hydrostatics.table import HydrostaticTable

    fine = demo_ship.demo_table()
    table = HydrostaticTable.from_hull(demo_ship.demo_hull(), z=(fine.z.min(), fine.z.max(), 13), n_heel=72,
                                       trim=(fine.trim.min(), fine.trim.max(), 7))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return demo.lift_at_kg(11.85).replace(hydrostatics=table)


@pytest.mark.slow
def test_a_coarse_table_gets_the_margin_its_own_energy_error_needs(coarse_lift, demo_runs):
    from lossofload import _core

    # the demo keeps the least margin: its probe's error is below STOP_MARGIN / PROBE_FACTOR
    demo_lift, _ = demo_runs
    margin, probe = demo_lift._system.early_stop_margin(1.0, np.pi / 2, 0.01)
    assert margin == _core.STOP_MARGIN and 0.0 < _core.PROBE_FACTOR * probe < margin, (margin, probe)  # 3.23e-4
    # the coarse table's runs drift by more than the demo's margin; its probe sees it
    runs = {d: simulate(coarse_lift, delay=d, duration=40.0, dt=0.01, save_states=True) for d in (0.5, 6.6)}
    error = budget_error(coarse_lift, runs)
    # 1.13e-2 measured: the demo's margin holds it 1.15 times, not 20
    assert 20.0 * error > 5.0 * _core.STOP_MARGIN, error
    margin, probe = coarse_lift._system.early_stop_margin(1.0, np.pi / 2, 0.01)
    assert margin >= 20.0 * error, (margin, probe, error)  # 0.61 (probe 1.53e-2) measured, 54 times
    # and the outcomes stay those of full runs, capsizes included (these alone do not
    # fail with the demo's margin here: the physics' own slack covered it; the margin
    # assertion above does)
    delays = np.random.default_rng(17).uniform(0.0, 20.0, 120)
    full = sweep_delay(coarse_lift, delays, 60.0, 0.01, early_stop=False)
    with pytest.warns(RuntimeWarning, match="keeps a margin of [0-9]+% below the floor"):
        fast = sweep_delay(coarse_lift, delays, 60.0, 0.01, early_stop=True)
    assert 10 <= full.capsized.values.sum() <= 110, full.capsized.values.sum()
    for name in ("roll_max", "time_of_roll_max", "capsized", "failed"):
        np.testing.assert_array_equal(fast[name].values, full[name].values, err_msg=name)
    assert np.mean(fast.end_time.values) < np.mean(full.end_time.values)  # it still stops early


def test_the_roll_floor_is_the_area_under_the_lever_arm_curve():
    # dynamic stability: the least potential over heave and trim at heel phi, less that
    # upright, is W int_0^phi h dphi with the lever h = -Mx / W (free sinkage and trim) of
    # the ship alone (Python's equilibria on the table: another solver, another route)
    from lossofload.hydrostatics.equilibrium import righting_lever

    lift = demo.demo_lift()
    w = lift.ship.mass * lift.gravity
    heel = np.radians(np.arange(-50.0, 50.01, 0.5))
    gz = righting_lever(lift.hydrostatics, lift.ship.mass, lift.ship.cog, heel).righting_lever.values
    expected = w * np.concatenate([[0.0], np.cumsum(0.5 * (gz[1:] + gz[:-1]) * np.diff(heel))])
    _, floor = lift._system.roll_energy_floor(list(heel))
    assert np.all(np.isfinite(floor))
    upright = np.argmin(np.abs(heel))
    expected, got = expected - expected[upright], floor - floor[upright]
    span = np.ptp(expected)
    assert span > 1e7  # a real barrier, tens of MJ
    assert np.max(np.abs(got - expected)) < 2e-4 * span, np.max(np.abs(got - expected)) / span  # 2e-5 measured


@pytest.mark.slow
def test_early_stop_leaves_every_outcome_of_200_random_delays_unchanged_capsizes_included():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        lift = demo.lift_at_kg(11.85)  # some delays capsize, some do not
    delays = np.random.default_rng(13).uniform(0.0, 20.0, 200)
    full = sweep_delay(lift, delays, 60.0, 0.01, early_stop=False)
    fast = sweep_delay(lift, delays, 60.0, 0.01, early_stop=True)
    assert fast.attrs["early_stop"] == 1 and full.attrs["early_stop"] == 0
    capsized = full.capsized.values
    assert 20 <= capsized.sum() <= 180, capsized.sum()  # both outcomes, many of each
    for name in ("roll_max", "time_of_roll_max", "capsized", "failed", "roll_at_delay", "rope_tension_at_delay",
                 "peak_rope_tension"):
        np.testing.assert_array_equal(fast[name].values, full[name].values, err_msg=name)
    # a capsized run's outcome is that of the row that reached the capsize angle
    np.testing.assert_array_equal(full.roll_max.values[capsized], np.pi / 2)
    assert np.all(full.time_of_roll_max.values[capsized] < full.end_time.values[capsized] - 1.0)
    ended = fast.end_time.values
    assert np.all(ended <= full.end_time.values)
    assert np.mean(ended) < 0.6 * 60.0, np.mean(ended)  # and it does stop: the saving is real


@pytest.mark.slow
def test_a_lift_without_an_energy_bound_runs_to_the_end_with_a_warning():
    from lossofload.radiation.convolution import ConvolutionRadiation

    lift = demo.demo_lift()
    conv = lift.replace(radiation=ConvolutionRadiation.from_hydro(demo_ship.demo_hydrodata(), dt=0.01, memory=20.0))
    with pytest.warns(RuntimeWarning, match="early_stop: the convolution radiation.*state-space"):
        sw = sweep_delay(conv, [1.0], 20.0, 0.01)
    assert sw.attrs["early_stop"] == 0 and float(sw.end_time[0]) == pytest.approx(20.0)
    with pytest.raises(InputError, match="early_stop must be True or False"):
        sweep_delay(lift, [1.0], 20.0, 0.01, early_stop="yes")


def test_a_radiation_model_gets_its_storage_function_at_the_first_sweep():
    lift = demo.demo_lift()
    small = one_pole_model(-0.8, 4e7)  # a roll memory of its own: few states, a quick Riccati solve
    plain = lift.replace(radiation=small)
    assert small.storage is None and plain._system.early_stop_blocker() is not None
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)
        sw = sweep_delay(plain, [1.0, 2.0], 40.0, 0.01)
    assert small.storage is not None and sw.attrs["early_stop"] == 1
    assert np.all(sw.end_time.values < 30.0)
    full = sweep_delay(plain, [1.0, 2.0], 40.0, 0.01, early_stop=False)
    np.testing.assert_array_equal(sw.roll_max.values, full.roll_max.values)
