"""Arm controller: joint position control at pi/2 rad/s, named configurations, TCP goals via IK.

Dynamic mode sets PyBullet position motors with `maxVelocity` = pi/2 and the
joints' efforts (Bullet ignores URDF velocity limits by itself); kinematic mode
moves each joint towards its target at the same velocity limit in sim time and
sets it directly. `CONFIGURATIONS` holds the pre-recorded poses: folded, candle,
look at workspace, hold, and pre/at each platform slot (computed once from the
analytic IK, so they stay consistent with the model's numbers).
"""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pybullet as p

from domains.errors import SimError
from sim import ik
from sim import model as m
from sim.camera import camera_in_base
from sim.control import DONE, FAILED, IDLE, RUNNING, Control

JOINT_TOL = 0.01  # rad
MIN_SPEED = 0.05  # rad/s: floor of a synchronised joint's velocity
FOLDED = (0.0100693, 0.0100693, -0.015708, 0.0221239, 0.11062)
# Camera about 0.32 m above the floor looking down-forward at the table band in front.
LOOK = (2.9496, 0.6025, -1.2670, 3.5000, 2.9234)
PRE_SLOT_LIFT = 0.12  # m above the plate for pre_platform_*
SLOT_TCP_LIFT = 0.03  # m above the plate for platform_*
LOOK_TURN = 0.45  # rad, J1 turn of the left / right workspace views
LOOK_SLOT_LIFT = 0.16  # m of the TCP above the plate in look_at_platform_*


def _slot_q(slot: str, lift: float) -> tuple[float, ...]:
    sx, sy = m.SLOT_XY[slot]
    res = ik.solve(sx, sy, m.slot_height() + lift, 0.0)
    if not res.ok:
        raise SimError(f"platform slot {slot} unreachable at +{lift} m: {res.reason}")
    return res.q


def _look_slot_q(slot: str, lift: float = LOOK_SLOT_LIFT) -> tuple[float, ...]:
    """The arm pose whose camera axis meets the plate at the slot's centre, the TCP `lift`
    above the plate: from `pre_platform_<slot>` the fingers hang in front of the camera
    right above the slot and hide what lies on it. The TCP target moves until the camera's
    axis (forward kinematics) hits the slot."""
    sx, sy = m.SLOT_XY[slot]
    plate = m.slot_height()
    x, y = sx, sy
    for _ in range(5):
        res = ik.solve(x, y, plate + lift, 0.0, None, plate)
        if not res.ok:
            raise SimError(f"no camera view of {slot}: {res.reason}")
        cam = camera_in_base(res.q)
        eye, view = cam[:3, 3], cam[:3, 2]
        hit = eye + view * (plate - eye[2]) / view[2]
        x, y = x + sx - hit[0], y + sy - hit[1]
    return res.q


def _tcp_q(x: float, y: float, z: float, pitch: float | None = None) -> tuple[float, ...]:
    res = ik.solve(x, y, z, 0.0, pitch)
    if not res.ok:
        raise SimError(f"configuration TCP ({x}, {y}, {z}) unreachable: {res.reason}")
    return res.q


@cache
def configurations() -> dict[str, tuple[float, ...]]:
    """Name -> joint vector of every pre-recorded configuration."""
    out: dict[str, tuple[float, ...]] = {
        "folded": FOLDED,
        "candle": tuple(m.CANDLE),
        "look_at_workspace": LOOK,
        "hold": _tcp_q(0.32, 0.0, 0.25),
    }
    # The same view turned left / right (J1 turns about -z: a smaller q1 looks left).
    look = out["look_at_workspace"]
    out["look_at_workspace_left"] = (look[0] - LOOK_TURN, *look[1:])
    out["look_at_workspace_right"] = (look[0] + LOOK_TURN, *look[1:])
    for slot in m.SLOT_XY:
        short = slot.removeprefix("platform-")
        out[f"pre_platform_{short}"] = _slot_q(slot, PRE_SLOT_LIFT)
        out[f"platform_{short}"] = _slot_q(slot, SLOT_TCP_LIFT)
        out[f"look_at_platform_{short}"] = _look_slot_q(slot)
    return out


