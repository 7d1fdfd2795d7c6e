"""HydroData.quality (asymmetry, spikes, definiteness of B, decay of K), drop_frequencies,
and fit_radiation's refusal of data that are not passive themselves (nonpassive=).

References: hand-built 2-DOF data whose scaled damping eigenvalues, spike deviations and
asymmetries are known in closed form; a Gaussian B(omega) whose retardation function is
known analytically, K(t) = (b0 sigma / sqrt(pi)) exp(-(sigma t / 2)^2); and the Capytaine
data of tests/data (the tilted barge PSD to -1.3e-5 of its diagonal scales, the untilted
barge not PSD at 3 rad/s, where its sway-roll damping coupling exceeds what its roll
damping allows, and the cylinder computed without a lid, whose irregular frequency near
8.2 rad/s makes B33 negative).
"""
from __future__ import annotations

import math
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from lossofload.errors import InputError, PassivityError
from lossofload.io.bem import read_capytaine
from lossofload.radiation.fit import fit_radiation
from lossofload.radiation.hydrodata import NONPASSIVE_TOL, HydroData, HydroDataWarning, passive_data
from lossofload.radiation.retardation import retardation_functions
from passivity_reference import assert_certificate_agrees

DATA = Path(__file__).parent / "data"
OMEGA = np.linspace(0.2, 4.0, 39)  # step 0.1
BELL = np.exp(-(OMEGA - 1.5) ** 2)


def quiet(fn, *args, **kwargs):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)
        return fn(*args, **kwargs)


def two_dofs(coupling=0.5, a21=None, spike=None, at=15):
    """Heave-pitch data: B = BELL [[1, c], [c, 4]] (diagonal scales 1 and 4 at the peak, so
    D^-1/2 B D^-1/2 = BELL [[1, c/2], [c/2, 1]], eigenvalues BELL (1 -+ c/2)); A = diag(10, 40)
    with A_12 = 1 and A_21 = `a21` at omega index `at`; a `spike` added to B_12 = B_21 there."""
    b = BELL[:, None, None] * np.array([[1.0, coupling], [coupling, 4.0]])
    a = np.tile(np.array([[10.0, 1.0], [1.0, 40.0]]), (OMEGA.size, 1, 1))
    if a21 is not None:
        a[at, 1, 0] = a21
    if spike is not None:
        b[at, 0, 1] += spike
        b[at, 1, 0] += spike
    return quiet(HydroData, omega=OMEGA, added_mass=a, radiation_damping=b, added_mass_inf=a[0],
                 dofs=("Heave", "Pitch"), source="two-dof")


@pytest.mark.slow
def test_quality_reports_known_asymmetry_eigenvalues_and_spikes():
    h = two_dofs(coupling=0.5, a21=1.2, spike=0.3, at=10)
    q = h.quality()
    # asymmetry of A before symmetrisation: 0.2 / sqrt(10 * 40) at omega[10], zero on the diagonal
    assert float(q.added_mass_asymmetry.sel(influenced_dof="Heave", radiating_dof="Pitch")) == pytest.approx(0.01)
    assert float(q.added_mass_asymmetry_omega[0, 1]) == pytest.approx(OMEGA[10])
    assert float(q.added_mass_asymmetry[0, 0]) == 0.0
    assert float(q.radiation_damping_asymmetry.max()) == 0.0
    # smallest scaled eigenvalue BELL (1 - c/2) away from the spike (D from the diagonal peaks 1 and 4)
    lam = q.damping_min_eigenvalue.values
    others = np.arange(OMEGA.size) != 10
    np.testing.assert_allclose(lam[others], BELL[others] * 0.75, rtol=1e-12)
    assert lam[10] == pytest.approx(BELL[10] * (1 - (0.5 + 0.3 / BELL[10]) / 2), rel=1e-12)
    assert bool(q.damping_psd.all())
    assert q.damping_min_eigenvalue.attrs["units"] == "1" and "D^-1/2 B D^-1/2" in q.damping_min_eigenvalue.attrs[
        "description"]
    # the spike: off the line through its neighbours by 0.3 (plus the bell's curvature) over sqrt(r_11 r_22)
    r11, r22 = np.ptp(BELL), 4 * np.ptp(BELL)
    curvature = abs(BELL[10] - 0.5 * (BELL[9] + BELL[11])) * 0.5
    dev = float(q.radiation_damping_spike[10, 0, 1])
    assert dev == pytest.approx((0.3 + np.sign(BELL[10] - 0.5 * (BELL[9] + BELL[11])) * curvature)
                                / math.sqrt(r11 * r22), rel=1e-9)
    flags = q.radiation_damping_spike_flag.values
    assert flags[10, 0, 1] and flags[10, 1, 0] and np.count_nonzero(flags) == 2
    assert not q.added_mass_spike_flag.values.any() and np.isnan(q.radiation_damping_spike.values[0]).all()


