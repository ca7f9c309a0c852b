"""Each skill fails with the right reason code under the matching fault (rate 1.0 profiles) or
misuse of its preconditions, and says so in its observations."""

from __future__ import annotations

import dataclasses
import math

import pytest
from skillkit import GRIPPER, ROBOT, make_world

from sim.faults import FaultProfile
from sim.placement import GAP
from skills.memory import Seen, memory_for
from skills.runner import run_skill

MISS = FaultProfile("miss", perception_miss=1.0)
SLIP = FaultProfile("slip", grasp_slip=1.0)
BLOCK = FaultProfile("block", blocked_path=1.0)


def _picked(w, obj="r20-1", loc="s1"):
    assert run_skill(w, "perceive_location", loc, ROBOT, GRIPPER).succeeded
    out = run_skill(w, "pick", obj, loc, ROBOT, GRIPPER)
    assert out.succeeded, out
    return out


def test_perception_miss_gives_object_not_perceived_on_pick(worlds):
    w = make_world("S1", ["R20", "M20"], faults=MISS)
    worlds.append(w)
    seen = run_skill(w, "perceive_location", "s1", ROBOT, GRIPPER)
    assert seen.succeeded and seen.observations.objects_at == ()  # a finding, not a failure
    assert [e.kind for e in w.events].count("perception_miss") >= 2
    out = run_skill(w, "pick", "r20-1", "s1", ROBOT, GRIPPER)
    assert out.reason == "OBJECT_NOT_PERCEIVED" and "no R20 seen at s1" in out.message
    assert out.observations.holding is None


def test_pick_without_perceiving_is_object_not_perceived(worlds):
    w = make_world("S1", ["R20"])
    worlds.append(w)
    out = run_skill(w, "pick", "r20-1", "s1", ROBOT, GRIPPER)
    assert out.reason == "OBJECT_NOT_PERCEIVED" and "not perceived" in out.message


@pytest.mark.parametrize("mode,seed", [("kinematic", 0), ("kinematic", 1), ("dynamic", 0)])
def test_grasp_slip_gives_grasp_lost(worlds, mode, seed):
    w = make_world("S1", ["R20"], mode=mode, faults=SLIP, seed=seed)
    worlds.append(w)
    assert run_skill(w, "perceive_location", "s1", ROBOT, GRIPPER).succeeded
    outs = [run_skill(w, "pick", "r20-1", "s1", ROBOT, GRIPPER)]
    if outs[0].succeeded:  # the slip happens within 0.03..0.40 m of TCP travel: maybe later
        outs.append(run_skill(w, "stage", "r20-1", "platform-left", GRIPPER))
    assert outs[-1].reason == "GRASP_LOST", outs
    assert outs[-1].observations.holding is None
    assert [e.kind for e in w.events] == ["grasp_slip"]
    assert w.object_place("r20-1") not in ("gripper", "platform-left")


def test_a_place_dependent_slip_fires_where_the_object_is_grasped(worlds):
    # The rate is looked up at the table the object stands on when the gripper closes
    # (it was looked up after the grasp, at "gripper", so `places:` rates never fired).
    slip_s1 = FaultProfile("slip-s1", places=(("S1", (("grasp_slip", 1.0),)),))
    w = make_world("S1", ["R20"], faults=slip_s1)
    worlds.append(w)
    assert run_skill(w, "perceive_location", "s1", ROBOT, GRIPPER).succeeded
    outs = [run_skill(w, "pick", "r20-1", "s1", ROBOT, GRIPPER)]
    if outs[0].succeeded:
        outs.append(run_skill(w, "stage", "r20-1", "platform-left", GRIPPER))
    assert outs[-1].reason == "GRASP_LOST", outs
    assert [e.kind for e in w.events] == ["grasp_slip"]
    elsewhere = make_world("S1", ["R20"], faults=FaultProfile(
        "slip-s2", places=(("S2", (("grasp_slip", 1.0),)),)))
    worlds.append(elsewhere)
    _picked(elsewhere)
    assert [e.kind for e in elsewhere.events] == []


