"""Incident waves (lossofload.waves): the spectra against their definitions and
independent quadrature, the dispersion relation against its analytic limits and a
tabulated root, the irregular sea's variance, its non-repetition and its
reproducibility across processes, threads and Dask workers, the ramp, the direction of
travel, and the energy outside a band (docs/conventions.md, "Waves and excitation")."""
import math
import os
import subprocess
import sys
import textwrap
import threading
import warnings

import lossofload as lol
import numpy as np
import pytest
from lossofload.waves import WaveWarning, ramp_factor, wave_number
from scipy.integrate import quad
from scipy.optimize import minimize_scalar

G = 9.81
SEAS = [(2.0, 6.0), (4.0, 10.0), (9.0, 15.0)]
GAMMAS = [1.0, 2.0, 3.3, 7.0]


def _integral(f, wp, power=0):
    """int_0^inf w^power f(w) dw by adaptive quadrature, split around the peak wp."""
    cuts = [0.0, 0.5 * wp, wp, 1.5 * wp, 3.0 * wp, np.inf]
    return sum(quad(lambda w: w ** power * float(f(w)), a, b, epsabs=0.0, epsrel=1e-13, limit=500)[0]
               for a, b in zip(cuts[:-1], cuts[1:]))


# --- spectra ---------------------------------------------------------------------------

@pytest.mark.parametrize("hs, tp", SEAS)
@pytest.mark.parametrize("gamma", GAMMAS)
def test_jonswap_holds_hs_squared_over_16_and_peaks_at_tp(hs, tp, gamma):
    spec = lol.Jonswap(hs, tp, gamma)
    wp = 2.0 * math.pi / tp
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # quad's round-off notice at 1e-13
        m0 = _integral(spec.spectrum, wp)
    assert m0 == pytest.approx(hs * hs / 16.0, rel=1e-9)
    assert spec.m0 == pytest.approx(hs * hs / 16.0, rel=1e-12)
    assert spec.hs == hs and spec.tp == tp
    peak = minimize_scalar(lambda w: -float(spec.spectrum(w)), bounds=(0.8 * wp, 1.2 * wp), method="bounded",
                           options={"xatol": 1e-12 * wp})
    assert peak.x == pytest.approx(wp, rel=1e-6)


@pytest.mark.parametrize("hs, tp", SEAS)
def test_pierson_moskowitz_holds_hs_squared_over_16_and_peaks_at_tp(hs, tp):
    spec = lol.PiersonMoskowitz(hs, tp)
    wp = 2.0 * math.pi / tp
    assert _integral(spec.spectrum, wp) == pytest.approx(hs * hs / 16.0, rel=1e-10)
    # dS/dw = 0 at wp: -5/w + 5 wp^4 / w^5 = 0
    peak = minimize_scalar(lambda w: -float(spec.spectrum(w)), bounds=(0.8 * wp, 1.2 * wp), method="bounded",
                           options={"xatol": 1e-12 * wp})
    assert peak.x == pytest.approx(wp, rel=1e-6)


def test_spectral_moments_against_quadrature_and_published_period_ratios():
    pm = lol.PiersonMoskowitz(4.0, 10.0)
    # the Pierson-Moskowitz spectrum's well-known ratios Tz = 0.710 Tp and T1 = 0.772 Tp
    assert pm.zero_crossing_period / pm.tp == pytest.approx(0.7104, abs=5e-4)
    assert pm.mean_period / pm.tp == pytest.approx(0.7718, abs=5e-4)
    for gamma in [2.0, 3.3, 5.0, 7.0]:
        js = lol.Jonswap(4.0, 10.0, gamma)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for n, m in enumerate([js.m0, js.m1, js.m2]):
                assert m == pytest.approx(_integral(js.spectrum, js.peak_frequency, n), rel=1e-9)
        # DNV-RP-C205 (3.5.5): the fits of Tz / Tp and T1 / Tp in gamma (within 0.25 % of the
        # exact spectrum for 1 <= gamma <= 7; with the peak widths 0.07 and 0.09 swapped Tz
        # is off by 0.38 % at gamma = 3.3)
        tz = 0.6673 + 0.05037 * gamma - 0.006230 * gamma ** 2 + 0.0003341 * gamma ** 3
        t1 = 0.7303 + 0.04936 * gamma - 0.006556 * gamma ** 2 + 0.0003610 * gamma ** 3
        assert js.zero_crossing_period / js.tp == pytest.approx(tz, rel=3e-3)
        assert js.mean_period / js.tp == pytest.approx(t1, rel=3e-3)


