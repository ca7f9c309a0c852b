"""One object carried by calling the skills directly: pick -> stage -> move -> unstage -> place,
and the compact domain's macros doing the same."""

from __future__ import annotations

import pytest
from skillkit import GRIPPER, ROBOT, make_world

from domains.catalogue import UNKNOWN, load_catalogue
from sim.arm import configurations
from sim.robot import Pose
from skills.memory import Seen, memory_for
from skills.perceive_location import merge
from skills.runner import run_skill


def _carry(w, obj: str = "r20-1") -> list:
    steps = [("perceive_location", "s1", ROBOT, GRIPPER),
             ("pick", obj, "s1", ROBOT, GRIPPER),
             ("stage", obj, "platform-right", GRIPPER),
             ("move_base_safe", "s1", "s2", ROBOT, GRIPPER),
             ("unstage", obj, "platform-right", GRIPPER),
             ("place", obj, "s2", ROBOT, GRIPPER)]
    outs = []
    for step in steps:
        out = run_skill(w, *step)
        assert out.succeeded, out
        outs.append(out)
    return outs


def test_kinematic_carry_between_tables(worlds):
    w = make_world("S1", ["R20", "M20"], seed=5)
    worlds.append(w)
    outs = _carry(w)
    move = outs[3]
    assert move.observations.platform["platform-right"] == "R20"  # carried along
    assert move.observations.location == "s2" and move.sim_s > 3
    assert not memory_for(w).perceived("s1")
    assert w.object_place("r20-1") == "S2" and w.object_place("m20-1") == "S1"
    x, y, _ = w.robot.base_pose()
    gx, gy, _ = w.arena.places["S2"].pose
    assert abs(x - gx) < 0.03 and abs(y - gy) < 0.03


def test_move_folds_the_arm_first(worlds):
    w = make_world("S1", ["R20"], seed=5)
    worlds.append(w)
    assert run_skill(w, "perceive_location", "s1", ROBOT, GRIPPER).succeeded
    out = run_skill(w, "move_base_safe", "s1", "s2", ROBOT, GRIPPER)
    assert out.succeeded and out.states == ("FOLD_ARM", "DRIVE", "VERIFY_POSE")
    folded = configurations()["folded"]
    assert max(abs(a - b) for a, b in zip(w.arm.joints(), folded, strict=True)) < 0.02


def test_compact_macros_carry_the_same_object(worlds):
    w = make_world("S1", ["R20"], seed=5)
    worlds.append(w)
    assert run_skill(w, "perceive_location", "s1", ROBOT, GRIPPER).succeeded
    out = run_skill(w, "pick_stage", "r20-1", "s1", ROBOT, GRIPPER, "n3", "n2")
    assert out.succeeded, out
    assert out.states == ("PICK", "STAGE")
    assert w.object_place("r20-1") == "platform-left"  # first free slot
    assert run_skill(w, "move_base_safe", "s1", "s2", ROBOT, GRIPPER).succeeded
    out = run_skill(w, "unstage_place", "r20-1", "s2", ROBOT, GRIPPER, "n2", "n3")
    assert out.succeeded, out
    assert w.object_place("r20-1") == "S2"


def test_compact_macro_failure_carries_the_step_reason(worlds):
    w = make_world("S1", ["R20", "CONTAINER_R"], seed=5)
    worlds.append(w)
    out = run_skill(w, "pick_insert", "r20-1", "container_r-1", "s1", ROBOT, GRIPPER)
    assert out.reason == "OBJECT_NOT_PERCEIVED" and out.message.startswith("pick:")
    assert run_skill(w, "perceive_location", "s1", ROBOT, GRIPPER).succeeded
    out = run_skill(w, "pick_insert", "r20-1", "container_r-1", "s1", ROBOT, GRIPPER)
    assert out.succeeded, out


@pytest.mark.slow
@pytest.mark.parametrize("otype", ["M30", "S40_40_G", "R20"])
def test_dynamic_carry_between_tables(worlds, otype):
    w = make_world("S1", [otype], mode="dynamic", seed=5)
    worlds.append(w)
    _carry(w, f"{otype.lower()}-1")
    assert w.object_place(f"{otype.lower()}-1") == "S2"


def test_same_seed_same_outcomes_and_state(worlds):
    runs = []
    for _ in range(2):
        w = make_world("S1", ["R20", "M20"], seed=11)
        worlds.append(w)
        outs = _carry(w)
        runs.append(([(o.action, o.outcome, o.states, round(o.sim_s, 9)) for o in outs],
                     w.state_hash()))
    assert runs[0] == runs[1]


def test_two_masks_of_one_view_stay_two_objects():
    # A crowded S1: an F20_20_G the camera could not name (cut by its neighbour) stood
    # 2.6 cm from an M20_100; merged within one view, the two were one M20_100.
    earlier = [Seen("M20_100", Pose(0.0, 0.0, 0.0, 0.0), 120, 0.5)]
    view = [Seen(UNKNOWN, Pose(0.013, -0.023, 0.0, 0.0), 260, 0.0),
            Seen("M20_100", Pose(0.001, 0.0, 0.0, 0.0), 130, 0.5),
            Seen("F20_20_B", Pose(0.05, 0.14, 0.0, 0.0), 170, 1.0)]
    first = merge([], view[:2])
    assert sorted(s.type for s in first) == ["M20_100", UNKNOWN]
    both = merge(earlier, view, catalogue=load_catalogue())
    assert sorted(s.type for s in both) == ["F20_20_B", "M20_100", UNKNOWN]
    assert [s.pixels for s in both if s.type == "M20_100"] == [130]