@pytest.mark.slow
def test_kernel_decay_against_an_analytic_kernel():
    """B = b0 w^2 exp(-(w / sigma)^2) (B(0) = 0, as the spectrum assumes) has
    K(t) / K(0) = (1 - (sigma t)^2 / 2) exp(-(sigma t)^2 / 4), |K| decreasing beyond
    t = sqrt(6) / sigma: the reported tail level is |K / K(0)| at the start of the last 10 %
    of t_max, below 1 %: decayed."""
    sigma, omega = 1.0, np.linspace(0.05, 5.0, 100)
    b = 100.0 * (omega ** 2 * np.exp(-(omega / sigma) ** 2))[:, None, None]
    a = np.full_like(b, 50.0)
    h = HydroData(omega=omega, added_mass=a, radiation_damping=b, added_mass_inf=a[0], dofs=("Heave",))
    q = h.quality()
    kernel = retardation_functions(h, warn=False)
    n_tail = max(2, math.ceil(0.1 * kernel.time.size))
    x = (sigma * kernel.time[-n_tail]) ** 2
    assert x > 6.0
    assert float(q.kernel_tail[0, 0]) == pytest.approx(abs(1 - x / 2) * math.exp(-x / 4), abs=1e-5)  # of the peak
    assert float(q.kernel_tail[0, 0]) < 0.01 and bool(q.kernel_decayed[0, 0])
    assert q.attrs["kernel_t_max"] == pytest.approx(kernel.time[-1])


@pytest.mark.slow
def test_real_data_tilted_barge_is_passive_to_bem_noise():
    """Capytaine's tilted barge: its smallest scaled damping eigenvalue is -1.3e-5 (noise):
    well inside NONPASSIVE_TOL, and the pre-check of fit_radiation passes silently."""
    h = quiet(read_capytaine, DATA / "barge_tilted_6dof.nc")
    lam = h.quality().damping_min_eigenvalue.values
    assert -1e-4 < lam.min() < 0.0
    assert NONPASSIVE_TOL == 1e-3
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert passive_data(h) is h


def test_drop_frequencies_by_value_and_mask():
    h = two_dofs(a21=1.2, at=10)
    out = h.drop_frequencies([OMEGA[10] * (1 + 1e-9), OMEGA[3]])
    np.testing.assert_array_equal(out.omega, np.delete(OMEGA, [3, 10]))
    np.testing.assert_array_equal(out.radiation_damping, np.delete(h.radiation_damping, [3, 10], axis=0))
    assert float(out.quality().added_mass_asymmetry.max()) == 0.0  # the asymmetric point went with it
    mask = OMEGA > 3.05
    assert h.drop_frequencies(mask).omega[-1] == pytest.approx(3.0)
    assert float(h.drop_frequencies(mask).quality().added_mass_asymmetry.max()) == pytest.approx(0.01)
    with pytest.raises(InputError, match=r"omega = 1.52 rad/s is not among the data's frequencies \(nearest 1.5 "):
        h.drop_frequencies([1.52])
    with pytest.raises(InputError, match="a mask over 39 frequencies"):
        h.drop_frequencies(np.ones(3, dtype=bool))
    with pytest.raises(InputError, match="fewer than two"):
        h.drop_frequencies(OMEGA > 0.25)


@pytest.mark.slow
def test_fit_refuses_data_made_non_passive_at_one_frequency_and_drops_it_on_request():
    """The tilted barge's heave-pitch damping with B_35 = 1.5 sqrt(B_33 B_55) at 5 rad/s (an
    irregular-frequency-like spike): indefinite there only. fit_radiation names the frequency,
    the eigenvalue and the DOFs; nonpassive="drop" fits the rest to a passive model."""
    h = quiet(read_capytaine, DATA / "barge_tilted_6dof.nc").select(["Heave", "Pitch"])
    k = int(np.argmin(np.abs(h.omega - 5.0)))
    b = h.radiation_damping.copy()
    b[k, 0, 1] = b[k, 1, 0] = 1.5 * math.sqrt(b[k, 0, 0] * b[k, 1, 1])
    bad = replace(h, radiation_damping=b)
    with pytest.raises(PassivityError, match=r"data themselves are not passive.*omega = 5 rad/s: smallest eigenvalue "
                                             r"-0\.\d+ \(DOFs Heave [+-]0\.\d\d, Pitch [+-]0\.\d\d\).*lid.*"
                                             r"hydro\.drop_frequencies\(\[5\]\).*nonpassive='drop'"):
        fit_radiation(bad, order=14)
    with pytest.warns(HydroDataWarning, match=r"dropped omega = 5 rad/s, where the damping data are not passive"):
        model = fit_radiation(bad, order=14, nonpassive="drop")
    assert model.is_passive() and assert_certificate_agrees(model).passive
    assert 5.0 not in model.omega_data and model.omega_data.size == h.omega.size - 1
    with pytest.raises(InputError, match="nonpassive must be 'raise' or 'drop'"):
        fit_radiation(bad, nonpassive="ignore")
    with pytest.raises(InputError, match="kernel= was computed from all of them"), pytest.warns(HydroDataWarning):
        fit_radiation(bad, nonpassive="drop", kernel=retardation_functions(bad, warn=False))


