"""Acceptance: each strategy x {all success, pick fails once, pick always fails, object lost
from the platform}: the exact plan-action state sequences, replans and goal outcomes.

Real CLIPS and real Fast Downward; the skills are scripted test doubles.
"""

from __future__ import annotations

import pytest
from kb_scenarios import (
    HAPPY,
    action_histories,
    goal_outcomes,
    replans,
    run,
    task_goal_states,
    unhappy,
)

PICK = "(pick o1-1 s1 youbot gripper)"
UNSTAGE = "(unstage o1-1 platform-left gripper)"
FAILED_ONCE = ["PENDING", "WAITING", "RUNNING", "EXECUTION-FAILED", "FAILED"]
PICK_FAILED_MSG = "pick o1-1 s1 youbot gripper: GRASP_FAILED scripted GRASP_FAILED"
PRECONDITION_MSG = ("unstage o1-1 platform-left gripper: PRECONDITION_VIOLATED precondition "
                    "(stored o1-1 platform-left) does not hold")
MISMATCH_MSG = ("mismatch: (stored o1-1 platform-left) no longer holds, needed by "
                "unstage o1-1 platform-left gripper")
PLANNER = ["replan-on-failure", "retry-then-replan", "replan-on-mismatch", "give-up-after-k"]
ALL = [*PLANNER, "rules-only"]
GOAL_LIFECYCLE = ["FORMULATED", "SELECTED", "EXPANDED", "COMMITTED", "DISPATCHED", "FINISHED",
                  "EVALUATED", "RETRACTED"]


@pytest.mark.parametrize("strategy", ALL)
def test_all_success(strategy: str) -> None:
    ex, skills = run(strategy, "all-success")
    assert ex.status().state == "COMPLETED"
    assert goal_outcomes(ex) == [("COMPLETED", "")]
    goal_modes = [e["mode"] for e in ex.events if e["kind"] == "goal"]
    assert goal_modes == GOAL_LIFECYCLE
    histories = action_histories(ex)
    assert len(histories) == 19
    assert all(states == HAPPY for _, states in histories)
    assert len(skills.requests) == 19
    assert ex.executed_cost() == 31  # the 2016 optimum
    assert task_goal_states(ex) == ["ACHIEVED"] * 3


@pytest.mark.parametrize("strategy", ["replan-on-failure", "replan-on-mismatch",
                                      "give-up-after-k"])
def test_pick_fails_once_replans(strategy: str) -> None:
    ex, skills = run(strategy, "pick-fails-once")
    assert goal_outcomes(ex) == [("FAILED", PICK_FAILED_MSG), ("COMPLETED", "")]
    assert replans(ex) == 1
    assert unhappy(ex) == [(PICK, FAILED_ONCE)]
    # first plan: move, perceive, the failed pick; the rest stayed PENDING
    first_plan = [h for h in action_histories(ex) if h[1] == ["PENDING"]]
    assert len(first_plan) == 16
    # the pick closed on nothing: the replan perceives s1 again before it
    # (monitor-pick-failed-perception-stale)
    assert len(skills.requests) == 21
    assert [str(r).split(" ", 1)[1] for r in skills.requests[2:5]] == [
        PICK, "(perceive_location s1 youbot gripper)", PICK]
    assert ex.status().state == "COMPLETED"


def test_retry_then_replan_pick_fails_once_retries_after_perceiving() -> None:
    ex, skills = run("retry-then-replan", "pick-fails-once")
    assert goal_outcomes(ex) == [("COMPLETED", "")]
    assert replans(ex) == 0
    assert unhappy(ex) == [(PICK, ["PENDING", "WAITING", "RUNNING", "EXECUTION-FAILED",
                                   "PENDING", "WAITING", "RUNNING", "EXECUTION-SUCCEEDED",
                                   "EFFECTS-APPLIED", "FINAL"])]
    assert [str(r) .split(" ", 1)[1] for r in skills.requests[:5]] == [
        "(move_base_safe start s1 youbot gripper)", "(perceive_location s1 youbot gripper)",
        PICK, "(perceive_location s1 youbot gripper)", PICK]
    assert ex.status().state == "COMPLETED"


def test_rules_only_pick_fails_once_picks_again() -> None:
    ex, skills = run("rules-only", "pick-fails-once")
    assert goal_outcomes(ex) == [("COMPLETED", "")]
    assert unhappy(ex) == [(PICK, FAILED_ONCE)]
    # the pick closed on nothing: s1 is looked at again before the next
    # (monitor-pick-failed-perception-stale)
    assert [r.action for r in skills.requests[2:5]] == ["pick", "perceive_location", "pick"]
    assert len(skills.requests) == 21
    assert ex.status().state == "COMPLETED"


@pytest.mark.parametrize("strategy", ["replan-on-failure", "replan-on-mismatch"])
def test_pick_always_fails_replans_until_the_goal_budget(strategy: str) -> None:
    ex, _skills = run(strategy, "pick-always-fails")
    assert goal_outcomes(ex) == [("FAILED", PICK_FAILED_MSG)] * 10  # max-goals: 10
    assert replans(ex) == 9
    assert unhappy(ex) == [(PICK, FAILED_ONCE)] * 10
    assert ex.status().state == "FAILED"
    assert ex.status().message.startswith("no goal left to pursue")
    assert task_goal_states(ex) == ["OPEN"] * 3


def test_retry_then_replan_pick_always_fails() -> None:
    ex, _ = run("retry-then-replan", "pick-always-fails")
    three_attempts = ["PENDING", "WAITING", "RUNNING", "EXECUTION-FAILED"] * 3 + ["FAILED"]
    assert goal_outcomes(ex) == [("FAILED", PICK_FAILED_MSG)] * 10
    assert replans(ex) == 9
    assert unhappy(ex) == [(PICK, three_attempts)] * 10
    assert ex.status().state == "FAILED"


