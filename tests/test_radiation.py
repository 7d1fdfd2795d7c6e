"""Retardation functions, Prony fits, stability and passivity: the cylinder of Section 2.5.5.

The cylinder (r 0.35 m, draught 0.63 m, depth 3 m, fresh water, mass 242 kg) is the
dissertation's validation case; its heave data are Capytaine's (tests/data/).
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from lossofload.radiation.fit import fit_radiation
from lossofload.radiation.hydrodata import HydroData
from lossofload.radiation.passivity import PassivityError, enforce_passivity
from lossofload.radiation.prony import flip_unstable, prony
from lossofload.radiation.retardation import (
    RadiationWarning,
    check_ogilvie,
    estimate_added_mass_inf,
    retardation_functions,
)
from passivity_reference import assert_certificate_agrees

RHO, G, R, MASS = 1000.0, 9.81, 0.35, 242.0


@pytest.fixture(scope="module")
def kernel(cylinder):
    return retardation_functions(cylinder)


@pytest.fixture(scope="module")
def fits(cylinder, kernel):
    return {order: fit_radiation(cylinder, order=order, kernel=kernel) for order in (2, 4, 6, 14)}


# -- retardation functions ---------------------------------------------------------

def _analytic_hydro(omega):
    """B(w) = b w^2 exp(-w^2): K(t) = b (1/2 - t^2/4) exp(-t^2/4) / sqrt(pi) exactly."""
    b = (omega ** 2 * np.exp(-omega ** 2))[:, None, None] * 100.0
    a = np.full_like(b, 5.0)
    return HydroData(omega=omega, added_mass=a, radiation_damping=b, added_mass_inf=a[0], dofs=("Heave",),
                     source="analytic")


def test_kernel_of_an_analytic_spectrum():
    hydro = _analytic_hydro(np.arange(1, 121) * 0.05)  # 0.05 .. 6 rad/s, B(6) ~ 1e-14
    k = retardation_functions(hydro, t_max=12.0, dt=0.05)
    exact = 100.0 * (0.5 - k.time ** 2 / 4) * np.exp(-k.time ** 2 / 4) / math.sqrt(math.pi)
    err = np.max(np.abs(k.kernel[:, 0, 0] - exact)) / np.max(np.abs(exact))
    assert err < 2e-4  # the linear low-frequency gap and the interpolation only


def test_taper_share_of_k0_of_an_analytic_spectrum_cut_at_its_peak():
    """B(w) = 100 w^2 exp(-w^2) peaks at 1 rad/s; data 0.05 .. 1 rad/s. The half-cosine taper
    over [1, 1.5] rad/s adds B(1) 0.5 / 2 to int_0^1 B dw = 100 (sqrt(pi) erf(1) / 4 - exp(-1) / 2),
    and K(0) is (2/pi) times the sum; the share of the taper is 0.327 (warned), against 1e-12
    for data up to 6 rad/s (not warned)."""
    import warnings

    from lossofload.radiation.retardation import TAPER_SHARE_WARN

    hydro = _analytic_hydro(np.arange(1, 21) * 0.05)
    data = 100.0 * (math.sqrt(math.pi) * math.erf(1.0) / 4 - math.exp(-1.0) / 2)
    tail = 100.0 * math.exp(-1.0) * 0.5 / 2
    with pytest.warns(RadiationWarning, match=r"analytic: the BEM frequencies \(0\.05 \.\. 1 rad/s\) stop before the "
                                              r"damping has fallen off \(Heave: B at 1 rad/s is 100% of its peak in "
                                              r"the data \(still rising\), the taper makes 33% of K\(0\)\)"):
        k = retardation_functions(hydro, t_max=12.0, dt=0.05)
    assert k.kernel[0, 0, 0] == pytest.approx((2 / np.pi) * (data + tail), rel=1e-3)
    assert k.spectrum.taper_share()[0] == pytest.approx(tail / (data + tail), rel=1e-3)
    assert tail / (data + tail) == pytest.approx(0.327, abs=1e-3) and TAPER_SHARE_WARN == 0.05
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        whole = retardation_functions(_analytic_hydro(np.arange(1, 121) * 0.05), t_max=12.0, dt=0.05)
    assert whole.spectrum.taper_share()[0] < 1e-10


@pytest.mark.slow
def test_cylinder_kernel_decays_and_matches_ogilvie(cylinder, kernel):
    assert kernel.decayed.all()
    k = kernel.kernel[:, 0, 0]
    assert np.argmax(np.abs(k)) == 0 and k[0] > 0
    # K(0) = (2/pi) int B dw: trapezoid over the BEM points alone agrees to 1 %
    trap = (2 / np.pi) * np.trapezoid(cylinder.radiation_damping[:, 0, 0], cylinder.omega)
    assert k[0] == pytest.approx(trap, rel=0.01)
    check = check_ogilvie(cylinder, kernel)
    assert check.ok and check.relative_deviation[0, 0] < 0.01
    # Ogilvie's estimate of A_inf from A(w) and B(w) alone, against Capytaine's omega = inf
    assert estimate_added_mass_inf(cylinder, kernel)[0, 0] == pytest.approx(cylinder.added_mass_inf[0, 0], rel=0.005)


def test_kernel_not_decayed_warns(cylinder):
    with pytest.warns(RadiationWarning, match="not decayed"):
        retardation_functions(cylinder, t_max=1.0)


def test_ogilvie_check_flags_a_wrong_a_inf(cylinder):
    from dataclasses import replace

    wrong = replace(cylinder, added_mass_inf=cylinder.added_mass_inf * 1.1)
    with pytest.warns(RadiationWarning, match="Ogilvie"):
        assert not check_ogilvie(wrong).ok


# -- Prony and stability -----------------------------------------------------------

def test_prony_recovers_exact_exponentials():
    dt = 0.05
    t = np.arange(200) * dt
    s = 2.0 * np.exp(-0.5 * t) * np.cos(3.0 * t + 0.3) + 0.7 * np.exp(-1.2 * t)
    poles, residues, pair = prony(s, dt, 3)
    assert pair.sum() == 1 and (~pair).sum() == 1
    np.testing.assert_allclose(np.sort_complex(poles), np.sort_complex([-1.2, -0.5 + 3.0j]), atol=1e-8)
    c_pair = residues[pair][0]
    assert abs(c_pair - np.exp(0.3j)) < 1e-8  # 2 Re(c e^{at}) = 2 cos(3t + 0.3) e^{-t/2}
    assert residues[~pair][0].real == pytest.approx(0.7, abs=1e-8)


def test_flipping_keeps_the_damping():
    rng = np.random.default_rng(1)
    poles = rng.normal(size=6) + 1j * rng.uniform(0.5, 4, size=6)
    residues = rng.normal(size=6) + 1j * rng.normal(size=6)
    pair = np.ones(6, bool)
    from lossofload.radiation.model import element_transfer

    w = np.linspace(0, 10, 101)
    before = element_transfer(poles, residues, pair, w).real
    p2, c2, flipped = flip_unstable(poles, residues)
    assert np.all(p2.real <= 0) and flipped.sum() == np.sum(poles.real > 0)
    np.testing.assert_allclose(element_transfer(p2, c2, pair, w).real, before, atol=1e-12)


# -- the cylinder fits (Figs. 2.5, 2.6) --------------------------------------------

@pytest.mark.slow
def test_fit_error_falls_with_order(fits, kernel, cylinder):
    t = np.linspace(0.0, 20.0, 2001)
    k_ref = kernel.at(t)[:, 0, 0]
    peak = np.max(np.abs(k_ref))
    kernel_err = {o: np.max(np.abs(m.impulse_response(t)[:, 0, 0] - k_ref)) / peak for o, m in fits.items()}
    b_ref = cylinder.radiation_damping[:, 0, 0]
    damping_err = {o: np.max(np.abs(m.damping(cylinder.omega)[:, 0, 0] - b_ref)) / np.max(b_ref)
                   for o, m in fits.items()}
    assert kernel_err[2] > kernel_err[4] > kernel_err[6]
    assert damping_err[2] > damping_err[4] > damping_err[6]
    assert kernel_err[6] < 0.01  # under 1 % of the peak at order 6
    # order 14: Prony alone fits K to 0.04 %; the high-frequency passivity correction
    # (a pole pair near 10 rad/s) adds 0.2 % of the peak to K
    assert kernel_err[14] < 0.005
    report = fits[14].fit_report()[0]
    assert report["prony_kernel_error"] < 0.001 and report["kernel_error"] < 0.005
    assert report["corrections"] >= 1 and report["order"] == 14 + 2


def test_fits_are_stable_and_passive(fits):
    for order, model in fits.items():
        assert model.is_passive(), order
        assert all(np.all(e.poles.real < 0) for e in model.elements)
        assert assert_certificate_agrees(model).passive, order
        assert model.asymptotic_margin() >= 0.0


def test_model_transfer_added_mass_against_bem(fits, cylinder):
    """Im H / w + A_inf reproduces A(w) (Kramers-Kronig through the fit), order 14."""
    a_fit = fits[14].added_mass(cylinder.omega)[:, 0, 0]
    a_ref = cylinder.added_mass[:, 0, 0]
    assert np.max(np.abs(a_fit - a_ref)) / cylinder.added_mass_inf[0, 0] < 0.01


def test_state_arrays_reproduce_the_kernel(fits):
    model = fits[6]
    arrays = model.state_arrays()
    assert arrays["pole"].size == model.n_states
    assert np.all(arrays["pole"].real < 0)
    real = arrays["weight"] == 1.0
    assert np.all(arrays["pole"][real].imag == 0) and np.all(arrays["residue"][real].imag == 0)
    assert np.all(arrays["pole"][~real].imag > 0)
    t = np.linspace(0, 10, 101)[:, None]
    k = (arrays["weight"] * (arrays["residue"] * np.exp(arrays["pole"] * t)).real).sum(axis=1)
    np.testing.assert_allclose(k, model.impulse_response(t[:, 0])[:, 0, 0], atol=1e-12)


# -- heave decay (Fig. 2.7) --------------------------------------------------------

@pytest.mark.slow
def test_heave_decay_state_space_converges_to_convolution(cylinder, kernel, fits):
    from cummins_reference import simulate_convolution, simulate_state_space

    stiffness = RHO * G * math.pi * R ** 2
    t_end = 200.0 * math.sqrt(R / G)  # non-dimensional time 200
    dt = 0.005
    x0 = R
    lags = np.arange(int(round(20.0 / dt)) + 1) * dt  # 20 s memory (K is below 0.4 % after 5 s)
    _, x_conv, _ = simulate_convolution(kernel.at(lags)[:, 0, 0], cylinder.added_mass_inf, MASS, stiffness,
                                        [x0], t_end=t_end, dt=dt)
    diff = {}
    for order in (2, 4, 6):
        _, x_ss, _ = simulate_state_space(fits[order], MASS, stiffness, [x0], t_end=t_end, dt=dt)
        diff[order] = np.max(np.abs(x_ss - x_conv)) / x0
    assert diff[2] > diff[4] > diff[6]
    assert diff[6] < 0.005  # under 0.5 % of the initial offset at order 6
    # The decay is real: damped, and no energy appears
    assert np.min(x_conv) / x0 < -0.5 and np.abs(x_conv[-200:]).max() / x0 < 0.5


@pytest.mark.slow
def test_convolution_reference_against_analytic_damper():
    """K(t) = 2 b delta(t) is not samplable; instead K = k0 exp(-t/tau): the convolution is then
    exactly one extra state, so simulate_convolution must match simulate_state_space."""
    from cummins_reference import simulate_convolution, simulate_state_space
    from lossofload.radiation.model import ElementFit, RadiationModel

    k0, tau = 50.0, 0.4
    fit = ElementFit(0, 0, np.array([-1 / tau + 0j]), np.array([k0 + 0j]), np.array([False]),
                     np.array(["prony"], dtype=object))
    model = RadiationModel(dofs=("Heave",), elements=[fit], added_mass_inf=np.array([[80.0]]),
                           reference_point=np.zeros(3), omega_check=np.geomspace(1e-3, 100, 100),
                           damping_scale=np.array([1.0]))
    err = {}
    for dt in (0.004, 0.002):
        lags = np.arange(int(round(10.0 / dt)) + 1) * dt
        _, xc, _ = simulate_convolution(k0 * np.exp(-lags / tau), 80.0, MASS, 3775.0, [0.1], t_end=10.0, dt=dt)
        _, xs, _ = simulate_state_space(model, MASS, 3775.0, [0.1], t_end=10.0, dt=dt)
        err[dt] = np.max(np.abs(xc - xs)) / 0.1
    assert err[0.002] < 2e-4
    assert 3.5 < err[0.004] / err[0.002] < 4.5  # second order in dt: the trapezoidal convolution


# -- passivity enforcement ---------------------------------------------------------

def test_enforcement_repairs_a_non_passive_fit(cylinder, kernel):
    raw = fit_radiation(cylinder, order=6, kernel=kernel, passivity=False)
    assert not raw.is_passive()  # order 6 as fitted goes negative at high frequency (s > 0)
    assert not assert_certificate_agrees(raw).passive
    fixed = enforce_passivity(raw)
    assert fixed.is_passive() and assert_certificate_agrees(fixed).passive
    w = cylinder.omega
    change = np.max(np.abs(fixed.damping(w) - raw.damping(w))) / np.max(cylinder.radiation_damping)
    assert change < 0.01


@pytest.mark.slow
def test_impossible_enforcement_raises():
    """Coupling damping three times the diagonal ones across the band: the policy can only
    pile damping onto the diagonals, far beyond the allowed change, so it must raise."""
    omega = np.linspace(0.1, 5.0, 50)
    bell = np.exp(-(omega - 2.0) ** 2)
    b = np.zeros((omega.size, 2, 2))
    b[:, 0, 0] = b[:, 1, 1] = 10.0 * bell
    b[:, 0, 1] = b[:, 1, 0] = 30.0 * bell
    a = np.tile(np.eye(2) * 100.0, (omega.size, 1, 1))
    hydro = HydroData(omega=omega, added_mass=a, radiation_damping=b, added_mass_inf=a[0],
                      dofs=("Surge", "Sway"), source="non-passive data")
    raw = fit_radiation(hydro, order=6, passivity=False)
    assert not raw.is_passive() and assert_certificate_agrees(raw).bands
    with pytest.raises(PassivityError, match="changes the .* damping"):
        enforce_passivity(raw)
    with pytest.raises(PassivityError, match="not passive after 0 iterations"):
        enforce_passivity(raw, max_iter=0, max_damping_change=np.inf)
    with pytest.raises(PassivityError):
        fit_radiation(hydro, order=6)


# -- writers -----------------------------------------------------------------------

def test_real_state_space_has_the_same_transfer(fits):
    from lossofload.radiation.realisation import real_state_space

    model = fits[6]
    a, b, c, per_dof = real_state_space(model)
    assert a.shape[0] == 2 * np.sum([e.pair.sum() for e in model.elements]) + np.sum(
        [(~e.pair).sum() for e in model.elements]) == per_dof.sum()
    assert np.all(np.linalg.eigvals(a).real < 0)
    w = np.array([0.3, 1.0, 3.0, 8.0])
    h = np.array([c @ np.linalg.solve(1j * wk * np.eye(a.shape[0]) - a, b) for wk in w])
    np.testing.assert_allclose(h, model.transfer(w), rtol=1e-10, atol=1e-12)


def test_hydrodyn_ss_file(fits, tmp_path):
    from lossofload.radiation.model import write_hydrodyn_ss
    from lossofload.radiation.realisation import real_state_space

    model = fits[4]
    path = tmp_path / "cylinder.ss"
    write_hydrodyn_ss(model, path)
    lines = path.read_text().splitlines()
    a, b, c, _ = real_state_space(model)
    n = a.shape[0]
    assert lines[1].split()[:6] == ["0", "0", "1", "0", "0", "0"]
    assert int(lines[2].split()[0]) == n
    assert [int(v) for v in lines[3].split()[:6]] == [0, 0, n, 0, 0, 0]
    assert len(lines) == 4 + 2 * n + 6  # HydroDyn's own consistency check
    a_read = np.array([[float(v) for v in line.split()] for line in lines[4:4 + n]])
    b_read = np.array([[float(v) for v in line.split()] for line in lines[4 + n:4 + 2 * n]])
    c_read = np.array([[float(v) for v in line.split()] for line in lines[4 + 2 * n:]])
    np.testing.assert_allclose(a_read, a, rtol=1e-9)
    np.testing.assert_allclose(b_read[:, 2], b[:, 0])
    np.testing.assert_allclose(c_read[2], -c[0], rtol=1e-9)  # HydroDyn's y = C x is the force, -mu
    assert not np.any(c_read[[0, 1, 3, 4, 5]])


@pytest.mark.slow
def test_dof_without_damping_gets_no_memory(cylinder):
    """Yaw of an axisymmetric body radiates nothing: its elements are not fitted, the rest is."""
    n_w = cylinder.omega.size
    a = np.zeros((n_w, 2, 2))
    b = np.zeros((n_w, 2, 2))
    a[:, 0, 0], b[:, 0, 0] = cylinder.added_mass[:, 0, 0], cylinder.radiation_damping[:, 0, 0]
    a[:, 1, 1] = 3.0
    b[:, 1, 1] = 1e-16 * np.sin(cylinder.omega)  # BEM noise
    hydro = HydroData(omega=cylinder.omega, added_mass=a, radiation_damping=b,
                      added_mass_inf=np.diag([cylinder.added_mass_inf[0, 0], 3.0]), dofs=("Heave", "Yaw"))
    model = fit_radiation(hydro, order=6)
    assert [(e.influenced, e.radiating) for e in model.elements] == [(0, 0)]
    assert model.is_passive() and assert_certificate_agrees(model).passive


@pytest.mark.slow
def test_plots(cylinder, kernel, fits, tmp_path):
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    from lossofload.plot.radiation import plot_damping, plot_fit, plot_kernel

    ax = plot_kernel(kernel, [fits[2], fits[6]])
    assert len(ax.get_lines()) == 3
    ax = plot_damping(cylinder, [fits[2], fits[6]])
    assert len(ax.get_lines()) == 3
    fig = plot_fit(cylinder, kernel, fits[6])
    fig.savefig(tmp_path / "fit.png")
    assert (tmp_path / "fit.png").stat().st_size > 1000


def test_zero_frequency_limit_and_wamit_with_both_limits(fits, cylinder, tmp_path):
    """The model's A(0) limit agrees with A_fit at a tiny frequency, and with the trend of the
    BEM points towards zero (A rises as w falls in 3 m of water); it fills the PER = -1 line."""
    from lossofload.io.bem import read_wamit, write_wamit

    model = fits[14]
    a0 = model.added_mass_zero()
    assert a0[0, 0] == pytest.approx(model.added_mass(1e-4)[0, 0], rel=1e-6)
    assert a0[0, 0] > cylinder.added_mass[0, 0, 0] > cylinder.added_mass_inf[0, 0]
    path = tmp_path / "cyl.1"
    write_wamit(cylinder, path, added_mass_zero=a0)
    back = read_wamit(path, reference_point=(0.0, 0.0, 0.0), rho=RHO)
    assert back.added_mass_zero[0, 0] == pytest.approx(a0[0, 0], rel=1e-6)
    assert back.added_mass_inf[0, 0] == pytest.approx(cylinder.added_mass_inf[0, 0], rel=1e-6)
