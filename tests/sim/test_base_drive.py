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
