"""Accuracy of the order-14 radiation fit in damping and added mass.

Data: tests/data/barge_100m_6dof.nc (a 100 m x 30 m x 5 m box barge, Capytaine, lid,
0.1-4 rad/s) about a point like a crane on the side of its deck, and the tilted
model-scale box of tests/data/barge_tilted_6dof.nc about its off-centre point.
Errors as `fit_radiation` records them (`ElementData.errors`): max over the BEM
frequencies of |B_fit - B| / max|B| and |A_fit - A| / max|A - A_inf| per element;
they are recomputed here from the model's transfer function.

Before this work (Prony, pole pairs added on the diagonals for passivity) the worst
significant element was, on the full-scale barge, 5.3 % in damping and 9.7 % in
added mass, with 215 states; on the tilted box 4.9 % and 24.9 %, 283 states.
"""
from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from lossofload.errors import InputError
from lossofload.io.bem import read_capytaine
from lossofload.radiation.fit import fit_radiation
from lossofload.radiation.hydrodata import HydroData, HydroDataWarning
from lossofload.radiation.passivity import _ldp
from lossofload.radiation.prony import prony_step
from lossofload.radiation.refine import ElementData, refine_element
from lossofload.radiation.retardation import ogilvie_added_mass_inf, retardation_functions, significant_elements
from passivity_reference import assert_certificate_agrees

pytestmark = pytest.mark.slow

DATA = Path(__file__).parent / "data"
CRANE_SIDE = np.array([-20.0, 12.0, 8.0])  # on the full-scale barge's deck, off the centre line [m]
TILTED_POINT = np.array([0.3, 0.1, 0.02])  # as tests/test_radiation_6dof.py


def _case(name, point):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)
        hydro = read_capytaine(DATA / name).transferred(point)
    kernel = retardation_functions(hydro)
    model = fit_radiation(hydro, order=14, kernel=kernel)
    prony = fit_radiation(hydro, order=14, kernel=kernel, refine=False, passivity=False)
    return hydro, kernel, model, prony


@pytest.fixture(scope="module")
def full_scale():
    return _case("barge_100m_6dof.nc", CRANE_SIDE)


@pytest.fixture(scope="module")
def tilted():
    return _case("barge_tilted_6dof.nc", TILTED_POINT)


def _errors(model, hydro):
    """(damping, added mass) error per element, from the model's transfer function."""
    w = hydro.omega
    b_peak = np.max(np.abs(hydro.radiation_damping), axis=0)
    a_rel = hydro.added_mass - hydro.added_mass_inf
    a_peak = np.max(np.abs(a_rel), axis=0)
    db = np.max(np.abs(model.damping(w) - hydro.radiation_damping), axis=0) / b_peak
    da = np.max(np.abs(model.added_mass(w) - hydro.added_mass), axis=0) / a_peak
    return db, da


def _fitted(model):
    mask = np.zeros((model.n_dofs, model.n_dofs), bool)
    for e in model.elements:
        mask[e.influenced, e.radiating] = True
    return mask


def _check_common(hydro, kernel, model, prony):
    """Passive, stable, every significant element fitted, no more states than the
    text's policy allows on top of Prony's (one pole pair and one real pole per DOF),
    and the recorded errors are the model's."""
    assert assert_certificate_agrees(model).passive  # proven (is_passive), and the dense scan agrees
    peak = np.max(np.abs(kernel.kernel), axis=0)
    np.testing.assert_array_equal(_fitted(model), significant_elements(np.diagonal(peak), peak, 1e-3))
    assert model.n_states <= prony.n_states + 2 * model.n_dofs
    for e in model.elements:
        assert e.order >= 14
    db, da = _errors(model, hydro)
    for e in model.elements:
        i, j = e.influenced, e.radiating
        assert e.damping_error == pytest.approx(db[i, j], rel=1e-9)
        assert e.added_mass_error == pytest.approx(da[i, j], rel=1e-9)
    return db, da


