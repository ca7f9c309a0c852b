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

from domains.errors import SimError
from sim import ik
from sim.grasp import grasp_tcp_z, jaw_envelope, open_width

BAND_X = (0.30, 0.46)  # base-frame x band of object centres
APPROACH = 0.05  # m: a straight approach of this length along the tool axis must fit
BAND_Y = (-0.24, 0.24)
EDGE_MARGIN = 0.015
GAP = 0.015

TRIES = 400  # random draws per object before the deterministic scan
SCAN_STEP = 0.015
CONTAINER_BAND_X = (0.30, 0.70)
INSERT_MIN_PITCH = math.radians(150)
CONTAINER_BAND_Y = (-0.32, 0.32)


def corners(x: float, y: float, yaw: float, sx: float, sy: float) -> np.ndarray:
    """The four corners of an sx x sy rectangle centred at (x, y), its x axis at yaw."""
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


def _candidates(rng: np.random.Generator, band_x=BAND_X, band_y=BAND_Y):
    """Random (bx, by, byaw) draws, then a deterministic scan of the band, nearest first."""
    for _ in range(TRIES):
        # Long axis pointing away (the jaw closes across the arm's plane) or across.
        byaw = rng.uniform(-0.35, 0.35) + (math.pi / 2 if rng.random() < 0.5 else 0.0)
        yield rng.uniform(*band_x), rng.uniform(*band_y), byaw
    xs = np.arange(band_x[0], band_x[1] + 1e-9, SCAN_STEP)
    ys = sorted(np.arange(band_y[0], band_y[1] + 1e-9, SCAN_STEP), key=abs)
    for bx in xs:
        for by in ys:
            for byaw in (0.0, math.pi / 2, 0.3, -0.3, math.pi / 2 + 0.3, math.pi / 2 - 0.3):
                yield float(bx), float(by), byaw


def _insertable(bx: float, by: float, top: float, byaw: float) -> bool:
    """A peg can be lowered into a container's centre from nearly above (pitch >= 150 deg)."""
    pitches = np.arange(math.pi, INSERT_MIN_PITCH - 1e-9, -ik.PITCH_STEP)
    return any(ik.solve(bx, by, top + 0.05, byaw, float(p), top).ok for p in pitches)


def footprint(x: float, y: float, yaw: float, otype) -> np.ndarray:
    """The area an object of `otype` at (x, y, yaw) keeps clear of others: GAP all round,
    and room for the open fingers beside a graspable object."""
    sx, sy, _ = otype.size
    width = sy if otype.container else jaw_envelope(sy)
    return corners(x, y, yaw, sx + GAP, width + GAP)


def _fits(place, t, bx: float, by: float, byaw: float, taken: list[np.ndarray],
          reach_container: bool = True):
    """(world pose, padded footprint) if an object of type t fits at this base-frame pose."""
    table = place.table
    c, s = math.cos(place.theta), math.sin(place.theta)
    sx, sy, sz = t.size
    z = table.height + sz / 2
    wx, wy = place.x + c * bx - s * by, place.y + s * bx + c * by
    wyaw = math.atan2(math.sin(place.theta + byaw), math.cos(place.theta + byaw))
    if not _inside(table, corners(wx, wy, wyaw, sx, sy), EDGE_MARGIN):
        return None
    pts = footprint(wx, wy, wyaw, t)
    if any(_overlap(pts, q) for q in taken):
        return None
    if not t.container:
        tz = grasp_tcp_z(z, sz, table.height)
        pre, at = ik.solve_approach(bx, by, tz, byaw, APPROACH, table.height, open_width(sy))
        if not (pre.ok and at.ok):
            return None
    elif reach_container and not _insertable(bx, by, table.height + sz, byaw):
        return None
    return (wx, wy, z, wyaw), pts


def table_poses(place, types: list, rng: np.random.Generator,
                taken: list[np.ndarray] | None = None) -> list[tuple[float, float, float, float]]:
    """World (x, y, z, yaw) of each object of `types` (ObjectType list) on the place's table."""
    if place.table is None:
        raise SimError(f"place {place.name!r} has no table to put objects on")
    taken = list(taken or [])
    # Graspable objects first (they need the reachable band), larger first; then
    # containers anywhere deeper on the table, their centre in reach if possible.
    order = sorted(range(len(types)), key=lambda i: (types[i].container,
                                                     -types[i].size[0] * types[i].size[1]))
    out: dict[int, tuple[float, float, float, float]] = {}
    for i in order:
        t = types[i]
        tries = [(BAND_X, BAND_Y, True)]
        if t.container:
            tries = [(CONTAINER_BAND_X, CONTAINER_BAND_Y, True),
                     (CONTAINER_BAND_X, CONTAINER_BAND_Y, False)]
        fit = None
        for band_x, band_y, reach in tries:
            for bx, by, byaw in _candidates(rng, band_x, band_y):
                fit = _fits(place, t, bx, by, byaw, taken, reach)
                if fit is not None:
                    break
            if fit is not None:
                break
        if fit is not None:
            out[i] = fit[0]
            taken.append(fit[1])
        else:
            raise SimError(f"cannot place {len(types)} objects ({', '.join(x.name for x in types)})"
                           f" within reach on the table of {place.name}")
    return [out[i] for i in range(len(types))]
