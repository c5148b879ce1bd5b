"""Confidence intervals: coverage at their level and shrinking like n^(-1/2)."""

from __future__ import annotations

import numpy as np
import pytest

from neurogel.parameters import ParameterError
from neurogel.uq.stats import mean, proportion, quantile


def test_wilson_interval_covers_the_true_probability(rng):
    p, n, trials = 0.3, 200, 400
    k = rng.binomial(n, p, size=trials)
    covered = [proportion(int(ki), n).low <= p <= proportion(int(ki), n).high for ki in k]
    assert np.mean(covered) == pytest.approx(0.95, abs=0.03)


def test_intervals_shrink_like_inverse_square_root(rng):
    x_small, x_large = rng.normal(size=1000), rng.normal(size=16000)
    assert mean(x_large).width / mean(x_small).width == pytest.approx(0.25, rel=0.1)
    assert quantile(x_large, 0.5).width / quantile(x_small, 0.5).width == pytest.approx(
        0.25, rel=0.25)
    assert proportion(4000, 16000).width / proportion(250, 1000).width == pytest.approx(
        0.25, rel=0.05)


def test_quantile_interval_covers_the_true_quantile(rng):
    covered = 0
    for _ in range(300):
        e = quantile(rng.exponential(size=150), 0.75)
        covered += e.low <= np.log(4.0) <= e.high
    assert covered / 300 >= 0.93


def test_edge_cases_and_bad_input():
    assert proportion(0, 10).low == 0.0 and proportion(10, 10).high == 1.0
    assert np.isnan(mean(np.array([np.nan])).value)
    assert np.isnan(quantile(np.array([]), 0.5).value)
    with pytest.raises(ParameterError, match="level"):
        mean(np.ones(3), level=1.5)
    with pytest.raises(ParameterError, match="quantile"):
        quantile(np.ones(3), 1.0)
    with pytest.raises(ParameterError, match="k <= n"):
        proportion(5, 3)
