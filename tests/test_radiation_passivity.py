"""The exact passivity test of a radiation model (lossofload.radiation.certificate) on small
models whose non-passive bands are known in closed form: the band edges are the positive
roots of a polynomial in q = w^2, found here without the test's pencils."""
from __future__ import annotations

import numpy as np
import pytest
from lossofload.errors import PassivityError
from lossofload.radiation.certificate import certify
from lossofload.radiation.model import ElementFit, RadiationModel
from lossofload.radiation.passivity import enforce_passivity
from numpy.polynomial import Polynomial as P
from passivity_reference import assert_certificate_agrees

GRID = np.concatenate([[0.0], np.geomspace(1e-3, 100.0, 4001)])


def _element(i, j, poles, residues, pair):
    return ElementFit(i, j, np.asarray(poles, complex), np.asarray(residues, complex), np.asarray(pair, bool),
                      np.array(["prony"] * len(poles), dtype=object))


def _model(elements, scale):
    n = len(scale)
    return RadiationModel(dofs=("Surge", "Sway")[:n], elements=elements, added_mass_inf=np.eye(n),
                          reference_point=np.zeros(3), omega_check=GRID, damping_scale=np.asarray(scale, float),
                          source="constructed")


# one DOF: a slow pole pair a = -sigma + i w0 with a complex residue c (its real part of
# H(i w) swings negative just below w0) on the positive background of a real pole -p
SIGMA, W0, C, P_REAL, R_REAL, SCALE = 0.03, 3.78, 0.003j, 1.0, 0.3, 2.0


def _one_dof():
    return _model([_element(0, 0, [-SIGMA + 1j * W0, -P_REAL], [C, R_REAL], [True, False])], [SCALE])


def _one_dof_edges(eps):
    """Where Re H(i w) / SCALE^2 = -eps. With q = w^2, S = sigma^2 + w0^2 and alpha = Re c
    sigma - Im c w0, the pair gives Re H = (2 alpha (S + q) + 4 Im c w0 q) / ((S + q)^2 -
    4 w0^2 q) and the real pole r p / (p^2 + q): a cubic in q once multiplied out."""
    s = SIGMA ** 2 + W0 ** 2
    alpha = C.real * SIGMA - C.imag * W0
    n1 = P([2 * alpha * s, 2 * alpha + 4 * C.imag * W0])
    d1 = P([s, 1.0]) ** 2 - P([0.0, 4 * W0 ** 2])
    d2 = P([P_REAL ** 2, 1.0])
    e = eps * SCALE ** 2
    roots = (n1 * d2 + R_REAL * P_REAL * d1 + e * d1 * d2).roots()
    q = np.sort(roots[(np.abs(roots.imag) < 1e-12 * np.abs(roots)) & (roots.real > 0)].real)
    return np.sqrt(q)


@pytest.mark.parametrize("eps", [1e-9, 1e-3])
def test_band_of_a_slow_pole_pair_has_the_analytic_edges(eps):
    """The dip is 0.13 rad/s wide below 3.78 rad/s and reaches -7.6e-3 of the damping scale:
    one band, its edges the roots to 1e-10, its worst point that of a fine scan of the
    closed form, by both pencils (the halved one of a symmetric model and the Hamiltonian)."""
    model = _one_dof()
    edges = _one_dof_edges(eps)
    assert edges.size == 2 and 3.6 < edges[0] < edges[1] < W0
    w = np.linspace(edges[0], edges[1], 200_001)
    lam = model.min_eigenvalue(w)  # one DOF: Re H / SCALE^2
    for symmetric in (True, False):
        cert = certify(model, eps, symmetric=symmetric)
        assert cert.symmetric is symmetric and not cert.passive
        assert len(cert.bands) == 1
        band = cert.bands[0]
        np.testing.assert_allclose([band.lo, band.hi], edges, rtol=1e-10)
        assert band.worst == pytest.approx(np.min(lam), rel=1e-9)
        assert band.omega_worst == pytest.approx(w[np.argmin(lam)], abs=1e-5 * (edges[1] - edges[0]))
        assert band.worst < -7e-3
    assert_certificate_agrees(model, eps)


