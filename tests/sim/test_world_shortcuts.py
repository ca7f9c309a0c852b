"""The exact shortcuts of the world's per-tick queries give what the plain code gives:
object places from one position read (`World.object_places`), the robot's remembered joint
states and link frames (`Robot.forget`), and the arm's Python-float kinematic step."""

from __future__ import annotations

import math

import numpy as np
import pybullet as p
import pytest

from sim import model as m
from sim.arm import JOINT_TOL
from sim.robot import SLOTS
from sim.world import World

INITIAL = {"S1": ["R20", "M20", "R20"], "S2": ["F20_20_B", "CONTAINER_B"]}


def _plain_place(w: World, name: str) -> str | None:
    """The former `World.object_place`: full object pose, slot, table, floor."""
    if name == w.gripper.holding:
        return "gripper"
    pos = np.array(p.getBasePositionAndOrientation(w.objects[name].body,
                                                   physicsClientId=w.client)[0])
    top = m.slot_height()
    if top - 0.01 < pos[2] < top + 0.08:
        bx, by, _ = w.robot.world_to_base(pos[0], pos[1])
        for slot in SLOTS:
            sx, sy = m.SLOT_XY[slot]
            if abs(bx - sx) <= m.SLOT_HALF[0] and abs(by - sy) <= m.SLOT_HALF[1]:
                return slot
    pose = w.object_pose(name)
    for place_name, table in w.arena.tables().items():
        c, s = math.cos(table.yaw), math.sin(table.yaw)
        u = c * (pose.x - table.x) + s * (pose.y - table.y)
        v = -s * (pose.x - table.x) + c * (pose.y - table.y)
        if (abs(u) <= table.size_x / 2 and abs(v) <= table.size_y / 2
                and table.height - 0.01 <= pose.z <= table.height + 0.15):
            return place_name
    return "floor" if pose.z < 0.10 else None


def _check_robot(w: World) -> None:
    """Every remembered read equals a fresh PyBullet query."""
    r = w.robot
    fresh = p.getJointStates(r.body, r.base_joints, physicsClientId=w.client)
    th = fresh[2][0]
    assert r.base_pose() == (fresh[0][0], fresh[1][0], math.atan2(math.sin(th), math.cos(th)))
    assert r.base_velocity() == tuple(s[1] for s in fresh)
    arm = p.getJointStates(r.body, r.arm_joints, physicsClientId=w.client)
    assert r.arm_q() == tuple(s[0] for s in arm)
    fingers = p.getJointStates(r.body, r.finger_joints, physicsClientId=w.client)
    assert r.finger_q() == tuple(s[0] for s in fingers)
    for link in r.link:
        if r.link[link] < 0:
            continue
        st = p.getLinkState(r.body, r.link[link], computeForwardKinematics=True,
                            physicsClientId=w.client)
        pos, orn = r.link_pose(link)
        assert tuple(pos) == st[4] and orn == st[5]
        cpos, corn = r.link_com_pose(link)
        assert tuple(cpos) == st[0] and corn == st[1]


def _check_places(w: World) -> None:
    places = w.object_places()
    assert list(places) == list(w.objects)
    for name in w.objects:
        assert places[name] == _plain_place(w, name) == w.object_place(name)


@pytest.mark.parametrize("mode", ["kinematic", "dynamic"])
def test_remembered_reads_and_places_match_pybullet(mode):
    with World(mode=mode, seed=3) as w:
        w.populate(INITIAL)
        w.put_on_slot("r20-2", "platform-middle")
        w.move_object("m20-1", 0.3, 0.2, 0.02, 0.4)  # on the floor
        _check_places(w)
        _check_robot(w)
        w.base.command_place("S2")
        w.arm.command_config("look_at_workspace")
        w.gripper.close()
        for _ in range(40):
            (w.advance if mode == "kinematic" else w.step)()
            _check_robot(w)
            _check_places(w)
        w.robot.set_base_pose(1.0, 0.5, 7.0)  # yaw beyond pi: base_pose wraps it
        _check_robot(w)
        w.robot.set_finger_q(0.004)
        _check_robot(w)
        _check_places(w)
        w.robot.set_arm_q((0.5, 1.0, -1.0, 1.5, 2.0))  # the base's frames stay remembered
        _check_robot(w)
        w.robot.set_finger_q(0.001)
        _check_robot(w)


def test_arm_step_matches_numpy_reference():
    """The kinematic arm step (Python floats) against the former numpy step."""
    with World(mode="kinematic") as w:
        arm = w.arm
        arm.command_config("look_at_workspace")
        dt = w.dt
        for i in range(200):
            if not arm.status.running:
                break
            n = (1, 3, 7, 20, 1, 50)[i % 6]
            cur = np.array(w.robot.arm_q())
            goal = np.array(arm.target)
            dist = np.abs(goal - cur)
            per = arm._speeds * dt
            k = float(np.max(np.where(dist >= JOINT_TOL, np.floor((dist - JOINT_TOL) / per) + 1,
                                      0)))
            timeout = math.floor((arm._budget - arm._elapsed) / dt) + 1
            assert arm.steps_left() == max(1, int(min(k, timeout)))
            step = np.clip(goal - cur, -arm._speeds * (n * dt), arm._speeds * (n * dt))
            want = cur + step
            arm.update(n * dt)
            assert w.robot.arm_q() == tuple(float(v) for v in want)
        assert arm.status.state == "DONE"
