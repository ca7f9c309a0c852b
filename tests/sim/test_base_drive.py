"""The base drives from START to every service area within tolerance without touching the arena."""

from __future__ import annotations

import math

import pybullet as p
import pytest

from sim.base_controller import POS_TOL, YAW_TOL
from sim.world import World


def _error(w: World, place: str) -> tuple[float, float]:
    x, y, th = w.robot.base_pose()
    g = w.arena.places[place]
    return math.hypot(x - g.x, y - g.y), abs(math.atan2(math.sin(th - g.theta),
                                                        math.cos(th - g.theta)))


def test_kinematic_start_to_every_place():
    with World(mode="kinematic", seed=0) as w:
        targets = [n for n in w.arena.places if n != "START"]
        assert len(targets) >= 15
        for name in targets:
            w.robot.set_base_pose(*w.arena.places["START"].pose)
            w.base.command_place(name)
            assert w.base.status.running
            w.run_until_idle(120)
            # Kinematic mode checks the collision box against walls, tables and obstacles
            # every step and fails with COLLISION on contact.
            assert w.base.status.done, (name, w.base.status)
            dist, dyaw = _error(w, name)
            assert dist <= POS_TOL and dyaw <= YAW_TOL, (name, dist, dyaw)
            assert not w.base_in_collision()


def test_dynamic_drive_touches_nothing():
    with World(mode="dynamic", seed=0) as w:
        w.base.command_place("S4")
        link = w.robot.link["base_link"]
        touched = 0
        while w.base.status.running and w.time < 80:
            w.step()
            for body in w.bodies.obstacles():
                touched += len(p.getContactPoints(w.robot.body, body, physicsClientId=w.client))
        assert w.base.status.done, w.base.status
        assert touched == 0
        dist, dyaw = _error(w, "S4")
        assert dist <= POS_TOL and dyaw <= YAW_TOL
        assert w.odometry.distance_m > 5.0  # START -> S4 is about 6 m around the divider
        assert link in w.robot.link.values()


def test_no_path_and_velocity_command():
    with World(mode="kinematic", seed=0) as w:
        status = w.base.command_goto(100.0, 100.0, 0.0)  # outside the arena
        assert status.failed and status.reason == "NO_PATH"
        x0, y0, th0 = w.robot.base_pose()
        w.base.command_velocity(0.2, 0.0, 0.0, 1.0)
        w.run_until_idle(5)
        x1, y1, _ = w.robot.base_pose()
        # 1 s at 0.2 m/s forward (heading ~ pi: towards -x), less the acceleration ramp.
        moved = (x1 - x0) * math.cos(th0) + (y1 - y0) * math.sin(th0)
        assert moved == pytest.approx(0.2, abs=0.03)


def test_blocked_path_fails_with_blocked():
    from sim.faults import FaultProfile

    profile = FaultProfile(name="block", blocked_path=1.0, blocked_duration_s=60.0)
    with World(mode="kinematic", seed=0, faults=profile) as w:
        w.base.command_place("S3")
        assert len(w.obstacles) == 1
        assert [e.kind for e in w.events] == ["blocked_path"]
        w.run_until_idle(120)
        assert w.base.status.failed and w.base.status.reason == "BLOCKED"
        assert not w.base_in_collision()


def _nudged(pose: tuple[float, float, float], forward: float, left: float = 0.0):
    x, y, th = pose
    return (x + forward * math.cos(th) - left * math.sin(th),
            y + forward * math.sin(th) + left * math.cos(th), th)


def test_drive_starts_from_close_to_a_table():
    """A drive may start where pick's base shuffles left the base, closer to the table than
    its navigation pose (here 5.5 cm: the 6 cm gap between bumper and table nearly gone).
    The first turn must not sweep the base into the table: the base backs off first.
    (Bench-5 task 4, seed 0: the second pick at S3 left the base there, and every drive
    to S5 then failed with COLLISION at 0 % progress.)"""
    with World(mode="kinematic", seed=0) as w:
        tables = sorted(w.arena.tables())
        assert len(tables) >= 10
        starts = [(name, _nudged(w.arena.places[name].pose, 0.055)) for name in tables]
        starts.append(("S3", (-1.7372, -13.4176, 3.0618)))  # bench-5 task 4, seed 0
        for name, start in starts:
            w.robot.set_base_pose(*start)
            assert not w.base_in_collision(), name
            goal = "START" if name != "START" else "S1"
            w.base.command_place(goal)
            w.run_until_idle(120)
            assert w.base.status.done, (name, w.base.status)
            dist, dyaw = _error(w, goal)
            assert dist <= POS_TOL and dyaw <= YAW_TOL, (name, dist, dyaw)


@pytest.mark.parametrize("mode", ["kinematic", "dynamic"])
def test_shift_moves_what_it_asks(mode: str):
    """A pick's base shuffle (`command_shift`) ends where it was asked to, in the base's
    own frame and with its heading held: no acceleration ramp lost, no overshoot."""
    with World(mode=mode, seed=0) as w:
        w.robot.set_base_pose(*w.arena.places["START"].pose)
        for dx, dy in [(0.03, 0.0), (-0.02, 0.045), (0.004, -0.1)]:
            x0, y0, th0 = w.robot.base_pose()
            w.base.command_shift(dx, dy, 0.08)
            w.run_until_idle(10)
            assert w.base.status.done, w.base.status
            if mode == "dynamic":  # let the base come to rest on its motors
                w.step(120)
            x1, y1, th1 = w.robot.base_pose()
            c, s = math.cos(th0), math.sin(th0)
            fx, fy = c * (x1 - x0) + s * (y1 - y0), -s * (x1 - x0) + c * (y1 - y0)
            assert fx == pytest.approx(dx, abs=0.002) and fy == pytest.approx(dy, abs=0.002)
            assert abs(math.remainder(th1 - th0, math.tau)) < 0.01
