"""Planner expansion: validated plans become plan-action facts; planning outcomes become goal
outcomes with a reason; the execution interface's misuse and monitor behaviour."""

from __future__ import annotations

import pytest
from kb_scenarios import TASK_2016

from agent.kb.executive import Executive
from agent.kb.snapshot import beliefs
from domains.errors import RulesError, SkillError
from domains.skill_contract import Observation, SkillResult
from domains.taskspec import parse_task
from domains.world import GoalSpec, WorldState
from planning.reference import load_cost_table


def _one_object(**kwargs: object) -> WorldState:
    return WorldState(robot_at="start", objects={"r20-1": "R20"}, on={"r20-1": "s1"},
                      goals=(GoalSpec("R20", "s5"),), **kwargs)  # type: ignore[arg-type]


def test_plan_becomes_plan_actions_and_the_first_request() -> None:
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    (request,) = ex.step()
    assert (request.action, request.args) == ("move_base_safe", ("start", "s1", "youbot",
                                                                 "gripper"))
    call = ex.expansion.calls[0]
    assert (call.status, call.outcome, call.cost, call.length) == ("solved", "EXPANDED", 31, 19)
    actions = sorted(ex.gateway.facts("plan-action"), key=lambda f: f["order"])
    assert [str(f["action-name"]) for f in actions[:3]] == ["move_base_safe",
                                                            "perceive_location", "pick"]
    assert [str(f["state"]) for f in actions] == ["RUNNING"] + ["PENDING"] * 18
    assert {str(t["assigned"]) for t in ex.status().task_goals} == {"o1-1", "o2-1", "o3-1"}


def test_unsolvable_goal_is_rejected_with_the_reason() -> None:
    ex = Executive("replan-on-failure", costs=load_cost_table(), planner_config="fast")
    ex.start(_one_object(slots=()))  # no platform: the robot cannot drive holding it
    assert ex.step() == []
    (goal,) = ex.status().goals
    assert goal.outcome == "REJECTED"
    assert goal.message.startswith("planner unsolvable")
    assert ex.status().state == "FAILED"
    assert "last goal: planner unsolvable" in ex.status().message


def test_timeout_fails_the_goal_without_replanning() -> None:
    # 1 ms for 25 objects: the planner's deadline passes at its first 5 ms poll, long
    # before any search can have written a plan. (Five objects with 10 ms found a plan
    # once in CI on a quiet machine: the test depended on the machine's speed.)
    from planning.randomtask import random_world

    ex = Executive("replan-on-failure", costs=load_cost_table(), time_limit_s=0.001)
    ex.start(random_world(25, seed=0))
    assert ex.step() == []
    (goal,) = ex.status().goals
    assert (goal.outcome, goal.message.split(":")[0]) == ("FAILED", "planner timeout")


def test_planning_layer_error_becomes_a_failed_goal() -> None:
    world = WorldState(robot_at="start", objects={"r20-1": "R20"}, on={"r20-1": "s1"},
                       goals=(GoalSpec("M20", "s5"),))  # no M20 anywhere
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(world)
    ex.step()
    (task_goal,) = ex.status().task_goals
    assert task_goal["state"] == "UNACHIEVABLE"  # the rules saw it before the planner
    assert ex.status().state == "FAILED"


def test_expansion_bug_surfaces_as_rules_error() -> None:
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(_one_object())

    def broken(_goal_id: object) -> None:
        raise KeyError("snapshot bug")

    ex.gateway.set_handler("plan-goal", broken)
    with pytest.raises(RulesError, match=r"\(plan-goal\) raised KeyError: 'snapshot bug'"):
        ex.step()


def test_report_for_unknown_request_is_misuse() -> None:
    ex = Executive("rules-only", costs=load_cost_table())
    ex.start(_one_object())
    ex.step()
    with pytest.raises(SkillError, match="unknown skill request #999"):
        ex.report(SkillResult(999, "SUCCEEDED"))
    with pytest.raises(ValueError, match="outcome must be one of"):
        SkillResult(1, "MAYBE")
    with pytest.raises(RulesError, match="start called twice"):
        ex.start(_one_object())


def test_object_seen_elsewhere_moves_the_belief_and_triggers_a_mismatch_replan() -> None:
    ex = Executive("replan-on-mismatch", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    (request,) = ex.step()  # move to s1
    ex.report(SkillResult.success(request))
    ex.observe(Observation.seen_at("s3", "o2-1"))  # o2 is not on s4 but on s3
    (request,) = ex.step()
    assert ("on", ("o2-1", "s3")) in beliefs(ex.gateway)
    assert ("on", ("o2-1", "s4")) not in beliefs(ex.gateway)
    goals = ex.status().goals
    assert goals[0].outcome == "FAILED"
    assert goals[0].message.startswith("mismatch: (on o2-1 s4) no longer holds")
    assert goals[1].mode == "DISPATCHED"
    assert request.action == "perceive_location"  # the new plan starts at s1
    assert ex.expansion.calls[1].config == "fast"


def test_skill_failure_with_reason_code_reaches_the_goal_message() -> None:
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(_one_object())
    (request,) = ex.step()
    ex.report(SkillResult.failure(request, "NAV_BLOCKED", "door closed"))
    ex.step()
    first = ex.status().goals[0]
    assert first.message == "move_base_safe start s1 youbot gripper: NAV_BLOCKED door closed"


def test_object_missed_by_perception_then_seen_again_is_reopened() -> None:
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    (request,) = ex.step()  # move to s1
    ex.report(SkillResult.success(request))
    ex.observe(Observation.seen_at("s1"))  # o1-1 not seen: lost
    ex.step()
    assert ex.status().task_goals[0]["state"] == "UNACHIEVABLE"
    assert ("on", ("o1-1", "s1")) not in beliefs(ex.gateway)
    ex.observe(Observation.seen_at("s1", "o1-1"))  # there after all
    ex.step()
    assert ex.status().task_goals[0]["state"] == "OPEN"
    assert ("on", ("o1-1", "s1")) in beliefs(ex.gateway)
    assert [e["kind"] for e in ex.new_events()][:2] == ["task", "goal"]
    assert ex.new_events() == []


def test_mismatch_during_a_running_skill_waits_for_its_result() -> None:
    ex = Executive("replan-on-mismatch", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    for _ in range(4):  # move, perceive, pick, stage o1-1
        (request,) = ex.step()
        ex.report(SkillResult.success(request))
    (running,) = ex.step()  # the move to the next source is running
    assert running.action == "move_base_safe"
    ex.observe(Observation.platform())  # o1-1 fell off while driving
    assert ex.step() == []  # nothing new while the move runs
    assert ex.status().goals[0].mode == "DISPATCHED"
    ex.report(SkillResult.success(running))
    (first_of_new_plan,) = ex.step()
    goals = ex.status().goals
    assert goals[0].outcome == "FAILED" and goals[0].message.startswith("mismatch: (stored o1-1")
    assert first_of_new_plan.goal_id == goals[1].id
    assert first_of_new_plan.action == "perceive_location"  # continue with the other two
    assert ex.status().task_goals[0]["state"] == "UNACHIEVABLE"