def test_jonswap_peak_widths_are_007_below_and_009_above():
    gamma = 3.3
    js, pm = lol.Jonswap(4.0, 10.0, gamma), lol.PiersonMoskowitz(4.0, 10.0)
    wp = js.peak_frequency
    ratio = lambda w: float(js.spectrum(w) / pm.spectrum(w))  # noqa: E731
    # one sigma from the peak the enhancement is gamma^exp(-1/2) instead of gamma
    for w in (wp * (1.0 - 0.07), wp * (1.0 + 0.09)):
        assert ratio(w) / ratio(wp) == pytest.approx(gamma ** (math.exp(-0.5) - 1.0), rel=1e-12)


def test_pierson_moskowitz_is_jonswap_with_gamma_one():
    pm, js = lol.PiersonMoskowitz(3.0, 8.0), lol.Jonswap(3.0, 8.0, gamma=1.0)
    w = np.linspace(0.0, 6.0, 601)
    np.testing.assert_array_equal(js.spectrum(w), pm.spectrum(w))
    np.testing.assert_allclose(js.cumulative(w), pm.cumulative(w), rtol=1e-15, atol=0.0)
    for n in range(3):
        assert js.moment(n) == pytest.approx(pm.moment(n), rel=1e-15)


def test_pierson_moskowitz_moments_are_the_closed_form():
    pm = lol.PiersonMoskowitz(4.0, 10.0)
    wp = pm.peak_frequency
    for n, m in enumerate([pm.m0, pm.m1, pm.m2]):
        assert m == pytest.approx(_integral(pm.spectrum, wp, n), rel=1e-10)


def test_tabulated_spectrum_round_trip():
    js = lol.Jonswap(4.0, 10.0)
    w = np.linspace(0.05, 8.0, 8001)
    tab = lol.TabulatedSpectrum(w, js.spectrum(w))
    np.testing.assert_array_equal(tab.spectrum(w), js.spectrum(w))
    assert tab.spectrum(0.01) == 0.0 and tab.spectrum(9.0) == 0.0  # zero outside the table
    # the piecewise-linear table holds the energy within its range, to the trapezoid's error
    within = float(js.cumulative(8.0) - js.cumulative(0.05))
    assert tab.m0 == pytest.approx(within, rel=1e-6)
    assert tab.hs == pytest.approx(4.0 * math.sqrt(within), rel=1e-6) and tab.hs == pytest.approx(4.0, rel=1e-4)
    assert tab.tp == pytest.approx(10.0, rel=2e-3)  # the table's grid point nearest the peak
    mid = 0.5 * (w[:-1] + w[1:])
    np.testing.assert_allclose(tab.cumulative(mid), js.cumulative(mid) - js.cumulative(0.05), atol=1e-5 * js.m0)
    # the irregular sea of the table has the table's energy in the band
    wave = lol.IrregularWave(tab, seed=4)
    omega, amplitude, _, _ = wave.components()
    assert np.all((omega >= w[0]) & (omega <= w[-1]))
    assert np.sum(amplitude ** 2 / 2) == pytest.approx(tab.m0 * (1 - 1e-4), rel=1e-12)


def test_tabulated_spectrum_is_piecewise_linear_exactly():
    # a triangle on [1, 2] with its peak 2 at 1.5: m0 = 1, mean 1.5, variance (1+4+2.25-2-1.5-3)/18
    tab = lol.TabulatedSpectrum([1.0, 1.5, 2.0], [0.0, 2.0, 0.0])
    assert tab.m0 == pytest.approx(1.0, rel=1e-15)
    assert tab.m1 == pytest.approx(1.5, rel=1e-15)
    assert tab.m2 == pytest.approx(1.5 ** 2 + 0.75 / 18.0, rel=1e-15)
    assert tab.cumulative(1.25) == pytest.approx(0.125, rel=1e-15)
    assert tab.tp == pytest.approx(2 * math.pi / 1.5) and tab.hs == pytest.approx(4.0)
    assert tab.energy_outside(1.0, 1.5) == pytest.approx(0.5, rel=1e-15)
    assert tab == lol.TabulatedSpectrum(np.array([1.0, 1.5, 2.0]), (0.0, 2.0, 0.0))


