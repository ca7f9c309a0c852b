"""The compact domain: its plans expand to executable main-domain plans of the same cost."""

from __future__ import annotations

import pytest

from domains.errors import PlanningError
from domains.paths import domain_dir
from domains.world import GoalSpec, WorldState
from planning.compact import expand_compact_plan
from planning.configs import CONFIGS
from planning.fd import PlanStatus, run_planner
from planning.pddl_model import load_domain, parse_problem
from planning.plan import GroundAction
from planning.problem import write_problem
from planning.randomtask import cost_range_world, random_world, uniform_costs
from planning.validate import replay


def _plan_compact_and_expand(world, costs, tmp_path):
    problem = tmp_path / "compact.pddl"
    problem.write_text(write_problem(world, costs, variant="compact").text)
    result = run_planner(domain_dir() / "domain-compact.pddl", problem, CONFIGS["lama-first"],
                         time_limit_s=10)
    assert result.status is PlanStatus.SOLVED and result.best is not None
    compact = result.best
    verdict = replay(load_domain(domain_dir() / "domain-compact.pddl"),
                     parse_problem(problem.read_text()), compact.actions, compact.reported_cost)
    assert verdict.valid, verdict.reason
    expanded = expand_compact_plan(compact.actions, world)
    main = replay(load_domain(domain_dir() / "domain.pddl"),
                  parse_problem(write_problem(world, costs).text), expanded)
    assert main.valid, main.reason
    assert main.cost == compact.reported_cost
    return compact.actions, expanded


def test_random_transport_maps_back(ref_costs, tmp_path):
    compact, expanded = _plan_compact_and_expand(random_world(7, seed=5), ref_costs, tmp_path)
    assert any(a.name == "pick_stage" for a in compact)
    assert len(expanded) > len(compact)
    assert {a.args[1] for a in expanded if a.name == "stage"} <= {
        "platform-left", "platform-middle", "platform-right"}


def test_insertion_maps_back(tmp_path):
    world = cost_range_world(seed=2)
    places = ("start", "s1", "s2", "s3", "s4", "s5", "s6")
    _, expanded = _plan_compact_and_expand(world, uniform_costs(places, 3), tmp_path)
    assert sum(a.name == "insert" for a in expanded) == 4


def test_partly_loaded_platform_and_held_object(ref_costs, tmp_path):
    world = WorldState("s1", {"a-1": "a", "b-1": "b", "c-1": "c"}, on={"a-1": "s1"},
                       stored={"b-1": "platform-left"}, holding="c-1",
                       goals=(GoalSpec("a", "s2"), GoalSpec("b", "s2"), GoalSpec("c", "s3")))
    _, expanded = _plan_compact_and_expand(world, ref_costs, tmp_path)
    assert GroundAction("unstage", ("b-1", "platform-left", "gripper")) in expanded


def test_expansion_chooses_first_free_slot_and_rejects_nonsense():
    world = WorldState("s1", {"a": "x", "b": "x"}, stored={"b": "platform-left"})
    plan = [GroundAction("pick_stage", ("a", "s1", "youbot", "gripper", "n2", "n1"))]
    out = expand_compact_plan(plan, world)
    assert out == (GroundAction("pick", ("a", "s1", "youbot", "gripper")),
                   GroundAction("stage", ("a", "platform-middle", "gripper")))
    with pytest.raises(PlanningError, match="not on the platform"):
        expand_compact_plan([GroundAction("unstage_place",
                                          ("a", "s1", "youbot", "gripper", "n1", "n2"))], world)
