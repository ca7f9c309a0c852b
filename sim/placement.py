"""Seeded initial object poses on a service-area table, inside the arm's reach from its nav pose.

Poses are drawn in the place's navigation frame (the robot standing at the nav
pose): a band in front of the base, long axes across the robot so that a
top-down grasp is reachable, footprints inside the table (with a margin) and
not overlapping each other (oriented-rectangle test). Each pose is checked with
the analytic IK before it is accepted.
"""

from __future__ import annotations

import math

import numpy as np

from agent.errors import SimError
from sim import ik
from sim.grasp import grasp_tcp_z

BAND_X = (0.30, 0.52)  # base-frame x band of object centres
BAND_Y = (-0.24, 0.24)
EDGE_MARGIN = 0.015
GAP = 0.015
TRIES = 4000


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


def table_poses(place, types: list, rng: np.random.Generator,
                taken: list[np.ndarray] | None = None) -> list[tuple[float, float, float, float]]:
    """World (x, y, z, yaw) of each object of `types` (ObjectType list) on the place's table."""
    table = place.table
    if table is None:
        raise SimError(f"place {place.name!r} has no table to put objects on")
    taken = list(taken or [])
    c, s = math.cos(place.theta), math.sin(place.theta)
    order = sorted(range(len(types)), key=lambda i: -types[i].size[0] * types[i].size[1])
    out: dict[int, tuple[float, float, float, float]] = {}
    for i in order:
        t = types[i]
        sx, sy, sz = t.size
        z = table.height + sz / 2
        for _ in range(TRIES):
            bx, by = rng.uniform(*BAND_X), rng.uniform(*BAND_Y)
            byaw = math.pi / 2 + rng.uniform(-0.35, 0.35)
            wx, wy = place.x + c * bx - s * by, place.y + s * bx + c * by
            wyaw = math.atan2(math.sin(place.theta + byaw), math.cos(place.theta + byaw))
            pts = _corners(wx, wy, wyaw, sx + GAP, sy + GAP)
            if not _inside(table, _corners(wx, wy, wyaw, sx, sy), EDGE_MARGIN):
                continue
            if any(_overlap(pts, q) for q in taken):
                continue
            if not t.container:
                tz = grasp_tcp_z(z, sz, table.height)
                if not ik.solve(bx, by, tz, byaw, min_z=table.height).ok:
                    continue
            taken.append(pts)
            out[i] = (wx, wy, z, wyaw)
            break
        else:
            raise SimError(f"cannot place {len(types)} objects ({', '.join(x.name for x in types)})"
                           f" within reach on the table of {place.name}")
    return [out[i] for i in range(len(types))]
