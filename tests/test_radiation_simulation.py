"""Radiation forces in the time loop: lol-core's complex-diagonal
state-space update against the NumPy reference of the same model, against the
convolution of the retardation function, and the energy budget closed by the
radiation work. The floating cylinder of Section 2.5.5, heave decay (Fig. 2.7)."""
import math

import lossofload as lol
import numpy as np
import pytest
from cummins_reference import simulate_convolution, simulate_state_space
from lossofload.errors import InputError
from lossofload.radiation.fit import fit_radiation
from lossofload.radiation.retardation import retardation_functions

RHO, G, R, MASS = 1000.0, 9.81, 0.35, 242.0
STIFFNESS = RHO * G * math.pi * R**2


@pytest.fixture(scope="module")
def model(cylinder):
    return fit_radiation(cylinder, order=6)


def cylinder_lift(model):
    """The cylinder as the 'ship' of a tandem lift with a negligible load that is
    released at t = 0 (delay = 0): a free-floating cylinder in heave."""
    ship = lol.RigidBody(MASS, np.diag([10.0, 10.0, 5.0]), cog=model.reference_point)
    load = lol.RigidBody(1e-6, 1e-6 * np.eye(3))
    hydro = lol.LinearHydrostatics(np.diag([STIFFNESS, 1e4, 1e4]), buoyancy=MASS * G, z_ref=0.0)
    return lol.TandemLift(ship, load, crane_tips=[[0.1, 0, 1.0], [-0.1, 0, 1.0]],
                          eyes=[[0.1, 0, 0.01], [-0.1, 0, 0.01]], hook_length=0.5,
                          hydrostatics=hydro, gravity=G, radiation=model)


def decay(model, t_end, dt):
    y = np.zeros(11)
    y[2] = R  # initial heave offset, as in Fig. 2.7
    return lol.simulate(cylinder_lift(model), delay=0.0, duration=t_end, dt=dt,
                        initial=lol.SeedState(y, np.zeros(11)))


@pytest.mark.slow
def test_state_space_update_equals_the_numpy_reference(model):
    t_end, dt = 20.0, 0.005
    res = decay(model, t_end, dt)
    _, x_ref, _ = simulate_state_space(model, MASS, STIFFNESS, [R], t_end=t_end, dt=dt)
    z = res.ship_position.sel(axis="z").values
    assert np.abs(z - x_ref[:, 0]).max() / R < 1e-10
    # the classic RK4 of the same equations converges to the same heave: two fourth-order
    # schemes, 9.5e-10 of R apart at this dt, 16.0 times less at half of it (measured)
    gap = {}
    for h in (dt, dt / 2):
        zh = decay(model, t_end, h).ship_position.sel(axis="z").values
        _, x_rk4, _ = simulate_state_space(model, MASS, STIFFNESS, [R], t_end=t_end, dt=h, scheme="rk4")
        gap[h] = np.abs(zh - x_rk4[:, 0]).max() / R
    assert gap[dt] < 2e-9
    assert 10 < gap[dt] / gap[dt / 2] < 25, gap
    assert z.min() / R < -0.3  # it really oscillates and decays
    # the other DOF stay at rest: heave is uncoupled for this body
    assert np.abs(res.ship_attitude.values).max() < 1e-12


@pytest.mark.slow
def test_state_space_follows_the_convolution_it_replaces(cylinder, model):
    t_end, dt = round(200.0 * math.sqrt(R / G) / 0.005) * 0.005, 0.005
    res = decay(model, t_end, dt)
    lags = np.arange(int(round(20.0 / dt)) + 1) * dt
    kernel = retardation_functions(cylinder).at(lags)[:, 0, 0]
    _, x_conv, _ = simulate_convolution(kernel, cylinder.added_mass_inf, MASS, STIFFNESS, [R], t_end=t_end, dt=dt)
    z = res.ship_position.sel(axis="z").values
    assert np.abs(z - x_conv[:, 0]).max() / R < 0.005


def test_energy_budget_closes_with_the_radiation_work(model):
    res = decay(model, 20.0, 0.005)
    budget = (res.kinetic_energy_ship + res.potential_energy_ship - res.radiation_work).values
    initial = 0.5 * STIFFNESS * R**2
    assert np.abs(budget - budget[0]).max() / initial < 1e-8
    # most of the initial energy has been radiated after 20 s
    assert -float(res.radiation_work[-1]) / initial > 0.8
    # passivity in the time domain: from rest, the memory force never does net work on the body
    assert float(res.radiation_work.max()) <= 1e-12 * initial


