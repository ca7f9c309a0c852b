"""Fact base <-> WorldState and fact base <-> JSON (a dump reloaded gives the same beliefs)."""

from __future__ import annotations

import json

from kb_scenarios import TASK_2016
from scripted_skills import ScriptedSkills

from agent.kb.executive import Executive
from agent.kb.snapshot import beliefs, planning_world
from domains.skill_contract import SkillResult
from domains.task_world import task_world
from domains.taskspec import parse_task
from domains.world import GoalSpec, WorldState
from planning.reference import load_cost_table


def test_world_round_trip_through_the_fact_base() -> None:
    world = WorldState(robot_at="s2", objects={"r20-1": "R20", "m20-1": "M20", "box-1": "BOX",
                                               "m30-1": "M30"},
                       on={"r20-1": "s1", "box-1": "s3"}, stored={"m20-1": "platform-middle"},
                       holding="m30-1", containers=frozenset({"box-1"}),
                       perceived=frozenset({"s2"}),
                       goals=(GoalSpec("R20", "s5"), GoalSpec("M20", "s3", into="box-1")))
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(world)
    back, ids = planning_world(ex.gateway)
    assert back == world
    assert ids == [1, 2]
    assert ("occupied", ("platform-middle",)) in beliefs(ex.gateway)
    assert ("gripper-is-free", ("gripper",)) not in beliefs(ex.gateway)


def test_a_given_up_object_on_the_platform_takes_its_slot_out_of_planning() -> None:
    world = WorldState(robot_at="s2", objects={"r20-1": "R20", "m20-1": "M20"},
                       on={"r20-1": "s1"}, stored={"m20-1": "platform-left"},
                       goals=(GoalSpec("R20", "s5"), GoalSpec("M20", "s5")))
    ex = Executive("give-up-after-k", costs=load_cost_table())
    ex.start(world)
    ex.gateway.assert_fact("object-status", name="m20-1", status="LOST")
    lost, _ = planning_world(ex.gateway)  # LOST on the platform: still planned with
    assert lost.stored == {"m20-1": "platform-left"} and "platform-left" in lost.slots
    for fact in ex.gateway.find("object-status", name="m20-1"):
        ex.gateway.modify(fact, status="GIVEN-UP")
    back, _ = planning_world(ex.gateway)
    assert "m20-1" not in back.objects and back.stored == {}
    assert back.slots == ("platform-middle", "platform-right")


def test_task_world_round_trip() -> None:
    world = task_world(parse_task(TASK_2016))
    ex = Executive("rules-only", costs=load_cost_table())
    ex.start(world)
    assert planning_world(ex.gateway)[0] == world


def test_dump_reloads_to_the_same_beliefs_mid_episode() -> None:
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    skills = ScriptedSkills()
    for _ in range(5):  # five actions in: o1-1 staged, driving on
        (request,) = ex.step()
        ex.report(skills.answer(request))
    ex.step()
    data = json.loads(json.dumps(ex.dump()))
    copy = Executive("replan-on-failure", costs=load_cost_table())
    copy.restore(data)
    assert copy.dump() == data
    assert beliefs(copy.gateway) == beliefs(ex.gateway)
    assert planning_world(copy.gateway) == planning_world(ex.gateway)
    assert ("stored", ("o1-1", "platform-left")) in beliefs(copy.gateway)
    # the restored executive carries on: the outstanding request, then the rest of the plan
    (pending,) = copy.status().pending
    copy.report(SkillResult.success(pending))
    while not copy.status().done:
        for request in copy.step():
            copy.report(skills.answer(request))
    assert copy.status().state == "COMPLETED"
    finals = {e["id"] for e in copy.events if e.get("state") == "FINAL"}
    assert len(finals) == 19
    assert len(skills.requests) == 5 + 13  # the 6th was answered directly above