@pytest.mark.slow
def test_real_data_untilted_barge_is_not_passive_at_3_rad_s():
    """Capytaine's untilted barge (coarse mesh, about the centre of the waterplane): at
    3 rad/s B_sway,roll = 9.5 N s but B_roll,roll = 0.001 N m s and B_sway,sway = 3123 N s/m,
    so B_24^2 > B_22 B_44: not positive semi-definite, by -1.3e-3 of the diagonal scales (roll
    damping peaks at 21 N m s). Refused naming 3 rad/s and roll; dropped on request."""
    h = quiet(read_capytaine, DATA / "barge_6dof.nc").select(["Sway", "Roll"])
    k = int(np.argmin(np.abs(h.omega - 3.0)))
    assert h.radiation_damping[k, 0, 1] ** 2 > h.radiation_damping[k, 0, 0] * h.radiation_damping[k, 1, 1]
    with pytest.raises(PassivityError, match=r"at omega = 3 rad/s: smallest eigenvalue -0\.0013\d \(DOFs Roll"):
        fit_radiation(h, order=14)
    with pytest.warns(HydroDataWarning, match="dropped omega = 3 rad/s"):
        assert assert_certificate_agrees(fit_radiation(h, order=14, nonpassive="drop")).passive


@pytest.mark.slow
def test_real_irregular_frequency_of_a_cylinder_without_lid():
    """Capytaine without a lid (scripts/make_cylinder_nolid_bem.py): the interior eigenvalue
    near k r = 2.405 spoils the heave damping, B33 = -0.97 N s/m at 8.25 rad/s (peak 37 N s/m),
    negative beyond 1e-3 of the peak from 7.8 to 8.4 rad/s. The fit refuses, naming 8.25 rad/s
    first and the lid as the cure; dropping the band fits a passive model. The same cylinder
    with a lid (cylinder_heave.nc) passes the check silently."""
    h = quiet(read_capytaine, DATA / "cylinder_heave_nolid.nc")
    bad, _ = h.nonpassive_report()
    np.testing.assert_allclose(bad, np.round(np.arange(7.8, 8.41, 0.05), 2))
    with pytest.raises(PassivityError, match=r"at omega = 8.25 rad/s: smallest eigenvalue -0\.02\d+ \(DOFs Heave "
                                             r"\+1\.00\);.* and 8 more frequencies\. .*irregular frequencies.*lid"):
        fit_radiation(h, order=6)
    with pytest.warns(HydroDataWarning, match=r"dropped omega = 7\.8, 7\.85, .*, 8\.4 rad/s"):
        model = fit_radiation(h, order=6, nonpassive="drop")
    assert assert_certificate_agrees(model).passive and model.omega_data.size == h.omega.size - 13
    lid = quiet(read_capytaine, DATA / "cylinder_heave.nc")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert passive_data(lid) is lid


def test_asymmetry_of_the_file_survives_the_estimate_of_a_inf(tmp_path):
    """A WAMIT .1 without the PER = 0 line: A_inf is estimated after reading, and quality()
    still reports the file's asymmetry, A_15 = 0.200 vs A_51 = 0.210 over sqrt(1 * 2)."""
    from lossofload.io.bem import read_wamit

    lines = []
    for per in (1.0, 2.0, 4.0, 8.0):
        a51 = 0.210 if per == 2.0 else 0.200
        lines += [f"{per} 1 1 1.0 0.1", f"{per} 1 5 0.200 0.01", f"{per} 5 1 {a51} 0.01", f"{per} 5 5 2.0 0.2"]
    path = tmp_path / "no_inf.1"
    path.write_text("\n".join(lines) + "\n")
    h = quiet(read_wamit, path, rho=1.0, reference_point=(0.0, 0.0, 0.0))
    q = h.quality()
    assert float(q.added_mass_asymmetry[0, 1]) == pytest.approx(0.01 / math.sqrt(2.0), rel=1e-9)
    assert float(q.added_mass_asymmetry_omega[0, 1]) == pytest.approx(np.pi)
