"""lol-core (quaternions, Kane's form, recursive kinematics) against an independent
NumPy implementation of the dissertation's own formulation (Tait-Bryan angles, eqs.
2.13-2.48, finite-difference Jacobians): the same motion from the same start."""
import lossofload as lol
import numpy as np
import pytest
from conftest import make_lift
from reference_dissertation import DissertationModel

pytestmark = pytest.mark.slow


@pytest.mark.parametrize("upright", [False, True])
def test_coupled_motion_matches_the_dissertation_formulation(upright):
    lift = make_lift(upright=upright)
    rng = np.random.default_rng(11)
    # near the load's hanging attitude (delta = atan(6.32 / 2.92) = 65 deg), everything moving
    y = np.r_[0.0, 0.0, 0.3, rng.uniform(-0.2, 0.2, 3), rng.uniform(-0.3, 0.3, 2), rng.uniform(-0.3, 0.3, 3)]
    y[9] = np.arctan2(6.32, 2.92) + 0.1
    yd = np.r_[rng.uniform(-0.3, 0.3, 3), rng.uniform(-0.05, 0.05, 3), rng.uniform(-0.2, 0.2, 5)]
    dt, n = 0.01, 300
    ours = lol.simulate(lift, delay=None, duration=n * dt, dt=dt, initial=lol.SeedState(y, yd))
    ref = DissertationModel.from_lift(lift).simulate(y, yd, dt, n)
    q = ours.generalized_coordinates.values
    # the reference stays away from its singularity (|delta| < 90 deg) on this run
    assert np.abs(ref[:, 9]).max() < np.radians(80)
    # angles and positions agree to far better than any modelling error would allow
    err = np.abs(q - ref[:, :11]).max(axis=0)
    motion = np.ptp(ref[:, :11], axis=0)
    assert np.all(err < 1e-6 + 1e-6 * motion), (err, motion)
    assert np.all(motion[3:] > 1e-3)  # every angle moves
    np.testing.assert_allclose(ours.generalized_coordinate_rates.values, ref[:, 11:], rtol=0,
                               atol=1e-5 * np.abs(ref[:, 11:]).max())
