"""The exceedance probability of a Monte Carlo: exact Clopper-Pearson bounds (closed
forms, a published table value, SciPy's beta quantiles), their coverage of a known
rate, the default level (the dynamic-roll limit of Table 1.1), and the direct
assessment of the criteria."""
import math

import lossofload as lol
import numpy as np
import pytest
import xarray as xr
from lossofload.errors import InputError
from lossofload.stability.criteria import DYNAMIC_ROLL_CRITERION, DirectAssessment

LIMIT = math.radians(30.0)


def _outcomes(roll_max, limit=LIMIT, failed=None, sea="long-crested JONSWAP Hs 1.5 m, Tp 8 s"):
    """A Monte Carlo's outcome set made up: roll_max [rad] per sample, every rope failed."""
    roll_max = np.asarray(roll_max, float)
    n = roll_max.size
    failed = np.ones(n, bool) if failed is None else np.asarray(failed, bool)
    return xr.Dataset({"roll_max": ("sample", roll_max), "failed": ("sample", failed),
                       "capsized": ("sample", np.zeros(n, bool)), "delay": ("sample", np.full(n, 5.0))},
                      attrs={"dynamic_roll_limit": limit, "sea": sea, "distribution": "uniform(0, 10)", "seed": 1})


def test_the_bounds_are_the_exact_clopper_pearson_values():
    # 5 of 10 at 95 %: the tabulated exact interval (0.1871, 0.8129)
    ex = lol.exceedance(_outcomes([1.0] * 5 + [0.0] * 5), level=0.5)
    assert (ex.n, int(ex.exceedances), float(ex.probability)) == (10, 5, 0.5)
    assert float(ex.lower) == pytest.approx(0.1871, abs=5e-5) and float(ex.upper) == pytest.approx(0.8129, abs=5e-5)
    # none of n: the upper bound is 1 - (alpha/2)^(1/n); all of n: the lower bound (alpha/2)^(1/n)
    for n in (1, 7, 40):
        none = lol.exceedance(_outcomes(np.zeros(n)), level=0.5, confidence=0.9)
        every = lol.exceedance(_outcomes(np.ones(n)), level=0.5, confidence=0.9)
        assert (float(none.lower), float(every.upper)) == (0.0, 1.0)
        assert float(none.upper) == pytest.approx(1.0 - 0.05 ** (1.0 / n), rel=1e-12)
        assert float(every.lower) == pytest.approx(0.05 ** (1.0 / n), rel=1e-12)
    # between: the beta quantiles alpha/2 of Beta(k, n - k + 1), 1 - alpha/2 of Beta(k + 1, n - k)
    from scipy.stats import beta

    ex = lol.exceedance(_outcomes([0.9] * 3 + [0.1] * 17), level=[0.0, 0.5, 1.0])
    np.testing.assert_array_equal(ex.exceedances, [20, 3, 0])
    assert float(ex.lower[1]) == pytest.approx(beta.ppf(0.025, 3, 18), rel=1e-12)
    assert float(ex.upper[1]) == pytest.approx(beta.ppf(0.975, 4, 17), rel=1e-12)


@pytest.mark.slow
def test_the_bounds_cover_a_known_rate_at_least_as_often_as_their_confidence():
    # 2000 synthetic studies of 50 samples exceeding at rate 0.1: the exact interval covers
    # 0.1 in at least 95 % of them, within three standard errors (a Wald interval: about 88 %)
    rng = np.random.default_rng(7)
    rate, n, sets = 0.1, 50, 2000
    covered = 0
    for _ in range(sets):
        ex = lol.exceedance(_outcomes((rng.random(n) < rate).astype(float)), level=0.5)
        covered += float(ex.lower) <= rate <= float(ex.upper)
    assert covered / sets >= 0.95 - 3.0 * math.sqrt(0.95 * 0.05 / sets)


def test_the_default_level_is_the_outcomes_dynamic_roll_limit_and_samples_without_an_outcome_are_left_out():
    roll = np.radians([10.0, 29.0, 31.0, 45.0, 50.0])
    ex = lol.exceedance(_outcomes(roll, failed=[True, True, True, True, False]))
    assert float(ex.level) == LIMIT and ex.n == 4 and ex.n_no_second_failure == 1
    assert int(ex.exceedances) == 2 and float(ex.probability) == 0.5
    assert "dynamic-roll limit" in str(ex)
    with pytest.raises(InputError, match="hold no dynamic-roll limit: give level="):
        lol.exceedance(_outcomes(roll, limit=math.nan))
    with pytest.raises(InputError, match="must be the Dataset of lol.monte_carlo"):
        lol.exceedance({"roll_max": roll})


@pytest.mark.slow
def test_the_direct_assessment_states_the_sea_the_probability_its_bounds_and_the_samples():
    report = lol.demo.demo_condition().report
    phi_f, phi_v = report.phi_f, report.phi_v
    assert report.dynamic_roll_limit == pytest.approx(min(abs(phi_f) - math.radians(3.0),
                                                          abs(phi_v) - math.radians(7.0)), abs=1e-15)
    assert DYNAMIC_ROLL_CRITERION.note == "constant linear damping and added mass"
    roll = report.dynamic_roll_limit + np.radians(np.linspace(-10.0, 10.0, 41))  # 20 of 41 above the limit
    outcomes = _outcomes(roll, limit=report.dynamic_roll_limit)
    direct = lol.exceedance(outcomes).report()
    assert isinstance(direct, DirectAssessment)
    assert (direct.exceedances, direct.n, direct.probability) == (20, 41, 20 / 41)
    assert direct.lower < 20 / 41 < direct.upper
    with_direct = report.with_direct_assessment(outcomes)
    assert with_direct.direct == direct
    text = str(with_direct)
    assert "Direct assessment (exposed waters" in text and "JONSWAP Hs 1.5 m, Tp 8 s" in text
    assert f"= {20 / 41:.4f}, 95% interval [{direct.lower:.4f}, {direct.upper:.4f}]" in text
    assert "20 of 41 samples" in text
    assert with_direct.to_dataset().attrs["direct_probability"] == 20 / 41
    with pytest.raises(InputError, match="default level"):
        lol.exceedance(outcomes, level=0.1).report()
    # the criteria of the lift itself, with the Monte Carlo: the same assessment at its own limit
    lc = lol.demo.demo_condition()
    own = lol.loading.lift_criteria(lc.lift, openings=lc.openings, monte_carlo=outcomes)
    assert own.direct is not None and own.direct.limit == own.dynamic_roll_limit
    assert own.direct.exceedances == int(np.sum(roll > own.dynamic_roll_limit))
