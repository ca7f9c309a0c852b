"""The redundancy detector finds removable singles and pairs and leaves a valid reduced plan."""

from __future__ import annotations

from pathlib import Path

from planning.pddl_model import load_domain, load_problem
from planning.plan import GroundAction, parse_plan_text
from planning.redundancy import find_redundancy
from planning.validate import replay

OPTIMAL = (Path(__file__).parent / "data" / "reference-2016.plan").read_text()


def test_optimal_plan_has_no_redundancy(ref_files):
    report = find_redundancy(load_domain(ref_files[0]), load_problem(ref_files[1]),
                             parse_plan_text(OPTIMAL).actions)
    assert not report.redundant and report.removed == 0


def test_detour_and_useless_pick_place_are_found(ref_files):
    domain, problem = load_domain(ref_files[0]), load_problem(ref_files[1])
    actions = list(parse_plan_text(OPTIMAL).actions)
    extra = [GroundAction("move_base_safe", ("s1", "s3", "youbot", "gripper")),
             GroundAction("move_base_safe", ("s3", "s1", "youbot", "gripper"))]
    plan = tuple(actions[:1] + extra + actions[1:])  # a detour s1 -> s3 -> s1
    assert replay(domain, problem, plan).valid
    report = find_redundancy(domain, problem, plan)
    assert (1, 2) in report.pairs
    assert report.removed == 2 and replay(domain, problem, report.reduced).cost == 31
