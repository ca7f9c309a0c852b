"""The problem generator: every path-length pair, metric, goals by type made concrete."""

from __future__ import annotations

import re

import pytest

from domains.errors import PlanningError
from domains.world import GoalSpec, WorldState
from planning.problem import assign_goals, write_problem
from planning.randomtask import random_world
from planning.reference import reference_world


def test_every_ordered_pair_has_a_path_length(ref_costs):
    text = write_problem(random_world(8, seed=3), ref_costs).text
    pairs = set(re.findall(r"\(= \(path-length (\S+) (\S+)\) (\d+)\)", text))
    locations = {a.lower() for a, _ in ref_costs}
    assert {(a, b) for a, b, _ in pairs} == {(a, b) for a in locations for b in locations}
    assert ("s5", "s1", "6") in pairs and ("s1", "s5", "7") in pairs
    assert ("s3", "s3", "100") in pairs
    assert "(= (total-cost) 0)" in text and "(:metric minimize (total-cost))" in text


def test_missing_pair_is_an_error(ref_costs):
    costs = dict(ref_costs)
    del costs[("S2", "S2")]
    with pytest.raises(PlanningError, match="s2->s2"):
        write_problem(reference_world(), costs)


def test_goal_already_satisfied_keeps_its_instance(ref_costs):
    world = WorldState("start", {"r20-1": "r20", "r20-2": "r20"},
                       on={"r20-1": "s1", "r20-2": "s5"},
                       goals=(GoalSpec("r20", "s5"), GoalSpec("r20", "s4")))
    assignment, _ = assign_goals(world, ref_costs)
    assert assignment == {0: "r20-2", 1: "r20-1"}


def test_assignment_prefers_the_cheaper_source(ref_costs):
    # s3 -> s4 costs 2, s1 -> s4 costs 7: the s3 object goes to s4, the s1 one to s2
    world = WorldState("start", {"m20-1": "m20", "m20-2": "m20"},
                       on={"m20-1": "s1", "m20-2": "s3"},
                       goals=(GoalSpec("m20", "s4"), GoalSpec("m20", "s2")))
    assignment, _ = assign_goals(world, ref_costs)
    assert assignment == {0: "m20-2", 1: "m20-1"}


def test_too_few_instances_is_rejected(ref_costs):
    world = WorldState("start", {"r20-1": "r20"}, on={"r20-1": "s1"},
                       goals=(GoalSpec("r20", "s5"), GoalSpec("r20", "s4")))
    with pytest.raises(PlanningError, match="inconsistent"):
        assign_goals(world, ref_costs)


def test_compact_variant_writes_a_slot_counter(ref_costs):
    world = WorldState("s1", {"a-1": "a", "b-1": "b"}, on={"a-1": "s1"},
                       stored={"b-1": "platform-middle"}, goals=(GoalSpec("a", "s2"),))
    text = write_problem(world, ref_costs, variant="compact").text
    assert "(free-slots n2)" in text and "(succ n0 n1)" in text and "(stored b-1)" in text
    main = write_problem(world, ref_costs).text
    assert "(stored b-1 platform-middle)" in main and "(occupied platform-middle)" in main


def test_problem_init_is_the_world_atoms_the_fact_base_asserts(ref_costs):
    from agent.kb import snapshot
    from planning.pddl_model import parse_problem
    from planning.problem import world_atoms

    assert snapshot.world_atoms is world_atoms  # one function from WorldState to atoms
    world = WorldState("start", {"r20-1": "r20", "m20-1": "m20", "c-1": "container_b",
                                 "f20-1": "f20", "x-1": "r20"},
                       on={"r20-1": "S1", "m20-1": "S1", "c-1": "S1"},
                       inserted={"r20-1": "c-1", "m20-1": "c-1"}, containers=frozenset({"c-1"}),
                       stored={"x-1": "platform_middle"}, holding="f20-1",
                       perceived=frozenset({"S1"}), goals=(GoalSpec("f20", "S5"),))
    problem = parse_problem(write_problem(world, ref_costs).text)
    atoms = {(p, *(a.lower() for a in args)) for p, args in world_atoms(world)}
    assert problem.init == atoms
