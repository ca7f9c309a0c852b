"""A grasp of every object type holds through a 2 m drive; release puts it down again."""

from __future__ import annotations

import math

import pybullet as p
import pytest

from sim.world import World

TYPES = ["F20_20_B", "F20_20_G", "S40_40_B", "S40_40_G", "M20_100", "M20", "M30", "R20"]


def _drive_2m(w: World, goal: tuple[float, float]) -> None:
    _, _, th = w.robot.base_pose()
    start = w.odometry.distance_m
    w.base.command_goto(*goal, th)
    w.run_until_idle(40)
    assert w.base.status.done, w.base.status
    assert w.odometry.distance_m - start >= 2.0


@pytest.mark.parametrize("mode", ["dynamic", "kinematic"])
def test_every_type_holds_through_a_2m_drive(mode, pick):
    with World(mode=mode, seed=5) as w:
        # Tables at 0.05 (S2, S6) and 0.15 m (S3).
        w.populate({"S2": TYPES[:3], "S3": TYPES[3:5], "S6": TYPES[5:]})
        for place, goal in (("S2", (0.6, -10.6)), ("S3", (-0.2, -11.0)), ("S6", (0.3, -11.3))):
            for name in sorted(n for n in w.objects if w.object_place(n) == place):
                pl = w.arena.places[place]
                w.robot.set_base_pose(*pl.pose)
                w.arm.command_config("folded")
                w.run_until_idle(10)
                assert pick(w, name, pl.table.height), (mode, name)
                assert w.grasp_monitor.finger_contacts() == (True, True)
                _drive_2m(w, goal)
                assert w.grasp_monitor.holding() == name, (mode, name)
                assert w.object_place(name) == "gripper"
                # Let go over the floor: it lands there.
                w.gripper.release()
                w.run_until_idle(5)
                w.step(120)
                assert w.grasp_monitor.holding() is None
                assert w.object_place(name) == "floor", (mode, name, w.object_pose(name))
                w.clear_object(name)  # out of the way of the next drive


def test_empty_close_grasps_nothing():
    with World(mode="dynamic", seed=0) as w:
        w.gripper.close()
        w.run_until_idle(5)
        assert w.gripper.status.done and w.gripper.holding is None
        assert w.gripper.width() == pytest.approx(0.0, abs=1e-3)
        w.gripper.open()
        w.run_until_idle(5)
        assert w.gripper.width() == pytest.approx(2 * w.robot.finger_travel, abs=1e-3)


def test_stage_on_platform_and_ride(pick):
    with World(mode="dynamic", seed=2) as w:
        w.populate({"S1": ["S40_40_G"]})
        pl = w.arena.places["S1"]
        w.robot.set_base_pose(*pl.pose)
        assert pick(w, "s40_40_g-1", pl.table.height)
        for config in ("pre_platform_left", "platform_left"):
            w.arm.command_config(config)
            w.run_until_idle(10)
        w.gripper.release()
        w.run_until_idle(5)
        w.arm.command_config("folded")
        w.run_until_idle(10)
        assert w.platform.contents()["platform-left"] == "s40_40_g-1"
        before = w.robot.world_to_base(*w.body_position(w.objects["s40_40_g-1"].body))
        w.base.command_place("S2")
        w.run_until_idle(60)
        assert w.base.status.done
        assert w.object_place("s40_40_g-1") == "platform-left"
        after = w.robot.world_to_base(*w.body_position(w.objects["s40_40_g-1"].body))
        assert math.dist(before[:2], after[:2]) < 0.01  # rode along without sliding


@pytest.mark.parametrize("otype", ["S40_40_G", "M20"])
def test_dynamic_grasp_holds_the_object_where_the_fingers_closed(otype, pick):
    """The grasp constraint keeps the object where it was grasped, in the palm frame (it was
    set in the palm's URDF frame where PyBullet expects the centre-of-mass frame, and the
    object hung 27 mm further down the tool axis)."""
    with World(mode="dynamic", seed=5) as w:
        (name,) = w.populate({"S2": [otype]})
        pl = w.arena.places["S2"]
        w.robot.set_base_pose(*pl.pose)
        assert pick(w, name, pl.table.height)
        w.step(240)
        palm = p.invertTransform(*w.robot.link_pose("gripper_palm_link"))
        obj = p.getBasePositionAndOrientation(w.objects[name].body, physicsClientId=w.client)
        held = p.multiplyTransforms(*palm, *obj)[0]
        grasped = w.gripper.rel[0]  # the object in the palm frame at the grasp
        assert math.dist(held, grasped) < 0.002, (held, grasped)
