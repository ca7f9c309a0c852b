"""Perception memory: perceive writes, pick takes, place adds, a move forgets; one per world."""

from __future__ import annotations

from skillkit import GRIPPER, ROBOT, make_world

from sim.robot import Pose
from skills.memory import PerceptionMemory, Seen, memory_for
from skills.runner import run_skill


def test_memory_operations():
    mem = PerceptionMemory()
    a = Seen("R20", Pose(1.0, 2.0, 0.1), 50)
    b = Seen("R20", Pose(1.1, 2.0, 0.1), 300)
    c = Seen("M20", Pose(1.2, 2.0, 0.1), 80)
    assert not mem.perceived("s1") and mem.at("s1") == ()
    mem.record("S1", [a, b, c])
    assert mem.perceived("s1")
    assert mem.of_type("s1", "R20") == [b, a]  # most pixels first
    assert mem.near("s1", 1.0, 2.0, 0.05) == [a]
    mem.remove("s1", b)
    assert mem.of_type("s1", "R20") == [a]
    mem.add("s2", c)
    assert not mem.perceived("s2") and mem.at("s2") == (c,)
    mem.forget()
    assert mem.locations() == [] and not mem.perceived("s1")


def test_skills_share_the_world_memory_and_a_move_forgets(worlds):
    w = make_world("S1", ["R20", "M20"])
    worlds.append(w)
    mem = memory_for(w)
    assert memory_for(w) is mem
    out = run_skill(w, "perceive_location", "s1", ROBOT, GRIPPER)
    assert out.succeeded and mem.perceived("s1")
    assert sorted(s.type for s in mem.at("s1")) == ["M20", "R20"]
    assert sorted(s.type for s in out.observations.objects_at) == ["M20", "R20"]
    assert out.observations.location == "s1"
    assert run_skill(w, "pick", "r20-1", "s1", ROBOT, GRIPPER).succeeded
    assert [s.type for s in mem.at("s1")] == ["M20"]  # the picked one left the memory
    assert mem.grasp_offset_z > 0  # the TCP grasps above the rod's centre
    assert run_skill(w, "place", "r20-1", "s1", ROBOT, GRIPPER).succeeded
    assert sorted(s.type for s in mem.at("s1")) == ["M20", "R20"]  # placed: known again
    assert run_skill(w, "move_base_safe", "s1", "s2", ROBOT, GRIPPER).succeeded
    assert mem.locations() == []
    other = make_world("S1", ["R20"])
    worlds.append(other)
    assert memory_for(other) is not mem
    assert run_skill(w, "perceive_location", "s2", ROBOT, GRIPPER).succeeded
    w.rebuild()  # a rebuilt world starts with an empty memory
    assert memory_for(w) is not mem and memory_for(w).locations() == []
