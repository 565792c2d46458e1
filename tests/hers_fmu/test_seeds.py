"""Intervals over seeds (hers_fmu.seeds): known cases, invariances, coverage, paired differences."""
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hers_fmu import HersValueError
from hers_fmu.seeds import mean_interval, paired_difference

#: Student t quantile 0.975 at 2 degrees of freedom in closed form: t = (2 p - 1) / sqrt(2 p (1 - p)) for nu = 2
T975_2 = 0.95 / math.sqrt(2.0 * 0.975 * 0.025)   # 4.3027
T975_9 = 2.262157                               # 0.975 at 9 degrees of freedom, from the tables (6 digits)


def test_known_case_three_values():
    iv = mean_interval([1.0, 2.0, 3.0])
    assert iv.mean == 2.0 and iv.sd == pytest.approx(1.0) and iv.n == 3 and iv.level == 0.95
    assert iv.half_width == pytest.approx(T975_2 / math.sqrt(3.0), rel=1e-12)
    assert iv.lo == pytest.approx(2.0 - T975_2 / math.sqrt(3.0)) and iv.contains(0.0) and not iv.contains(4.5)


def test_known_case_ten_values():
    x = np.arange(10.0)
    iv = mean_interval(x)
    assert iv.mean == 4.5 and iv.half_width == pytest.approx(T975_9 * np.std(x, ddof=1) / math.sqrt(10), rel=1e-6)


def test_level_widens_the_interval():
    x = [0.3, 1.1, 0.7, 0.9]
    assert mean_interval(x, 0.5).half_width < mean_interval(x, 0.95).half_width < mean_interval(x, 0.99).half_width


def test_constant_values_give_a_zero_width():
    iv = mean_interval([2.5] * 5)
    assert iv.mean == 2.5 and iv.half_width == 0.0 and iv.contains(2.5)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.floats(-1e3, 1e3), min_size=2, max_size=30), st.floats(-1e3, 1e3), st.floats(0.1, 10.0))
def test_shift_and_scale(xs, shift, scale):
    a = mean_interval(xs)
    b = mean_interval([scale * x + shift for x in xs])
    assert b.mean == pytest.approx(scale * a.mean + shift, abs=1e-9 * (1 + abs(shift) + scale * 1e3))
    assert b.half_width == pytest.approx(scale * a.half_width, rel=1e-6, abs=1e-7 * scale)


def test_coverage_is_the_level():
    """Of 4000 intervals from 5 normal draws each, 95 % +- 4 binomial sd contain the true mean."""
    rng = np.random.default_rng(20261224)
    n_rep = 4000
    hits = sum(mean_interval(rng.normal(3.0, 2.0, 5)).contains(3.0) for _ in range(n_rep))
    sd = math.sqrt(0.95 * 0.05 / n_rep)
    assert abs(hits / n_rep - 0.95) < 4 * sd


def test_paired_difference_of_a_shift_is_exact():
    a = np.array([1.0, 5.0, -2.0, 7.5])
    iv = paired_difference(a + 0.25, a)
    assert iv.mean == pytest.approx(0.25) and iv.half_width == pytest.approx(0.0, abs=1e-12)


def test_pairing_removes_the_common_spread():
    """Two designs on the same roads: the paired interval is far narrower than the two separate ones."""
    rng = np.random.default_rng(7)
    road = rng.normal(10.0, 1.0, 12)                 # the road's share, common to both designs
    a, b = road + rng.normal(0.0, 0.01, 12), 0.9 * road + rng.normal(0.0, 0.01, 12)
    d = paired_difference(a, b)
    assert d.mean == pytest.approx(np.mean(a - b)) and d.half_width == pytest.approx(mean_interval(a - b).half_width)
    assert d.half_width < 0.2 * (mean_interval(a).half_width + mean_interval(b).half_width)
    assert d.lo > 0.0  # a is larger on every road, and the interval says so


@pytest.mark.parametrize("args,match", [(([1.0],), "^values must be a 1-D sequence of at least 2"),
                                        (([1.0, float("nan")],), "^values must be finite"),
                                        (([1.0, 2.0], 1.0), "^level must be in"),
                                        (([[1.0, 2.0]],), "^values must be a 1-D")])
def test_bad_input(args, match):
    with pytest.raises(HersValueError, match=match):
        mean_interval(*args)
    with pytest.raises(HersValueError, match="^a and b must pair"):
        paired_difference([1.0, 2.0], [1.0, 2.0, 3.0])
