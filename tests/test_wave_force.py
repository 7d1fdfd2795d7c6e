"""The wave excitation in a run: calm-water bits at zero amplitude, a regular wave's
steady heave against the closed-form single-DOF response, the displaced mode, threads,
the energy audit with the waves' work, sweeps in waves."""
import subprocess
import sys
import warnings
from dataclasses import replace

import lossofload as lol
import numpy as np
import pytest
from lossofload import _core
from lossofload.io.bem import read_capytaine
from lossofload.model.sea import coefficients
from lossofload.radiation import fit_radiation
from lossofload.waves import IrregularWave, Jonswap, RegularWave

DATA = "tests/data/cylinder_excitation.nc"
RHO, G = 1025.0, 9.81
#: the cylinder of the data: radius 1 m, draught 1 m (tests/data/README.md)
MASS = RHO * np.pi * 1.0 * 1.0
K_HEAVE = RHO * G * np.pi * 1.0


def _hydro(dofs=None):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        h = read_capytaine(DATA)
    return h if dofs is None else h.select(dofs)


def _demo():
    """The demo lift with the cylinder's excitation data standing in for the ship's (the
    force's plumbing, not its size, is under test here), given at the demo ship's COG."""
    lift = lol.demo.demo_lift()
    return lift.replace(excitation=replace(_hydro(), reference_point=np.asarray(lift.ship.cog, float)))


@pytest.fixture(scope="module")
def demo_in_waves():
    return _demo()


def _common(a, b):
    names = [n for n in a.data_vars if n in b.data_vars and n not in ("wave_work", "wave_elevation")]
    return [n for n in names if not np.array_equal(a[n].values, b[n].values, equal_nan=True)]


@pytest.mark.slow
def test_a_wave_of_zero_amplitude_gives_the_calm_water_bits(demo_in_waves):
    lift = demo_in_waves
    calm = lol.simulate(lift, 6.6, 20.0, 0.01, save_states=False)
    still = lol.simulate(lift, 6.6, 20.0, 0.01, waves=RegularWave(0.0, 1.0, heading=np.pi / 2))
    assert _common(calm, still) == []
    assert np.all(still["wave_work"].values == 0.0) and np.all(still["wave_elevation"].values == 0.0)
    assert np.all(calm["wave_elevation"].values == 0.0)
    delays = np.linspace(0.0, 10.0, 5)
    a = lol.sweep_delay(lift, delays, 20.0, 0.01, early_stop=False)
    b = lol.sweep_delay(lift, delays, 20.0, 0.01, waves=RegularWave(0.0, 1.0, heading=np.pi / 2))
    for name in a.data_vars:
        assert np.array_equal(a[name].values, b[name].values, equal_nan=True), name


@pytest.mark.slow
def test_sweeps_in_waves_do_not_stop_early_and_keep_their_outcomes(demo_in_waves):
    lift = demo_in_waves
    sea = RegularWave(0.5, 1.0, heading=np.pi / 2)
    delays = np.linspace(2.0, 10.0, 4)
    on = lol.sweep_delay(lift, delays, 20.0, 0.01, waves=sea, early_stop=True)
    off = lol.sweep_delay(lift, delays, 20.0, 0.01, waves=sea, early_stop=False)
    assert on.attrs["early_stop"] == "off: waves do work the bound does not cover"
    for name in on.data_vars:
        assert np.array_equal(on[name].values, off[name].values, equal_nan=True), name
    # each branch is the run of its delay in the trunk's sea
    one = lol.simulate(lift, float(delays[2]), 20.0, 0.01, waves=sea)
    roll = np.abs(one["ship_attitude"].sel(angle="roll").values)
    assert on["roll_max"].values[2] == pytest.approx(float(np.max(roll)), rel=1e-12)


