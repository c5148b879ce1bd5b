"""Estimators with confidence intervals for independent samples: probabilities, means and
quantiles.

All intervals are at level ``level`` (0.95 by default) and shrink like ``n^(-1/2)``:

* a probability ``k/n`` by the Wilson score interval;
* a mean by the normal interval ``mean +- z s / sqrt(n)``;
* a quantile by the distribution-free order-statistic interval, whose ranks are the
  ``(1 -+ level)/2`` quantiles of the binomial law ``B(n, q)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.stats import binom, norm

from ..parameters import ParameterError

__all__ = ["Estimate", "proportion", "mean", "quantile"]


@dataclass(frozen=True)
class Estimate:
    """A point estimate with its confidence interval ``[low, high]`` and the sample size."""

    value: float
    low: float
    high: float
    n: int

    @property
    def width(self) -> float:
        """``high - low``."""
        return self.high - self.low


def _check_level(level: float) -> float:
    if not 0.0 < level < 1.0:
        raise ParameterError(f"confidence level must lie in (0, 1), got {level!r}")
    return float(level)


def proportion(k: int, n: int, level: float = 0.95) -> Estimate:
    """Wilson score interval of a probability from ``k`` successes in ``n`` trials.

    Examples
    --------
    >>> e = proportion(50, 100)
    >>> round(e.value, 2), round(e.low, 3), round(e.high, 3)
    (0.5, 0.404, 0.596)
    """
    level = _check_level(level)
    if n < 1 or not 0 <= k <= n:
        raise ParameterError(f"need 0 <= k <= n and n >= 1, got k={k!r}, n={n!r}")
    z = float(norm.ppf(0.5 + level / 2))
    p = k / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    low = 0.0 if k == 0 else max(centre - half, 0.0)
    high = 1.0 if k == n else min(centre + half, 1.0)
    return Estimate(p, low, high, int(n))


def mean(x: np.ndarray, level: float = 0.95) -> Estimate:
    """Sample mean of the finite values of ``x`` with its normal confidence interval.

    Examples
    --------
    >>> e = mean(np.array([1.0, 2.0, 3.0, 4.0]))
    >>> e.value, round(e.width, 3)
    (2.5, 2.53)
    """
    level = _check_level(level)
    x = np.asarray(x, dtype=float)
    x = x[np.isfinite(x)]
    n = x.size
    if n == 0:
        return Estimate(math.nan, math.nan, math.nan, 0)
    m = float(x.mean())
    if n == 1:
        return Estimate(m, math.nan, math.nan, 1)
    half = float(norm.ppf(0.5 + level / 2)) * float(x.std(ddof=1)) / math.sqrt(n)
    return Estimate(m, m - half, m + half, int(n))


def quantile(x: np.ndarray, q: float, level: float = 0.95) -> Estimate:
    """Quantile ``q`` of the finite values of ``x`` with its order-statistic interval.

    The interval is ``[x_(r), x_(s)]`` with ranks ``r, s`` the ``(1 -+ level)/2`` binomial
    quantiles; it is clipped to the sample's extremes when ``n`` is too small to reach the
    level.

    Examples
    --------
    >>> e = quantile(np.arange(1.0, 101.0), 0.5)
    >>> e.value, e.low, e.high
    (50.5, 40.0, 61.0)
    """
    level = _check_level(level)
    if not 0.0 < q < 1.0:
        raise ParameterError(f"quantile must lie in (0, 1), got {q!r}")
    x = np.sort(np.asarray(x, dtype=float))
    x = x[np.isfinite(x)]
    n = x.size
    if n == 0:
        return Estimate(math.nan, math.nan, math.nan, 0)
    lo_rank = int(binom.ppf((1 - level) / 2, n, q))
    hi_rank = int(binom.ppf((1 + level) / 2, n, q)) + 1
    lo = x[min(max(lo_rank - 1, 0), n - 1)]
    hi = x[min(max(hi_rank - 1, 0), n - 1)]
    return Estimate(float(np.quantile(x, q)), float(lo), float(hi), int(n))
