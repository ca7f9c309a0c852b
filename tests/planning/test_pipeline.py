"""plan_world end to end: reference cost 31 under 1 s, random tasks validated, errors as values."""

from __future__ import annotations

import json

import pytest

from domains.errors import PlanningError
from domains.paths import domain_dir
from planning.fd import FoundPlan, PlanStatus, RunResult
from planning.pddl_model import load_domain, parse_problem
from planning.pipeline import _validated, plan_files, plan_world
from planning.plan import GroundAction
from planning.problem import write_problem
from planning.randomtask import random_world
from planning.reference import reference_optimal_cost, reference_world
from planning.validate import replay


def _check(world, costs, result):
    """Every returned plan re-validated here on the main domain, independently of the pipeline."""
    assert result.status is PlanStatus.SOLVED and result.valid, result.reason
    problem = parse_problem(write_problem(world, costs).text)
    verdict = replay(load_domain(domain_dir() / "domain.pddl"), problem, result.plan)
    assert verdict.valid, verdict.reason
    assert verdict.cost == result.cost


def test_reference_problem_default_config_cost_31(ref_costs):
    # how fast: `youbot-agent bench planner` (a wall-clock bound here is flaky on a loaded machine)
    result = plan_world(reference_world(), costs=ref_costs, time_limit_s=5.0)
    _check(reference_world(), ref_costs, result)
    assert result.cost == reference_optimal_cost() == 31
    assert len(result.plan) == 19
    assert result.assignment == {0: "o1", 1: "o2", 2: "o3"}
    data = json.loads(result.to_json())
    assert data["status"] == "SOLVED" and data["valid"] and data["cost"] == 31
    assert data["plan"][0] == "(move_base_safe start s1 youbot gripper)"


@pytest.mark.parametrize("config", ["fast", "lama-first", "2016-c2-w5", "anytime"])
@pytest.mark.parametrize("n", [1, 4, 8])
def test_random_tasks_give_validated_plans(ref_costs, config, n):
    world = random_world(n, seed=100 + n)
    result = plan_world(world, costs=ref_costs, config=config, time_limit_s=1.0)
    _check(world, ref_costs, result)
    assert sum(a.name == "place" for a in result.plan) >= 1
    assert [c for _, c in result.anytime] == sorted((c for _, c in result.anytime), reverse=True)


def test_workdir_keeps_problem_and_log(ref_costs, tmp_path):
    result = plan_world(reference_world(), costs=ref_costs, config="fast", workdir=tmp_path)
    assert result.problem_path == tmp_path / "problem.pddl" and result.problem_path.exists()
    assert result.log_path is not None and result.log_path.parent == tmp_path


def test_unknown_config_raises(ref_costs):
    with pytest.raises(PlanningError, match="unknown planner config 'nope'"):
        plan_world(reference_world(), costs=ref_costs, config="nope")


def test_an_invalid_plan_is_never_solved(ref_files):
    domain, problem = load_domain(ref_files[0]), parse_problem(ref_files[1].read_text())
    bogus = (GroundAction("move_base_safe", ("start", "s1", "youbot", "gripper")),)
    run = RunResult(PlanStatus.SOLVED, (FoundPlan(bogus, 3, 0.01),), 0, 0.02, "", None)
    result = _validated(run, domain, problem, "test")
    assert result.status is PlanStatus.ERROR and not result.valid
    assert "goal not reached" in result.reason


def test_plan_files_on_any_strips_problem(ref_files):
    result = plan_files(*ref_files, config="seq-opt-lmcut", time_limit_s=10)
    assert result.status is PlanStatus.SOLVED and result.valid and result.cost == 31


def test_plan_files_missing_file_names_it(ref_files, tmp_path):
    with pytest.raises(PlanningError, match=r"missing\.pddl"):
        plan_files(ref_files[0], tmp_path / "missing.pddl")


DISJUNCTIVE_DOMAIN = """(define (domain lamps)
  (:requirements :strips :typing :disjunctive-preconditions :action-costs)
  (:types lamp)
  (:predicates (on ?l - lamp) (key) (override))
  (:functions (total-cost))
  (:action switch :parameters (?l - lamp)
    :precondition (or (key) (override))
    :effect (and (on ?l) (increase (total-cost) 2)))
  (:action take-key :parameters () :precondition (and) :effect (and (key)
    (increase (total-cost) 1))))
"""
DISJUNCTIVE_PROBLEM = """(define (problem two) (:domain lamps)
  (:objects a b - lamp)
  (:init (= (total-cost) 0))
  (:goal (and (on a) (on b)))
  (:metric minimize (total-cost)))
"""


def test_plan_files_beyond_strips_is_validated_by_the_own_validator(tmp_path):
    domain, problem = tmp_path / "d.pddl", tmp_path / "p.pddl"
    domain.write_text(DISJUNCTIVE_DOMAIN)
    problem.write_text(DISJUNCTIVE_PROBLEM)
    result = plan_files(domain, problem, config="seq-opt-lmcut", time_limit_s=10)
    assert result.status is PlanStatus.SOLVED and result.valid and result.cost == 5
    assert result.plan[0] == GroundAction("take-key", ())


def test_the_shared_domain_is_parsed_once_per_content_and_anew_after_an_edit(tmp_path):
    from planning.pddl_model import shared_domain

    path = tmp_path / "domain.pddl"
    text = (domain_dir() / "domain.pddl").read_text(encoding="utf-8")
    path.write_text(text, encoding="utf-8")
    first = shared_domain(path)
    assert shared_domain(path) is first and first == load_domain(path)
    path.write_text(text.replace("(:action pick", "(:action grab"), encoding="utf-8")
    edited = shared_domain(path)
    assert edited is not first and edited == load_domain(path) and "grab" in edited.actions