def _cylinder_lift(radiation=None, excitation=None):
    ship = lol.RigidBody(mass=MASS, inertia=np.diag([900.0, 900.0, 1600.0]), cog=np.zeros(3))
    load = lol.RigidBody(mass=10.0, inertia=np.eye(3))
    hydro = lol.LinearHydrostatics(stiffness=np.diag([K_HEAVE, 0.0, 0.0]), buoyancy=MASS * G, z_ref=0.0)
    tips = [[-1.0, 0.0, 3.0], [1.0, 0.0, 3.0]]
    eyes = [[-1.0, 0.0, 0.2], [1.0, 0.0, 0.2]]
    return lol.TandemLift(ship, load, tips, eyes, 2.0, hydrostatics=hydro, gravity=G, radiation=radiation,
                          excitation=excitation)


def _free_at_rest(lift):
    x = np.zeros(26)
    x[3] = 1.0  # ship quaternion
    x[7:10] = [0.0, 0.0, -50.0]  # load far below, falling freely
    x[10] = 1.0
    return lol.State(lol.Phase.FREE, x, 0.0, lift._system.initial_extra("free", x, 0.0))


@pytest.fixture(scope="module")
def heave_model():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return fit_radiation(_hydro(["Heave"]), order=6)


@pytest.mark.slow
@pytest.mark.parametrize("omega", [1.0, 1.5])
def test_a_regular_wave_drives_the_heave_of_its_closed_form(heave_model, omega):
    """Steady heave of the cylinder in a regular wave (linear hydrostatics in heave only,
    the heave radiation fit): amplitude and phase of ``X a / (k - omega^2 (m + A(omega)) +
    i omega B(omega))`` with the same fit's A and B, to 0.5 % and 1 deg."""
    lift = _cylinder_lift(heave_model, _hydro(["Heave"]))
    a = 0.2
    wave = RegularWave(a, omega, heading=0.0, phase=0.3, ramp=10.0)
    res = lol.simulate(lift, None, 120.0, 0.005, initial=_free_at_rest(lift), output_every=2, waves=wave)
    t = res.time.values
    z = res["ship_position"].sel(axis="z").values
    keep = t > 60.0
    basis = np.column_stack([np.cos(omega * t[keep]), np.sin(omega * t[keep]), np.ones(keep.sum())])
    c, *_ = np.linalg.lstsq(basis, z[keep], rcond=None)
    measured = c[0] - 1j * c[1]  # z = Re(Z e^{i omega t})
    x = _hydro(["Heave"]).excitation[list(_hydro().omega).index(omega), 0, 0]
    added = float(heave_model.added_mass(omega)[0, 0, 0])
    damping = float(heave_model.damping(omega)[0, 0, 0])
    expected = a * np.exp(0.3j) * x / (K_HEAVE - omega ** 2 * (MASS + added) + 1j * omega * damping)
    assert abs(measured) == pytest.approx(abs(expected), rel=5e-3)
    assert abs(np.degrees(np.angle(measured / expected))) < 1.0


@pytest.mark.slow
def test_the_energy_audit_closes_with_the_waves_work(heave_model):
    lift = _cylinder_lift(heave_model, _hydro(["Heave"]))
    wave = RegularWave(0.3, 1.5, ramp=5.0)
    res = lol.simulate(lift, None, 30.0, 0.005, initial=_free_at_rest(lift), waves=wave)
    ship = (res["kinetic_energy_ship"] + res["potential_energy_ship"]).values
    budget = ship - res["radiation_work"].values - res["wave_work"].values
    swing = np.ptp(res["wave_work"].values)
    assert swing > 1e2  # the waves do work
    assert np.ptp(budget) < 1e-6 * swing


@pytest.mark.slow
def test_the_displaced_mode_is_the_mean_one_until_the_ship_drifts(demo_in_waves):
    lift = demo_in_waves
    sea = RegularWave(0.5, 1.0, heading=np.pi / 2, ramp=5.0)
    # the ship alone in heave only (linear hydrostatics in heave, roll, pitch; no drift in plan)
    cyl = _cylinder_lift(None, _hydro(["Heave"]))
    start = _free_at_rest(cyl)
    mean = lol.simulate(cyl, None, 10.0, 0.01, initial=start, waves=sea)
    moved = lol.simulate(cyl, None, 10.0, 0.01, initial=start, waves=sea, wave_phase="displaced")
    z0, z1 = (r["ship_position"].sel(axis="z").values for r in (mean, moved))
    assert np.max(np.abs(z0 - z1)) <= 1e-12 * np.max(np.abs(z0))
    # the demo after the loss drifts sideways: the phases at its position differ
    a = lol.simulate(lift, 2.0, 20.0, 0.01, waves=sea)
    b = lol.simulate(lift, 2.0, 20.0, 0.01, waves=sea, wave_phase="displaced")
    assert np.max(np.abs(a["ship_position"].sel(axis="y").values)) > 0.1
    assert not np.array_equal(a["ship_attitude"].values, b["ship_attitude"].values)