@pytest.mark.parametrize("mode", ["kinematic", "dynamic"])
def test_blocked_path_gives_nav_blocked(worlds, mode):
    w = make_world("S1", ["R20"], mode=mode, faults=BLOCK, at="START")
    worlds.append(w)
    memory_for(w).record("start", [])
    out = run_skill(w, "move_base_safe", "start", "s1", ROBOT, GRIPPER)
    assert out.reason == "NAV_BLOCKED" and "BLOCKED" in out.message
    assert [e.kind for e in w.events][:1] == ["blocked_path"]
    assert not memory_for(w).perceived("start")  # the robot moved: memory forgotten


def test_unreachable_object_gives_ik_unreachable(worlds):
    w = make_world("S1", ["R20"])
    worlds.append(w)
    true = w.object_pose("r20-1")
    x, y, _ = w.robot.base_to_world(0.95, 0.0)  # beyond the arm's reach, still "on the table"
    memory_for(w).record("s1", [Seen("R20", dataclasses.replace(true, x=x, y=y), 100)])
    out = run_skill(w, "pick", "r20-1", "s1", ROBOT, GRIPPER)
    assert out.reason == "IK_UNREACHABLE"
    assert out.states[-1] == "PREGRASP_IK"  # failed before moving the arm


def test_wrong_pose_gives_grasp_failed(worlds):
    w = make_world("S1", ["R20"])
    worlds.append(w)
    true = w.object_pose("r20-1")
    x, y, _ = w.robot.world_to_base(true.x, true.y)
    wx, wy, _ = w.robot.base_to_world(x - 0.08, y)  # 8 cm short: nothing between the fingers
    memory_for(w).record("s1", [Seen("R20", dataclasses.replace(true, x=wx, y=wy), 100)])
    out = run_skill(w, "pick", "r20-1", "s1", ROBOT, GRIPPER)
    assert out.reason == "GRASP_FAILED" and out.states[-1] == "VERIFY_GRASP"
    assert w.object_place("r20-1") == "S1"


def test_stage_on_occupied_slot_and_empty_gripper(worlds):
    w = make_world("S1", ["R20", "M20"])
    worlds.append(w)
    out = run_skill(w, "stage", "r20-1", "platform-left", GRIPPER)
    assert out.reason == "NOT_HOLDING"
    _picked(w)
    assert run_skill(w, "stage", "r20-1", "platform-left", GRIPPER).succeeded
    assert run_skill(w, "pick", "m20-1", "s1", ROBOT, GRIPPER).succeeded
    out = run_skill(w, "stage", "m20-1", "platform-left", GRIPPER)
    assert out.reason == "SLOT_OCCUPIED" and "holds a R20" in out.message
    assert out.observations.holding == "M20"
    assert out.observations.platform["platform-left"] == "R20"
    out = run_skill(w, "pick", "r20-1", "s1", ROBOT, GRIPPER)
    assert out.reason == "GRIPPER_NOT_FREE"


def test_unstage_from_empty_slot_and_place_with_empty_gripper(worlds):
    w = make_world("S1", ["R20"])
    worlds.append(w)
    assert run_skill(w, "unstage", "r20-1", "platform-right", GRIPPER).reason == "SLOT_EMPTY"
    assert run_skill(w, "place", "r20-1", "s1", ROBOT, GRIPPER).reason == "NOT_HOLDING"
    assert run_skill(w, "insert", "r20-1", "container_b-1", GRIPPER, ROBOT,
                     "s1").reason == "NOT_HOLDING"


