"""The time domain in waves against the frequency domain: the steady response of the free
ship to regular waves against `lol.rao` of the same data (a box barge with a hydrostatic
table, the demo ship resting heeled), irregular seas' variances against the spectrum and
the RAO, the same bits for a seed whatever runs it, and waves in simulate_many,
Simulator, resumed runs and sweep results files.

Conventions: docs/conventions.md, "Waves and excitation" and "Response amplitude
operators"."""
from __future__ import annotations

import math
import warnings
from pathlib import Path

import lossofload as lol
import numpy as np
import pytest
from lossofload.io.bem import read_capytaine
from lossofload.radiation import fit_radiation
from lossofload.waves import IrregularWave, Jonswap, RegularWave

DATA = Path(__file__).parent / "data"
#: the box barge of the data: 60 m x 20 m x 4 m draught (tests/data/README.md)
LENGTH, BEAM, DRAUGHT = 60.0, 20.0, 4.0
COMPARED = ("heave", "roll", "pitch")
#: periods of the regular runs: the ramp, the transient's decay, then two windows fitted
RAMP, SETTLE, WINDOW = 3, 6, 6


def _quiet(f, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return f(*args, **kw)


@pytest.fixture(scope="module")
def barge():
    """The box barge floating freely: mass rho L B T, COG 1 m above the water on the centre
    line, radii of gyration 0.35 B, 0.25 L, 0.26 L; the exact hydrostatics of its hull as a
    table; the radiation fitted to its six DOFs (the two non-passive top frequencies left
    out); a linear roll damping of 5 % of critical at the table's roll stiffness."""
    hydro = _quiet(read_capytaine, DATA / "box_barge_excitation.nc")
    hull = lol.Hull.from_file(DATA / "box_barge_hull.gdf", waterline=0.0)
    table = lol.HydrostaticTable.from_hull(hull, n_heel=72, trim=(-0.2, 0.2, 9), n_z=21, rho=hydro.rho, g=hydro.g)
    model = _quiet(fit_radiation, hydro, order=8, nonpassive="drop")
    mass = hydro.rho * LENGTH * BEAM * DRAUGHT
    inertia = mass * np.diag([(0.35 * BEAM) ** 2, (0.25 * LENGTH) ** 2, (0.26 * LENGTH) ** 2])
    ship = lol.RigidBody(mass, inertia, cog=(0.0, 0.0, 1.0))
    c44 = lol.linearize(table, mass, ship.cog).stiffness[1, 1]
    a44 = float(np.interp(0.8, hydro.omega, hydro.added_mass[:, 3, 3]))
    damping = lol.RollDamping(linear=0.1 * math.sqrt(c44 * (inertia[0, 0] + a44)))
    load = lol.RigidBody(1.0, 0.1 * np.eye(3))
    return lol.TandemLift(ship, load, [[5.0, 8.0, 10.0], [-5.0, 8.0, 10.0]], [[5.0, 8.0, 5.0], [-5.0, 8.0, 5.0]],
                          2.0, hydrostatics=table, radiation=model, excitation=hydro, damping=damping,
                          gravity=hydro.g)


@pytest.fixture(scope="module")
def demo():
    """The demo lift with the demo ship's excitation; its roll damping without the quadratic
    part (the RAO is linear). The ship alone rests heeled by its counter-ballast."""
    lift = lol.demo.demo_lift()
    excitation = _quiet(lol.demo.ship.demo_excitation)
    return lift.replace(excitation=excitation, damping=lol.RollDamping(linear=lift.damping.linear))


def _amplitude(t, y, omega, keep):
    """Complex amplitude Y of y = Re(Y e^{i omega t}) + c0 + c1 t, least squares over ``keep``
    (the trend takes the slow drift of an unrestrained DOF)."""
    basis = np.column_stack([np.cos(omega * t[keep]), np.sin(omega * t[keep]), np.ones(keep.sum()), t[keep]])
    c, *_ = np.linalg.lstsq(basis, y[keep], rcond=None)
    return c[0] - 1j * c[1]


def _steady_response(lift, omega, heading, amplitude=0.2, dt=0.05):
    """Heave, roll and pitch over the elevation in two consecutive windows of WINDOW whole
    periods after the ramp and SETTLE periods, from the ship alone at rest."""
    period = 2 * math.pi / omega
    duration = math.ceil((RAMP + SETTLE + 2 * WINDOW) * period / dt) * dt
    wave = RegularWave(amplitude, omega, heading=heading, ramp=RAMP * period, gravity=lift.excitation.g)
    res = lol.simulate(lift, None, duration, dt, initial=lift.static_state(support="none"), waves=wave)
    t = res.time.values
    end = t[-1] - 1e-9
    windows = [(t > end - 2 * WINDOW * period) & (t <= end - WINDOW * period), t > end - WINDOW * period]
    series = {"heave": res["ship_position"].sel(axis="z").values,
              "roll": res["ship_attitude"].sel(angle="roll").values,
              "pitch": res["ship_attitude"].sel(angle="pitch").values}
    eta = res["wave_elevation"].values
    return {d: [_amplitude(t, y, omega, w) / _amplitude(t, eta, omega, w) for w in windows] for d, y in series.items()}


def _resonances(lift, heading):
    """The frequencies of the peaks of |RAO| of heave, roll and pitch (model radiation)."""
    hydro = lift.excitation
    w = np.linspace(hydro.omega[0], hydro.omega[-1], 400)
    r = _quiet(lol.rao, lift, w, heading, radiation="model").rao_amplitude.isel(heading=0)
    return {d: float(w[int(np.argmax(r.sel(dof=d).values))]) for d in COMPARED}


CASES = {"barge": (0.5, 1.3, 1.6), "demo": (0.4, 1.2, 1.5)}


@pytest.mark.slow
@pytest.mark.parametrize("ship", ["barge", "demo"])
@pytest.mark.parametrize("heading", [math.pi / 2, 3 * math.pi / 4], ids=["beam", "oblique"])
def test_regular_waves_give_the_rao(ship, heading, request):
    """Steady heave, roll and pitch over the elevation, fitted over WINDOW = 6 whole periods
    after a ramp of 3 and 6 more periods (the transient of the start decays with the
    radiation and roll damping: the two last 6-period windows agree to 1 % and 1 deg),
    amplitude 0.2 m (linear regime), against `lol.rao(..., radiation="model")` of the same
    lift: amplitude within 2 %, phase within 3 deg, at three frequencies at least 20 % away
    from every peak of |RAO|. The table's non-linear restoring with small waves is the
    linear stiffness at rest; the excitation in ship axes (the default of both) for the
    demo ship resting heeled. The difference to radiation="data" (the fit's error) is
    printed. A DOF that the RAO says is still (the barge's pitch in beam seas, by its
    symmetry) must be still in the time domain too. Yaw and sway have no stiffness: the
    trend term of the fit takes their drift; with wave_phase="mean" the drift does not
    move the force's phase."""
    lift = request.getfixturevalue(ship)
    peaks = _resonances(lift, heading)
    for omega in CASES[ship]:
        assert all(abs(omega / p - 1) > 0.2 for p in peaks.values()), (omega, peaks)
    for omega in CASES[ship]:
        measured = _steady_response(lift, omega, heading)
        model = _quiet(lol.rao, lift, omega, heading, radiation="model").rao.isel(omega=0, heading=0)
        data = _quiet(lol.rao, lift, omega, heading, radiation="data").rao.isel(omega=0, heading=0)
        for dof in COMPARED:
            first, last = measured[dof]
            expected = complex(model.sel(dof=dof))
            if abs(expected) < 1e-9:
                assert abs(last) < 1e-9, (ship, omega, dof, abs(last))
                continue
            ratio, phase = abs(last / expected), math.degrees(np.angle(last / expected))
            vs_data = last / complex(data.sel(dof=dof))
            print(f"\n{ship} heading {math.degrees(heading):.0f} deg omega {omega} {dof}: |td / rao_model| = "
                  f"{ratio:.5f}, phase {phase:+.3f} deg; vs rao_data {abs(vs_data):.4f}, "
                  f"{math.degrees(np.angle(vs_data)):+.2f} deg; windows {abs(first / last):.5f}, "
                  f"{math.degrees(np.angle(first / last)):+.3f} deg")
            assert abs(abs(first / last) - 1) < 0.01 and abs(math.degrees(np.angle(first / last))) < 1.0
            assert abs(ratio - 1) < 0.02, (ship, omega, dof, ratio)
            assert abs(phase) < 3.0, (ship, omega, dof, phase)


#: the irregular sea on the barge: beam seas, peak period away from roll (0.82 rad/s) and
#: heave (0.92 rad/s) resonance, the band cut to the data's frequencies
def _sea(seed, lift):
    return IrregularWave(Jonswap(1.5, 11.0), heading=math.pi / 2, seed=seed, n_components=200,
                         omega_range=(0.3, 2.0), gravity=lift.excitation.g)


IRREGULAR_DURATION, IRREGULAR_DT, IRREGULAR_SKIP = 40000.0, 0.1, 100.0


@pytest.mark.slow
def test_irregular_seas_have_the_spectrum_s_variances(barge):
    """Over 39900 s (after a 100 s start: the ramp of 3 Tp and the transient's decay) of
    four seeds (a record long enough to resolve the components' frequencies: adjacent
    components near the peak lie closer than 2 pi / 1400 s, and a 1400 s record's
    elevation variance scatters by 20 % from seed to seed): the elevation's variance
    within 3 % of (Hs/4)^2 (the band 0.3-2 rad/s holds all but 0.6 % of the spectrum's
    m0), and the standard deviations of heave and roll within 8 % of
    sqrt(sum |RAO(omega_k)|^2 a_k^2 / 2) over the components (the RAO with the fitted
    radiation)."""
    for seed in range(4):
        sea = _sea(seed, barge)
        res = lol.simulate(barge, None, IRREGULAR_DURATION, IRREGULAR_DT, initial=barge.static_state(support="none"),
                           waves=sea)
        keep = res.time.values >= IRREGULAR_SKIP
        omega, amplitude, _, _ = sea.components()
        r = _quiet(lol.rao, barge, omega, math.pi / 2, radiation="model").rao_amplitude.isel(heading=0)
        eta = res["wave_elevation"].values[keep]
        ratio = {"elevation": float(np.var(eta) / (sea.spectrum.hs / 4) ** 2)}
        for dof, y in (("heave", res["ship_position"].sel(axis="z").values),
                       ("roll", res["ship_attitude"].sel(angle="roll").values)):
            expected = math.sqrt(float(np.sum(r.sel(dof=dof).values ** 2 * amplitude ** 2 / 2)))
            ratio[dof] = float(np.std(y[keep]) / expected)
        print(f"\nseed {seed}: elevation variance / (Hs/4)^2 = {ratio['elevation']:.4f}, std heave / RAO's = "
              f"{ratio['heave']:.4f}, std roll / RAO's = {ratio['roll']:.4f}")
        assert abs(ratio["elevation"] - 1) < 0.03
        assert abs(ratio["heave"] - 1) < 0.08 and abs(ratio["roll"] - 1) < 0.08
