"""The footprint's and camera's numeric shortcuts give numpy's answers bit for bit (numpy's
general functions are the reference): percentile, median, mean, covariance, the cross
product, the rectangle search's areas; the camera's pose memo and the classifier's per-type
predictions give the plain computation's answers."""

from __future__ import annotations

import numpy as np
import pytest

from domains.catalogue import load_catalogue
from sim import classify as cl
from sim import footprint as fpm
from sim.camera import camera_in_base, cross, plain_camera_in_base
from sim.footprint import covariance, mean, median, percentile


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


def test_mean_is_numpys():
    rng = np.random.default_rng(11)
    for n in (1, 2, 3, 7, 8, 9, 89, 300, 2000):
        for x in (rng.normal(2.9, 0.02, (n, 2)), rng.uniform(0, 255, (n, 3)).round()):
            for axis in (0, 1):
                assert mean(x, axis).tobytes() == x.mean(axis=axis).tobytes(), (n, axis)
            assert mean(x[:, :2], 0).tobytes() == x[:, :2].mean(axis=0).tobytes()


def _plain_area(xy: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """The rectangle search's areas as they were: one product per direction, np.ptp."""
    c, s = np.cos(angles), np.sin(angles)
    u = xy @ np.stack([c, s])
    v = xy @ np.stack([-s, c])
    return np.ptp(u, axis=0) * np.ptp(v, axis=0)


def test_rectangle_search_areas_are_one_product_per_direction():
    rng = np.random.default_rng(13)
    for n in (3, 4, 12, 89, 400, 3000):
        for _ in range(10):
            xy = rng.normal(0, 0.01, (n, 2)) * rng.uniform(0.2, 5, 2)
            xy -= xy.mean(axis=0)
            guess = rng.uniform(-np.pi, np.pi)
            for steps in (fpm._COARSE, fpm._FINE):
                angles = guess + steps
                assert fpm._area(xy, angles).tobytes() == _plain_area(xy, angles).tobytes()


def test_camera_pose_memo_is_the_forward_kinematics():
    rng = np.random.default_rng(17)
    qs = [tuple(rng.uniform(-2.5, 2.5, 5).tolist()) for _ in range(50)]
    qs += [(0.0, -0.0, 0.0, 0.0, 0.0), (-0.0, 0.0, 0.0, 0.0, 0.0)]
    for _ in range(3):  # computed, then remembered
        for q in qs:
            got = camera_in_base(q)
            assert got.tobytes() == plain_camera_in_base(q).tobytes(), q
            got[0, 0] = 99.0  # a caller's change does not reach the memo
            assert camera_in_base(q).tobytes() == plain_camera_in_base(q).tobytes()


def _plain_distance(fp, otype, cut):
    """`distance` as it was: every prediction from the type on every call."""
    sx, sy, sz = otype.size
    dl = cl._one_sided(fp.length, sx, cut) / (cl.SIGMA_LENGTH + cl.SIGMA_LENGTH_REL * sx)
    dw = cl._one_sided(fp.width, sy, cut) / cl.SIGMA_WIDTH
    dh = cl._one_sided(fp.height, sz, cut) / cl.SIGMA_HEIGHT
    dc = (np.asarray(fp.colour) - cl.COLOUR_GAIN * np.asarray(otype.rgba[:3])) / cl.SIGMA_COLOUR
    df = (fp.flat - cl.FLAT_SHARE[cl.top_kind(otype)]) / cl.SIGMA_FLAT
    return float(dl * dl + dw * dw + dh * dh + df * df + float(dc @ dc))


def test_distances_with_remembered_predictions_are_the_plain_ones():
    types = load_catalogue().appearances()
    rng = np.random.default_rng(19)
    for _ in range(200):
        fp = fpm.Footprint(0.0, 0.0, 0.0, *rng.uniform(0.005, 0.12, 3).tolist(), 0.1,
                           tuple(rng.uniform(0, 1, 3).tolist()), 0.003, 80, 1.2,
                           float(rng.uniform(0, 1)))
        for cut in (False, True):
            plain = [_plain_distance(fp, t, cut) for t in types]
            assert [cl.distance(fp, t, cut) for t in types] == plain
            assert cl.distances(fp, types, cut) == plain
            assert cl.distances(fp, types[::-1], cut) == plain[::-1]  # another list