class ArmController:
    """Moves the five arm joints to targets; ticked by the World once per step."""

    def __init__(self, world) -> None:
        self.world = world
        self.robot = world.robot
        self.status = Control(IDLE)
        self.target: tuple[float, ...] | None = None
        self._elapsed = 0.0
        self._budget = 0.0
        self._start_span = 1.0
        self._speeds = np.full(5, m.ARM_VELOCITY)
        self._speed_list = [float(v) for v in self._speeds]

    def command_joints(self, q) -> Control:
        """Move to joint vector q (URDF convention); FAILED `JOINT_LIMIT` if out of limits."""
        q = tuple(float(v) for v in q)
        bad = ik.within_limits(q)
        if bad:
            self.status = Control(FAILED, "JOINT_LIMIT")
            return self.status
        self.target = q
        cur = np.array(self.robot.arm_q())
        span = float(np.abs(np.array(q) - cur).max())
        self._start_span = max(span, 1e-6)
        self._elapsed = 0.0
        self._budget = span / m.ARM_VELOCITY + 3.0
        # Synchronised: every joint arrives together (a straight line in joint space), the
        # one with the longest way at the velocity limit.
        delta = np.abs(np.array(q) - cur)
        self._speeds = np.maximum(m.ARM_VELOCITY * delta / self._start_span, MIN_SPEED)
        self._speed_list = [float(v) for v in self._speeds]
        if self.world.mode == "dynamic":
            for j, qi, spec, v in zip(self.robot.arm_joints, q, m.ARM_JOINTS, self._speeds,
                                      strict=True):
                p.setJointMotorControl2(self.robot.body, j, p.POSITION_CONTROL,
                                        targetPosition=qi, force=spec.effort,
                                        maxVelocity=float(v), positionGain=0.3,
                                        velocityGain=1.0, physicsClientId=self.world.client)
        self.status = Control(RUNNING)
        return self.status

    def command_config(self, name: str) -> Control:
        """Move to a pre-recorded configuration (see `configurations()`)."""
        configs = configurations()
        if name not in configs:
            raise SimError(f"unknown arm configuration {name!r}; known: {', '.join(configs)}")
        return self.command_joints(configs[name])

    def command_tcp(self, x: float, y: float, z: float, yaw: float = 0.0, frame: str = "world",
                    pitch: float | None = None, min_z: float = 0.0) -> ik.IKResult:
        """Move the tool centre point to (x, y, z) with gripper yaw; IK in the base frame."""
        bx, by, byaw = self._to_base(x, y, yaw, frame)
        res = ik.solve(bx, by, z, byaw, pitch, min_z)
        if not res.ok:
            self.status = Control(FAILED, "IK_UNREACHABLE")
            self.last_ik = res
            return res
        self.last_ik = res
        self.command_joints(res.q)
        return res

    def approach(self, x: float, y: float, z: float, yaw: float = 0.0, frame: str = "world",
                 back: float = 0.08, min_z: float = 0.0,
                 jaw: float | None = None) -> tuple[ik.IKResult, ik.IKResult]:
        """IK (pre, at) for a straight approach along the tool axis; no motion (see ik)."""
        bx, by, byaw = self._to_base(x, y, yaw, frame)
        return ik.solve_approach(bx, by, z, byaw, back, min_z, jaw)

    def _to_base(self, x: float, y: float, yaw: float, frame: str) -> tuple[float, float, float]:
        if frame == "world":
            bx, by, _ = self.robot.world_to_base(x, y)
            return bx, by, yaw - self.robot.base_pose()[2]
        if frame == "base":
            return x, y, yaw
        raise SimError(f"unknown frame {frame!r} (world or base)")

    def joints(self) -> tuple[float, ...]:
        """Current joint angles."""
        return self.robot.arm_q()

    def tcp_world(self) -> np.ndarray:
        """World position of the tool centre point."""
        pos, orn = self.robot.link_pose("gripper_palm_link")
        rot = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
        return pos + rot[:, 2] * m.TCP_Z

    def update(self, dt: float) -> Control:
        """Advance the motion by one step."""
        if self.status.state != RUNNING or self.target is None:
            return self.status
        self._elapsed += dt
        cur = self.robot.arm_q()
        goal = self.target
        if self.world.mode == "kinematic":
            # Python floats, elementwise: the same IEEE operations as numpy's clip and add.
            moved = []
            for g, c, v in zip(goal, cur, self._speed_list, strict=True):
                lim = v * dt
                moved.append(c + min(max(g - c, -lim), lim))
            cur = tuple(moved)
            self.robot.set_arm_q(cur)
        err = max(abs(g - c) for g, c in zip(goal, cur, strict=True))
        if err < JOINT_TOL:
            self.status = Control(DONE, progress=1.0)
        elif self._elapsed > self._budget:
            self.status = Control(FAILED, "TIMEOUT", self.status.progress)
        else:
            self.status = Control(RUNNING, progress=round(1.0 - err / self._start_span, 4))
        return self.status

    def steps_left(self) -> int | None:
        """Kinematic mode: steps until the running motion arrives (or times out), so the
        world may jump there in one update (the same joint values as step by step); 1 in
        dynamic mode; None when nothing runs."""
        if self.status.state != RUNNING or self.target is None:
            return None
        if self.world.mode != "kinematic":
            return 1
        dt = self.world.dt
        k = 0.0
        for g, c, v in zip(self.target, self.robot.arm_q(), self._speed_list, strict=True):
            d = abs(g - c)
            if d >= JOINT_TOL:
                k = max(k, math.floor((d - JOINT_TOL) / (v * dt)) + 1.0)
        timeout = math.floor((self._budget - self._elapsed) / dt) + 1
        return max(1, int(min(k, timeout)))

    def hold_current(self) -> None:
        """Dynamic mode: keep the joints where they are (after set-up teleports)."""
        q = self.robot.arm_q()
        self.target = q
        if self.world.mode == "dynamic":
            for j, qi, spec in zip(self.robot.arm_joints, q, m.ARM_JOINTS, strict=True):
                p.setJointMotorControl2(self.robot.body, j, p.POSITION_CONTROL,
                                        targetPosition=qi, force=spec.effort,
                                        maxVelocity=m.ARM_VELOCITY, positionGain=0.3,
                                        velocityGain=1.0, physicsClientId=self.world.client)