def test_the_grid_misses_the_band_that_the_exact_test_finds_and_the_enforcement_removes():
    """The same dip made 0.007 rad/s wide (sigma 1.5e-3): between two points of the 4001-point
    check grid, which sees only positive eigenvalues; the exact test reports the band. The
    enforcement, passive on its grid at once, fails on the band with max_rounds = 0, naming
    it; one more round on the grid with the band's frequencies added repairs it."""
    model = _model([_element(0, 0, [-1.5e-3 + 1j * W0, -P_REAL], [1.5e-4j, R_REAL], [True, False])], [SCALE])
    assert np.min(model.min_eigenvalue()) > 0.0
    cert = assert_certificate_agrees(model)
    assert len(cert.bands) == 1 and not model.is_passive()
    band = cert.bands[0]
    assert band.hi - band.lo < 0.01 and not np.any((GRID > band.lo) & (GRID < band.hi))
    with pytest.raises(PassivityError, match=r"passive on its check grid but, by the exact test, not passive in "
                                             r"3\.7726\d \.\. 3\.7796\d rad/s \(smallest scaled eigenvalue -0\.0076 "
                                             r"at 3\.778\d* rad/s\).*after 1 round of enforcement"):
        enforce_passivity(model, max_rounds=0)
    fixed = enforce_passivity(model)
    assert assert_certificate_agrees(fixed).passive
    assert fixed.omega_check.size == GRID.size + 34 and np.all(np.isin(GRID, fixed.omega_check))


# two DOFs, not symmetric: H_12 a slow pair, H_21 = 0, both diagonals the same real pole.
# The Hermitian part [[b, h / 2], [conj(h) / 2, b]] has lambda = b - |h| / 2.
A2, C2, P2, R2 = -0.04 + 2.5j, 0.01j, 1.0, 0.5


def test_band_of_a_non_symmetric_model_has_the_analytic_edges():
    """lambda = -eps where |h|^2 = 4 (b + eps)^2. With h(s) = (2 Re c s - 2 Re(c conj a)) / (s^2 -
    2 Re a s + |a|^2): |h(i w)|^2 = (4 Re(c conj a)^2 + 4 Re(c)^2 q) / ((|a|^2 - q)^2 + 4 Re(a)^2
    q), and b = r p / (p^2 + q): a quartic in q. The Hamiltonian pencil (the halved one needs
    H = H^T) finds the band between its two positive roots."""
    diag = [_element(k, k, [-P2], [R2], [False]) for k in (0, 1)]
    model = _model([diag[0], _element(0, 1, [A2], [C2], [True]), diag[1]], [1.0, 1.0])
    eps = 1e-9
    num = P([4 * (C2 * np.conj(A2)).real ** 2, 4 * C2.real ** 2])
    den = P([abs(A2) ** 2, -1.0]) ** 2 + P([0.0, 4 * A2.real ** 2])
    bg = P([R2 * P2 + eps * P2 ** 2, eps])  # (b + eps) (p^2 + q)
    roots = (num * P([P2 ** 2, 1.0]) ** 2 - 4 * bg ** 2 * den).roots()
    edges = np.sqrt(np.sort(roots[(np.abs(roots.imag) < 1e-12 * np.abs(roots)) & (roots.real > 0)].real))
    assert edges.size == 2
    cert = assert_certificate_agrees(model, eps)
    assert not cert.symmetric and len(cert.bands) == 1
    np.testing.assert_allclose([cert.bands[0].lo, cert.bands[0].hi], edges, rtol=1e-10)
    # the scan's lambda is that closed form, so the worst point is its minimum
    w = np.linspace(edges[0], edges[1], 100_001)
    h = (2 * C2.real * 1j * w - 2 * (C2 * np.conj(A2)).real) / ((1j * w) ** 2 - 2 * A2.real * 1j * w + abs(A2) ** 2)
    closed = R2 * P2 / (P2 ** 2 + w ** 2) - np.abs(h) / 2
    assert cert.bands[0].worst == pytest.approx(np.min(closed), rel=1e-8)


def test_a_passive_model_is_certified_by_both_pencils():
    """The one-DOF model without its slow pair: positive real part everywhere (a real pole),
    no crossing of -eps, passive by the halved and by the Hamiltonian pencil."""
    model = _model([_element(0, 0, [-P_REAL, -0.2 + 1.0j], [R_REAL, 0.01], [False, True])], [SCALE])
    for symmetric in (True, False):
        cert = certify(model, 1e-9, symmetric=symmetric)
        assert cert.passive and not cert.bands and cert.crossings.size == 0
    assert model.is_passive() and assert_certificate_agrees(model).passive
    assert "proven" in model.passivity().describe()


