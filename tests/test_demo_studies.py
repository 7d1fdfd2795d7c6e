"""Studies on the demo ship, in kind with the dissertation's Chapter 4."""

import lossofload as lol
import numpy as np
import pytest
from lossofload import demo


@pytest.fixture
def lift(demo_lift):
    return demo_lift


def test_phi_max_mirrors_phi_at_td_over_the_first_7_s(lift):
    # Figs. 4.1, 4.2: strong negative correlation between phi_max and phi(td)
    sw = lol.sweep_delay(lift, np.arange(0.0, 7.01, 0.25), 60.0, 0.01)
    r = np.corrcoef(sw.roll_at_delay.values, sw.roll_max.values)[0, 1]
    assert r < -0.8, r
    assert np.ptp(np.degrees(sw.roll_at_delay.values)) > 0.5  # the coupled roll really moves


@pytest.mark.slow
def test_inboard_crane_first_is_worse_than_outboard_first(lift):
    # Section 4.3: phi_max larger for e0 near 90 deg than for e0 in 180..360 deg
    yaws = np.radians([90.0, 180.0, 225.0, 270.0, 315.0])
    m = lol.sweep_configurations(lift, [lift.hook_length], yaws, np.arange(0.0, 30.01, 2.0), 60.0, 0.01)
    worst = m.roll_max.isel(hook_length=0).values
    assert np.all(worst[0] > worst[1:] + np.radians(2.0)), np.degrees(worst)


@pytest.mark.slow
@pytest.mark.filterwarnings("ignore")
def test_capsizing_threshold_exists_and_the_linear_model_shows_no_jump():
    g = lol.gm_threshold(demo.lift_at_kg, [10.0, 11.0, 11.5, 12.0, 12.5, 13.0], [0.0, 3.0, 6.6], 60.0, 0.01,
                         tolerance=0.05)
    assert np.isfinite(g.attrs["gm_cap"]) and g.capsized.any() and not g.capsized.all()
    jumps = np.degrees(np.diff(g.roll_max.values))
    jumps_linear = np.degrees(np.diff(g.roll_max_linear.values))
    assert jumps.max() > 30.0  # the non-linear model jumps to capsize
    assert jumps_linear.max() < 10.0 and not g.capsized_linear.any()  # the linear one rises smoothly
