"""The coupled 6-DOF fit: a tilted box barge about an off-centre point, order 14 for all 36.

Data: tests/data/barge_tilted_6dof.nc (Capytaine): the box of barge_6dof.nc heeled
4 deg, trimmed 2 deg and yawed 15 deg, so that no symmetry is left and every DOF
couples with every other; moved by the rigid-body transfer to a point off the centre
line, forward and above the waterline.
"""
from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from lossofload.io.bem import read_capytaine
from lossofload.radiation.fit import fit_radiation
from lossofload.radiation.hydrodata import HydroDataWarning
from lossofload.radiation.passivity import PassivityError, enforce_passivity
from lossofload.radiation.retardation import retardation_functions
from passivity_reference import assert_certificate_agrees

pytestmark = pytest.mark.slow

DATA = Path(__file__).parent / "data"
POINT = np.array([0.3, 0.1, 0.02])  # "COG" of the barge in the data's axes [m]


@pytest.fixture(scope="module")
def barge():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)
        return read_capytaine(DATA / "barge_tilted_6dof.nc").transferred(POINT)


@pytest.fixture(scope="module")
def kernel(barge):
    return retardation_functions(barge)


@pytest.fixture(scope="module")
def raw(barge, kernel):
    return fit_radiation(barge, order=14, kernel=kernel, passivity=False)


@pytest.fixture(scope="module")
def model(barge, kernel):
    return fit_radiation(barge, order=14, kernel=kernel)


def test_every_significant_element_fitted_at_order_14(barge, kernel, model):
    peak = np.max(np.abs(kernel.kernel), axis=0)
    diag = np.diagonal(peak)
    significant = peak > 1e-3 * np.sqrt(np.outer(diag, diag))
    fitted = np.zeros((6, 6), bool)
    for e in model.elements:
        fitted[e.influenced, e.radiating] = True
        assert e.order >= 14
    np.testing.assert_array_equal(fitted, significant)
    assert fitted.sum() == 36
    for row in model.fit_report():
        assert row["prony_kernel_error"] < 0.03, row
        assert row["kernel_error"] < 0.03, row


def test_coupled_model_is_stable_and_passive(model):
    assert all(np.all(e.poles.real < 0) for e in model.elements)
    assert assert_certificate_agrees(model).passive  # proven (is_passive), and the dense scan agrees
    assert model.damping_change < 0.1


def _scaled(model, pair, factor):
    from dataclasses import replace

    elements = [replace(e, residues=e.residues * factor) if {e.influenced, e.radiating} == pair else e
                for e in model.elements]
    return replace(model, elements=elements)


def test_enforcement_repairs_a_deliberately_non_passive_coupling(raw, barge):
    """Sway-roll coupling residues scaled by 1.3: the smallest eigenvalue of the scaled 6x6
    damping falls to -0.018 (the fit as it comes: -0.0024); the policy must restore
    passivity while changing no diagonal damping by more than 5 % of its peak."""
    broken = _scaled(raw, {1, 3}, 1.3)
    assert np.min(broken.min_eigenvalue()) < -0.01
    assert assert_certificate_agrees(broken).worst < -0.01
    fixed = enforce_passivity(broken)
    assert assert_certificate_agrees(fixed).passive
    w = barge.omega
    before = np.diagonal(broken.damping(w), axis1=1, axis2=2)
    after = np.diagonal(fixed.damping(w), axis1=1, axis2=2)
    scale = np.max(np.diagonal(barge.radiation_damping, axis1=1, axis2=2), axis=0)
    change = np.max(np.abs(after - before), axis=0) / scale
    assert np.all(change < 0.05)
    assert fixed.damping_change == pytest.approx(np.max(change), rel=1e-6)
    # off-diagonal elements are never touched
    for e in fixed.elements:
        if e.influenced != e.radiating:
            assert set(e.origin) <= {"prony", "flipped"}


def test_enforcement_refuses_a_coupling_too_large_to_repair(raw):
    """Roll-pitch coupling scaled by 1.5: passivity would need half the roll damping again."""
    broken = _scaled(raw, {3, 4}, 1.5)
    with pytest.raises(PassivityError, match="changes the"):
        enforce_passivity(broken)