def test_a_zero_slope_to_rounding_is_zero_and_a_real_slope_is_kept():
    """K'(0) = sum Re(a c): terms that cancel in exact arithmetic (-1.1 x 3 + 3.3 x 1) leave
    a float sum of -4e-16, whose sign would decide the one-DOF stage's correction; it is
    0, in any units of time (poles and residues x 2), and a slope of 1e-6 of the terms is not."""
    cancelling = _element(0, 0, [-1.1, -3.3], [3.0, -1.0], [False, False])
    assert float(np.sum((cancelling.poles * cancelling.residues).real)) != 0.0
    assert cancelling.high_frequency_slope() == 0.0
    faster = _element(0, 0, [-2.2, -6.6], [6.0, -2.0], [False, False])
    assert faster.high_frequency_slope() == 0.0
    sloped = _element(0, 0, [-1.1, -3.3], [3.0, -1.0 + 1e-6], [False, False])
    assert sloped.high_frequency_slope() == pytest.approx(-3.3e-6, rel=1e-6)


@pytest.fixture(scope="module")
def off_centre_box():
    """The untilted box about a point off its centre line (tests/test_radiation_6dof.py),
    its non-passive frequency dropped: its order-8 fit needs two rounds of enforcement."""
    import warnings
    from pathlib import Path

    from lossofload.io.bem import read_capytaine
    from lossofload.radiation.fit import fit_radiation
    from lossofload.radiation.hydrodata import NONPASSIVE_TOL, passive_data

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the box's known data notes (tests/data/README.md)
        hydro = read_capytaine(Path(__file__).parent / "data" / "barge_6dof.nc").transferred(np.array([0.0, 0.2, 0.0]))
        hydro = passive_data(hydro, "drop", NONPASSIVE_TOL)
        return hydro, fit_radiation(hydro, order=8)


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore::lossofload.radiation.retardation.RadiationWarning")  # the box's short BEM range
@pytest.mark.parametrize("lam", [0.25, 4.0])
def test_the_fit_of_froude_scaled_data_is_the_froude_scaled_fit(off_centre_box, lam):
    """BEM data at Froude scale lam (lossofload.fleet.froude_hydrodata: frequencies /
    sqrt(lam), B_ij x lam^(2.5 + r_i + r_j)) give the fit of the original data scaled:
    poles / sqrt(lam), residues of K_ij x lam^(2 + r_i + r_j) (r = 1 for a rotation), the
    same states, enforcement iterations and refined check grid, to 1e-9 of each pole and
    of the element's largest residue. The enforcement is at work here (corrections on
    the diagonals, the check grid refined on a band the exact test found): a decision of
    the fit taken in its units (an absolute tolerance, a sign of rounding) changes the
    model by 1e-3 to 0.2 of its residues."""
    import math

    from lossofload.fleet import froude_hydrodata
    from lossofload.radiation.fit import fit_radiation

    hydro, fit = off_centre_box
    assert fit.omega_check.size > 4002 and fit.passivity_iterations > 0
    assert any(set(e.origin) - {"prony", "flipped"} for e in fit.elements)
    scaled = fit_radiation(froude_hydrodata(hydro, lam), order=8)
    rotation = np.array([d.lower() in ("roll", "pitch", "yaw") for d in fit.dofs], float)
    assert scaled.passivity_iterations == fit.passivity_iterations
    np.testing.assert_allclose(scaled.omega_check * math.sqrt(lam), fit.omega_check, rtol=1e-9)
    assert [(e.influenced, e.radiating, list(e.origin)) for e in scaled.elements] == \
        [(e.influenced, e.radiating, list(e.origin)) for e in fit.elements]
    for a, b in zip(fit.elements, scaled.elements):
        np.testing.assert_array_equal(a.pair, b.pair)
        assert np.all(np.abs(b.poles * math.sqrt(lam) - a.poles) <= 1e-9 * np.abs(a.poles))
        power = 2.0 + rotation[a.influenced] + rotation[a.radiating]
        assert np.max(np.abs(b.residues / lam**power - a.residues)) <= 1e-9 * np.max(np.abs(a.residues))
