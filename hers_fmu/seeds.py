"""Figures over seeds: the mean of a per-seed figure and a paired difference, with Student t intervals (scipy).

A random-road figure (an RMS over one run, say) is a random variable: each road seed gives one
draw.  Runs with different seeds are independent, so over N seeds the mean has the interval

    mean +- t_{(1 + level) / 2, N - 1} s / sqrt(N),

s the sample standard deviation (N - 1 in the denominator).  The interval assumes the per-seed
figures are independent and close enough to normal for Student t; an RMS over a window many times
longer than the system's slowest time constant is (a sum of many nearly independent parts).

Two designs run on the same seeds (the same roads) give paired figures; their difference per seed
cancels the road's share of the spread, and its interval is the one above applied to the
differences.  docs/statistics.md shows both in use.

This is analysis after runs, never on an FMU's step path.
"""
import math
from dataclasses import dataclass

import numpy as np
from scipy import stats

from .errors import HersValueError

__all__ = ["Interval", "mean_interval", "paired_difference"]


@dataclass(frozen=True)
class Interval:
    """A mean over seeds and its two-sided Student t confidence interval.

    Attributes
    ----------
    mean : float
        Sample mean (the unit of the figures).
    half_width : float
        Half-width of the interval (same unit); the interval is [mean - half_width, mean + half_width].
    sd : float
        Sample standard deviation, N - 1 in the denominator (same unit).
    n : int
        Number of seeds, >= 2.
    level : float
        Confidence level, in (0, 1) (0.95).
    """

    mean: float
    half_width: float
    sd: float
    n: int
    level: float

    @property
    def lo(self):
        """Lower end of the interval."""
        return self.mean - self.half_width

    @property
    def hi(self):
        """Upper end of the interval."""
        return self.mean + self.half_width

    def contains(self, x):
        """Whether x lies in the closed interval [lo, hi]."""
        return self.lo <= x <= self.hi


def mean_interval(values, level=0.95):
    """Mean of per-seed figures and its Student t interval (scipy.stats.t).

    Parameters
    ----------
    values : array_like, 1-D
        One figure per seed, finite, at least 2.
    level : float
        Confidence level in (0, 1); 0.95 by default.

    Returns
    -------
    Interval
    """
    x = np.asarray(values, dtype=float)
    if x.ndim != 1 or x.size < 2:
        raise HersValueError(f"values must be a 1-D sequence of at least 2 figures but had shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise HersValueError(f"values must be finite but were {x.tolist()!r}")
    if not 0.0 < level < 1.0:
        raise HersValueError(f"level must be in (0, 1) but was {level!r}")
    n = int(x.size)
    sd = float(np.std(x, ddof=1))
    half = float(stats.t.ppf(0.5 * (1.0 + level), n - 1)) * sd / math.sqrt(n)
    return Interval(float(np.mean(x)), half, sd, n, float(level))


def paired_difference(a, b, level=0.95):
    """Mean of the per-seed differences a - b and its Student t interval.

    Parameters
    ----------
    a, b : array_like, 1-D, same length
        The same figure of two designs, seed by seed (a[i] and b[i] on the same seed).
    level : float
        Confidence level in (0, 1).

    Returns
    -------
    Interval
        Of a - b (the unit of the figures).
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        raise HersValueError(f"a and b must pair seed by seed but had shapes {a.shape} and {b.shape}")
    return mean_interval(a - b, level)
