"""Conservation laws of the multibody core: momentum without external
forces, energy with gravity and linear hydrostatics, through both failures."""
import lossofload as lol
import numpy as np
import pytest
from conftest import LOAD_MASS, SHIP_MASS, make_lift
from scipy.spatial.transform import Rotation


def rotations(q):
    return Rotation.from_quat(q, scalar_first=True).as_matrix()


def momenta(res, lift):
    """Linear momentum and angular momentum about the system's centre of mass (E)."""
    ms, ml = lift.ship.mass, lift.load.mass
    rs, rl = res.ship_position.values, res.load_position.values
    vs, vl = res.ship_velocity.values, res.load_velocity.values
    p = ms * vs + ml * vl
    c = (ms * rs + ml * rl) / (ms + ml)
    hs = np.einsum("tij,jk,tk->ti", rotations(res.ship_quaternion.values), lift.ship.inertia,
                   res.ship_angular_velocity.values)
    hl = np.einsum("tij,jk,tk->ti", rotations(res.load_quaternion.values), lift.load.inertia,
                   res.load_angular_velocity.values)
    h = ms * np.cross(rs - c, vs) + ml * np.cross(rl - c, vl) + hs + hl
    return p, h


def random_seed_state(rng, scale=0.2):
    y = np.zeros(11)
    y[3:6] = rng.uniform(-0.3, 0.3, 3)
    y[6:8] = rng.uniform(-0.5, 0.5, 2)
    y[8:11] = rng.uniform(-1.0, 1.0, 3)
    ydot = rng.uniform(-scale, scale, 11)
    ydot[:3] *= 5.0
    return lol.SeedState(y, ydot)


@pytest.mark.filterwarnings("ignore:the rope tension")  # a rigid rod in free space may push
@pytest.mark.parametrize("seed", [1, 2])
def test_momentum_and_kinetic_energy_conserved_without_external_forces(seed):
    lift = make_lift(gravity=0.0, hydrostatics=False)
    res = lol.simulate(lift, delay=None, duration=10.0, dt=0.001, output_every=100,
                       initial=random_seed_state(np.random.default_rng(seed)))
    p, h = momenta(res, lift)
    # Scales that do not vanish by symmetry: |m v| and |H| of the motion itself.
    p_scale = np.abs(SHIP_MASS * res.ship_velocity.values).max() + np.abs(LOAD_MASS * res.load_velocity.values).max()
    assert np.abs(p - p[0]).max() / p_scale < 1e-9
    assert np.abs(h - h[0]).max() / np.linalg.norm(h[0]) < 1e-9
    ke = (res.kinetic_energy_ship + res.kinetic_energy_load).values
    assert np.abs(ke - ke[0]).max() / ke[0] < 1e-8
    # The motion is not trivial: the rope swings and the load tumbles.
    assert np.ptp(res.rope_angles.values[:, 0]) > 0.1


def energy_drift(dt, duration=60.0, delay=6.6):
    res = lol.simulate(make_lift(), delay=delay, duration=duration, dt=dt, output_every=max(1, int(0.05 / dt)))
    e = res.total_energy.values
    return np.abs(e - e[0]).max() / abs(e[0]), res


def test_energy_conserved_through_both_failures():
    err, res = energy_drift(0.005)
    assert err < 1e-7
    # It is a real exchange: the roll motion carries energy many orders above the error.
    assert res.kinetic_energy_ship.max() > 1e5 * err * abs(res.total_energy[0])
    assert int(res.phase[-1]) == 1 and int(res.phase[0]) == 0


def test_energy_error_falls_as_dt_to_the_fourth():
    errs = [energy_drift(dt, duration=20.0)[0] for dt in (0.02, 0.01, 0.005)]
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    # RK4: a factor 16 per halving; 11 would be third order, 22 would be a fluke.
    assert np.all((ratios > 12.0) & (ratios < 22.0)), (errs, ratios)


def test_load_swings_past_90_deg_relative_to_the_rope_with_energy_conserved():
    # Eye 6.32 m forward and 2.92 m above the COG: on the aft rope the load pitches
    # towards atan(6.32/2.92) = 65 deg and overshoots. With delay=None it keeps swinging.
    res = lol.simulate(make_lift(), delay=None, duration=30.0, dt=0.005, output_every=2)
    r_es = rotations(res.ship_quaternion.values)
    r_el = rotations(res.load_quaternion.values)
    a, b = res.rope_angles.values.T
    r_sr = Rotation.from_euler("YX", np.c_[b, a]).as_matrix()  # Ry(beta) Rx(alpha)
    r_rl = np.einsum("tji,tkj,tkl->til", r_sr, r_es, r_el)
    tilt = np.degrees(np.arccos(np.clip(r_rl[:, 2, 2], -1, 1)))  # load z axis against the rope
    assert tilt.max() > 100.0, tilt.max()
    e = res.total_energy.values
    assert np.abs(e - e[0]).max() / abs(e[0]) < 1e-8
