"""Base controller: follow a grid path with velocity control, then fine-align to the goal pose.

`command_goto(x, y, theta)` plans with `domains.navgraph.grid_path` over the
arena's inflated occupancy grid (the grid the planner's navigation costs use),
then each `update(dt)` computes a world-frame velocity: towards a look-ahead
waypoint at up to `BASE_NAV_SPEED`, slowing for the goal, heading along the
direction of travel and turning to the goal heading on the last stretch; at the
end a proportional fine alignment. Velocities and accelerations are bounded.
Dynamic mode drives the virtual x / y / yaw joints with velocity motors of
bounded force; kinematic mode integrates the pose, resets the joints and checks
the footprint against walls, tables and obstacles every step.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable

import numpy as np
import pybullet as p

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
BLOCK_RANGE = 0.30  # m: laser return closer than this in the direction of travel
BLOCK_SCAN_RANGE = 0.9  # m: the blocked check casts short rays (every 2nd of 181)
MAP_MATCH = 0.06  # m: laser returns this close to a mapped wall or table are the map
BLOCK_WAIT = 1.0  # s blocked before the command fails
LASER_PERIOD = 12  # steps between laser checks (20 Hz)
HEADING_PERIOD = 6  # steps between heading decisions
FOOTPRINT_MARGIN = 0.012  # m kept between the collision box and the arena (grid check)
PERIMETER_STEP = 0.015  # m between the footprint's perimeter test points
TURN_POINT_TOL = 0.004  # m: reach a point where the heading changes this closely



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
        """free[i, j]: the footprint at points[i] with headings[j] lies in free cells."""
        pts = np.asarray(points, dtype=float)
        hs = np.asarray(headings, dtype=float)
        c, s = np.cos(hs)[None, :, None], np.sin(hs)[None, :, None]
        u, v = self.pts[:, 0][None, None, :], self.pts[:, 1][None, None, :]
        wx = pts[:, 0][:, None, None] + c * u - s * v
        wy = pts[:, 1][:, None, None] + s * u + c * v
        inside, occ = grid_cells(self.grid, wx, wy)
        return np.all(inside & ~occ, axis=2)

    def sweep_free(self, x: float, y: float, th: float, to: float) -> bool:
        """Whether turning in place from th to `to` keeps the footprint free."""
        delta = wrap(to - th)
        n = max(1, int(abs(delta) / math.radians(10)) + 1)
        return all(self.free(x, y, th + delta * k / n) for k in range(n + 1))


class BaseController:
    """Drives the base along grid paths; ticked by the World once per step."""

    def __init__(self, world) -> None:
        self.world = world
        self.robot = world.robot
        self.status = Control(IDLE)
        self.path: list[tuple[float, float]] = []
        self.goal: tuple[float, float, float] | None = None
        self.distance_m = 0.0
        self.on_path: Callable[[list[tuple[float, float]]], None] | None = None
        self._vel = np.zeros(3)
        self._idx = 0
        self._phase = ""
        self._elapsed = 0.0
        self._budget = 0.0
        self._blocked_for = 0.0
        self._tick = 0
        self._vel_cmd: tuple[float, float, float, float] | None = None
        self._length = 0.0
        self._parked = False
        self._heading: float | None = None
        self._tick_heading = 0
        self._footprint = Footprint(world.arena)
        self._map = world.arena.occupancy(MAP_MATCH)

    # --- commands ---------------------------------------------------------------------
    def command_goto(self, x: float, y: float, theta: float, resume: bool = False) -> Control:
        """Plan a path to (x, y) and drive it, ending at heading theta. `resume` marks a
        new attempt at the same goal (after waiting for a blocked path): it is not a new
        base goal, so the per-goal faults are not drawn again."""
        from domains.navgraph import grid_path

        sx, sy, _ = self.robot.base_pose()
        arena = self.world.arena
        inflate = arena.robot.inflate
        # Approach the goal straight along its heading from PRE_GOAL behind it, so that the
        # base turns with room around it rather than right in front of the table.
        pre = (x - PRE_GOAL * math.cos(theta), y - PRE_GOAL * math.sin(theta))
        path = []
        if arena.occupancy(inflate).is_free(*pre) and math.dist((sx, sy), (x, y)) > PRE_GOAL:
            path = grid_path(arena, (sx, sy), pre, inflate)
            if path:
                path = [*path, (x, y)]
        if not path:
            path = grid_path(arena, (sx, sy), (x, y), inflate)
        self.goal = (float(x), float(y), float(theta))
        self._vel_cmd = None
        if not path:
            self.path = []
            self.status = Control(FAILED, "NO_PATH")
            return self.status
        self.path = [(float(a), float(b)) for a, b in path]
        self._schedule(self.robot.base_pose()[2], float(theta))
        self._length = sum(math.dist(a, b) for a, b in zip(self.path, self.path[1:], strict=False))
        self._idx = 1 if len(self._samples) > 1 else 0
        self._phase = "follow"
        self._heading = None
        self._elapsed = 0.0
        self._blocked_for = 0.0
        self._budget = 20.0 + 3.0 * self._length / m.BASE_NAV_SPEED
        self.status = Control(RUNNING, progress=0.0)
        if self.on_path is not None and not resume:
            self.on_path(self.path)
        return self.status

    def command_place(self, name: str, resume: bool = False) -> Control:
        """Drive to a named place's navigation pose (`resume`: see `command_goto`)."""
        place = self.world.arena.places[name]
        return self.command_goto(place.x, place.y, place.theta, resume)

    def command_velocity(self, vx: float, vy: float, wz: float, duration: float) -> Control:
        """Base-frame velocities for `duration` seconds (short, unchecked moves)."""
        self.goal = None
        self.path = []
        self._vel_cmd = (float(vx), float(vy), float(wz), float(duration))
        self._elapsed = 0.0
        self.status = Control(RUNNING)
        return self.status

    def stop(self) -> None:
        """Stop now; the command ends IDLE."""
        self._vel[:] = 0.0
        self._vel_cmd = None
        self.goal = None
        self._apply(np.zeros(3), self.world.dt)
        self.status = Control(IDLE)

    # --- tick ---------------------------------------------------------------------------
    def update(self, dt: float) -> Control:
        """Advance the running command by one step of dt seconds."""
        if self.status.state != RUNNING:
            if self.world.mode == "dynamic" and not self._parked:
                self._apply(np.zeros(3), dt)
                self._parked = True
            return self.status
        self._parked = False
        self._elapsed += dt
        x, y, th = self.robot.base_pose()
        if self._vel_cmd is not None:
            vx, vy, wz, duration = self._vel_cmd
            c, s = math.cos(th), math.sin(th)
            want = np.array([c * vx - s * vy, s * vx + c * vy, wz])
            if self._elapsed >= duration:
                want[:] = 0.0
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
            err = np.array([gx - x, gy - y])
            yaw_err = wrap(gth - th)
            dist = float(np.hypot(*err))
            if dist < POS_TOL and abs(yaw_err) < YAW_TOL and np.abs(self._vel).max() < 0.02:
                self._drive(np.zeros(3), dt)
                self.status = Control(DONE, progress=1.0)
                return self.status
            lin = err * 2.0
            n = float(np.hypot(*lin))
            if n > ALIGN_SPEED:
                lin *= ALIGN_SPEED / n
            want = np.array([lin[0], lin[1], float(np.clip(2.0 * yaw_err, -0.5, 0.5))])
            remaining = dist
        if self._drive(want, dt):
            return self._fail("COLLISION", dt)
        progress = 1.0 - min(1.0, remaining / max(self._length, 1e-6))
        self.status = Control(RUNNING, progress=round(progress, 4))
        return self.status

    # --- internals ----------------------------------------------------------------------
    def _schedule(self, start_heading: float, goal_heading: float) -> None:
        """Dense samples of the path, the heading of each leg, distances to the next stop."""
        pts = resample(self.path)
        hs = plan_headings(self._footprint, pts, start_heading, goal_heading)
        self.heading_plan_ok = hs is not None
        if hs is None:  # no free schedule on the grid: face along the path, turn at the end
            hs = [math.atan2(b[1] - a[1], b[0] - a[0]) for a, b in itertools.pairwise(pts)]
            hs.append(goal_heading)
        self._samples, self._headings = pts, hs
        self._turns = [k > 0 and abs(wrap(hs[k] - hs[k - 1])) > 1e-6 for k in range(len(hs))]
        n = len(pts)
        # rest[k]: path length after point k; to_stop[k]: from point k to the next turn point.
        self._rest = [0.0] * n
        self._to_stop = [0.0] * n
        for k in range(n - 2, -1, -1):
            seg = math.dist(pts[k], pts[k + 1])
            self._rest[k] = self._rest[k + 1] + seg
            turns_next = k + 1 == n - 1 or abs(wrap(hs[k + 1] - hs[k])) > 1e-6
            self._to_stop[k] = seg + (0.0 if turns_next else self._to_stop[k + 1])
        # Driving towards point k, the next stop is to_stop[k] beyond it (0 if k turns).
        self._to_stop = [*self._to_stop[1:], 0.0] if n > 1 else [0.0]

    def _follow(self, x: float, y: float, th: float) -> tuple[np.ndarray, float]:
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
        w = float(np.clip(2.5 * err, -m.BASE_MAX_YAW_RATE, m.BASE_MAX_YAW_RATE))
        stop = to_target + self._to_stop[k]
        if self._turns[k]:
            stop = to_target
        speed = min(m.BASE_NAV_SPEED, STOP_SPEED + math.sqrt(2 * 0.8 * ACCEL * stop))
        speed *= max(0.0, 1.0 - abs(err) / TURN_GATE)
        lin = np.array([tx - x, ty - y]) / to_target * speed if to_target > 1e-09 else np.zeros(2)
        return np.array([lin[0], lin[1], w]), remaining

    def _blocked(self, want: np.ndarray, remaining: float, dt: float) -> bool:
        """Something in the corridor ahead: laser points or the proximity field (obstacles)."""
        self._tick += 1
        if remaining < 0.5 or self._tick % LASER_PERIOD:
            if self._blocked_for > 0:
                want[:] = 0.0
            return self._blocked_for > BLOCK_WAIT
        speed = float(np.hypot(want[0], want[1]))
        seen = speed > 1e-6 and self._obstacle_ahead(want[:2] / speed)
        if seen:
            self._blocked_for += dt * LASER_PERIOD
            want[:] = 0.0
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
        points = []
        for which, (ox, oy, _) in (("front", m.LASER_FRONT), ("back", m.LASER_BACK)):
            ranges, angles = self.world.laser.scan_with_angles(which, BLOCK_SCAN_RANGE, 2)
            yaw = 0.0 if which == "front" else math.pi
            hit = ranges < self.world.laser.max_range - 1e-6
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
        self._vel[:] = 0.0
        self._apply(np.zeros(3), dt)
        self.status = Control(FAILED, reason, self.status.progress)
        return self.status

    def _drive(self, want: np.ndarray, dt: float) -> bool:
        """Rate-limit towards `want` and apply; True if the kinematic move collided."""
        dv = want - self._vel
        lin = dv[:2]
        n = float(np.hypot(*lin))
        if n > ACCEL * dt:
            lin = lin * (ACCEL * dt / n)
        dw = float(np.clip(dv[2], -YAW_ACCEL * dt, YAW_ACCEL * dt))
        self._vel = self._vel + np.array([lin[0], lin[1], dw])
        return self._apply(self._vel, dt)

    def _apply(self, vel: np.ndarray, dt: float) -> bool:
        robot, client = self.robot, self.world.client
        if self.world.mode == "dynamic":
            before = robot.base_pose()
            forces = (m.BASE_FORCE, m.BASE_FORCE, m.BASE_TORQUE)
            for j, v, f in zip(robot.base_joints, vel, forces, strict=True):
                p.setJointMotorControl2(robot.body, j, p.VELOCITY_CONTROL, targetVelocity=float(v),
                                        force=f, physicsClientId=client)
            self._last = before
            return False
        x, y, th = robot.base_pose()
        if not np.any(vel):
            return False
        nx, ny, nth = x + vel[0] * dt, y + vel[1] * dt, th + vel[2] * dt
        robot.set_base_pose(nx, ny, nth)
        if self.world.base_in_collision():
            robot.set_base_pose(x, y, th)
            self._vel[:] = 0.0
            return True
        self.distance_m += math.hypot(nx - x, ny - y)
        return False

    def after_physics(self) -> None:
        """Dynamic mode: accumulate the distance driven during the physics step."""
        if self.world.mode == "dynamic" and hasattr(self, "_last"):
            x, y, _ = self.robot.base_pose()
            self.distance_m += math.hypot(x - self._last[0], y - self._last[1])