def test_insert_without_a_perceived_container_and_outside_it(worlds):
    w = make_world("S1", ["R20", "CONTAINER_B"])
    worlds.append(w)
    _picked(w)
    mem = memory_for(w)
    box = mem.of_type("s1", "CONTAINER_B")[0]
    mem.remove("s1", box)
    out = run_skill(w, "insert", "r20-1", "container_b-1", GRIPPER, ROBOT, "s1")
    assert out.reason == "OBJECT_NOT_PERCEIVED" and out.observations.holding == "R20"
    # The container is believed 14 cm from where it is: the peg lands beside it.
    bx, by, _ = w.robot.world_to_base(box.pose.x, box.pose.y)
    far = 0.14 if by < 0 else -0.14
    wx, wy, _ = w.robot.base_to_world(bx, by + far)
    mem.add("s1", dataclasses.replace(box, pose=dataclasses.replace(box.pose, x=wx, y=wy)))
    out = run_skill(w, "insert", "r20-1", "container_b-1", GRIPPER, ROBOT, "s1")
    assert out.reason == "INSERT_FAILED", out


def test_time_budget_of_a_real_skill(worlds):
    w = make_world("S1", ["R20"], at="START")
    worlds.append(w)
    out = run_skill(w, "move_base_safe", "start", "s1", ROBOT, GRIPPER, budget_s=2.0)
    assert out.reason == "TIMEOUT" and out.sim_s == pytest.approx(2.0, abs=0.01)
    w.step(10)
    assert not w.base.status.running  # a failed skill stops the base


def test_platform_drop_shows_in_the_move_observations_and_unstage_fails(worlds):
    w = make_world("S1", ["R20"], faults=FaultProfile("drop", platform_drop_per_m=0.9))
    worlds.append(w)
    _picked(w)
    assert run_skill(w, "stage", "r20-1", "platform-middle", GRIPPER).succeeded
    move = run_skill(w, "move_base_safe", "s1", "s2", ROBOT, GRIPPER)
    assert move.succeeded
    assert move.observations.platform["platform-middle"] is None  # it fell off on the way
    assert "platform_drop" in [e.kind for e in w.events]
    out = run_skill(w, "unstage", "r20-1", "platform-middle", GRIPPER)
    assert out.reason == "SLOT_EMPTY"


@pytest.mark.parametrize("side,adjusts", [(0.30, True), (0.40, False)])
def test_object_beyond_reach_adjusts_the_base_once_or_gives_up(worlds, side, adjusts):
    w = make_world("S1", ["R20"])
    worlds.append(w)
    x, y, th = w.robot.base_pose()
    true = w.object_pose("r20-1")
    by = w.robot.world_to_base(true.x, true.y)[1]
    s = -math.copysign(side, by)  # the robot stands `side` m further along the table
    w.robot.set_base_pose(x - math.sin(th) * s, y + math.cos(th) * s, th)
    assert run_skill(w, "perceive_location", "s1", ROBOT, GRIPPER).succeeded
    out = run_skill(w, "pick", "r20-1", "s1", ROBOT, GRIPPER)
    if adjusts:
        assert out.succeeded, out
        assert out.states.count("ADJUST_BASE") == 1 and out.states.count("PREGRASP_IK") == 2
    else:
        assert out.reason == "IK_UNREACHABLE" and "ADJUST_BASE" not in out.states


def test_base_shuffles_at_one_table_stay_within_the_bound_of_its_navigation_pose(worlds):
    # An earlier pick at S3 left the base 2.7 cm towards the table; an object deep on the
    # table (out of reach from there) asks for more. The base may end at most 3 cm from
    # the navigation pose towards the table, not 5.4 cm (the bumper then nearly touches
    # the table): the pick gives up instead.
    w = make_world("S3", ["R20"])
    worlds.append(w)
    nx, ny, th = w.arena.places["S3"].pose
    c, s = math.cos(th), math.sin(th)
    w.robot.set_base_pose(nx + 0.027 * c, ny + 0.027 * s, th)
    pose = w.object_pose("r20-1")
    w.move_object("r20-1", nx + 0.50 * c, ny + 0.50 * s, pose.z, th + 0.3)
    assert run_skill(w, "perceive_location", "s3", ROBOT, GRIPPER).succeeded
    out = run_skill(w, "pick", "r20-1", "s3", ROBOT, GRIPPER)
    x, y, _ = w.robot.base_pose()
    forward = (x - nx) * c + (y - ny) * s
    assert 0.027 - 0.002 <= forward <= 0.03 + 0.002, (forward, out.states)
    assert out.reason == "IK_UNREACHABLE", out


