"""Seeded initial object poses on a service-area table, inside the arm's reach from its nav pose.

Poses are drawn in the place's navigation frame (the robot standing at the nav
pose): a band in front of the base, long axes pointing away from the robot or
across it (+-20 degrees), footprints (with room for the open fingers) inside
the table (with a margin) and not overlapping each other (oriented rectangles).
Each pose is checked with the analytic IK (grasp pose and a straight 8 cm approach)
before it is accepted.
"""

from __future__ import annotations

import math

import numpy as np

from agent.errors import SimError
from sim import ik
from sim.grasp import grasp_tcp_z, jaw_envelope, open_width

BAND_X = (0.30, 0.46)  # base-frame x band of object centres
APPROACH = 0.05  # m: a straight approach of this length along the tool axis must fit
BAND_Y = (-0.24, 0.24)
EDGE_MARGIN = 0.015
GAP = 0.015

TRIES = 400  # random draws per object before the deterministic scan
SCAN_STEP = 0.015


def _corners(x: float, y: float, yaw: float, sx: float, sy: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    pts = [(u, v) for u, v in ((sx / 2, sy / 2), (-sx / 2, sy / 2), (-sx / 2, -sy / 2),
                               (sx / 2, -sy / 2))]
    return np.array([(x + c * u - s * v, y + s * u + c * v) for u, v in pts])


def _overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Separating-axis test of two convex quadrilaterals."""
    for poly in (a, b):
        for i in range(4):
            edge = poly[(i + 1) % 4] - poly[i]
            axis = np.array([-edge[1], edge[0]])
            pa, pb = a @ axis, b @ axis
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def _inside(table, pts: np.ndarray, margin: float) -> bool:
    c, s = math.cos(table.yaw), math.sin(table.yaw)
    for x, y in pts:
        u = c * (x - table.x) + s * (y - table.y)
        v = -s * (x - table.x) + c * (y - table.y)
        if abs(u) > table.size_x / 2 - margin or abs(v) > table.size_y / 2 - margin:
            return False
    return True


def _candidates(rng: np.random.Generator):
    """Random (bx, by, byaw) draws, then a deterministic scan of the band, nearest first."""
    for _ in range(TRIES):
        # Long axis pointing away (the jaw closes across the arm's plane) or across.
        byaw = rng.uniform(-0.35, 0.35) + (math.pi / 2 if rng.random() < 0.5 else 0.0)
        yield rng.uniform(*BAND_X), rng.uniform(*BAND_Y), byaw
    xs = np.arange(BAND_X[0], BAND_X[1] + 1e-9, SCAN_STEP)
    ys = sorted(np.arange(BAND_Y[0], BAND_Y[1] + 1e-9, SCAN_STEP), key=abs)
    for bx in xs:
        for by in ys:
            for byaw in (0.0, math.pi / 2, 0.3, -0.3, math.pi / 2 + 0.3, math.pi / 2 - 0.3):
                yield float(bx), float(by), byaw


def _fits(place, t, bx: float, by: float, byaw: float, taken: list[np.ndarray]):
    """(world pose, padded footprint) if an object of type t fits at this base-frame pose."""
    table = place.table
    c, s = math.cos(place.theta), math.sin(place.theta)
    sx, sy, sz = t.size
    z = table.height + sz / 2
    wx, wy = place.x + c * bx - s * by, place.y + s * bx + c * by
    wyaw = math.atan2(math.sin(place.theta + byaw), math.cos(place.theta + byaw))
    if not _inside(table, _corners(wx, wy, wyaw, sx, sy), EDGE_MARGIN):
        return None
    # Keep room for the open fingers beside a graspable object.
    width = sy if t.container else jaw_envelope(sy)
    pts = _corners(wx, wy, wyaw, sx + GAP, width + GAP)
    if any(_overlap(pts, q) for q in taken):
        return None
    if not t.container:
        tz = grasp_tcp_z(z, sz, table.height)
        pre, at = ik.solve_approach(bx, by, tz, byaw, APPROACH, table.height, open_width(sy))
        if not (pre.ok and at.ok):
            return None
    return (wx, wy, z, wyaw), pts


def table_poses(place, types: list, rng: np.random.Generator,
                taken: list[np.ndarray] | None = None) -> list[tuple[float, float, float, float]]:
    """World (x, y, z, yaw) of each object of `types` (ObjectType list) on the place's table."""
    if place.table is None:
        raise SimError(f"place {place.name!r} has no table to put objects on")
    taken = list(taken or [])
    order = sorted(range(len(types)), key=lambda i: -types[i].size[0] * types[i].size[1])
    out: dict[int, tuple[float, float, float, float]] = {}
    for i in order:
        for bx, by, byaw in _candidates(rng):
            fit = _fits(place, types[i], bx, by, byaw, taken)
            if fit is not None:
                out[i] = fit[0]
                taken.append(fit[1])
                break
        else:
            raise SimError(f"cannot place {len(types)} objects ({', '.join(x.name for x in types)})"
                           f" within reach on the table of {place.name}")
    return [out[i] for i in range(len(types))]
