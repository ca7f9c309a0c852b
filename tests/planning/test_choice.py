"""The choice encoding: the planner chooses which instance serves a goal when a type has
extra instances; deliver steps are stripped and the plan validated with that assignment."""

from __future__ import annotations

import pytest

from domains.errors import PlanningError
from domains.world import GoalSpec, WorldState
from planning.pipeline import default_domain, plan_world
from planning.problem import (
    choice_domain,
    manipulation_costs,
    pin_assignment,
    serve_costs,
    write_problem,
)
from planning.randomtask import random_world, uniform_costs

PLACES = ("start", "s1", "s2", "s3", "s4")
COSTS = uniform_costs(PLACES, 5, 100)


def _twins() -> WorldState:
    # Two R20 at equal distance on s1 and s2; the M20 at s2; both wanted on s3.
    return WorldState(robot_at="start", objects={"r20-1": "R20", "r20-2": "R20", "m20-1": "M20"},
                      on={"r20-1": "s1", "r20-2": "s2", "m20-1": "s2"},
                      goals=(GoalSpec("R20", "s3"), GoalSpec("M20", "s3")))


def test_a_type_with_extra_instances_becomes_a_goal_slot() -> None:
    text = write_problem(_twins(), COSTS, choice=True)
    assert text.slots == {"goal-0": 0}
    assert "(served goal-0)" in text.text and "(on m20-1 s3)" in text.text
    assert "(may-serve r20-1 goal-0)" in text.text and "(may-serve r20-2 goal-0)" in text.text
    assert text.assignment == {1: "m20-1"}


def test_without_extra_instances_the_problem_is_unchanged() -> None:
    world = random_world(6, seed=3, places=PLACES[1:])
    costs = uniform_costs(PLACES, 5, 100)
    assert write_problem(world, costs, choice=True) == write_problem(world, costs)


# `fast` (lama-first) searches with unit costs: it weighs no serve cost.
@pytest.mark.parametrize("config", ["bounded", "cost-aware"])
def test_the_planner_picks_the_cheaper_instance_when_priced(config: str) -> None:
    for expensive, cheap in (("r20-2", "r20-1"), ("r20-1", "r20-2")):
        result = plan_world(_twins(), costs=COSTS, config=config,
                            serve_costs={(expensive, "s3"): 50})
        assert result.valid, result.reason
        assert result.assignment == {0: cheap, 1: "m20-1"}
        assert not any(a.name == "deliver" for a in result.plan)
        picked = {a.args[0] for a in result.plan if a.name == "pick"}
        assert picked == {cheap, "m20-1"}


def test_pinning_a_deliver_choice_gives_a_plain_problem() -> None:
    world, chosen = pin_assignment(_twins(), {"goal-0": 0}, [("r20-2", "goal-0", "s3")])
    assert chosen == {0: "r20-2"} and world.goals[0].obj == "r20-2"
    with pytest.raises(PlanningError, match="no such goal slot"):
        pin_assignment(_twins(), {"goal-0": 0}, [("r20-2", "goal-9", "s3")])


def test_the_choice_domain_adds_deliver_and_needs_the_heavy_mark() -> None:
    text = choice_domain(default_domain("compact").read_text())
    assert "(:action deliver" in text and "goal-slot" in text
    with pytest.raises(PlanningError, match="heavy"):
        choice_domain("(define (domain d) (:types a) (:predicates (p)) (:functions (f)))")


def test_manipulation_counts_price_the_source_table_and_kind() -> None:
    counts = {("pick", "S2", "R20"): (20, 8), ("pick", "s1", "R20"): (20, 0),
              ("stage", "s2", "R20"): (20, 0), ("move_base_safe", "s2", "-"): (9, 9)}
    take = manipulation_costs(counts, ("pick", "stage"), failure_cost=10)
    assert take[("s2", "R20")] > 3 > 0 > take[("s1", "R20")]
    priced = serve_costs(_twins(), counts, failure_cost=10)
    assert priced[("r20-2", "s3")] == round(take[("s2", "R20")])
    assert priced.get(("r20-1", "s3"), 0) == 0  # below the prior: clamped to 0
    # No M20 counts at s2: the kinds pooled at that place stand in.
    assert priced[("m20-1", "s3")] > 0
    assert serve_costs(_twins(), {}) == {}