def test_give_up_after_k_pick_always_fails_carries_on() -> None:
    ex, skills = run("give-up-after-k", "pick-always-fails")
    assert goal_outcomes(ex) == [("FAILED", PICK_FAILED_MSG)] * 3 + [("COMPLETED", "")]
    assert replans(ex) == 3
    assert unhappy(ex) == [(PICK, FAILED_ONCE)] * 3
    assert task_goal_states(ex) == ["UNACHIEVABLE", "ACHIEVED", "ACHIEVED"]
    assert ex.status().task_goals[0]["reason"] == "no usable o1 left (o1-1 given-up)"
    assert ex.status().state == "PARTIAL"
    assert not any("o1-1" in r.args for r in skills.requests[3 * 3:] if r.action == "pick")


def test_rules_only_pick_always_fails_gives_up() -> None:
    ex, _ = run("rules-only", "pick-always-fails")
    assert goal_outcomes(ex) == [("COMPLETED", "")]
    assert unhappy(ex) == [(PICK, FAILED_ONCE)] * 3  # give-up-after: 3
    assert task_goal_states(ex) == ["UNACHIEVABLE", "ACHIEVED", "ACHIEVED"]
    assert ex.status().state == "PARTIAL"


@pytest.mark.parametrize("strategy", ["replan-on-failure", "retry-then-replan",
                                      "give-up-after-k"])
def test_lost_object_fails_the_unstage_precondition_then_replans(strategy: str) -> None:
    ex, skills = run(strategy, "lost-from-platform")
    assert goal_outcomes(ex) == [("FAILED", PRECONDITION_MSG), ("COMPLETED", "")]
    assert replans(ex) == 1
    # the unstage was never requested: the generic precondition check stopped it
    assert unhappy(ex) == [(UNSTAGE, ["PENDING", "WAITING", "EXECUTION-FAILED", "FAILED"])]
    assert task_goal_states(ex) == ["UNACHIEVABLE", "ACHIEVED", "ACHIEVED"]
    assert ex.status().task_goals[0]["reason"] == "no usable o1 left (o1-1 lost)"
    assert ex.status().state == "PARTIAL"
    assert len(skills.requests) == 17


def test_replan_on_mismatch_replans_before_anything_fails() -> None:
    ex, skills = run("replan-on-mismatch", "lost-from-platform")
    assert goal_outcomes(ex) == [("FAILED", MISMATCH_MSG), ("COMPLETED", "")]
    assert replans(ex) == 1
    assert unhappy(ex) == []  # no action failed
    # the mismatch was handled right after the 6th request: 6 actions of plan 1 ran
    first_goal = ex.status().goals[0].id
    ran = [e for e in ex.events if e["kind"] == "plan-action" and e["goal"] == first_goal
           and e["state"] == "FINAL"]
    assert len(ran) == 6
    assert ex.status().state == "PARTIAL"
    assert len(skills.requests) == 17


def test_rules_only_lost_object_carries_on() -> None:
    ex, _ = run("rules-only", "lost-from-platform")
    assert goal_outcomes(ex) == [("COMPLETED", "")]
    assert unhappy(ex) == []
    assert task_goal_states(ex) == ["UNACHIEVABLE", "ACHIEVED", "ACHIEVED"]
    assert ex.status().state == "PARTIAL"


def test_rules_only_matches_the_planner_on_the_2016_task(capsys: pytest.CaptureFixture) -> None:
    planner, _ = run("replan-on-failure", "all-success")
    rules, _ = run("rules-only", "all-success")
    print(f"planner: {len(planner.executed_actions())} actions, cost "
          f"{planner.executed_cost()}; rules-only: {len(rules.executed_actions())} actions, "
          f"cost {rules.executed_cost()}")
    assert len(rules.executed_actions()) == len(planner.executed_actions()) == 19
    assert rules.executed_cost() == planner.executed_cost() == 31
    assert planner.expansion.calls[0].cost == 31
    # greedy order: nearest source first (S1, then S2, then S4), then the destination S5
    moves = [a for a in rules.executed_actions() if a.startswith("(move_base_safe")]
    assert moves == ["(move_base_safe start s1 youbot gripper)",
                     "(move_base_safe s1 s2 youbot gripper)",
                     "(move_base_safe s2 s4 youbot gripper)",
                     "(move_base_safe s4 s5 youbot gripper)"]


@pytest.mark.parametrize("spec", [
    "PPT<S1,(M20_100,R20),S5>",
    "BMT<S2,S1,S4,line(R20,M20),S4>",
    "BTT<initialsituation(<S1,(R20,R20)><S2,M20>);goalsituation(<S4,line(R20)><S5,line(R20,M20)>)>",
])
def test_rules_only_completes_other_tasks_like_the_planner(spec: str) -> None:
    from scripted_skills import ScriptedSkills, drive

    from agent.kb.executive import Executive
    from domains.taskspec import parse_task
    from planning.reference import load_cost_table

    done = {}
    for strategy in ("replan-on-failure", "rules-only"):
        ex = Executive(strategy, costs=load_cost_table())
        ex.start(parse_task(spec))
        drive(ex, ScriptedSkills())
        assert ex.status().state == "COMPLETED", (strategy, ex.status())
        assert set(task_goal_states(ex)) == {"ACHIEVED"}
        done[strategy] = (len(ex.executed_actions()), ex.executed_cost())
    print(spec, done)
    planner_cost, rules_cost = done["replan-on-failure"][1], done["rules-only"][1]
    assert planner_cost <= rules_cost <= 1.5 * planner_cost
