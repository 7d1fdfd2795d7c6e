"""Wind on the demo ship and the hull's cross-flow drag (docs/conventions.md, "Wind and
cross-flow drag"): the steady heel against the crossing of the heeling arm and the
table's lever-arm curve, the steady drift against the drag's formula, the gust spectra
against their formulas (NPD, API), the seed's reproducibility, and the energy budget
closed by the wind's work and the drag's dissipation."""
import math

import lossofload as lol
import numpy as np
import pytest
from lossofload import _core
from lossofload.constants import RHO_AIR, RHO_SEAWATER
from lossofload.demo import ship as demo_ship
from lossofload.hydrostatics import righting_lever
from lossofload.wind import GUST_PERIOD, api_spectrum, gust_series, mean_speed, npd_spectrum
from scipy.optimize import brentq
from scipy.signal import welch

# a beam wind towards starboard (-y), on a windage of a heavy-lift ship with its cranes
SPEED, AREA, HEIGHT_HULL = 35.0, 5000.0, 25.0
CD = 1.0


@pytest.fixture(scope="module")
def drifting(demo_lift):
    """The demo ship alone (after both failures) with cross-flow drag and its roll damping
    under the steady beam wind, run long enough to settle. Without its radiation model:
    the order-14 fit has a static gain (a steady sway force of about 9 % of the drag at
    this drift, and a yaw moment that turns the ship at 0.02 deg/s) where the potential
    flow's damping vanishes at zero frequency."""
    cog = demo_lift.ship.cog
    drag = lol.CrossFlowDrag(CD, length=demo_ship.LPP)
    lift = demo_lift.replace(drag=drag, radiation=None)
    wind = lol.Wind(SPEED, -np.pi / 2, AREA, (cog[0], 0.0, HEIGHT_HULL))
    start = lift.static_state("none")
    res = lol.simulate(lift, None, 900.0, 0.05, initial=start, wind=wind, output_every=20)
    return lift, wind, res


def _steady(res, name, n=60):
    return res[name].values[-n:].mean(0)


@pytest.mark.slow
def test_steady_heel_is_the_crossing_of_heeling_arm_and_lever_arm_curve(drifting):
    """Heeling arm(phi) = F(phi) (z_w - z_d) cos(phi) / W, F(phi) = 1/2 rho_air C A cos(phi)
    (U - V)^2 with the drift V of the drag's balance; GZ(phi) of the table with free
    trim; the run's steady heel within 0.1 deg of where they cross, which the wind moves
    several degrees from the ship's own heel."""
    lift, wind, res = drifting
    ship, table = lift.ship, lift.hydrostatics
    draught, centre = lift.drag.resolved(ship, lift.load.mass, table, lift.gravity)
    u = float(mean_speed(SPEED, wind.height(lift), "npd"))
    k = 0.5 * RHO_SEAWATER * CD * draught * demo_ship.LPP
    drift = u / (1.0 + math.sqrt(k / (0.5 * RHO_AIR * AREA)))
    lever = HEIGHT_HULL - centre[2]
    weight = ship.mass * lift.gravity
    heel = np.radians(np.arange(10.0, 35.0, 0.5))
    gz = righting_lever(table, ship.mass, ship.cog, heel).righting_lever.values

    def net(phi):
        arm = 0.5 * RHO_AIR * AREA * math.cos(phi) * (u - drift) ** 2 * lever * math.cos(phi) / weight
        return np.interp(phi, heel, gz) - arm  # the wind to starboard heels to positive roll

    crossing = brentq(net, heel[0], heel[-1])
    own = brentq(lambda p: np.interp(p, heel, gz), heel[0], heel[-1])
    roll = res.ship_attitude.values[-60:, 0]
    assert np.ptp(roll) < np.radians(0.02)  # settled
    assert np.degrees(crossing - own) > 3.0
    assert abs(np.degrees(roll.mean() - crossing)) < 0.1, (np.degrees(roll.mean()), np.degrees(crossing))


@pytest.mark.slow
def test_steady_drift_is_the_drags_balance_of_the_wind(drifting):
    """In the steady drift the drag 1/2 rho C_D T L cos(phi) V^2 balances the wind 1/2
    rho_air C A cos(phi) (U - V)^2: V = U / (1 + sqrt(rho C_D T L / (rho_air C A))), to 1 %."""
    lift, wind, res = drifting
    draught, _ = lift.drag.resolved(lift.ship, lift.load.mass, lift.hydrostatics, lift.gravity)
    u = float(mean_speed(SPEED, wind.height(lift), "npd"))
    expected = u / (1.0 + math.sqrt(RHO_SEAWATER * CD * draught * demo_ship.LPP / (RHO_AIR * AREA)))
    v = _steady(res, "ship_velocity")
    speed = math.hypot(v[0], v[1])
    assert abs(speed / expected - 1.0) < 0.01, (speed, expected)