def test_full_scale_barge_within_two_percent_in_damping(full_scale):
    """Damping: every significant element within 2 % of its peak after enforcement
    (achieved 1.4 %). Added mass: within 3 % of max |A - A_inf| (achieved 2.7 %, pitch
    near 1.9 rad/s, where the BEM's own A and the A its damping implies by
    Kramers-Kronig differ by 2.9 %: see the next test)."""
    hydro, kernel, model, prony = full_scale
    db, da = _check_common(hydro, kernel, model, prony)
    fitted = _fitted(model)
    assert fitted.sum() == 24
    assert np.max(db[fitted]) < 0.02
    assert np.max(da[fitted]) < 0.03
    assert model.coupling_change < 0.02  # the least change: passivity moved no B_ij by 2 %
    # and no element lost accuracy against the Prony fit itself in either measure
    db0, da0 = _errors(prony, hydro)
    assert np.max(db[fitted]) < np.max(db0[fitted]) and np.max(da[fitted]) < np.max(da0[fitted])


def _kramers_kronig_gap(hydro, kernel):
    """max |A_K - A| / max |A - A_inf| per element, A_K the added mass of the exact
    kernel (Ogilvie's relation with the data's A_inf): what a fit that keeps K can reach."""
    a_k = hydro.added_mass_inf - (ogilvie_added_mass_inf(hydro, kernel) - hydro.added_mass)
    a_peak = np.max(np.abs(hydro.added_mass - hydro.added_mass_inf), axis=0)
    return np.max(np.abs(a_k - hydro.added_mass), axis=0) / a_peak


@pytest.mark.parametrize("case", ["full_scale", "tilted"])
def test_added_mass_as_close_as_the_kernel_allows(case, request):
    """The fit keeps the kernel (within max(Prony's error, 0.1 %)), so its added mass
    can be no closer to the BEM's than the added mass of the exact kernel: where
    A_inf and A(w) of the data disagree by Ogilvie's relation (the tilted box: up to
    24 % of an element's max |A - A_inf|) that limit is the data's, not the fit's. Every
    element lies within 1 % of it (or within 2 %)."""
    hydro, kernel, model, prony = request.getfixturevalue(case)
    _, da = _errors(model, hydro)
    gap = _kramers_kronig_gap(hydro, kernel)
    fitted = _fitted(model)
    assert np.all(da[fitted] < np.maximum(gap[fitted] + 0.01, 0.02))
    for e in model.elements:
        assert e.kernel_error < 0.03


def test_tilted_barge_damping_within_two_and_a_half_percent(tilted):
    """All 36 elements coupled: damping within 2.5 % of each element's peak after
    enforcement (achieved 2.4 %; before this work 4.9 %)."""
    hydro, kernel, model, prony = tilted
    db, _ = _check_common(hydro, kernel, model, prony)
    assert _fitted(model).sum() == 36
    assert np.max(db) < 0.025


def test_refinement_keeps_the_cylinder_kernel(cylinder):
    """The cylinder of Section 2.5.5: the refined fit's kernel (over 20 s, against the
    exact transform of the data's spectrum) is no worse than the Prony fit's and within
    0.15 % of its peak at order 14; its added mass is closer to the BEM's."""
    kernel = retardation_functions(cylinder)
    t = np.linspace(0.0, 20.0, 2001)
    k_ref = kernel.at(t)[:, 0, 0]
    for order in (6, 14):
        fits = {refine: fit_radiation(cylinder, order=order, kernel=kernel, refine=refine) for refine in (False, True)}
        err = {r: np.max(np.abs(m.impulse_response(t)[:, 0, 0] - k_ref)) / np.max(np.abs(k_ref))
               for r, m in fits.items()}
        assert err[True] <= err[False], order
        assert fits[True].element(0, 0).added_mass_error < fits[False].element(0, 0).added_mass_error, order
    assert err[True] < 0.0015


def _rational_hydro(poles, residues, a_inf=50.0):
    """Heave data of an exact rational transfer function (pairs, state layout)."""
    from lossofload.radiation.model import element_transfer

    omega = np.arange(1, 121) * 0.05
    pair = np.ones(len(poles), bool)
    h = element_transfer(np.asarray(poles), np.asarray(residues), pair, omega)
    return HydroData(omega=omega, added_mass=(a_inf + h.imag / omega)[:, None, None],
                     radiation_damping=h.real[:, None, None], added_mass_inf=np.array([[a_inf]]),
                     dofs=("Heave",), source="rational")