def test_the_core_force_is_the_sum_of_the_components_with_the_ramp():
    """lol-core's wrench at the mean position is ``ramp(t) Re(sum a e^{ip} X e^{i omega t})``
    of the waves module's components and ramp, for an irregular sea."""
    lift = _cylinder_lift(None, _hydro())
    sea = IrregularWave(Jonswap(1.0, 8.0), heading=np.pi / 4, n_components=50, omega_range=(0.5, 2.0))
    c = coefficients(lift, sea)
    force = _core.WaveExcitation(**c, displaced=False)
    t = np.linspace(0.0, 60.0, 37)
    got = force.evaluate(t, np.zeros_like(t), np.zeros_like(t))
    omega, amplitude, phase, _ = sea.components()
    data = _hydro()
    x = np.stack([np.interp(omega, data.omega, data.excitation[:, 1, j].real)
                  + 1j * np.interp(omega, data.omega, data.excitation[:, 1, j].imag) for j in range(6)], axis=1)
    expected = np.real((amplitude * np.exp(1j * phase))[None, :, None] * x[None] * np.exp(1j * omega[None, :, None]
                                                                                            * t[:, None, None]))
    expected = expected.sum(axis=1) * sea.ramp_factor(t)[:, None]
    scale = np.max(np.abs(expected))
    assert np.max(np.abs(got - expected)) < 1e-10 * scale



def test_the_ramp_of_the_elevation_is_the_bits_of_the_force_s():
    """The waves module's ramp is lol-core's: the core's ramped wrench is its unramped
    wrench times ``ramp_factor`` to the bit, through the ramp and past its ends."""
    lift = _cylinder_lift(None, _hydro())
    sea = IrregularWave(Jonswap(1.0, 8.0), heading=np.pi / 4, n_components=20, omega_range=(0.5, 2.0), ramp=13.0,
                        ramp_start=-2.0)
    c = coefficients(lift, sea)
    ramped = _core.WaveExcitation(**c, displaced=False)
    unramped = _core.WaveExcitation(**(c | {"ramp": 0.0}), displaced=False)
    t = np.linspace(-5.0, 15.0, 403)
    zero = np.zeros_like(t)
    np.testing.assert_array_equal(ramped.evaluate(t, zero, zero),
                                  unramped.evaluate(t, zero, zero) * sea.ramp_factor(t)[:, None])


_THREADS = """
import sys, warnings
from dataclasses import replace
import numpy as np
import lossofload as lol
from lossofload.io.bem import read_capytaine
with warnings.catch_warnings():
    warnings.simplefilter("ignore")
    data = read_capytaine(sys.argv[1])
lift = lol.demo.demo_lift()
lift = lift.replace(excitation=replace(data, reference_point=np.asarray(lift.ship.cog, float)))
s = lol.sweep_delay(lift, np.linspace(0, 8, 6), 12.0, 0.01, waves=lol.waves.RegularWave(0.5, 1.0, heading=np.pi / 2))
sys.stdout.write(np.concatenate([s[n].values.astype(float) for n in s.data_vars]).tobytes().hex())
"""


@pytest.mark.slow
@pytest.mark.subprocess
def test_sweeps_in_waves_are_the_same_on_one_and_two_threads():
    import os

    out = []
    for threads in ("1", "2"):
        env = dict(os.environ, RAYON_NUM_THREADS=threads)
        out.append(subprocess.run([sys.executable, "-c", _THREADS, DATA], env=env, capture_output=True, text=True,
                                  check=True).stdout)
    assert out[0] and out[0] == out[1]