def test_quantile_inverts_the_cumulative_energy():
    for spec in (lol.Jonswap(4.0, 10.0), lol.PiersonMoskowitz(4.0, 10.0),
                 lol.TabulatedSpectrum([0.2, 0.5, 0.8, 2.0], [0.0, 3.0, 1.0, 0.0])):
        e = np.linspace(0.001, 0.999, 37) * spec.m0
        np.testing.assert_allclose(spec.cumulative(spec.quantile(e)), e, rtol=1e-12)


def test_jonswap_quantile_is_the_root_of_the_cumulative_energy_to_its_rounding():
    """JONSWAP's inverse (a table, a cubic in the cell, Newton steps) against the
    bisection to the last bit, over the whole range of energies and peak widths: within
    1e-12 relative in frequency where the cumulative energy's rounding allows it (its
    slope S omega above 1e-3 m0), and each frequency a root of C(omega) = E to 1e-15 m0
    (the frequency one step of the table away is off by 1e-3 of m0)."""
    from lossofload.waves.spectra import Spectrum

    e_unit = np.concatenate([np.random.default_rng(0).uniform(0.0, 1.0, 500), [1e-200, 1e-9, 1.0 - 1e-9]])
    for spec in (lol.Jonswap(1.5, 8.0), lol.Jonswap(4.0, 12.0, gamma=1.0), lol.Jonswap(0.5, 3.0, gamma=7.0)):
        e = e_unit * spec.m0
        fast, exact = spec.quantile(e), Spectrum.quantile(spec, e)
        conditioned = spec.spectrum(exact) * exact > 1e-3 * spec.m0
        assert conditioned.sum() > 300
        np.testing.assert_allclose(fast[conditioned], exact[conditioned], rtol=1e-12, atol=0.0)
        np.testing.assert_allclose(spec.cumulative(fast), e, rtol=0.0, atol=1e-15 * spec.m0)


# --- dispersion ------------------------------------------------------------------------

def test_deep_water_dispersion():
    w = np.array([0.1, 0.5, 1.0, 3.0])
    np.testing.assert_array_equal(wave_number(w), w * w / G)
    assert lol.RegularWave(1.0, 0.5).wavelength == pytest.approx(2 * math.pi * G / 0.25, rel=1e-15)


def test_finite_depth_dispersion():
    h = 20.0
    # the root of x tanh x = 1 (omega^2 h / g = 1) is kh = 1.19967864025773 (tabulated)
    assert wave_number(math.sqrt(G / h), depth=h) * h == pytest.approx(1.19967864025773, rel=1e-13)
    # the relation itself, from very shallow (kh = 1e-4) to deep (kh = 40)
    kh = np.geomspace(1e-4, 40.0, 200)
    omega = np.sqrt(G * kh / h * np.tanh(kh))
    np.testing.assert_allclose(wave_number(omega, depth=h) * h, kh, rtol=1e-13)
    # limits: shallow water k = omega / sqrt(g h), deep water omega^2 / g
    assert wave_number(1e-4, depth=h) == pytest.approx(1e-4 / math.sqrt(G * h), rel=1e-8)
    assert wave_number(3.0, depth=h) == pytest.approx(9.0 / G, rel=1e-14)
    assert lol.RegularWave(1.0, 0.5, depth=h).wave_number == pytest.approx(float(wave_number(0.5, depth=h)))


# --- irregular seas: variance, non-repetition, reproducibility --------------------------

@pytest.mark.slow
def test_irregular_sea_variance_over_three_hours_is_hs_over_4_squared():
    """The mean square of a 3-hour record (the ramp off) is within 3 % of (hs/4)^2 for
    every seed; a 3-hour record of a JONSWAP sea has a sampling scatter of about 2 % in
    its variance, so the mean over the seeds is held tighter (1 %)."""
    t = np.arange(0.0, 3 * 3600.0, 0.25)
    for spec in (lol.Jonswap(4.0, 10.0), lol.PiersonMoskowitz(6.0, 12.0)):
        target = (spec.hs / 4.0) ** 2
        variances = [np.mean(lol.IrregularWave(spec, seed=s, ramp=0.0).elevation(t) ** 2) for s in range(5)]
        assert max(abs(np.array(variances) / target - 1.0)) < 0.03, variances
        assert np.mean(variances) == pytest.approx(target, rel=0.01)


