"""Base controller: follow a grid path with velocity control, then fine-align to the goal pose.

`command_goto(x, y, theta)` plans with `domains.navgraph.grid_path` over the
arena's inflated occupancy grid (the grid the planner's navigation costs use),
then each `update(dt)` computes a world-frame velocity: towards a look-ahead
waypoint at up to `BASE_NAV_SPEED`, slowing for the goal, heading along the
direction of travel and turning to the goal heading on the last stretch; at the
end a proportional fine alignment. Velocities and accelerations are bounded.
Dynamic mode drives the virtual x / y / yaw joints with velocity motors of
bounded force; kinematic mode integrates the pose, resets the joints and checks
the footprint against walls, tables and obstacles at every update of the law: a
drive's law at 20 Hz (`TRACK_STEPS`), shifts and velocity moves every step.
A drive that starts too close to the arena backs off before it turns;
`command_shift` moves the base a short straight offset exactly (pick's shuffles).
"""

from __future__ import annotations

import itertools
import math
from collections import OrderedDict
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np
import pybullet as p
from scipy.ndimage import distance_transform_edt

from domains.arena import box_window
from domains.errors import SimError
from domains.navgraph import grid_path, station_trees
from sim import model as m
from sim.angles import wrap
from sim.control import DONE, FAILED, IDLE, RUNNING, Control
from sim.headings import plan_headings, resample

POS_TOL = 0.01  # m, fine alignment done within this
YAW_TOL = 0.02  # rad
WAYPOINT_TOL = 0.02  # m: a path sample is passed within this (no corner cutting)
PRE_GOAL = 0.15  # m: the last leg enters the goal straight along its heading
STOP_SPEED = 0.03  # m/s allowed at a turn point (the base then turns in place)
TURN_GATE = 0.12  # rad: translation fades out as the heading error grows to this
TURN_IN = 0.6  # m of remaining path over which the heading turns to the goal heading
ACCEL = 1.0  # m/s^2
YAW_ACCEL = 2.0  # rad/s^2
ALIGN_SPEED = 0.10  # m/s cap during fine alignment
SHIFT_SPEED = 0.08  # m/s cap of a short straight shift (`command_shift`)
SHIFT_TOL = 0.001  # m: a shift is done this close to its target
SHIFT_SLACK_S = 2.0  # s a shift may take beyond twice its nominal time
BLOCK_RANGE = 0.30  # m: laser return closer than this in the direction of travel
BLOCK_SCAN_RANGE = 0.9  # m: the blocked check casts short rays (every 2nd of 181)
MAP_MATCH = 0.06  # m: laser returns this close to a mapped wall or table are the map
BLOCK_WAIT = 1.0  # s blocked before the command fails
LASER_PERIOD = 12  # steps between laser checks (20 Hz)
HEADING_PERIOD = 6  # steps between heading decisions
FOOTPRINT_MARGIN = 0.012  # m kept between the collision box and the arena (grid check)
PERIMETER_STEP = 0.015  # m between the footprint's perimeter test points
PERIMETER_GROUP = 16  # `Footprint.free_table` tests the perimeter points it must in groups of 16
TURN_POINT_TOL = 0.004  # m: reach a point where the heading changes this closely
ESCAPE_MAX_M = 0.20  # m: a drive that starts too close to the arena backs off at most this far
ESCAPE_STEP_M = 0.01  # m between the back-off distances tried
ESCAPE_DIRECTIONS = 16  # directions tried, straight back first, then alternating either side
ESCAPE_TRIES = 60  # free back-off points tried (a grid path and a heading schedule each)
TRACK_STEPS = 12  # kinematic mode: a drive's control law runs every 12th step (20 Hz)
TRACK_CHECK_M = 0.02  # kinematic tracks: the footprint is tested this often along the way ...
TRACK_CHECK_RAD = 0.05  # ... and this often while turning
# Tracks hand over to the stepped law (laser on) this close to an obstacle or a floor object:
# the blocked scan's reach (laser offset + BLOCK_SCAN_RANGE) + BLOCK_RANGE + an object's size.
NEAR_UNMAPPED_M = 0.30 + BLOCK_SCAN_RANGE + BLOCK_RANGE + 0.30
_ZERO = (0.0, 0.0, 0.0)
CLEAR_SLACK = 0.10  # m added to the footprint's reach before a pose is sure to be free
OBSTACLE_REACH = 0.25  # m: at least an obstacle's half diagonal (sim.scene.spawn_obstacle)
_hypot = np.hypot  # C hypot on floats: the same values the array version gave


def _clip(value: float, limit: float) -> float:
    """`value` clipped to [-limit, limit] (np.clip's result on floats)."""
    return min(max(value, -limit), limit)



