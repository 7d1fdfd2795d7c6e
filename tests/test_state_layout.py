"""Where each channel lies in a state vector (lossofload.model.state.state_slice) and the
ship's attitude read from it (ship_attitude), for every phase."""
import math

import cases
import lossofload as lol
import numpy as np
import pytest
from lossofload import _core
from lossofload.model.state import SHIP_QUATERNION, ship_attitude, state_slice


def test_the_slices_give_back_the_recorded_channels_of_every_phase():
    # a rigid run ends free, an elastic one holds the load hanging: each state vector,
    # cut by state_slice, is the result's channels at that time
    rigid = lol.simulate(cases.dissertation_lift(), 0.1, 0.3, 0.01)
    elastic = lol.simulate(cases.dissertation_lift(ropes=[lol.Rope(ea=1e9), lol.Rope(ea=1e9)]), None, 0.05, 0.001)
    for result, i, phase in [(rigid, 5, "coupled"), (rigid, -1, "free"), (elastic, -1, "hanging")]:
        row = result.isel(time=i)
        state = lol.State.from_result(result, time=float(row.time))
        assert state.phase.value == phase
        for name in _core.state_channels(phase):
            np.testing.assert_array_equal(state.vector[state_slice(phase, name)],
                                          np.atleast_1d(row[name].values))
        np.testing.assert_array_equal(state.vector[SHIP_QUATERNION], row.ship_quaternion.values)


def test_a_state_of_another_phase_names_what_it_holds():
    with pytest.raises(lol.InputError, match="a free state holds no 'rope_angles'; it holds ship_position"):
        state_slice("free", "rope_angles")


@pytest.mark.parametrize("axis, index", [((1, 0, 0), 0), ((0, 1, 0), 1), ((0, 0, 1), 2)])
def test_ship_attitude_of_a_rotation_about_one_axis_is_that_angle(axis, index):
    # q = [cos(a/2), sin(a/2) n]: a rotation by a about the ship's x, y or z axis is a
    # roll, pitch or yaw of a alone
    a = 0.3
    vector = cases.dissertation_lift().static_state().vector.copy()
    vector[SHIP_QUATERNION] = [math.cos(a / 2), *(math.sin(a / 2) * np.array(axis, float))]
    expected = np.zeros(3)
    expected[index] = a
    np.testing.assert_allclose(ship_attitude(vector), expected, atol=1e-12)
    state = lol.State("coupled", vector)
    assert state.ship_attitude() == ship_attitude(vector)
