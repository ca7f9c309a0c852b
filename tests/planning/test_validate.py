"""The validator accepts the known optimal plan and rejects broken ones with the step and reason."""

from __future__ import annotations

from pathlib import Path

import pytest
from upcheck import validate_with_up

from domains.errors import PlanningError
from planning.pddl_model import parse_domain, parse_problem
from planning.plan import GroundAction, parse_plan_text
from planning.validate import validate_files

OPTIMAL = (Path(__file__).parent / "data" / "reference-2016.plan").read_text()


def test_optimal_reference_plan_is_valid_with_cost_31(ref_files):
    plan = parse_plan_text(OPTIMAL)
    assert plan.reported_cost == 31 and len(plan.actions) == 19
    verdict = validate_files(*ref_files, plan.actions, plan.reported_cost)
    assert verdict.valid, verdict.reason
    assert verdict.cost == 31


def test_missing_step_is_rejected_with_its_index(ref_files):
    actions = list(parse_plan_text(OPTIMAL).actions)
    del actions[1]  # perceive at s1
    verdict = validate_files(*ref_files, actions)
    assert not verdict.valid
    assert verdict.step == 1
    assert verdict.action == GroundAction("pick", ("o1", "s1", "youbot", "gripper"))
    assert "(perceived s1)" in verdict.reason


def test_violated_precondition_names_the_atom(ref_files):
    actions = list(parse_plan_text(OPTIMAL).actions)
    actions[4], actions[3] = actions[3], actions[4]  # drive while holding o1
    verdict = validate_files(*ref_files, actions)
    assert not verdict.valid and verdict.step == 3
    assert verdict.reason == "unmet precondition (gripper-is-free gripper)"


def test_wrong_cost_is_rejected(ref_files):
    plan = parse_plan_text(OPTIMAL)
    verdict = validate_files(*ref_files, plan.actions, reported_cost=30)
    assert not verdict.valid
    assert "reported cost 30 != recomputed cost 31" in verdict.reason


def test_unreached_goal_is_rejected(ref_files):
    actions = parse_plan_text(OPTIMAL).actions[:-1]
    verdict = validate_files(*ref_files, actions)
    assert not verdict.valid and "(on o3 s5)" in verdict.reason


def test_unknown_action_and_object(ref_files):
    assert "unknown action" in validate_files(*ref_files, [GroundAction("fly", ())]).reason
    bad = [GroundAction("move_base_safe", ("start", "mars", "youbot", "gripper"))]
    assert "unknown object 'mars'" in validate_files(*ref_files, bad).reason


def test_unified_planning_agrees(ref_files):
    actions = parse_plan_text(OPTIMAL).actions
    assert validate_with_up(*ref_files, actions)[0]
    assert not validate_with_up(*ref_files, actions[:-1])[0]
    broken = list(actions)
    del broken[1]
    assert not validate_with_up(*ref_files, broken)[0]


@pytest.mark.parametrize("text,line,what", [
    ("(define (domain d)\n  (:predicates (p))\n  (:action a :parameters () "
     ":precondition (q) :effect (p)))", 3, "undeclared predicate 'q'"),
    ("(define (domain d)\n  (:predicates (p)))\n)", 3, "unbalanced"),
    ("(define (domain d)\n (:predicates (p))\n (:action a :effect (increase (total-cost) -1)))",
     3, "negative cost"),
])
def test_malformed_domain_names_line(text, line, what):
    with pytest.raises(PlanningError) as err:
        parse_domain(text, "d.pddl")
    assert f"d.pddl:{line}:" in str(err.value) and what in str(err.value)


def test_malformed_problem_names_line():
    with pytest.raises(PlanningError, match=r"p.pddl:3: 'x' is not an integer"):
        parse_problem("(define (problem p) (:domain d)\n (:init\n (= (f a) x))\n (:goal (and)))",
                      "p.pddl")