def test_a_path_blocked_briefly_is_waited_out(worlds):
    brief = FaultProfile("brief-block", blocked_path=1.0, blocked_duration_s=6.0)
    w = make_world("S1", ["R20"], mode="kinematic", faults=brief, at="START")
    worlds.append(w)
    out = run_skill(w, "move_base_safe", "start", "s1", ROBOT, GRIPPER)
    assert out.succeeded, out
    assert "WAIT_FOR_CLEAR" in out.states
    assert [e.kind for e in w.events][:1] == ["blocked_path"]


def test_blocked_path_fails_only_after_the_patience(worlds):
    from skills.move_base_safe import PATIENCE_S

    w = make_world("S1", ["R20"], mode="kinematic", faults=BLOCK, at="START")
    worlds.append(w)
    out = run_skill(w, "move_base_safe", "start", "s1", ROBOT, GRIPPER)
    assert out.reason == "NAV_BLOCKED"
    assert out.sim_s >= PATIENCE_S


def test_place_keeps_clear_of_a_sighting_perception_could_not_name(worlds):
    w = make_world("S1", ["R20", "M20"])
    worlds.append(w)
    assert run_skill(w, "perceive_location", "s1", ROBOT, GRIPPER).succeeded
    other = next(s for s in memory_for(w).at("s1") if s.type == "M20")
    assert run_skill(w, "pick", "r20-1", "s1", ROBOT, GRIPPER).succeeded
    # the M20 left on the table was seen but not named (a misclassification as "unknown")
    memory_for(w).record("s1", [dataclasses.replace(other, type="unknown")])
    out = run_skill(w, "place", "r20-1", "s1", ROBOT, GRIPPER)
    assert out.succeeded, out
    assert w.object_place("r20-1") == "S1"


@pytest.mark.parametrize("seed", range(4, 11))  # 4, 7, 8, 9 and 10 came too close before
def test_place_on_a_table_not_perceived_since_arriving_keeps_clear_of_what_stands_there(
        worlds, seed):
    # Bench-5 task 5 seed 3: two objects were placed on S1 before anyone had looked at it;
    # the second went 2.6 cm from the M20_100 the task put there, the pick of the M20_100
    # closed on both (and took the other), and three views later the two read as one.
    # place now looks at a table it has not perceived since the robot came.
    w = make_world("S1", ["R20", "M20_100", "F20_20_G", "M20"], seed=seed)
    worlds.append(w)
    _picked(w)
    memory_for(w).forget()  # as after a drive: nothing on S1 is known
    out = run_skill(w, "place", "r20-1", "s1", ROBOT, GRIPPER)
    assert out.succeeded, out
    mine = w.object_pose("r20-1")
    for name, obj in w.objects.items():
        if name == "r20-1":
            continue
        other = w.object_pose(name)
        need = (w.catalogue["R20"].size[1] + w.catalogue[obj.type].size[1]) / 2 + GAP / 2
        assert math.hypot(mine.x - other.x, mine.y - other.y) >= need, (name, seed)


def test_unstage_checks_the_slot_against_what_was_believed_staged_not_the_true_type(worlds):
    # The platform check compared the true type on the slot with the action's: the agent
    # acted on the simulator's truth. It now compares the type its stage believed it put
    # there (a misclassified pick stages an R20 believed an M20), and the platform
    # monitor's occupancy.
    w = make_world("S1", ["R20"])
    worlds.append(w)
    _picked(w)
    assert run_skill(w, "stage", "m20-1", "platform-left", GRIPPER).succeeded
    assert memory_for(w).staged == {"platform-left": "M20"}
    out = run_skill(w, "unstage", "r20-1", "platform-left", GRIPPER)
    assert out.reason == "SLOT_EMPTY" and "holds M20, not a R20" in out.message
    out = run_skill(w, "unstage", "m20-1", "platform-left", GRIPPER)
    assert out.succeeded, out
    assert out.observations.holding == "R20"  # the grasp monitor reads what it holds
    assert memory_for(w).staged == {}