@pytest.mark.slow
def test_the_wind_work_and_the_drag_close_the_energy_budget(drifting):
    """energy_budget = total energy less every work accumulator (radiation, roll damping,
    drag, wind): constant to the integrator's accuracy while the wind puts in and the
    drag takes out energies a thousand times the budget's drift."""
    _, _, res = drifting
    budget = res.energy_budget.values
    wind, drag = res.wind_work.values[-1], res.drag_work.values[-1]
    assert wind > 0.0 > drag
    assert np.max(np.abs(budget - budget[0])) < 1e-4 * wind



@pytest.mark.slow
@pytest.mark.parametrize("gust", ["npd", "api"])
def test_gust_spectrum_and_mean_match_their_formulas(demo_lift, gust):
    """Welch's estimate of the gust lol-core evaluates (the interpolated series), averaged
    over 24 seeds, in bands of the frequencies from 0.005 to 0.5 Hz, within 5 % of the
    spectrum's formula averaged over the same frequencies; its mean over the period is
    the profile's mean speed at the centre's height."""
    cog = demo_lift.ship.cog
    z_hull = 30.0
    fs = 4.0
    t = np.arange(0.0, GUST_PERIOD, 1.0 / fs)
    estimates = []
    for seed in range(24):
        wind = lol.Wind(20.0, 0.0, 100.0, (cog[0], 0.0, z_hull), gust=gust, seed=seed)
        speed = wind.force_model(demo_lift).speed(t)
        if seed == 0:
            z = wind.height(demo_lift)
            assert abs(speed.mean() - float(mean_speed(20.0, z))) < 1e-9
        f, p = welch(speed, fs=fs, nperseg=4096)
        estimates.append(p)
    p = np.mean(estimates, 0)
    s = npd_spectrum(f, 20.0, z) if gust == "npd" else api_spectrum(f, 20.0, z)
    edges = np.geomspace(0.005, 0.5, 11)
    for lo, hi in zip(edges[:-1], edges[1:]):
        band = (f >= lo) & (f < hi)
        ratio = p[band].mean() / s[band].mean()
        assert abs(ratio - 1.0) < 0.05, (gust, lo, hi, ratio)


def test_a_seed_gives_its_gust_and_another_seed_another():
    """The same seed gives the same bits of the series and of lol-core's evaluation of it;
    another seed another series (the phases are the seed's)."""
    t = np.linspace(0.0, 600.0, 2401)

    def speed(seed):
        samples, dt = gust_series("npd", 15.0, 30.0, seed)
        return samples, _core.Wind(15.0, 0.0, 100.0, 1.0, RHO_AIR, np.zeros(3), samples, dt).speed(t)

    (a, ua), (b, ub), (_, uc) = speed(7), speed(7), speed(8)
    assert np.array_equal(a, b) and np.array_equal(ua, ub)
    assert np.std(ua - uc) > 0.5 * np.std(ua)


@pytest.fixture(scope="module")
def gusty(demo_lift):
    cog = demo_lift.ship.cog
    lift = demo_lift.replace(drag=lol.CrossFlowDrag(CD, length=demo_ship.LPP))
    return lift, lol.Wind(30.0, -np.pi / 2, AREA, (cog[0], 0.0, HEIGHT_HULL), gust="api", seed=3)


@pytest.mark.slow
def test_many_runs_a_stepped_run_and_sweeps_in_wind_are_the_runs_of_simulate(gusty):
    """simulate_many, the Simulator and sweep_breaking_load give simulate's run in the
    same wind; a sweep in wind runs to the end (its early stop off, and why), and the wind
    changes the outcome."""
    lift, wind = gusty
    delays = [1.0, 2.5]
    many = lol.simulate_many(lift, delays, 4.0, 0.01, wind=wind)
    for d in delays:
        one = lol.simulate(lift, d, 4.0, 0.01, wind=wind, capsize_angle=None)
        for name in ("ship_position", "ship_attitude", "wind_work", "drag_work", "rope_tension"):
            assert np.array_equal(many[name].sel(delay=d).values, one[name].values), name
    sim = lol.Simulator(lift, 0.01, delay=2.5, wind=wind)
    sim.step(400)
    end = lol.State.from_result(lol.simulate(lift, 2.5, 4.0, 0.01, wind=wind, capsize_angle=None))
    assert sim.state.time == end.time and np.array_equal(sim.state.vector, end.vector)
    swept = lol.sweep_delay(lift, delays, 4.0, 0.01, wind=wind)
    calm = lol.sweep_delay(lift, delays, 4.0, 0.01)
    assert swept.attrs["early_stop"] == "off: wind does work the bound does not cover"
    assert swept.attrs["wind"] == repr(wind)
    assert np.all(np.abs(swept.roll_max.values - calm.roll_max.values) > 1e-4)
    broken = lol.sweep_breaking_load(lift, [None], 4.0, 0.01, delay=2.5, wind=wind)
    assert broken.attrs["early_stop"] == swept.attrs["early_stop"]
    assert broken.roll_max.values[0] == swept.roll_max.sel(delay=2.5).values