def test_roll_decay_state_space_against_convolution(barge, kernel, model):
    """Free roll decay with linear hydrostatics, all six DOFs coupled: order-14 state space
    against the convolution of the data's K (memory = the kernel length)."""
    from cummins_reference import simulate_convolution, simulate_state_space

    rho, g = barge.rho, barge.g
    length, beam, draught = 5.4, 1.0, 0.32
    mass = rho * length * beam * draught
    kg = POINT[2]  # height of the reference point (the COG) above the waterline
    inertia = np.diag([mass] * 3 + [mass * (0.35 * beam) ** 2, mass * (0.25 * length) ** 2,
                                    mass * (0.26 * length) ** 2])
    awp = length * beam
    gm_t = beam ** 2 / (12 * draught) + draught / 2 - (draught + kg)
    gm_l = length ** 2 / (12 * draught) + draught / 2 - (draught + kg)
    c = np.zeros((6, 6))
    c[2, 2] = rho * g * awp
    c[3, 3] = rho * g * length * beam * draught * gm_t
    c[4, 4] = rho * g * length * beam * draught * gm_l
    assert gm_t > 0
    x0 = np.zeros(6)
    x0[3] = math.radians(5.0)
    dt, t_end = 0.01, 20.0
    _, x_ss, _ = simulate_state_space(model, inertia, c, x0, t_end=t_end, dt=dt)
    lags = np.arange(int(round(kernel.time[-1] / dt)) + 1) * dt
    _, x_cv, _ = simulate_convolution(kernel.at(lags), barge.added_mass_inf, inertia, c, x0, t_end=t_end, dt=dt)
    roll_ss, roll_cv = np.degrees(x_ss[:, 3]), np.degrees(x_cv[:, 3])
    assert np.max(np.abs(roll_ss - roll_cv)) < 0.05  # deg, on a 5 deg decay
    assert np.min(roll_cv) < -1.0  # it does swing through


OFF_CENTRE = np.array([0.0, 0.2, 0.0])  # on the deck of the untilted box, off its centre line [m]


def test_exact_test_finds_the_band_between_the_check_frequencies_and_enforcement_removes_it():
    """The untilted box (barge_6dof.nc, 3 rad/s dropped: its damping data are not passive
    there) about a point off the centre line, order 14. One round of the enforcement on the
    4001-point check grid from 1e-3 to 80 rad/s leaves the smallest scaled eigenvalue at
    +9.7e-6 or more on the grid, but below -9e-6 between 7.841 and 7.854 rad/s, inside one
    step of the grid (0.022 rad/s there). The exact test finds that band, as the dense scan
    does; enforce_passivity refines the grid there and proves its result passive."""
    from lossofload.radiation.hydrodata import NONPASSIVE_TOL, passive_data
    from lossofload.radiation.passivity import _enforce_on_grid

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)
        hydro = passive_data(read_capytaine(DATA / "barge_6dof.nc").transferred(OFF_CENTRE), "drop", NONPASSIVE_TOL)
    raw = fit_radiation(hydro, order=14, passivity=False, check_range=(1e-3, 80.0))
    one_round = _enforce_on_grid(raw, max_iter=40, tol=1e-9, margin=1e-6, max_damping_change=0.1, cover=2.0,
                                 clearance=1e-5)
    assert np.min(one_round.min_eigenvalue()) > 9e-6
    cert = assert_certificate_agrees(one_round)
    assert len(cert.bands) == 1
    band = cert.bands[0]
    assert 7.84 < band.lo < band.omega_worst < band.hi < 7.855 and band.worst < -9e-6
    grid = one_round.omega_check
    assert np.count_nonzero((grid > band.lo) & (grid < band.hi)) == 0
    fixed = enforce_passivity(raw)
    assert assert_certificate_agrees(fixed).passive
    assert fixed.omega_check.size > grid.size  # the band's frequencies joined the grid
    assert fixed.coupling_change < 0.02
