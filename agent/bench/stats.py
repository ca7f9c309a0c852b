"""Confidence intervals for benchmark reports: Wilson for shares, Student t for means.

Both return an `Estimate` (value, low, high, n); with fewer than two samples a
mean has no interval (low = high = nan), with no samples nothing is known (all nan).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

Z95 = 1.959963984540054  # two-sided 95 % quantile of the standard normal


@dataclass(frozen=True)
class Estimate:
    """A point estimate with its 95 % confidence interval and the sample size."""

    value: float
    low: float
    high: float
    n: int

    @property
    def known(self) -> bool:
        """Whether there is a value at all."""
        return not math.isnan(self.value)

    @property
    def has_interval(self) -> bool:
        """Whether the interval is defined (n >= 2 for a mean, n >= 1 for a share)."""
        return not (math.isnan(self.low) or math.isnan(self.high))

    def overlaps(self, other: Estimate) -> bool:
        """Whether the two intervals share a point (undefined intervals always overlap)."""
        if not (self.has_interval and other.has_interval):
            return True
        return self.low <= other.high and other.low <= self.high

    def format(self, digits: int = 2, scale: float = 1.0, unit: str = "") -> str:
        """`value [low, high]` (scaled, e.g. 100 for percent), `n/a` when unknown."""
        if not self.known:
            return "n/a"
        value = f"{self.value * scale:.{digits}f}{unit}"
        if not self.has_interval:
            return value
        return f"{value} [{self.low * scale:.{digits}f}, {self.high * scale:.{digits}f}]"


NAN = float("nan")


def wilson(successes: int, n: int, z: float = Z95) -> Estimate:
    """The share successes / n with its Wilson score interval."""
    if n <= 0:
        return Estimate(NAN, NAN, NAN, 0)
    if not 0 <= successes <= n:
        raise ValueError(f"successes {successes} outside 0..{n}")
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    # min/max with p: the bounds contain the share despite rounding (p = 1, high 1 - 1e-16)
    return Estimate(p, min(p, max(0.0, centre - half)), max(p, min(1.0, centre + half)), n)


def mean_ci(values: Sequence[float], confidence: float = 0.95,
            bounds: tuple[float, float] | None = None) -> Estimate:
    """The mean of `values` with its Student-t interval, clipped to `bounds` if given."""
    from scipy import stats

    n = len(values)
    if n == 0:
        return Estimate(NAN, NAN, NAN, 0)
    mean = math.fsum(values) / n
    if n == 1:
        return Estimate(mean, NAN, NAN, 1)
    var = math.fsum((v - mean) ** 2 for v in values) / (n - 1)
    half = float(stats.t.ppf(0.5 + confidence / 2, n - 1)) * math.sqrt(var / n)
    low, high = mean - half, mean + half
    if bounds is not None:
        low, high = max(bounds[0], low), min(bounds[1], high)
    return Estimate(mean, low, high, n)