@pytest.mark.slow
def test_the_ship_alone_floats_at_rest_in_the_free_phase():
    lift = lol.demo.demo_lift()
    s = lift.static_state(support="none")
    assert s.phase is lol.Phase.FREE
    res = lol.simulate(lift, None, 2.0, 0.01, initial=s)
    for name in ("ship_position", "ship_attitude"):
        v = res[name].values
        assert np.max(np.abs(v - v[0])) < 1e-6, name


def _sea(seed=3):
    return IrregularWave(Jonswap(1.5, 9.0), heading=np.pi / 2, seed=seed, n_components=60, omega_range=(0.3, 4.0),
                         ramp=10.0)


def _differing(a, b, names=None):
    names = [n for n in (names or a.data_vars) if n in b.data_vars]
    return [n for n in names if not np.array_equal(a[n].values, b[n].values, equal_nan=True)]


@pytest.mark.slow
def test_many_runs_and_a_stepped_run_in_waves_are_the_runs_of_simulate(demo_in_waves):
    lift, sea = demo_in_waves, _sea()
    delays = [1.0, 2.5]
    many = lol.simulate_many(lift, delays, 4.0, 0.01, waves=sea)
    for d in delays:
        one = lol.simulate(lift, d, 4.0, 0.01, waves=sea, capsize_angle=None)
        assert _differing(many.sel(delay=d), one, ["ship_position", "ship_attitude", "wave_work",
                                                   "wave_elevation", "rope_tension"]) == []
    sim = lol.Simulator(lift, 0.01, delay=2.5, waves=sea)
    sim.step(400)
    end = lol.State.from_result(lol.simulate(lift, 2.5, 4.0, 0.01, waves=sea, capsize_angle=None))
    assert sim.state.time == end.time and np.array_equal(sim.state.vector, end.vector)


@pytest.mark.slow
def test_a_wave_run_resumed_from_its_state_goes_on_as_the_whole_run(demo_in_waves):
    lift, sea = demo_in_waves, _sea()
    whole = lol.simulate(lift, 2.0, 4.0, 0.01, waves=sea, capsize_angle=None)
    first = lol.simulate(lift, 2.0, 3.0, 0.01, waves=sea, capsize_angle=None, save_states=True)
    with pytest.raises(lol.InputError, match=r"initial has no force-model states.*save_states=True"):
        lol.simulate(lift, 2.0, 1.0, 0.01, initial=lol.State.from_result(first.drop_vars("force_model_states")),
                     waves=sea)
    rest = lol.simulate(lift, 2.0, 1.0, 0.01, initial=lol.State.from_result(first), waves=sea, capsize_angle=None)
    tail = whole.sel(time=rest.time.values, method="nearest")
    np.testing.assert_allclose(rest.time.values, tail.time.values, rtol=0, atol=1e-12)
    # the resumed clock is 3 + k dt where the whole run's is k dt: rounding apart, the same run
    np.testing.assert_allclose(rest.ship_position.values, tail.ship_position.values, rtol=0, atol=1e-9)
    np.testing.assert_allclose(rest.ship_attitude.values, tail.ship_attitude.values, rtol=0, atol=1e-11)
    np.testing.assert_allclose(rest.wave_elevation.values, tail.wave_elevation.values, rtol=0, atol=1e-12)


@pytest.mark.slow
def test_two_seeds_give_two_seas_and_a_results_file_keeps_its_sea(demo_in_waves, tmp_path):
    lift = demo_in_waves
    a = lol.simulate(lift, 1.0, 2.0, 0.01, waves=_sea(3), capsize_angle=None)
    b = lol.simulate(lift, 1.0, 2.0, 0.01, waves=_sea(4), capsize_angle=None)
    assert not np.array_equal(a.wave_elevation.values, b.wave_elevation.values)
    assert not np.array_equal(a.ship_position.values, b.ship_position.values)
    path = tmp_path / "sweep.npz"
    lol.sweep_delay(lift, [0.5, 1.0], 2.0, 0.01, waves=_sea(3), results_file=path, chunk_size=1)
    with pytest.raises(lol.InputError, match="waves"):
        lol.sweep_delay(lift, [0.5, 1.0], 2.0, 0.01, waves=_sea(4), results_file=path, chunk_size=1)
