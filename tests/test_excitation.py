"""First-order wave excitation of the BEM data the wave tests use, against physics: the box barge
of tests/data/box_barge_excitation.nc and the demo ship's package data
(lossofload/demo/data/demo_ship_excitation.nc), both Capytaine with a lid.

References: the long-wave limit of the heave force (the hydrostatic force of the wave's
elevation on the waterplane, rho g A_wp, with the hull's waterplane from the exact
hydrostatics of its closed mesh, not the BEM's), Newman's Haskind relation between the
excitation and the radiation damping of the same body, and for the demo ship the radiation
file made by another script from the same mesh (demo_ship_bem.nc). How the data were made
and the numbers measured on them: tests/data/README.md, lossofload/demo/data/README.md.
"""
from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from lossofload.demo import ship as demo_ship
from lossofload.hydrostatics.exact import hydrostatics
from lossofload.hydrostatics.hull import Hull
from lossofload.io.bem import read_capytaine
from lossofload.radiation.hydrodata import HydroDataWarning

DATA = Path(__file__).parent / "data"
LENGTH, BEAM, DRAUGHT = 60.0, 20.0, 4.0  # the barge (scripts/make_box_barge_excitation.py)
HEAVE, ROLL = 2, 3


def haskind_error(hydro, power_circle, omega_max, name):
    """The largest relative error in heave and roll, up to ``omega_max``, of Newman's relation in
    deep water, B_jj = k / (8 pi rho g c_g) int_0^2pi |X_j|^2 dbeta with c_g = g / (2 omega),
    the integral by the trapezoidal rule of ``power_circle`` (n_omega, n, n_dofs): |X_j|^2 at
    n headings equally spaced over the circle."""
    k = hydro.omega ** 2 / hydro.g
    cg = hydro.g / (2 * hydro.omega)
    integral = 2 * math.pi * power_circle.mean(axis=1)
    haskind = k[:, None] * integral / (8 * math.pi * hydro.rho * hydro.g * cg[:, None])
    low = hydro.omega <= omega_max + 1e-9
    damping = np.einsum("wii->wi", hydro.radiation_damping)
    error = np.abs(haskind[low] / damping[low] - 1.0).max(axis=0)
    print(f"\n{name} Haskind, omega <= {omega_max} rad/s: heave {error[HEAVE]:.4f}, roll {error[ROLL]:.4f}")
    return error[HEAVE], error[ROLL]


def long_wave_heave(hydro, area, volume):
    """The heave excitation of long waves to first order in k T: the waterplane's hydrostatic
    force less the inertia of the displaced water and the added mass in the wave's vertical
    acceleration, rho g A_wp - omega^2 (rho V + A_33), per unit amplitude."""
    return hydro.rho * hydro.g * area - hydro.omega ** 2 * (hydro.rho * volume + hydro.added_mass[:, 2, 2])


# ---------------------------------------------------------------------- the box barge
@pytest.fixture(scope="module")
def barge():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", HydroDataWarning)  # the coarse mesh's asymmetric couplings
        return read_capytaine(DATA / "box_barge_excitation.nc")


@pytest.fixture(scope="module")
def barge_hull():
    return Hull.from_file(DATA / "box_barge_hull.gdf", waterline=0.0)


def test_barge_long_wave_heave_is_the_waterplane_force(barge, barge_hull):
    """At 0.2 rad/s (k T = 0.016) in beam seas the heave force is rho g L B less omega^2 (rho V +
    A_33), L B and V = L B T from the closed hull's exact hydrostatics: measured to 3e-4 (the
    next order, (k T)^2 and (k B)^2). Without the k T term it is 8 % smaller: the limit is
    approached as the expansion says. The phase is that of the crest over the reference point
    (0.5 deg: the damping's share); a sign flip reads 180 deg. Waves travelling along +x push
    the barge in surge a quarter period before the crest passes its centre: +90 deg (a
    conjugated reader or a heading taken as where the waves come from gives -90 deg); so in sway
    for waves along +y. Measured within 0.01 deg."""
    upright = hydrostatics(barge_hull, 0.0, rho=barge.rho, g=barge.g)
    area, volume = float(upright.waterplane_area), float(upright.volume)
    assert area == pytest.approx(LENGTH * BEAM, rel=1e-12) and volume == pytest.approx(LENGTH * BEAM * DRAUGHT)
    beam_seas = int(np.argmin(np.abs(barge.headings - math.pi / 2)))
    x3 = barge.excitation[0, beam_seas, HEAVE]
    expected = long_wave_heave(barge, area, volume)[0]
    print(f"\nbarge, {barge.omega[0]} rad/s, beam seas: |X3| / (rho g A_wp - omega^2 (rho V + A33)) = "
          f"{abs(x3) / expected:.5f}, |X3| / (rho g A_wp) = {abs(x3) / (barge.rho * barge.g * area):.4f}, "
          f"phase {math.degrees(np.angle(x3)):.3f} deg")
    assert abs(abs(x3) / expected - 1.0) < 1e-3
    assert abs(math.degrees(np.angle(x3))) < 1.0
    assert abs(math.degrees(np.angle(barge.excitation[0, 0, 0])) - 90.0) < 1.0
    assert abs(math.degrees(np.angle(barge.excitation[0, beam_seas, 1])) - 90.0) < 1.0  # sway, waves along +y