def test_components_carry_equal_energy_from_their_bins_on_no_uniform_grid():
    spec = lol.Jonswap(4.0, 10.0)
    wave = lol.IrregularWave(spec, seed=7, n_components=150)
    omega, amplitude, phase, heading = wave.components()
    lo, hi = wave.frequency_band
    assert spec.energy_outside(lo, hi) == pytest.approx(1e-4, rel=1e-9)
    np.testing.assert_allclose(amplitude, math.sqrt(2 * spec.m0 * (1 - 1e-4) / 150), rtol=1e-12)
    # component i lies in the i-th bin of equal energy
    position = (spec.cumulative(omega) - spec.cumulative(lo)) / (spec.m0 * (1 - 1e-4)) * 150
    assert np.all((position >= np.arange(150) - 1e-9) & (position <= np.arange(1, 151) + 1e-9))
    assert np.all(np.diff(omega) > 0)
    assert np.all((phase >= 0) & (phase < 2 * math.pi)) and np.all(heading == 0.0)
    assert np.ptp(np.diff(omega)) > 0.5 * np.mean(np.diff(omega))  # far from a uniform grid
    narrow = lol.IrregularWave(spec, seed=7, omega_range=(0.5, 0.9))
    assert np.all((narrow.components()[0] >= 0.5) & (narrow.components()[0] <= 0.9))


@pytest.mark.slow
def test_the_record_does_not_repeat():
    """A uniform grid of spacing dw repeats after 2 pi / dw; the irregular sea's record,
    at the grid spacing of its own band and number of components, does not."""
    wave = lol.IrregularWave(lol.Jonswap(4.0, 10.0), seed=3, ramp=0.0)
    lo, hi = wave.frequency_band
    dw = (hi - lo) / wave.n_components
    period = 2 * math.pi / dw
    t = np.arange(0.0, 3 * 3600.0, 0.2)
    correlation = np.corrcoef(wave.elevation(t), wave.elevation(t + period))[0, 1]
    assert abs(correlation) < 0.15, correlation
    # the same amplitudes and phases on the uniform grid: the record repeats (the check's control)
    _, amplitude, phase, _ = wave.components()
    grid = dw * (round(lo / dw) + np.arange(wave.n_components))
    uniform = lambda s: np.sum(amplitude[:, None] * np.cos(grid[:, None] * s + phase[:, None]), axis=0)  # noqa: E731
    assert np.corrcoef(uniform(t[:20000]), uniform(t[:20000] + period))[0, 1] > 0.999


REPRO = """
import lossofload as lol, numpy as np
wave = lol.IrregularWave(lol.Jonswap(3.0, 9.0), heading=0.4, seed=12345, n_components=64)
print(wave.elevation(np.linspace(-5.0, 600.0, 4001), x=7.0, y=-3.0).tobytes().hex())
"""


def _record():
    wave = lol.IrregularWave(lol.Jonswap(3.0, 9.0), heading=0.4, seed=12345, n_components=64)
    return wave.elevation(np.linspace(-5.0, 600.0, 4001), x=7.0, y=-3.0)


@pytest.mark.slow
@pytest.mark.subprocess
def test_same_seed_same_bits_in_other_processes_with_one_and_two_threads():
    local = _record().tobytes().hex()
    for threads in ("1", "2"):
        env = dict(os.environ, OMP_NUM_THREADS=threads, OPENBLAS_NUM_THREADS=threads, MKL_NUM_THREADS=threads)
        out = subprocess.run([sys.executable, "-c", textwrap.dedent(REPRO)], env=env, capture_output=True, text=True,
                             check=True).stdout.strip()
        assert out == local