def test_refinement_recovers_exact_poles():
    """Data of two pole pairs whose residues give B(0) = 0 and K'(0) = 0, as radiation
    data have: started from poles 20 % off, the refinement finds the true poles and
    residues."""
    poles = np.array([-0.4 + 1.5j, -0.9 + 3.0j])
    c1 = 3.0 + 1.0j
    # B(0) = -2 sum Re(c / a) = 0 and K'(0) = 2 sum Re(a c) = 0, linear in c2 = x + i y
    a2 = poles[1]
    lhs = np.array([[a2.real / abs(a2) ** 2, a2.imag / abs(a2) ** 2], [a2.real, -a2.imag]])
    x, y = np.linalg.solve(lhs, [-(c1 / poles[0]).real, -(poles[0] * c1).real])
    residues = np.array([c1, x + 1j * y])
    hydro = _rational_hydro(poles, residues)
    t = np.arange(0.0, 30.0, prony_step(hydro))
    from lossofload.radiation.model import element_impulse

    pair = np.ones(2, bool)
    data = ElementData(hydro.omega, hydro.radiation_damping[:, 0, 0], hydro.added_mass[:, 0, 0] - 50.0, t,
                       element_impulse(poles, residues, pair, t))
    found, res = refine_element(data, poles * 1.2, pair, zero_slope=True, max_nfev=200)
    order = np.argsort(found.imag)
    np.testing.assert_allclose(found[order], poles, rtol=1e-6)
    np.testing.assert_allclose(res[order], residues, rtol=1e-5)


def test_least_distance_problem():
    """min |y| subject to y1 + y2 >= 2 and y1 >= 1.5: y = (1.5, 0.5); inconsistent rows -> None."""
    y = _ldp(np.array([[1.0, 1.0], [1.0, 0.0]]), np.array([2.0, 1.5]))
    np.testing.assert_allclose(y, [1.5, 0.5], atol=1e-12)
    y = _ldp(np.array([[1.0, 1.0]]), np.array([-1.0]))  # already satisfied at 0
    np.testing.assert_allclose(y, [0.0, 0.0], atol=1e-12)
    assert _ldp(np.array([[1.0], [-1.0]]), np.array([1.0, 0.0])) is None


def test_kernel_tol_must_be_a_fraction(cylinder):
    with pytest.raises(InputError, match="kernel_tol"):
        fit_radiation(cylinder, order=6, kernel_tol=-0.1)
    with pytest.raises(InputError, match="kernel_tol"):
        fit_radiation(cylinder, order=6, kernel_tol=math.nan)


def test_least_change_adds_no_states_and_records_its_change(tilted):
    """The tilted box's fit with the sway-roll coupling scaled by 1.3 (smallest scaled
    eigenvalue -0.018): made passive with no state beyond the one-DOF corrections, every
    element's poles kept, and `coupling_change` the largest change of any B_ij over the
    BEM frequencies relative to sqrt(max B_ii max B_jj)."""
    from dataclasses import replace

    from lossofload.radiation.passivity import enforce_passivity

    hydro, kernel, model, _ = tilted
    raw = fit_radiation(hydro, order=14, kernel=kernel, passivity=False)
    broken = replace(raw, elements=[replace(e, residues=e.residues * 1.3) if {e.influenced, e.radiating} == {1, 3}
                                    else e for e in raw.elements])
    assert np.min(broken.min_eigenvalue()) < -0.01
    fixed = enforce_passivity(broken)
    assert assert_certificate_agrees(fixed).passive
    for before in broken.elements:
        after = fixed.element(before.influenced, before.radiating)
        np.testing.assert_array_equal(after.poles[:before.n_states], before.poles)
        assert set(after.origin[before.n_states:]) <= {"high-frequency", "low-frequency"}
    w = hydro.omega
    scale = np.outer(broken.damping_scale, broken.damping_scale)
    change = np.max(np.abs(fixed.damping(w) - broken.damping(w)), axis=0) / scale
    assert fixed.coupling_change == pytest.approx(np.max(change), rel=1e-9)
    assert fixed.coupling_change < 0.05
