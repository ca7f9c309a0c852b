"""Statistics for benchmark reports.

Per configuration: Wilson intervals for shares, Student t for means; both return an
`Estimate` (value, low, high, n); with fewer than two samples a mean has no interval
(low = high = nan), with no samples nothing is known (all nan).

Paired comparisons (two strategies on the same tasks and seeds, common random
numbers): the exact McNemar test for a binary outcome (Dietterich 1998; a two-sided
binomial test of the discordant pairs at 1/2), a paired bootstrap of the mean
difference (percentile interval and a two-sided bootstrap p-value; the resampling
Generator is seeded from a key, so a report is reproducible), the Wilcoxon
signed-rank test as a check, and Holm's step-down correction over a family of tests.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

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


# ---- paired comparisons ----
@dataclass(frozen=True)
class PairedResult:
    """One paired comparison of A against B: the mean difference A - B (shares for a
    McNemar test: success rate of A minus that of B) with its interval, the raw p-value,
    the pairs it rests on and, for McNemar, the discordant counts (A only, B only)."""

    test: str
    n: int
    diff: float
    low: float
    high: float
    p: float
    a_only: int = 0
    b_only: int = 0
    check_p: float = NAN  # Wilcoxon signed-rank p (bootstrap comparisons)


def mcnemar_exact(a_only: int, b_only: int) -> float:
    """Two-sided exact McNemar p-value from the discordant pairs (A succeeded and B not,
    and the reverse): the binomial test of a_only out of a_only + b_only at 1/2."""
    from scipy import stats

    if a_only < 0 or b_only < 0:
        raise ValueError(f"discordant counts must be >= 0, got {a_only}, {b_only}")
    n = a_only + b_only
    if n == 0:
        return 1.0
    return float(min(1.0, 2.0 * stats.binom.cdf(min(a_only, b_only), n, 0.5)))


def mcnemar(a: Sequence[bool], b: Sequence[bool], key: str = "",
            resamples: int = 10_000) -> PairedResult:
    """Exact McNemar on paired binary outcomes; diff = share(A) - share(B) with the paired
    bootstrap interval of that difference (seeded from `key`)."""
    if len(a) != len(b):
        raise ValueError(f"paired samples differ in length: {len(a)} and {len(b)}")
    a_only = sum(1 for x, y in zip(a, b, strict=True) if x and not y)
    b_only = sum(1 for x, y in zip(a, b, strict=True) if y and not x)
    boot = paired_bootstrap([float(x) - float(y) for x, y in zip(a, b, strict=True)], key,
                            resamples)
    return PairedResult("mcnemar", len(a), boot.diff, boot.low, boot.high,
                        mcnemar_exact(a_only, b_only), a_only, b_only)


def seed_of(key: str) -> int:
    """A stable 64-bit seed from a text key (sha256), for reproducible resampling."""
    import hashlib

    return int.from_bytes(hashlib.sha256(key.encode("utf-8")).digest()[:8], "little")


def paired_bootstrap(diffs: Sequence[float], key: str, resamples: int = 10_000,
                     confidence: float = 0.95) -> PairedResult:
    """Mean of the paired differences with a percentile bootstrap interval (pairs
    resampled with replacement, `resamples` times, Generator seeded from `key`) and the
    two-sided bootstrap p-value 2 min(P*(mean <= 0), P*(mean >= 0)), each share counted
    as (k + 1) / (resamples + 1)."""

    d = np.asarray(diffs, dtype=float)
    n = len(d)
    if n == 0:
        return PairedResult("bootstrap", 0, NAN, NAN, NAN, NAN)
    mean = float(math.fsum(d) / n)
    if n == 1 or np.all(d == d[0]):
        p = 1.0 if d[0] == 0 else NAN
        return PairedResult("bootstrap", n, mean, mean, mean, p, check_p=p)
    rng = np.random.default_rng(seed_of(key))
    means = np.empty(resamples)
    batch = max(1, 2_000_000 // n)
    for start in range(0, resamples, batch):
        stop = min(resamples, start + batch)
        idx = rng.integers(0, n, size=(stop - start, n))
        means[start:stop] = d[idx].mean(axis=1)
    alpha = 1.0 - confidence
    low, high = np.quantile(means, [alpha / 2, 1 - alpha / 2])
    le = (int(np.sum(means <= 0.0)) + 1) / (resamples + 1)
    ge = (int(np.sum(means >= 0.0)) + 1) / (resamples + 1)
    p = min(1.0, 2.0 * min(le, ge))
    check = wilcoxon_p(d) if np.any(d != 0) else 1.0
    return PairedResult("bootstrap", n, mean, float(low), float(high), p, check_p=check)


PERMUTATION_MAX_N = 13  # scipy's wilcoxon (method "auto") runs an exact sign-flip test up to this


def wilcoxon_p(d: np.ndarray) -> float:
    """The two-sided p-value of `scipy.stats.wilcoxon(d)` (method "auto"). Where scipy
    would run its exact permutation test (ties or zeros among at most 13 differences:
    all 2^n sign flips, the signed-rank statistic of each computed one flip at a time),
    the same null distribution is enumerated in one array and compared the way
    `scipy.stats.permutation_test` compares it, giving the same value."""
    from scipy import stats

    nonzero = d[d != 0]
    magnitudes = np.abs(nonzero)
    ties = len(np.unique(magnitudes)) < len(magnitudes)
    if len(d) > PERMUTATION_MAX_N or not (ties or len(nonzero) < len(d)):
        return float(stats.wilcoxon(d).pvalue)
    ranks = stats.rankdata(magnitudes, method="average")
    observed = float(ranks[nonzero > 0].sum())
    # every sign pattern of the nonzero differences (a zero flipped is still zero: each
    # pattern stands for 2^zeros flips, which divides out of the shares)
    k = len(nonzero)
    signs = (np.arange(1 << k)[:, None] >> np.arange(k)[None, :]) & 1
    null = signs @ ranks
    gamma = abs(np.finfo(float).eps * 100 * observed)
    total = float(1 << k)
    less = np.count_nonzero(null <= observed + gamma) / total
    greater = np.count_nonzero(null >= observed - gamma) / total
    return float(np.clip(min(less, greater) * 2, 0.0, 1.0))


def holm(pvalues: Sequence[float]) -> list[float]:
    """Holm step-down adjusted p-values (same order as given; nan stays nan and does not
    count in the family size)."""
    known = sorted((p, i) for i, p in enumerate(pvalues) if not math.isnan(p))
    m = len(known)
    out = [NAN] * len(pvalues)
    running = 0.0
    for rank, (p, i) in enumerate(known):
        running = max(running, min(1.0, (m - rank) * p))
        out[i] = running
    return out