def test_barge_haskind_relation_in_heave_and_roll(barge):
    """Newman's relation between the excitation and the radiation damping, two separate BEM
    problems. The box's reflection symmetries give |X(-beta)| = |X(beta)|: the five headings
    0 .. 180 deg are the full circle every 45 deg. Up to 0.8 rad/s, where that 8-heading rule
    is within 2e-4 (heave) and 2.3e-3 (roll) of a 24-heading one (--quadrature of the script),
    the coarse mesh meets the relation to 0.6 % in heave and 2.1 % in roll (Capytaine's direct
    formulation; its source formulation misses it by 3-5 % and 11-14 % on this box). A wrong
    scaling (rho, g, a factor omega or 2) or a heading set that is not the circle misses it by
    far more."""
    power = np.abs(barge.excitation) ** 2
    np.testing.assert_allclose(np.degrees(barge.headings), [0.0, 45.0, 90.0, 135.0, 180.0], atol=1e-9)
    circle = power[:, [0, 1, 2, 3, 4, 3, 2, 1]]  # 0 .. 315 deg, 225 .. 315 by the symmetry about y = 0
    heave, roll = haskind_error(barge, circle, 0.8, "barge")
    assert heave < 0.01
    assert roll < 0.03


# ---------------------------------------------------------------------- the demo ship
@pytest.fixture(scope="module")
def ship():
    return demo_ship.demo_excitation()


def test_demo_excitation_repeats_the_demo_radiation(ship):
    """The same mesh, lid, rotation centre and solver as demo_ship_bem.nc (another script, another
    run): the radiation of the excitation file's solve is that file's to 1e-6 of the diagonal
    scales, A_inf too; and the headings are the full circle every 45 deg, in radians."""
    radiation = demo_ship.demo_hydrodata()
    np.testing.assert_array_equal(ship.omega, radiation.omega)
    np.testing.assert_allclose(ship.reference_point, demo_ship.REFERENCE_POINT, atol=1e-12)
    np.testing.assert_allclose(ship.headings, np.radians(np.arange(0.0, 360.0, 45.0)), atol=1e-12)
    assert ship.excitation.shape == (ship.omega.size, 8, 6)
    for name in ("added_mass", "radiation_damping", "added_mass_inf"):
        mine, theirs = getattr(ship, name), getattr(radiation, name)
        diag = np.abs(np.einsum("...ii->...i", theirs)).reshape(-1, 6).max(axis=0)
        assert np.max(np.abs(mine - theirs) / np.sqrt(np.outer(diag, diag))) < 1e-6, name
    assert demo_ship.demo_excitation() is ship  # cached


def test_demo_long_wave_heave_is_the_waterplane_force(ship):
    """At 0.05 rad/s (k L = 0.04) the heave force is rho g A_wp - omega^2 (rho V + A_33) at every
    heading, A_wp and V of the demo hull's exact hydrostatics: measured 0.38 % below it, the
    BEM mesh's waterplane being 0.38 % smaller than the hull's (coarser facets of the same
    surface, 3201.96 m^2 against 3214.06 m^2); phases within 0.15 deg."""
    upright = hydrostatics(demo_ship.demo_hull(), 0.0, rho=ship.rho, g=ship.g)
    x3 = ship.excitation[0, :, HEAVE]
    ratio = np.abs(x3) / long_wave_heave(ship, float(upright.waterplane_area), float(upright.volume))[0]
    print(f"\ndemo ship, {ship.omega[0]} rad/s: |X3| / (rho g A_wp - omega^2 (rho V + A33)) = "
          f"{ratio.min():.5f} .. {ratio.max():.5f}")
    assert np.all(np.abs(ratio - 1.0) < 6e-3)
    assert np.all(np.abs(np.degrees(np.angle(x3))) < 0.5)


def test_demo_haskind_relation_in_heave_and_roll(ship):
    """Newman's relation over the eight headings (the pontoon breaks the port-starboard
    symmetry: |X| at 45 and 315 deg differ by up to half of its largest value in roll, so the
    whole circle is computed). Up to 0.5 rad/s the 8-heading rule is within 1e-4 of a
    24-heading one (--quadrature of the script); there the shipped mesh meets the relation to
    1.2 % in heave and 5.7 % in roll. The roll's is the error of Capytaine's source
    formulation on this hull (the one the radiation data were made with, kept so that both
    come from one solver): 7.4 % on the coarser mesh, and Capytaine's direct formulation meets
    the relation to 0.3 % on both meshes."""
    heave, roll = haskind_error(ship, np.abs(ship.excitation) ** 2, 0.5, "demo ship")
    assert heave < 0.02
    assert roll < 0.07