def test_added_mass_sets_the_natural_period(model):
    # Without the memory force the heave period is 2 pi sqrt((m + A_inf) / k).
    from dataclasses import replace
    no_memory = replace(model, elements=[])
    res = decay(no_memory, 30.0, 0.005)
    z = res.ship_position.sel(axis="z").values
    t = res.time.values
    up = np.flatnonzero((z[:-1] < 0) & (z[1:] >= 0))
    crossings = t[up] - z[up] * 0.005 / (z[up + 1] - z[up])
    expected = 2 * math.pi * math.sqrt((MASS + model.added_mass_inf[0, 0]) / STIFFNESS)
    assert np.diff(crossings).mean() == pytest.approx(expected, rel=1e-6)


def test_time_step_too_large_for_the_fastest_pole_is_refused(model):
    fastest = max(np.abs(e.poles).max() for e in model.elements)
    with pytest.raises(InputError, match="dt = .* is too large"):
        decay(model, 10 * 4.0 / fastest, 4.0 / fastest)


def test_convolution_in_the_time_loop_matches_the_state_space_of_an_exponential_kernel(model):
    # K = k0 exp(-t / tau) is exactly one real state: the convolution baseline of
    # lol-core must converge to it at second order in dt (trapezoidal rule).
    from dataclasses import replace

    from lossofload.radiation.convolution import ConvolutionRadiation
    from lossofload.radiation.model import ElementFit

    k0, tau = 50.0, 0.4
    one = replace(model, elements=[ElementFit(0, 0, np.array([-1 / tau + 0j]), np.array([k0 + 0j]),
                                              np.array([False]), np.array(["prony"], dtype=object))])
    err = {}
    for dt in (0.004, 0.002):
        lags = np.arange(int(round(8.0 / dt)) + 1) * dt
        conv = ConvolutionRadiation(k0 * np.exp(-lags / tau)[:, None, None], dt, one.dofs, one.added_mass_inf,
                                    one.reference_point)
        zc = decay(conv, 10.0, dt).ship_position.sel(axis="z").values
        zs = decay(one, 10.0, dt).ship_position.sel(axis="z").values
        err[dt] = np.abs(zc - zs).max() / R
    assert err[0.002] < 2e-4
    assert 3.5 < err[0.004] / err[0.002] < 4.5, err


@pytest.mark.slow
def test_convolution_in_the_time_loop_follows_the_numpy_convolution(cylinder):
    from lossofload.radiation.convolution import ConvolutionRadiation

    dt = 0.005
    conv = ConvolutionRadiation.from_hydro(cylinder, dt=dt, memory=20.0)
    res = decay(conv, 20.0, dt)
    _, x_ref, _ = simulate_convolution(conv.kernel[:, 0, 0], cylinder.added_mass_inf, MASS, STIFFNESS, [R],
                                       t_end=20.0, dt=dt)
    # two second-order schemes (RK4 with interpolated history, Newmark): agree to O(dt^2)
    assert np.abs(res.ship_position.sel(axis="z").values - x_ref[:, 0]).max() / R < 2e-3
    budget = (res.kinetic_energy_ship + res.potential_energy_ship - res.radiation_work).values
    assert np.abs(budget - budget[0]).max() / (0.5 * STIFFNESS * R**2) < 1e-6


def test_convolution_refuses_another_time_step(cylinder):
    from lossofload.radiation.convolution import ConvolutionRadiation

    conv = ConvolutionRadiation.from_hydro(cylinder, dt=0.01, memory=5.0)
    with pytest.raises(InputError, match="differs from the convolution kernel's sampling step"):
        decay(conv, 1.0, 0.005)


def test_convolution_history_keeps_sampling_at_any_start_time(model):
    """The system is autonomous: the same decay started at t0 = 5000 s is the run from
    t0 = 0 shifted in time, to rounding. (The history sampled at t_last + dt drifted off
    the grid t0 + k dt and froze, silently, after some steps at a large t0.)"""
    from dataclasses import replace

    from lossofload.radiation.convolution import ConvolutionRadiation
    from lossofload.radiation.model import ElementFit

    k0, tau, dt = 50.0, 0.4, 0.004
    one = replace(model, elements=[ElementFit(0, 0, np.array([-1 / tau + 0j]), np.array([k0 + 0j]),
                                              np.array([False]), np.array(["prony"], dtype=object))])
    lags = np.arange(int(round(8.0 / dt)) + 1) * dt
    conv = ConvolutionRadiation(k0 * np.exp(-lags / tau)[:, None, None], dt, one.dofs, one.added_mass_inf,
                                one.reference_point)
    y = np.zeros(11)
    y[2] = R
    runs = [lol.simulate(cylinder_lift(conv), delay=t0, duration=10.0, dt=dt,
                         initial=lol.SeedState(y, np.zeros(11), time=t0)).ship_position.sel(axis="z").values
            for t0 in (0.0, 5000.0)]
    assert np.abs(runs[1] - runs[0]).max() / R < 1e-9
