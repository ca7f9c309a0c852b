"""Measure one object from its back-projected depth points: support, footprint, height, colour.

The points of an object's segmentation mask (world frame) are projected onto
the table plane. The footprint's yaw is the principal axis of those points
(the long axis, modulo pi), its extents and centre are the span of the points
along that axis and across it, widened by one pixel's footprint (pixel centres
lie up to half a pixel inside the object's outline on each side). The support
height is the median height of the background pixels around the mask (the
table, the floor or the platform plate the object stands on); the object's
height is its top (a high percentile of the points) above that. The colour is
the mean RGB of the upper part of the object (its top faces: side faces are
shaded differently).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

TOP_PERCENTILE = 95.0  # the object's top: this percentile of its points' heights
BRIGHT_PERCENTILE = 75.0  # colour: the mean of the pixels at least this bright (lit faces)
FLAT_TOL_M = 0.001
SUPPORT_BELOW_M = 0.03  # background points this far below the object's lowest point count
SUPPORT_ABOVE_M = 0.005  # ... and up to this far above it


@dataclass(frozen=True)
class Footprint:
    """What the points of one object measure (metres, radians, colour 0..1)."""

    x: float  # footprint centre (world)
    y: float
    yaw: float  # long axis, in (-pi/2, pi/2]
    length: float  # extent along the long axis
    width: float  # extent across it
    height: float  # top above the support
    support_z: float
    colour: tuple[float, float, float]
    pixel_m: float  # footprint of one pixel at the object's distance
    points: int
    elongation: float  # ratio of the principal spreads (1 for a round footprint)
    flat: float  # share of the points within FLAT_TOL_M of the top (a flat top face: high)


def percentile(x: np.ndarray, q: float) -> float:
    """`np.percentile(x, q)` of a 1-d array (its default linear interpolation), bit for bit,
    without its general machinery (a partition around the two neighbours, numpy's own
    interpolation formula in float64; other dtypes go to numpy)."""
    if x.dtype != np.float64:
        return float(np.percentile(x, q))
    n = x.size
    virtual = (n - 1) * (q / 100)
    if virtual >= n - 1:
        return float(x.max())
    lo = math.floor(virtual)
    part = np.partition(x, (lo, lo + 1))
    a, b = float(part[lo]), float(part[lo + 1])
    t = virtual - lo
    return b - (b - a) * (1 - t) if t >= 0.5 else a + (b - a) * t


def median(x: np.ndarray) -> float:
    """`np.median(x)` of a 1-d array, bit for bit (the middle element, or numpy's mean of the
    two middle ones in the array's own dtype), without its general machinery."""
    half = x.size // 2
    if x.size % 2:
        return float(np.partition(x, half)[half])
    return float(np.mean(np.partition(x, (half - 1, half))[half - 1:half + 1]))


def mean(x: np.ndarray, axis: int) -> np.ndarray:
    """`x.mean(axis)` of a float64 array, bit for bit (numpy's own steps: `np.add.reduce`,
    then a true division by the count), without its general machinery."""
    out = np.add.reduce(x, axis=axis)
    out /= x.shape[axis]
    return out


def covariance(rel: np.ndarray) -> np.ndarray:
    """`np.cov(rel.T)` of (n, 2) points, bit for bit (numpy's own steps: centre on the
    mean, the product with the transpose, times 1 / (n - 1)) without its general
    machinery."""
    x = np.array(rel.T, dtype=float)
    x -= mean(x, 1)[:, None]
    c = np.dot(x, x.T.conj())
    c *= np.true_divide(1, x.shape[1] - 1)
    return c


def support_height(obj_z: np.ndarray, background_z: np.ndarray) -> float:
    """Height of the surface an object stands on: the median of the background points around
    it that lie near its lowest point; the lowest point itself if there are none."""
    low = float(obj_z.min())
    near = background_z[(background_z >= low - SUPPORT_BELOW_M)
                        & (background_z <= low + SUPPORT_ABOVE_M)]
    return median(near) if near.size else low


_COARSE = np.radians(np.arange(-45.0, 45.0, 1.0))  # the search's steps around the guess
_FINE = np.radians(np.arange(-1.0, 1.01, 0.1))


def _area(xy: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Area of the rectangle around the points with its sides along each of `angles`: the
    points' spans along (cos, sin) and (-sin, cos), both directions of every angle in one
    product (the same sums of products per point as one product per direction)."""
    c, s = np.cos(angles), np.sin(angles)
    n = len(angles)
    axes = np.empty((2, 2 * n))
    axes[0, :n], axes[1, :n], axes[0, n:], axes[1, n:] = c, s, -s, c
    uv = xy @ axes
    span = uv.max(axis=0) - uv.min(axis=0)  # np.ptp
    return span[:n] * span[n:]


def _min_area_yaw(xy: np.ndarray, guess: float) -> float:
    """Yaw of the long side of the smallest rectangle around the points (searched over 90
    degrees in 1-degree steps, then refined to 0.1 degree); `guess` breaks near-ties."""
    coarse = guess + _COARSE
    best = float(coarse[int(np.argmin(_area(xy, coarse)))])
    fine = best + _FINE
    return float(fine[int(np.argmin(_area(xy, fine)))])


def _half_turn(yaw: float) -> float:
    """The same axis, as an angle in (-pi/2, pi/2]."""
    yaw = math.atan2(math.sin(yaw), math.cos(yaw))
    if yaw > math.pi / 2:
        yaw -= math.pi
    elif yaw <= -math.pi / 2:
        yaw += math.pi
    return yaw


def measure(points: np.ndarray, rgb: np.ndarray, support_z: float,
            pixel_m: float) -> Footprint:
    """The footprint of one object's points (n, 3) with their colours (n, 3, 0..255)."""
    xy = points[:, :2]
    centre = mean(xy, 0)
    rel = xy - centre
    cov = covariance(rel) if len(xy) > 2 else np.eye(2) * 1e-9
    vals, vecs = np.linalg.eigh(cov)
    pca = math.atan2(vecs[1, 1], vecs[0, 1])
    yaw = _min_area_yaw(rel, pca)
    c, s = math.cos(yaw), math.sin(yaw)
    u = rel @ np.array([c, s])
    v = rel @ np.array([-s, c])
    if float(v.max()) - float(v.min()) > float(u.max()) - float(u.min()):
        yaw += math.pi / 2  # the long side is across: turn a quarter
    yaw = _half_turn(yaw)
    c, s = math.cos(yaw), math.sin(yaw)
    u = rel @ np.array([c, s])
    v = rel @ np.array([-s, c])
    u0, u1, v0, v1 = float(u.min()), float(u.max()), float(v.min()), float(v.max())
    cu, cv = (u0 + u1) / 2, (v0 + v1) / 2
    top = percentile(points[:, 2], TOP_PERCENTILE)
    height = max(top - support_z, 0.0)
    flat = int(np.count_nonzero(points[:, 2] >= top - FLAT_TOL_M)) / len(points)  # np.mean
    bright = mean(rgb, 1)
    lit = bright >= percentile(bright, BRIGHT_PERCENTILE)
    colour = mean(rgb[lit], 0) / 255.0
    spread = math.sqrt(max(vals[1], 0.0) / max(vals[0], 1e-12))
    return Footprint(
        x=float(centre[0] + c * cu - s * cv), y=float(centre[1] + s * cu + c * cv), yaw=yaw,
        length=u1 - u0, width=v1 - v0, height=height,
        support_z=support_z, colour=(float(colour[0]), float(colour[1]), float(colour[2])),
        pixel_m=pixel_m, points=len(points), elongation=spread, flat=flat)