def grid_cells(grid, wx: np.ndarray, wy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For world coordinates (any shape): (inside the grid, occupied) per point; points
    outside the grid read the nearest border cell's occupancy."""
    cols = np.floor((wx - grid.origin[0]) / grid.resolution).astype(int)
    rows = np.floor((wy - grid.origin[1]) / grid.resolution).astype(int)
    rows_n, cols_n = grid.shape
    inside = (rows >= 0) & (rows < rows_n) & (cols >= 0) & (cols < cols_n)
    occ = grid.occupied[np.clip(rows, 0, rows_n - 1), np.clip(cols, 0, cols_n - 1)]
    return inside, occ

class Footprint:
    """The base rectangle tested against the arena's occupancy grid (2-D, cheap)."""

    def __init__(self, arena, margin: float = FOOTPRINT_MARGIN) -> None:
        self.grid = arena.occupancy(margin)
        lx, ly = m.BASE_COLLISION[0] / 2, m.BASE_COLLISION[1] / 2
        nu = math.ceil(2 * lx / PERIMETER_STEP) + 1
        nv = math.ceil(2 * ly / PERIMETER_STEP) + 1
        us = np.linspace(-lx, lx, nu)
        vs = np.linspace(-ly, ly, nv)
        self.pts = np.concatenate([
            np.stack([us, np.full(nu, ly)], 1), np.stack([us, np.full(nu, -ly)], 1),
            np.stack([np.full(nv, lx), vs], 1), np.stack([np.full(nv, -lx), vs], 1)])
        key = (_arena_key(arena), round(float(margin), 6))
        if key not in self._maps:
            self._maps[key] = self._make_maps()
        self._clearance, self._reach, self._by_reach, self._point_reach, self._free_bordered \
            = self._maps[key]

    # the clearance tables of a footprint, made once per arena and margin (`_make_maps`)
    _maps: ClassVar[dict[tuple, tuple]] = {}

    def _make_maps(self) -> tuple:
        occ = np.pad(self.grid.occupied, 1, constant_values=True)
        clearance = distance_transform_edt(~occ)[1:-1, 1:-1] * self.grid.resolution
        reach = float(np.hypot(*np.abs(self.pts).max(axis=0))) + 1.5 * self.grid.resolution \
            + 1e-6
        # perimeter points farthest from the centre first; each clear where the
        # clearance exceeds its own reach (its distance + 1.5 cells)
        r = np.hypot(self.pts[:, 0], self.pts[:, 1])
        order = np.argsort(-r, kind="stable")
        point_reach = r[order] + 1.5 * self.grid.resolution + 1e-6
        # free cells with a row and a column of border cells after the last (not free):
        # flat index row * (cols + 1) + col reads a border cell for row or col -1 or n
        free_bordered = np.pad(~self.grid.occupied, ((0, 1), (0, 1)),
                               constant_values=False).ravel()
        return clearance, reach, self.pts[order], point_reach, free_bordered

    def free(self, x: float, y: float, th: float) -> bool:
        """Whether the footprint at (x, y, th) lies in free cells."""
        c, s = math.cos(th), math.sin(th)
        wx = x + c * self.pts[:, 0] - s * self.pts[:, 1]
        wy = y + s * self.pts[:, 0] + c * self.pts[:, 1]
        g = self.grid
        cols = np.floor((wx - g.origin[0]) / g.resolution).astype(int)
        rows = np.floor((wy - g.origin[1]) / g.resolution).astype(int)
        rows_n, cols_n = g.shape
        inside = (rows >= 0) & (rows < rows_n) & (cols >= 0) & (cols < cols_n)
        if not inside.all():
            return False
        return not bool(g.occupied[rows, cols].any())

    def free_table(self, points, headings) -> np.ndarray:
        """free[i, j]: the footprint at points[i] with headings[j] lies in free cells.

        A perimeter point at distance r from the base centre lies in a free cell at every
        heading when the centre's cell is farther than r plus 1.5 cells from every occupied
        cell (and the grid's edge): the cell holding the point has its centre within
        r + sqrt(2) cells of the centre's cell centre. So a point clear by the base's half
        diagonal is free at every heading, and at the others only the perimeter points not
        cleared so are tested (`_free_table`), with the answer the full test gives.
        """
        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        hs = np.asarray(headings, dtype=float)
        out = np.ones((len(pts), len(hs)), dtype=bool)
        clearance = self._clearance_at(pts)
        near = ~(clearance > self._reach)
        if near.any():
            out[near] = self._free_table(pts[near], hs, clearance[near])
        return out

    def _clearance_at(self, pts: np.ndarray) -> np.ndarray:
        """Per point: its cell's distance (m) to the nearest occupied cell or the grid's
        edge (0 off the grid)."""
        g = self.grid
        cols = np.floor((pts[:, 0] - g.origin[0]) / g.resolution).astype(int)
        rows = np.floor((pts[:, 1] - g.origin[1]) / g.resolution).astype(int)
        rows_n, cols_n = g.shape
        inside = (rows >= 0) & (rows < rows_n) & (cols >= 0) & (cols < cols_n)
        clearance = np.zeros(len(pts))
        clearance[inside] = self._clearance[rows[inside], cols[inside]]
        return clearance

    def _free_table(self, pts: np.ndarray, hs: np.ndarray, clearance: np.ndarray) -> np.ndarray:
        """`free_table` of points near the arena: per point, its perimeter points that its
        clearance does not clear (a prefix of `_by_reach`), in groups of PERIMETER_GROUP."""
        # needed[i]: how many of the farthest perimeter points point i must test
        needed = np.searchsorted(-self._point_reach, -clearance, side="right")
        needed = np.minimum(-(-needed // PERIMETER_GROUP) * PERIMETER_GROUP, len(self._by_reach))
        out = np.ones((len(pts), len(hs)), dtype=bool)
        c, s = np.cos(hs)[None, :, None], np.sin(hs)[None, :, None]
        for k in np.unique(needed):
            if k == 0:
                continue
            sel = needed == k
            u, v = self._by_reach[:k, 0][None, None, :], self._by_reach[:k, 1][None, None, :]
            out[sel] = self._cells_free(pts[sel], c * u, s * v, s * u, c * v)
        return out

    def _cells_free(self, pts: np.ndarray, cu: np.ndarray, sv: np.ndarray, su: np.ndarray,
                    cv: np.ndarray) -> np.ndarray:
        """free[i, j]: every offset point (x + cu - sv, y + su + cv) of heading j lies in a
        free cell of the grid (what `grid_cells` says: inside and not occupied)."""
        g = self.grid
        rows_n, cols_n = g.shape
        # in place, the float operations of `grid_cells` in its order
        wx = pts[:, 0][:, None, None] + cu
        wx -= sv
        wx -= g.origin[0]
        wx /= g.resolution
        np.floor(wx, out=wx)
        np.clip(wx, -1, cols_n, out=wx)  # off the grid: a cell of the border (not free)
        wy = pts[:, 1][:, None, None] + su
        wy += cv
        wy -= g.origin[1]
        wy /= g.resolution
        np.floor(wy, out=wy)
        np.clip(wy, -1, rows_n, out=wy)
        flat = wy.astype(np.intp)
        flat *= cols_n + 1
        flat += wx.astype(np.intp)
        return self._free_bordered[flat].all(axis=2)

    def escapes(self, x: float, y: float, th: float) -> Iterator[tuple[float, float]]:
        """Points reached by a straight move from (x, y) at heading th where the footprint
        is free: straight back first, then directions turning away from it on either side
        in turn (ESCAPE_DIRECTIONS in all), each nearest first (every ESCAPE_STEP_M up to
        ESCAPE_MAX_M)."""
        half = ESCAPE_DIRECTIONS // 2
        turns = [0, *itertools.chain.from_iterable((k, -k) for k in range(1, half)), half]
        for k in turns:
            a = th + math.pi + 2 * math.pi * k / ESCAPE_DIRECTIONS
            for i in range(1, round(ESCAPE_MAX_M / ESCAPE_STEP_M) + 1):
                d = i * ESCAPE_STEP_M
                ex, ey = x + d * math.cos(a), y + d * math.sin(a)
                if self.free(ex, ey, th):
                    yield ex, ey

    def sweep_free(self, x: float, y: float, th: float, to: float) -> bool:
        """Whether turning in place from th to `to` keeps the footprint free."""
        delta = wrap(to - th)
        n = max(1, int(abs(delta) / math.radians(10)) + 1)
        return all(self.free(x, y, th + delta * k / n) for k in range(n + 1))


ROUTE_MEMO = 96  # kinematic routes kept per process (see `BaseController.command_goto`)


@dataclass(eq=False)
class _Route:
    """A command's path, heading schedule (`BaseController._schedule`) and law run ahead."""

    path: tuple[tuple[float, float], ...]
    samples: list = field(default_factory=list)
    headings: list = field(default_factory=list)
    turns: list = field(default_factory=list)
    rest: list = field(default_factory=list)
    to_stop: list = field(default_factory=list)
    heading_plan_ok: bool = False
    length: float = 0.0
    law: tuple[list[tuple], list[float]] | None = None
    collisions: dict = field(default_factory=dict)  # `BaseController._clear_rows`' memo


_ROUTES: OrderedDict[tuple, _Route] = OrderedDict()


def _arena_key(arena) -> tuple:
    """What a route and the clearance depend on in an arena: its boxes, bounds, grid."""
    return tuple(arena.boxes()), tuple(arena.bounds), arena.resolution, arena.robot


class Clearance:
    """Distances from the arena's walls and tables, for skipping collision tests.

    `clear(x, y)`: the base footprint centred at (x, y) is, at every heading, farther
    than CLEAR_SLACK from every wall and table box (2-D, so any height): the distance
    at the nearest cell centre (exact point-to-box distance, computed once per arena),
    less half a cell diagonal (distance changes at most as fast as the point moves),
    exceeds the footprint's half diagonal plus the slack."""

    _cache: ClassVar[dict[tuple, Clearance]] = {}

    def __init__(self, boxes: tuple, bounds: tuple, resolution: float) -> None:
        x0, y0, x1, y1 = bounds
        self.origin, self.res = (x0, y0), resolution
        cols = math.ceil((x1 - x0) / resolution)
        rows = math.ceil((y1 - y0) / resolution)
        gx, gy = np.meshgrid(x0 + (np.arange(cols) + 0.5) * resolution,
                             y0 + (np.arange(rows) + 0.5) * resolution)
        dist = np.full((rows, cols), np.inf)
        self.reach = math.hypot(m.BASE_COLLISION[0] / 2, m.BASE_COLLISION[1] / 2) + CLEAR_SLACK
        threshold = self.reach + resolution * math.sqrt(0.5)
        for cx, cy, sx, sy, yaw in boxes:
            # farther cells stay clear of this box whatever their distance (`box_window`)
            win = box_window(self.origin, resolution, (rows, cols), (cx, cy, sx, sy, yaw),
                             threshold)
            c, s = math.cos(yaw), math.sin(yaw)
            dist[win] = np.minimum(dist[win], box_distance(gx[win], gy[win], cx, cy, sx, sy,
                                                           c, s))
        self._free = (dist - resolution * math.sqrt(0.5) > self.reach).tolist()
        self._shape = (rows, cols)
        self._boxes = [(cx, cy, sx / 2.0, sy / 2.0, math.cos(yaw), math.sin(yaw))
                       for cx, cy, sx, sy, yaw in boxes]
        self._box_arrays = np.array(boxes, dtype=float).reshape(-1, 5)
        self._near_boxes: dict[tuple[int, int], list[tuple]] = {}

    @classmethod
    def of(cls, arena) -> Clearance:
        """The table of an arena (cached by its boxes)."""
        key = _arena_key(arena)
        if key not in cls._cache:
            cls._cache[key] = cls(key[0], key[1], key[2])
        return cls._cache[key]

    def clear(self, x: float, y: float) -> bool:
        """See the class docstring (outside the table: False)."""
        col = math.floor((x - self.origin[0]) / self.res)
        row = math.floor((y - self.origin[1]) / self.res)
        if not (0 <= row < self._shape[0] and 0 <= col < self._shape[1]):
            return False
        return self._free[row][col]

    def clear_pose(self, x: float, y: float, th: float) -> bool:
        """The footprint at (x, y) and heading th is farther than CLEAR_SLACK from every
        wall and table box: a separating axis of the two rectangles (either's sides) with a
        gap beyond the slack, for every box that could come that near from this cell (the
        others are clear by the class docstring's bound, box by box)."""
        col = math.floor((x - self.origin[0]) / self.res)
        row = math.floor((y - self.origin[1]) / self.res)
        if not (0 <= row < self._shape[0] and 0 <= col < self._shape[1]):
            return False
        near = self._near_boxes.get((row, col))
        if near is None:
            near = self._near_boxes[(row, col)] = self._boxes_near(row, col)
        lx, ly = m.BASE_COLLISION[0] / 2, m.BASE_COLLISION[1] / 2
        c, s = math.cos(th), math.sin(th)
        for bx, by, hx, hy, cb, sb in near:
            tx, ty = bx - x, by - y
            cd, sd = abs(c * cb + s * sb), abs(s * cb - c * sb)  # |cos|, |sin| of yaw - th
            if (abs(tx * c + ty * s) - lx - hx * cd - hy * sd <= CLEAR_SLACK
                    and abs(ty * c - tx * s) - ly - hx * sd - hy * cd <= CLEAR_SLACK
                    and abs(tx * cb + ty * sb) - hx - lx * cd - ly * sd <= CLEAR_SLACK
                    and abs(ty * cb - tx * sb) - hy - lx * sd - ly * cd <= CLEAR_SLACK):
                return False  # no axis separates them by more than the slack
        return True

    def _boxes_near(self, row: int, col: int) -> list[tuple]:
        """The boxes a footprint centred in cell (row, col) could come within CLEAR_SLACK
        of: those whose distance from the cell centre, less half a cell diagonal, does not
        exceed the footprint's half diagonal plus the slack (`reach`)."""
        gx = self.origin[0] + (col + 0.5) * self.res
        gy = self.origin[1] + (row + 0.5) * self.res
        b = self._box_arrays
        c, s = np.cos(b[:, 4]), np.sin(b[:, 4])
        dist = box_distance(gx, gy, b[:, 0], b[:, 1], b[:, 2], b[:, 3], c, s)
        near = dist - self.res * math.sqrt(0.5) <= self.reach + 1e-9
        return [self._boxes[i] for i in np.flatnonzero(near)]


ArrayOrFloat = np.ndarray | float


def box_distance(x: ArrayOrFloat, y: ArrayOrFloat, cx: ArrayOrFloat, cy: ArrayOrFloat,
                 sx: ArrayOrFloat, sy: ArrayOrFloat, c: ArrayOrFloat, s: ArrayOrFloat
                 ) -> np.ndarray:
    """Distance from points (x, y) to boxes centred at (cx, cy), sized sx by sy, turned by
    the angle whose cosine and sine are c and s (0 inside); numpy broadcasting."""
    du = np.maximum(np.abs(c * (x - cx) + s * (y - cy)) - sx / 2.0, 0.0)
    dv = np.maximum(np.abs(-s * (x - cx) + c * (y - cy)) - sy / 2.0, 0.0)
    return np.hypot(du, dv)


def corridor_rays(ox: float, oy: float, angles: np.ndarray, d: np.ndarray, ahead: float,
                  side: float, reach: float = BLOCK_SCAN_RANGE, eps: float = 1e-6) -> np.ndarray:
    """Which rays from (ox, oy) at `angles` (base frame) reach, within `reach`, the corridor
    `_obstacle_ahead` counts returns in: along the unit direction d between `ahead` and
    `ahead` + BLOCK_RANGE, across it within `side` (grown by `eps` against rounding). A
    ray that misses it ends outside it wherever it hits: its return is never counted.
    Per ray the segment is clipped to both slabs (Liang-Barsky)."""
    ux, uy = np.cos(angles), np.sin(angles)
    lo, hi = np.zeros(len(angles)), np.full(len(angles), reach)
    nx, ny = -float(d[1]), float(d[0])
    for v0, dv, a, b in ((ox * d[0] + oy * d[1], ux * d[0] + uy * d[1], ahead - eps,
                          ahead + BLOCK_RANGE + eps),
                         (ox * nx + oy * ny, ux * nx + uy * ny, -side - eps, side + eps)):
        flat = np.abs(dv) < 1e-12
        with np.errstate(divide="ignore", invalid="ignore"):
            r1, r2 = (a - v0) / dv, (b - v0) / dv
        inside = bool(a <= v0 <= b)
        r_lo = np.where(flat, 0.0 if inside else np.inf, np.minimum(r1, r2))
        r_hi = np.where(flat, reach if inside else -np.inf, np.maximum(r1, r2))
        lo, hi = np.maximum(lo, r_lo), np.minimum(hi, r_hi)
    return lo <= hi


class BaseController:
    """Drives the base along grid paths; ticked by the World once per step."""

    prune_rays: ClassVar[bool] = True  # `_obstacle_ahead` casts only `corridor_rays` (tests: off)
    pose_clearance: ClassVar[bool] = True  # `_clear_at` with a heading: `Clearance.clear_pose`

    def __init__(self, world) -> None:
        self.world = world
        self.robot = world.robot
        self.status = Control(IDLE)
        self.path: list[tuple[float, float]] = []
        self.goal: tuple[float, float, float] | None = None
        self.distance_m = 0.0
        self.on_path: Callable[[list[tuple[float, float]]], None] | None = None
        self._vel = [0.0, 0.0, 0.0]
        self._idx = 0
        self._phase = ""
        self._elapsed = 0.0
        self._budget = 0.0
        self._blocked_for = 0.0
        self._tick = 0
        self._vel_cmd: tuple[float, float, float, float] | None = None
        self._shift: tuple[float, float, float, float, float] | None = None
        self._length = 0.0
        self._parked = False
        self._heading: float | None = None
        self._tick_heading = 0
        self._footprint = Footprint(world.arena)
        self._map = world.arena.occupancy(MAP_MATCH)
        self._virtual: list[float] | None = None  # the pose while a track is precomputed
        self._track: list[tuple[float, float, float, float, Control]] | None = None
        self._track_steps = 0
        self._track_d0 = 0.0
        self._sensed: list[float] | None = None  # the pose while the stepped law runs ahead
        self._ahead = 0  # steps `run_ahead` took that the next `update` stands for
        self._seen: dict[tuple, bool] = {}  # `run_ahead`: its blocked checks (`_blocked`)
        self._moved = 0.0  # the distance of the last virtual step (`_run_law`)
        self._arena_shapes: dict[int, tuple] | None = None  # walls', tables' (`_collision_key`)
        # The maps load at start-up, each made once per arena and process: the clearance
        # that skips collision tests, the route graph and its stations' trees.
        self._clearance: Clearance | None = Clearance.of(world.arena)
        station_trees(world.arena, world.arena.robot.inflate)

    # --- commands ---------------------------------------------------------------------
    def command_goto(self, x: float, y: float, theta: float, resume: bool = False) -> Control:
        """Plan a path to (x, y) and drive it, ending at heading theta. `resume` marks a
        new attempt at the same goal (after waiting for a blocked path): it is not a new
        base goal, so the per-goal faults are not drawn again.

        Kinematic mode keeps the route (path, heading schedule, the law run ahead) of the
        last ROUTE_MEMO commands per process, by exact start pose, velocity and goal: a
        sweep drives the same legs from the same poses again and again."""
        start = self.robot.base_pose()
        goal = (float(x), float(y), float(theta))
        key = None
        if self.world.mode == "kinematic":
            key = (_arena_key(self.world.arena), start, tuple(self._vel), goal)
        route = _ROUTES.get(key) if key is not None else None
        if route is None:
            route = self._route(start, goal)
            if key is not None:
                _ROUTES[key] = route
                while len(_ROUTES) > ROUTE_MEMO:
                    _ROUTES.popitem(last=False)
        else:
            _ROUTES.move_to_end(key)
        self.goal = goal
        self._vel_cmd = None
        self._shift = None
        self._ahead = 0
        if not route.path:
            self.path = []
            self.status = Control(FAILED, "NO_PATH")
            return self.status
        self.path = list(route.path)
        self._samples, self._headings, self._turns = route.samples, route.headings, route.turns
        self._rest, self._to_stop = route.rest, route.to_stop
        self.heading_plan_ok = route.heading_plan_ok
        self._length = route.length
        self._idx = 1 if len(self._samples) > 1 else 0
        self._phase = "follow"
        self._heading = None
        self._elapsed = 0.0
        self._blocked_for = 0.0
        self._budget = 20.0 + 3.0 * self._length / m.BASE_NAV_SPEED
        self._track = None
        self.status = Control(RUNNING, progress=0.0)
        if self.on_path is not None and not resume:
            self.on_path(self.path)
        if self._trackable():
            if route.law is None:
                route.law = self._run_law()
            self._plan_track(route.law, route.collisions)
        return self.status

    def _grid_route(self, sx: float, sy: float, x: float, y: float,
                    theta: float) -> list[tuple[float, float]]:
        """A grid path from (sx, sy) to (x, y) that enters the goal straight along its
        heading from PRE_GOAL behind it where it can (so that the base turns with room
        around it rather than right in front of the table); [] if there is none."""
        arena = self.world.arena
        inflate = arena.robot.inflate
        pre = (x - PRE_GOAL * math.cos(theta), y - PRE_GOAL * math.sin(theta))
        if arena.occupancy(inflate).is_free(*pre) and math.dist((sx, sy), (x, y)) > PRE_GOAL:
            path = grid_path(arena, (sx, sy), pre, inflate)
            if path:
                return [*path, (x, y)]
        return grid_path(arena, (sx, sy), (x, y), inflate)

    def _route(self, start: tuple[float, float, float],
               goal: tuple[float, float, float]) -> _Route:
        """The grid path from `start` to `goal` and its heading schedule (no path: empty).

        A base standing closer to the arena than the footprint margin (a pick's base
        shuffles bring it towards the table) would sweep a corner into the table when it
        turns: it first backs off at its heading, straight back where it can, to the nearest
        point (`Footprint.escapes`) from which the rest of the path has a free heading
        schedule.
        If no such point lies within ESCAPE_MAX_M (ESCAPE_TRIES tried), the path starts
        where the base is, as from anywhere else."""
        sx, sy, sth = start
        x, y, theta = goal
        path = [(float(a), float(b)) for a, b in self._grid_route(sx, sy, x, y, theta)]
        if not path:
            return _Route(())
        schedule = None
        if not self._footprint.free(sx, sy, sth):
            for tries, (ex, ey) in enumerate(self._footprint.escapes(sx, sy, sth)):
                if tries >= ESCAPE_TRIES:
                    break
                rest = self._grid_route(ex, ey, x, y, theta)
                if not rest:
                    continue
                out = [(float(sx), float(sy)), *((float(a), float(b)) for a, b in rest)]
                backed = self._schedule(out, sth, theta, len(resample(out[:2])))
                if backed[-1]:  # the heading plan held
                    path, schedule = out, backed
                    break
        if schedule is None:
            schedule = self._schedule(path, sth, theta)
        route = _Route(tuple(path), *schedule)
        route.length = sum(math.dist(a, b) for a, b in itertools.pairwise(path))
        return route

    def command_place(self, name: str, resume: bool = False) -> Control:
        """Drive to a named place's navigation pose (`resume`: see `command_goto`)."""
        place = self.world.arena.places[name]
        return self.command_goto(place.x, place.y, place.theta, resume)

    def command_velocity(self, vx: float, vy: float, wz: float, duration: float) -> Control:
        """Base-frame velocities for `duration` seconds (short, unchecked moves)."""
        self.goal = None
        self.path = []
        self._vel_cmd = (float(vx), float(vy), float(wz), float(duration))
        self._shift = None
        self._track = None
        self._ahead = 0
        self._elapsed = 0.0
        self.status = Control(RUNNING)
        return self.status

    def command_shift(self, dx: float, dy: float, speed: float = SHIFT_SPEED) -> Control:
        """Move the base straight by (dx, dy) in its own frame, heading held, at up to
        `speed`: position feedback on the remaining offset, slowing to stop on the target
        (within SHIFT_TOL: the base moves what is asked, with no ramp lost or overshot).
        FAILED `COLLISION` (kinematic mode) on contact, `TIMEOUT` after twice the nominal
        time plus SHIFT_SLACK_S."""
        x, y, th = self.robot.base_pose()
        c, s = math.cos(th), math.sin(th)
        self.goal = None
        self.path = []
        self._vel_cmd = None
        self._track = None
        self._ahead = 0
        self._elapsed = 0.0
        self._shift = (x + c * dx - s * dy, y + s * dx + c * dy, th, float(speed),
                       2.0 * math.hypot(dx, dy) / max(speed, 1e-6) + SHIFT_SLACK_S)
        self.status = Control(RUNNING)
        return self.status

    def _shift_step(self, x: float, y: float, th: float, dt: float) -> Control:
        tx, ty, th0, speed, budget = self._shift
        ex, ey = tx - x, ty - y
        dist = float(_hypot(ex, ey))
        if dist < SHIFT_TOL and max(map(abs, self._vel)) < 0.02:
            self._shift = None
            self._vel = [0.0, 0.0, 0.0]
            self._apply(_ZERO, dt)
            self.status = Control(DONE, progress=1.0)
            return self.status
        if self._elapsed > budget:
            self._shift = None
            return self._fail("TIMEOUT", dt)
        v = min(speed, math.sqrt(2 * 0.5 * ACCEL * dist), dist / dt)
        want = [ex / dist * v, ey / dist * v, _clip(2.0 * wrap(th0 - th), 0.5)] if dist > 1e-9 \
            else [0.0, 0.0, 0.0]
        if self._drive(want, dt):
            self._shift = None
            return self._fail("COLLISION", dt)
        return self.status

    def stop(self) -> None:
        """Stop now; the command ends IDLE."""
        self._vel = [0.0, 0.0, 0.0]
        self._vel_cmd = None
        self._shift = None
        self._track = None
        self._ahead = 0
        self.goal = None
        self._apply(_ZERO, self.world.dt)
        self.status = Control(IDLE)

    # --- tick ---------------------------------------------------------------------------
    def update(self, dt: float) -> Control:
        """Advance the running command by one step of dt seconds."""
        if self._ahead:
            # `run_ahead` already stepped the law over this update's steps
            if round(dt / self.world.dt) != self._ahead:
                raise SimError(f"base update over {dt / self.world.dt:g} steps after "
                               f"running {self._ahead} ahead")
            self._ahead = 0
            return self.status
        if self.status.state != RUNNING:
            if self.world.mode == "dynamic" and not self._parked:
                self._apply(_ZERO, dt)
                self._parked = True
            return self.status
        self._parked = False
        if self._track is not None:
            return self._follow_track(dt)
        self._elapsed += dt
        x, y, th = self._pose()
        if self._shift is not None:
            return self._shift_step(x, y, th, dt)
        if self._vel_cmd is not None:
            vx, vy, wz, duration = self._vel_cmd
            c, s = math.cos(th), math.sin(th)
            want = [c * vx - s * vy, s * vx + c * vy, wz]
            if self._elapsed >= duration:
                want = [0.0, 0.0, 0.0]
                self.status = Control(DONE, progress=1.0)
            self._drive(want, dt)
            return self.status
        assert self.goal is not None
        gx, gy, gth = self.goal
        if self._elapsed > self._budget:
            return self._fail("TIMEOUT", dt)
        if self._phase == "follow":
            want, remaining = self._follow(x, y, th)
            if remaining < 0.02:
                self._phase = "align"
            elif self._blocked(want, remaining, dt):
                return self._fail("BLOCKED", dt)
        if self._phase == "align":
            ex, ey = gx - x, gy - y
            yaw_err = wrap(gth - th)
            dist = float(_hypot(ex, ey))
            if dist < POS_TOL and abs(yaw_err) < YAW_TOL and max(map(abs, self._vel)) < 0.02:
                self._drive(_ZERO, dt)
                self.status = Control(DONE, progress=1.0)
                return self.status
            lx, ly = ex * 2.0, ey * 2.0
            n = float(_hypot(lx, ly))
            if n > ALIGN_SPEED:
                lx, ly = lx * (ALIGN_SPEED / n), ly * (ALIGN_SPEED / n)
            want = [lx, ly, _clip(2.0 * yaw_err, 0.5)]
            remaining = dist
        if self._drive(want, dt):
            return self._fail("COLLISION", dt)
        progress = 1.0 - min(1.0, remaining / max(self._length, 1e-6))
        self.status = Control(RUNNING, progress=round(progress, 4))
        return self.status

    # --- internals ----------------------------------------------------------------------
    def _schedule(self, path: list[tuple[float, float]], start_heading: float,
                  goal_heading: float, lead: int = 1) -> tuple[list, list, list, list, list, bool]:
        """Dense samples of the path, the heading of each leg, which samples turn, path
        length after each, distances to the next stop; whether the heading plan held.
        `lead`: the first samples, a back-off, are driven at the start heading."""
        pts = resample(path)
        # Turns whose last TURN_GATE the base drives through free space where there are
        # (D1 -> S2 brushed the pillar otherwise); where there are none, turns as before.
        hs = plan_headings(self._footprint, pts, start_heading, goal_heading, lead, TURN_GATE)
        if hs is None:
            hs = plan_headings(self._footprint, pts, start_heading, goal_heading, lead)
        plan_ok = hs is not None
        if hs is None:  # no free schedule on the grid: face along the path, turn at the end
            hs = [math.atan2(b[1] - a[1], b[0] - a[0]) for a, b in itertools.pairwise(pts)]
            hs.append(goal_heading)
        turns = [k > 0 and abs(wrap(hs[k] - hs[k - 1])) > 1e-6 for k in range(len(hs))]
        n = len(pts)
        # rest[k]: path length after point k; to_stop[k]: from point k to the next turn point.
        rest = [0.0] * n
        to_stop = [0.0] * n
        for k in range(n - 2, -1, -1):
            seg = math.dist(pts[k], pts[k + 1])
            rest[k] = rest[k + 1] + seg
            turns_next = k + 1 == n - 1 or abs(wrap(hs[k + 1] - hs[k])) > 1e-6
            to_stop[k] = seg + (0.0 if turns_next else to_stop[k + 1])
        # Driving towards point k, the next stop is to_stop[k] beyond it (0 if k turns).
        to_stop = [*to_stop[1:], 0.0] if n > 1 else [0.0]
        return pts, hs, turns, rest, to_stop, plan_ok

    def _follow(self, x: float, y: float, th: float) -> tuple[list[float], float]:
        pts, hs = self._samples, self._headings
        while self._idx < len(pts) - 1 and math.dist((x, y), pts[self._idx]) < (
                TURN_POINT_TOL if self._turns[self._idx] else WAYPOINT_TOL):
            self._idx += 1
        k = self._idx
        tx, ty = pts[k]
        to_target = math.dist((x, y), (tx, ty))
        remaining = to_target + self._rest[k]
        heading = hs[k - 1] if k > 0 else hs[0]
        err = wrap(heading - th)
        w = _clip(2.5 * err, m.BASE_MAX_YAW_RATE)
        stop = to_target + self._to_stop[k]
        if self._turns[k]:
            stop = to_target
        speed = min(m.BASE_NAV_SPEED, STOP_SPEED + math.sqrt(2 * 0.8 * ACCEL * stop))
        speed *= max(0.0, 1.0 - abs(err) / TURN_GATE)
        if to_target > 1e-09:
            return [(tx - x) / to_target * speed, (ty - y) / to_target * speed, w], remaining
        return [0.0, 0.0, w], remaining

    def _blocked(self, want: list[float], remaining: float, dt: float) -> bool:
        """Something in the corridor ahead: laser points or the proximity field (obstacles).
        A precomputed track has nothing unmapped to see (`_trackable`): no check."""
        if self._virtual is not None:
            return False
        before = self._tick
        self._tick += max(1, round(dt / self.world.dt))  # steps: one law step may cover 4
        if remaining < 0.5 or self._tick // LASER_PERIOD == before // LASER_PERIOD:
            if self._blocked_for > 0:
                want[:] = _ZERO
            return self._blocked_for > BLOCK_WAIT
        speed = float(_hypot(want[0], want[1]))
        if speed <= 1e-6:
            seen = False
        elif self._sensed is None:
            seen = self._obstacle_ahead(np.array(want[:2]) / speed)
        elif self._out_of_sight(want[0] / speed, want[1] / speed):
            seen = False  # nothing the check could count is near: it finds nothing
        else:  # running ahead: the world stands still but for the base, so a check from
            # the same pose in the same direction finds what it found (`_seen`)
            key = (*self._sensed, want[0], want[1])
            seen = self._seen.get(key)
            if seen is None:
                self.robot.set_base_pose(*self._sensed)  # the pose stepping would have
                seen = self._seen[key] = self._obstacle_ahead(np.array(want[:2]) / speed)
        if seen:
            self._blocked_for += self.world.dt * LASER_PERIOD
            want[:] = _ZERO
        else:
            self._blocked_for = 0.0
        return self._blocked_for > BLOCK_WAIT

    def _obstacle_ahead(self, direction: np.ndarray) -> bool:
        x, y, th = self.robot.base_pose()
        c, s = math.cos(th), math.sin(th)
        d = np.array([c * direction[0] + s * direction[1], -s * direction[0] + c * direction[1]])
        lx, ly = m.BASE_COLLISION[0] / 2, m.BASE_COLLISION[1] / 2
        ahead = abs(lx * d[0]) + abs(ly * d[1])
        side = abs(lx * d[1]) + abs(ly * d[0])
        points = [np.zeros((0, 2))]
        laser = self.world.laser
        for which, (ox, oy, _) in (("front", m.LASER_FRONT), ("back", m.LASER_BACK)):
            yaw = 0.0 if which == "front" else math.pi
            # only the rays that can end in the corridor counted below (`corridor_rays`)
            select = corridor_rays(ox, oy, laser.angles[::2] + yaw, d, ahead, side) \
                if self.prune_rays else None
            if select is not None and not select.any():
                continue
            ranges, angles = laser.scan_with_angles(which, BLOCK_SCAN_RANGE, 2, select)
            hit = ranges < laser.max_range - 1e-6
            a = angles[hit] + yaw
            points.append(np.stack([ox + ranges[hit] * np.cos(a), oy + ranges[hit] * np.sin(a)], 1))
        pts = np.concatenate(points)
        # Returns from the known arena (walls, tables on the map) are not obstacles.
        wx, wy = x + c * pts[:, 0] - s * pts[:, 1], y + s * pts[:, 0] + c * pts[:, 1]
        pts = pts[~self._known_map(wx, wy)]
        along = pts @ d
        lateral = pts @ np.array([-d[1], d[0]])
        if np.any((along > ahead) & (along < ahead + BLOCK_RANGE) & (np.abs(lateral) < side)):
            return True
        # The lasers are blind beside the base: a proximity field sees obstacles there.
        link = self.robot.link["base_link"]
        for body in self.world.obstacle_bodies():
            for pt in p.getClosestPoints(self.robot.body, body, BLOCK_RANGE, link, -1,
                                         physicsClientId=self.world.client):
                rel = np.array(pt[6][:2]) - (x, y)
                if float(rel @ direction) > 0:
                    return True
        return False

    def _known_map(self, wx: np.ndarray, wy: np.ndarray) -> np.ndarray:
        inside, occ = grid_cells(self._map, wx, wy)
        return ~inside | occ

    def _fail(self, reason: str, dt: float) -> Control:
        self._vel = [0.0, 0.0, 0.0]
        self._apply(_ZERO, dt)
        self.status = Control(FAILED, reason, self.status.progress)
        return self.status

    def _drive(self, want: list[float], dt: float) -> bool:
        """Rate-limit towards `want` and apply; True if the kinematic move collided."""
        v = self._vel
        dx, dy, dw = want[0] - v[0], want[1] - v[1], want[2] - v[2]
        n = float(_hypot(dx, dy))
        if n > ACCEL * dt:
            dx, dy = dx * (ACCEL * dt / n), dy * (ACCEL * dt / n)
        dw = _clip(dw, YAW_ACCEL * dt)
        self._vel = [v[0] + dx, v[1] + dy, v[2] + dw]
        return self._apply(self._vel, dt)

    def _apply(self, vel: list[float], dt: float) -> bool:
        robot, client = self.robot, self.world.client
        if self._virtual is not None:  # precomputing a track: no pybullet, no collision test
            if any(vel):
                x, y, th = self._virtual
                nx, ny, nth = x + vel[0] * dt, y + vel[1] * dt, th + vel[2] * dt
                self._virtual = [nx, ny, math.atan2(math.sin(nth), math.cos(nth))]
                self._moved = math.hypot(nx - x, ny - y)
                self.distance_m += self._moved
            return False
        if self.world.mode == "dynamic":
            before = robot.base_pose()
            forces = (m.BASE_FORCE, m.BASE_FORCE, m.BASE_TORQUE)
            for j, v, f in zip(robot.base_joints, vel, forces, strict=True):
                p.setJointMotorControl2(robot.body, j, p.VELOCITY_CONTROL, targetVelocity=float(v),
                                        force=f, physicsClientId=client)
            self._last = before
            return False
        x, y, th = self._pose()
        if not any(vel):
            return False
        nx, ny, nth = x + vel[0] * dt, y + vel[1] * dt, th + vel[2] * dt
        sensed = self._sensed is not None
        # Running ahead, pybullet tests only poses the arena could touch (`Clearance`).
        if not sensed or not self._clear_at(nx, ny, nth):
            robot.set_base_pose(nx, ny, nth)
            if self.world.base_in_collision():
                robot.set_base_pose(x, y, th)
                if sensed:
                    self._sensed = [x, y, th]
                self._vel = [0.0, 0.0, 0.0]
                return True
        if sensed:
            self._sensed = [nx, ny, nth]
        self.distance_m += math.hypot(nx - x, ny - y)
        return False

    # --- kinematic tracks -------------------------------------------------------------
    def _pose(self) -> tuple[float, float, float]:
        if self._virtual is not None:
            return tuple(self._virtual)
        if self._sensed is not None:  # what robot.base_pose() reads back after stepping
            x, y, th = self._sensed
            return x, y, math.atan2(math.sin(th), math.cos(th))
        return self.robot.base_pose()

    def _trackable(self) -> bool:
        """Kinematic mode drives a precomputed track (see `_plan_track`)."""
        return self.world.mode == "kinematic" and self._virtual is None

    def _unmapped(self) -> list[tuple[float, float]]:
        """Where something the map does not know stands: obstacles, objects on the floor
        in the arena (what the laser's blocked check and the proximity field react to)."""
        w = self.world
        out = [tuple(w.body_position(b)[:2]) for b in w.obstacle_bodies()]
        x0, y0, x1, y1 = w.arena.bounds
        for name, obj in w.objects.items():
            px, py, pz = p.getBasePositionAndOrientation(obj.body, physicsClientId=w.client)[0]
            if pz < 0.10 and x0 <= px <= x1 and y0 <= py <= y1 and w.object_place(name) == "floor":
                out.append((px, py))
        return out

    def _run_law(self) -> tuple[list[tuple], list[float]]:
        """Run this command's control law ahead at 20 Hz on a virtual pose (the same law,
        no pybullet) until it ends: per row (x, y, th, status, law state) and the distance
        it added (the distances are summed from the odometer of each command)."""
        saved_vel, d0 = self._vel, self.distance_m
        self._virtual = list(self.robot.base_pose())
        dt = TRACK_STEPS * self.world.dt
        rows: list[tuple] = []
        moved: list[float] = []
        try:
            while self.status.state == RUNNING:
                self._moved = 0.0
                self.update(dt)
                x, y, th = self._virtual
                law = (list(self._vel), self._idx, self._phase, self._elapsed)
                rows.append((x, y, th, self.status, law))
                moved.append(self._moved)
        finally:
            self._virtual = None
            self._vel, self.distance_m = saved_vel, d0
        return rows, moved

    def _plan_track(self, law: tuple[list[tuple], list[float]], memo: dict | None = None) -> None:
        """The track of this command from its law run ahead (`_run_law`): the footprint
        tested along it, cut where something unmapped is near; `update` then only looks the
        pose up, and `steps_left` says when the command ends."""
        d0 = self.distance_m
        start = self.robot.base_pose()
        rows: list[tuple] = []
        odometer = d0
        for (x, y, th, status, state), step in zip(*law, strict=True):
            odometer += step  # as the law adds each step to the odometer
            rows.append((x, y, th, odometer - d0, status, state))
        # Near anything unmapped the laser could see, the law is stepped with its laser
        # from the row before (the track ends RUNNING there and hands its state over).
        near = self._first_near(rows, self._unmapped())
        if near is not None:
            rows = rows[:near]
            if rows:
                x, y, th, dist, status, state = rows[-1]
                rows[-1] = (x, y, th, dist, Control(RUNNING, status.progress), state)
        rows = self._clear_rows(start, rows, memo)
        self._elapsed = 0.0
        self._idx = 1 if len(self._samples) > 1 else 0
        self._phase = "follow"
        self._tick = 0
        self._blocked_for = 0.0
        self.status = Control(RUNNING, progress=0.0)
        self._track, self._track_steps, self._track_d0 = (rows or None), 0, d0

    @staticmethod
    def _first_near(rows: list[tuple], points: list[tuple[float, float]]) -> int | None:
        """The first row within NEAR_UNMAPPED_M of one of `points`, or None."""
        if not points or not rows:
            return None
        xy = np.array([(r[0], r[1]) for r in rows])
        pts = np.array(points, dtype=float)
        d = np.hypot(xy[:, None, 0] - pts[None, :, 0], xy[:, None, 1] - pts[None, :, 1])
        hit = np.nonzero((d < NEAR_UNMAPPED_M).any(axis=1))[0]
        return int(hit[0]) if len(hit) else None

    def _clear_rows(self, start: tuple[float, float, float], rows: list,
                    memo: dict | None = None) -> list:
        """The rows up to the first pose whose footprint touches the arena (tested every
        TRACK_CHECK_M / TRACK_CHECK_RAD); that one ends the track with FAILED COLLISION.

        `memo` (a kept route's, whose rows and start are those of its law): the first
        colliding row found before for as many rows among the same bodies, at the same
        poses (`_collision_key`): the same poses are tested against the same shapes."""
        key = (len(rows), self._collision_key()) if memo is not None else None
        if key is not None and key in memo:
            i = memo[key]
            self._near_obstacles()
            self.robot.set_base_pose(*start)  # as the test leaves it (the joints' raw yaw)
        else:
            i = self._first_collision(start, rows)
            if key is not None:
                memo[key] = i
        if i is None:
            return rows
        keep = rows[:i]
        px, py, pth, dist, before, law = keep[-1] if keep else (*start, 0.0, rows[i][4], None)
        failed = Control(FAILED, "COLLISION", before.progress)
        return [*keep, (px, py, pth, dist, failed, law)]

    def _collision_key(self) -> tuple:
        """What `base_in_collision` tests the footprint against: every body's pose and
        collision shapes (walls, tables, obstacles)."""
        w = self.world
        if self._arena_shapes is None:  # a body's shapes never change: read once per world
            self._arena_shapes = {b: tuple(p.getCollisionShapeData(b, -1, physicsClientId=w.client))
                                  for b in w.bodies.obstacles()}
        out = []
        for body in w.bodies.obstacles() + w.obstacle_bodies():
            pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=w.client)
            shapes = self._arena_shapes.get(body)
            if shapes is None:  # obstacles come and go (their ids may be reused): read now
                shapes = tuple(p.getCollisionShapeData(body, -1, physicsClientId=w.client))
            out.append((body, pos, orn, shapes))
        return tuple(out)

    def _first_collision(self, start: tuple[float, float, float], rows: list) -> int | None:
        """The index of the first row whose footprint touches the arena (`_clear_rows`)."""
        robot = self.robot
        last = start
        self._near_obstacles()
        try:
            for i, (x, y, th, *_) in enumerate(rows):
                final = i == len(rows) - 1
                if not final and math.hypot(x - last[0], y - last[1]) < TRACK_CHECK_M \
                        and abs(wrap(th - last[2])) < TRACK_CHECK_RAD:
                    continue
                last = (x, y, th)
                if self._clear_at(x, y, th):  # pybullet would find nothing there
                    continue
                robot.set_base_pose(x, y, th)
                if self.world.base_in_collision():
                    return i
        finally:
            robot.set_base_pose(*start)
        return None

    def _follow_track(self, dt: float) -> Control:
        n = max(1, round(dt / self.world.dt))
        self._track_steps += n
        self._elapsed += dt
        track = self._track
        assert track is not None
        j = min(self._track_steps // TRACK_STEPS, len(track)) - 1
        if j < 0:
            return self.status
        x, y, th, dist, status, law = track[j]
        self.robot.set_base_pose(x, y, th)
        self.distance_m = self._track_d0 + dist
        last = j == len(track) - 1
        self.status = status if last else Control(RUNNING, status.progress)
        if self.status.state != RUNNING:
            self._track = None
            self._vel = [0.0, 0.0, 0.0]
        elif last:  # the track handed over: step the law (with its laser) from here
            self._track = None
            vel, self._idx, self._phase, self._elapsed = law
            self._vel = list(vel)
        return self.status

    def stepped(self) -> bool:
        """Kinematic mode, a command running without a track: the law is stepped at 240 Hz
        (near something unmapped, after a hand-over, short velocity moves)."""
        return (self.world.mode == "kinematic" and self.status.state == RUNNING
                and self._track is None)

    def run_ahead(self, limit: int, drop_at: float | None = None) -> int:
        """Kinematic mode, the law stepped: step it now, up to `limit` steps, exactly as
        one `advance()` per law update (`_law_steps`) would, and stop after the update whose
        status is no longer RUNNING or whose distance reaches `drop_at`. The next `update` over the
        steps returned only takes the result (the World moves the rest over them then).
        The pose stays in Python: pybullet sees it at every laser check that casts rays, at
        every step the arena could touch the footprint (`Clearance`), and at the end."""
        if not self.stepped() or limit < 1:
            return 0
        start = self.robot.base_pose()
        states = p.getJointStates(self.robot.body, self.robot.base_joints,
                                  physicsClientId=self.world.client)
        raw = [start[0], start[1], states[2][0]]
        self._sensed = list(raw)
        self._near_obstacles()
        self._seeable = self._in_laser_plane()
        self._seen = {}
        dt, steps = self.world.dt, 0
        try:
            while steps < limit:
                k = min(self._law_steps(self.world.steps + steps), limit - steps)
                self.update(k * dt)
                steps += k
                if self.status.state != RUNNING or (
                        drop_at is not None and self.distance_m >= drop_at):
                    break
        finally:
            pose, self._sensed = self._sensed, None
            if pose != raw:
                self.robot.set_base_pose(*pose)
        self._ahead = steps
        return steps

    def _near_obstacles(self) -> None:
        """Before `_clear_at`: the arena's clearance, where the obstacles stand now."""
        if self._clearance is None:
            self._clearance = Clearance.of(self.world.arena)
        self._near = [tuple(self.world.body_position(b)[:2])
                      for b in self.world.obstacle_bodies()]

    def _in_laser_plane(self) -> list[tuple[float, float, float, bool]]:
        """(x, y, reach, obstacle) of what the blocked check could count: obstacles, and
        objects reaching down to the lasers' plane (not those riding on the platform or held
        up high); reach: the farthest a counted return or proximity point on it can be from
        (x, y), its centre; obstacle: the proximity field sees it too."""
        w = self.world
        out = [(x, y, OBSTACLE_REACH, True) for x, y in self._near]
        plane = m.BASE_LINK_Z + m.LASER_FRONT[2] + 1e-3
        for obj in w.objects.values():
            low, _high = p.getAABB(obj.body, physicsClientId=w.client)
            if low[2] < plane:
                x, y, _ = p.getBasePositionAndOrientation(obj.body, physicsClientId=w.client)[0]
                out.append((x, y, math.hypot(*w.catalogue[obj.type].size) / 2, False))
        return out

    def _out_of_sight(self, dx: float, dy: float) -> bool:
        """Running ahead, driving along the unit vector (dx, dy): nothing the blocked check
        could count (`_in_laser_plane`) is within CLEAR_SLACK plus its reach of where the
        check counts it (`_obstacle_ahead`). A counted laser return lies in the corridor ahead
        of the footprint: along the direction between its front and BLOCK_RANGE beyond, across
        it within its half width; a proximity point (obstacles) lies within BLOCK_RANGE of
        the base box and ahead of the centre."""
        assert self._sensed is not None
        x, y, th = self._sensed
        c, s = math.cos(th), math.sin(th)
        d0, d1 = c * dx + s * dy, -s * dx + c * dy  # the direction in the base frame
        lx, ly = m.BASE_COLLISION[0] / 2, m.BASE_COLLISION[1] / 2
        ahead = abs(lx * d0) + abs(ly * d1)
        side = abs(lx * d1) + abs(ly * d0)
        for ox, oy, reach, obstacle in self._seeable:
            rx, ry = ox - x, oy - y
            along, across = rx * dx + ry * dy, abs(ry * dx - rx * dy)
            off_along = max(ahead - along, along - ahead - BLOCK_RANGE, 0.0)
            if math.hypot(off_along, max(across - side, 0.0)) <= reach + CLEAR_SLACK:
                return False
            if obstacle and along > -(reach + CLEAR_SLACK):
                u, v = c * rx + s * ry, c * ry - s * rx  # its centre in the base frame
                off_box = math.hypot(max(abs(u) - lx, 0.0), max(abs(v) - ly, 0.0))
                if off_box <= BLOCK_RANGE + reach + CLEAR_SLACK:
                    return False
        return True

    def _clear_at(self, x: float, y: float, th: float | None = None) -> bool:
        """Whether the footprint centred at (x, y), at any heading (or at heading `th`:
        `Clearance.clear_pose`), surely touches no wall, table or obstacle (so pybullet's
        test would find nothing)."""
        assert self._clearance is not None
        if not self._clearance.clear(x, y) and (
                th is None or not self.pose_clearance or not self._clearance.clear_pose(x, y, th)):
            return False
        reach = self._clearance.reach + OBSTACLE_REACH
        return all(math.hypot(x - ox, y - oy) > reach for ox, oy in self._near)

    def _law_steps(self, at: int) -> int:
        """Kinematic mode, the law stepped: how many 1/240 s steps its next update covers
        from world step `at`. A drive to a goal steps its law at 20 Hz, as a track does,
        on every TRACK_STEPS-th world step (the 10 Hz platform checks fall on those);
        a shift and a velocity move step it every step."""
        if self._shift is not None or self._vel_cmd is not None:
            return 1
        return TRACK_STEPS - at % TRACK_STEPS

    def steps_left(self) -> int | None:
        """Kinematic mode: steps until the running command may change its status (a track's
        end; the law's next update when it is stepped: `_law_steps`); None when nothing
        runs."""
        if self.status.state != RUNNING:
            return None
        if self._track is None:
            return self._law_steps(self.world.steps)
        return max(1, len(self._track) * TRACK_STEPS - self._track_steps)

    def steps_to_distance(self, distance_m: float) -> int | None:
        """Steps until the total distance reaches `distance_m` on the running track (None:
        not on this track, or no track)."""
        if self._track is None or self.status.state != RUNNING:
            return None
        for j, row in enumerate(self._track):
            if self._track_d0 + row[3] >= distance_m:
                return max(1, (j + 1) * TRACK_STEPS - self._track_steps)
        return None

    def after_physics(self) -> None:
        """Dynamic mode: accumulate the distance driven during the physics step."""
        if self.world.mode == "dynamic" and hasattr(self, "_last"):
            x, y, _ = self.robot.base_pose()
            self.distance_m += math.hypot(x - self._last[0], y - self._last[1])