def test_same_seed_same_bits_in_two_threads():
    local = _record()
    results: list[np.ndarray] = []
    threads = [threading.Thread(target=lambda: results.append(_record())) for _ in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    assert len(results) == 2
    for r in results:
        np.testing.assert_array_equal(r, local)


@pytest.mark.slow
@pytest.mark.subprocess
def test_same_seed_same_bits_on_a_dask_worker():
    distributed = pytest.importorskip("distributed")
    cluster = distributed.LocalCluster(n_workers=1, threads_per_worker=2, processes=True, dashboard_address=":0")
    with cluster, distributed.Client(cluster) as client:
        remote = client.submit(_record, pure=False).result()
        worker_pids = client.run(os.getpid)
    assert os.getpid() not in worker_pids.values()  # another process
    np.testing.assert_array_equal(remote, _record())


def test_two_seeds_differ():
    spec = lol.Jonswap(3.0, 9.0)
    a, b = lol.IrregularWave(spec, seed=1), lol.IrregularWave(spec, seed=2)
    assert not np.any(a.components()[2] == b.components()[2])
    assert not np.any(a.components()[0] == b.components()[0])
    t = np.linspace(0.0, 600.0, 3001)
    assert np.corrcoef(a.elevation(t), b.elevation(t))[0, 1] < 0.5
    assert lol.IrregularWave(spec, seed=1) == a
    np.testing.assert_array_equal(lol.IrregularWave(spec, seed=1).elevation(t), a.elevation(t))


def test_the_pickled_wave_is_the_same_wave():
    import pickle

    wave = lol.IrregularWave(lol.TabulatedSpectrum([0.3, 0.6, 1.2], [0.0, 2.0, 0.0]), seed=5)
    copy = pickle.loads(pickle.dumps(wave))
    assert copy == wave
    t = np.linspace(0.0, 100.0, 101)
    np.testing.assert_array_equal(copy.elevation(t), wave.elevation(t))


# --- the ramp --------------------------------------------------------------------------

def test_the_ramp_is_a_smooth_start():
    d, t0 = 20.0, 5.0
    f = lambda t: ramp_factor(t, d, t0)  # noqa: E731
    assert f(t0 - 1.0) == 0.0 and f(t0) == 0.0 and f(t0 + d) == 1.0 and f(t0 + 2 * d) == 1.0
    assert f(t0 + d / 2) == pytest.approx(0.5, abs=1e-15)
    s = np.linspace(t0, t0 + d, 1001)
    assert np.all(np.diff(f(s)) > 0)
    # C1 and C2 at both ends: near them f = 10 s^3 (and 1 - 10 (1 - s)^3), so the one-sided
    # difference quotients of f' and f'' vanish like 10 h^2 / d^3 and 60 h / d^3 (a linear
    # ramp would give 1 / d, a half-cosine pi^2 h / (4 d^2) and pi^2 / (2 d^2))
    for end, sign in ((t0, 1.0), (t0 + d, -1.0)):
        for h in (1e-1, 1e-2):
            slope = (f(end + sign * h) - f(end)) / (sign * h)
            assert abs(slope) <= 1.05 * 10.0 * h ** 2 / d ** 3
            curvature = (f(end + 2 * sign * h) - 2 * f(end + sign * h) + f(end)) / h ** 2
            assert abs(curvature) <= 1.05 * 60.0 * h / d ** 3
    # the peak slope of the quintic is 15 / (8 d), at the middle
    mid = t0 + d / 2
    assert (f(mid + 1e-4) - f(mid - 1e-4)) / 2e-4 == pytest.approx(15 / (8 * d), rel=1e-6)
    np.testing.assert_array_equal(ramp_factor(s, 0.0, t0), 1.0)  # ramp 0: none
    # the quintic as written, in correctly rounded arithmetic: the same bits, in any shape
    q = np.clip((s - t0) / d, 0.0, 1.0)
    np.testing.assert_array_equal(f(s), q * q * q * (10.0 + q * (-15.0 + 6.0 * q)))
    grid = s[:1000].reshape(20, 50)
    np.testing.assert_array_equal(f(grid), f(grid.ravel()).reshape(20, 50))
    assert f(np.float64(t0 + d / 2)).shape == ()


def test_the_ramp_is_part_of_the_wave():
    spec = lol.Jonswap(2.0, 8.0)
    wave = lol.IrregularWave(spec, seed=2, ramp=30.0, ramp_start=-10.0)
    full = lol.IrregularWave(spec, seed=2, ramp=0.0)
    t = np.linspace(-20.0, 40.0, 601)
    np.testing.assert_array_equal(wave.elevation(t), full.elevation(t) * wave.ramp_factor(t))
    assert np.all(wave.elevation(t[t <= -10.0]) == 0.0)
    np.testing.assert_array_equal(wave.elevation(t[t >= 20.0]), full.elevation(t[t >= 20.0]))
    # defaults: three peak periods (three periods of a regular wave) from t = 0
    assert lol.IrregularWave(spec).ramp_duration == pytest.approx(24.0)
    assert lol.RegularWave(1.0, 0.5).ramp_duration == pytest.approx(3 * 2 * math.pi / 0.5)
    assert lol.RegularWave(1.0, 0.5).ramp_start == 0.0


# --- regular waves: the phase convention and the direction of travel --------------------

def test_regular_wave_elevation_is_the_stated_cosine():
    a, w, p = 1.5, 0.6, 0.7
    k = w * w / G
    t = np.linspace(0.0, 50.0, 11)
    x, y = 12.0, -4.0
    for beta in (0.0, 0.5, math.pi / 2, math.pi):
        wave = lol.RegularWave(a, w, heading=beta, phase=p, ramp=0.0)
        expected = a * np.cos(w * t - k * (x * math.cos(beta) + y * math.sin(beta)) + p)
        np.testing.assert_allclose(wave.elevation(t, x, y), expected, rtol=0, atol=1e-12)
    om, amp, ph, hd = lol.RegularWave(a, w, heading=0.5, phase=p).components()
    assert (om[0], amp[0], ph[0], hd[0]) == (w, a, p, 0.5)


@pytest.mark.parametrize("beta, direction", [(0.0, (1.0, 0.0)), (math.pi / 2, (0.0, 1.0)), (math.pi, (-1.0, 0.0))])
def test_a_crest_travels_along_the_heading(beta, direction):
    wave = lol.RegularWave(1.0, 0.8, heading=beta, ramp=0.0)
    c = wave.omega / wave.wave_number  # the phase speed
    # at t = 0 a crest is at the origin (phase 0); dt later it is c dt further along the heading
    dt = 3.0
    assert wave.elevation(0.0) == pytest.approx(1.0)
    ahead = wave.elevation(dt, c * dt * direction[0], c * dt * direction[1])
    behind = wave.elevation(dt, -c * dt * direction[0], -c * dt * direction[1])
    assert ahead == pytest.approx(1.0, abs=1e-12)
    assert behind < 0.6
    # a point x along the heading sees the origin's record k x later in phase
    x = 25.0
    t = np.linspace(0.0, 30.0, 31)
    np.testing.assert_allclose(wave.elevation(t, x * direction[0], x * direction[1]),
                               wave.elevation(t - wave.wave_number * x / wave.omega), atol=1e-12)


def test_zero_amplitude_is_calm_water_to_the_bit():
    t = np.linspace(-5.0, 50.0, 111)
    for wave in (lol.RegularWave(0.0, 0.7, phase=2.0), lol.RegularWave(0.0, 0.7, ramp=0.0)):
        eta = wave.elevation(t, 3.0, 1.0)
        assert np.all(eta == 0.0) and not np.any(np.signbit(eta))


# --- energy outside a band --------------------------------------------------------------

def test_energy_outside_matches_the_pierson_moskowitz_distribution():
    pm = lol.PiersonMoskowitz(4.0, 10.0)
    wp = 2 * math.pi / 10.0
    cdf = lambda w: math.exp(-1.25 * (wp / w) ** 4)  # noqa: E731 (the closed-form share of m0 below w)
    for lo, hi in [(0.2, 3.0), (0.5, 1.0), (0.7, 5.0), (0.05, 10.0)]:
        assert pm.energy_outside(lo, hi) == pytest.approx(cdf(lo) + 1.0 - cdf(hi), rel=1e-12, abs=1e-15)
    assert pm.energy_outside(0.5, math.inf) == pytest.approx(cdf(0.5), rel=1e-12)
    js = lol.Jonswap(4.0, 10.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        inside = quad(lambda w: float(js.spectrum(w)), 0.5, 0.9, epsrel=1e-12, limit=200)[0]
    assert js.energy_outside(0.5, 0.9) == pytest.approx(1.0 - inside / js.m0, rel=1e-9)


def test_energy_outside_the_data_is_warned_with_its_fraction_and_band():
    wave = lol.IrregularWave(lol.PiersonMoskowitz(4.0, 10.0))
    expected = wave.energy_outside(0.4, 2.0)
    assert 0.01 < expected < 0.2
    with pytest.warns(WaveWarning, match=rf"{100 * expected:.2f}% of the wave spectrum's energy \(m0\) lies outside "
                                         r"the BEM data's frequency range \[0.4, 2\] rad/s"):
        assert wave.warn_outside(0.4, 2.0, source="the BEM data") == expected
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert wave.warn_outside(0.2, 6.0) < 0.01  # below the threshold: no warning
        assert lol.RegularWave(1.0, 0.5).warn_outside(0.2, 3.0) == 0.0
    with pytest.warns(WaveWarning, match=r"100.00% of the regular wave \(omega = 5 rad/s\)"):
        assert lol.RegularWave(1.0, 5.0).warn_outside(0.2, 3.0) == 1.0
    assert issubclass(WaveWarning, UserWarning)
