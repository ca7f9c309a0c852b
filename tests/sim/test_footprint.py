"""The footprint's and camera's numeric shortcuts give numpy's answers bit for bit (numpy's
general functions are the reference): percentile, median, covariance, the cross product."""

from __future__ import annotations

import numpy as np
import pytest

from sim.camera import cross
from sim.footprint import covariance, median, percentile


@pytest.mark.parametrize("dtype", [np.float64, np.float32])
def test_percentile_and_median_are_numpys(dtype):
    rng = np.random.default_rng(5)
    for n in [*range(1, 40), 89, 100, 257, 1000, 4097]:
        for x in (rng.normal(0.3, 0.05, n), rng.integers(0, 7, n) * 0.01,  # with ties
                  np.full(n, 0.1), rng.uniform(0, 255, n)):
            x = x.astype(dtype)
            for q in (95.0, 75.0, 50.0, 0.0, 100.0, 12.5):
                want = float(np.percentile(x, q))
                assert percentile(x.copy(), q) == want, (n, q, dtype)
            assert median(x.copy()) == float(np.median(x)), (n, dtype)


def test_percentile_leaves_its_input_alone():
    x = np.array([3.0, 1.0, 2.0, 5.0, 4.0])
    percentile(x, 75.0)
    median(x)
    assert x.tolist() == [3.0, 1.0, 2.0, 5.0, 4.0]


def test_cross_is_numpys():
    rng = np.random.default_rng(7)
    for _ in range(2000):
        a, b = rng.normal(size=3), rng.normal(size=3) * rng.uniform(1e-3, 1e3)
        assert cross(a, b).tobytes() == np.cross(a, b).tobytes()


def test_covariance_is_numpys():
    rng = np.random.default_rng(9)
    for n in (3, 4, 5, 17, 89, 300, 2000):
        for _ in range(20):
            xy = rng.normal(2.9, 0.02, (n, 2)) * rng.uniform(0.1, 10, 2)
            rel = xy - xy.mean(axis=0)
            assert covariance(rel).tobytes() == np.cov(rel.T).tobytes(), n
