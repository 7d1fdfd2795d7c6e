"""lol.Simulator: a run stepped from Python is the same run as
simulate, bit for bit, however the steps are split into calls."""

import lossofload as lol
import numpy as np
import pytest
from lossofload.errors import InputError, SimulationError


@pytest.fixture
def lift(demo_lift):
    return demo_lift


@pytest.mark.parametrize("chunks", [[1000], [1, 7, 100, 892], [1] * 1000])
def test_stepping_equals_simulate_bit_for_bit(lift, chunks):
    dt, delay, n = 0.01, 6.6, sum(chunks)
    res = lol.simulate(lift, delay=delay, duration=n * dt, dt=dt, save_states=True)
    sim = lol.Simulator(lift, dt, delay=delay)
    for c in chunks:
        sim.step(c)
    end = lol.State.from_result(res, time=float(res.time[-1]))
    assert sim.time == pytest.approx(float(res.time[-1]), abs=1e-12)
    assert sim.state.phase == end.phase == lol.Phase.FREE
    np.testing.assert_array_equal(sim.state.vector, end.vector)
    np.testing.assert_array_equal(sim.state.extra, end.extra)
    t_f, tension = sim.failure
    assert t_f == res.attrs["failure_time"] and tension == res.attrs["rope_tension_at_delay"]


def test_before_the_failure_there_is_none(lift):
    sim = lol.Simulator(lift, 0.01, delay=6.6)
    sim.step(10)
    assert sim.failure is None and sim.state.phase == lol.Phase.COUPLED


def test_bad_inputs_and_an_ended_run(lift):
    with pytest.raises(InputError, match="dt"):
        lol.Simulator(lift, 0.0)
    sim = lol.Simulator(lift, 0.01)
    for bad in (-1, 1.5, True):
        with pytest.raises(InputError, match="^n must be a whole number"):
            sim.step(bad)
    # a ship driven out of its table: the run ends; the state stays readable
    start = lift.static_state()
    vector = start.vector.copy()
    vector[15] = 10.0  # heave velocity 10 m/s (coupled layout, docs/conventions.md): up and out of the table
    sim = lol.Simulator(lift, 0.01, initial=lol.State(start.phase, vector, start.time, start.extra))
    with pytest.raises(SimulationError, match="outside the table range"):
        sim.step(1000)
    with pytest.raises(SimulationError, match="ended with an error"):
        sim.step(1)
    assert np.all(np.isfinite(sim.state.vector))
