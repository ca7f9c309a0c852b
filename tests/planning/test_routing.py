"""The routing search for atwork transport tasks (planning.routing), alone and in the portfolio."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from domains.errors import PlanningError
from domains.paths import domain_dir
from domains.world import GoalSpec, WorldState
from planning.compact import expand_compact_plan
from planning.fd import PlanStatus
from planning.pddl_model import load_domain, load_problem, parse_problem
from planning.pipeline import plan_files, world_costs
from planning.problem import write_problem
from planning.randomtask import cost_range_world, random_world
from planning.reformulate import compact_task
from planning.routing import requests_of, solve
from planning.validate import replay

DATA = Path(__file__).parent / "data" / "ipc"
MAIN = domain_dir() / "domain.pddl"


def _files(tmp_path: Path, world: WorldState, goal_extra: str = "") -> Path:
    text = write_problem(world, world_costs()).text
    if goal_extra:
        text = text.replace("(:goal (and", f"(:goal (and {goal_extra}", 1)
    path = tmp_path / "p.pddl"
    path.write_text(text)
    return path


def _compact(problem: Path):
    dom = load_domain(MAIN)
    prob = load_problem(problem, dom)
    task = compact_task(dom, prob)
    assert task is not None
    cdom = load_domain(task.domain)
    return dom, prob, task, cdom, parse_problem(task.problem_text, "compact", cdom)


def test_every_improving_route_is_a_valid_plan_on_both_domains(tmp_path):
    problem = _files(tmp_path, random_world(12, seed=3))
    dom, prob, task, cdom, cprob = _compact(problem)
    req = requests_of(cprob)
    assert req is not None and req.capacity == 3
    wanted = {(o, there) for o, here, there in req.moves}
    assert wanted and all(("on", o, there) not in prob.init for o, there in wanted)
    assert all(o in prob.objects for o, _ in wanted)
    found = solve(req, [f"n{k}" for k in range(4)], time.perf_counter() + 60, patience=300)
    assert found and [c for _, c, _ in found] == sorted({c for _, c, _ in found}, reverse=True)
    for _, cost, actions in found:
        compact = replay(cdom, cprob, actions)
        assert compact.valid and compact.cost == cost, compact.reason
        main = replay(dom, prob, expand_compact_plan(actions, task.world))
        assert main.valid and main.cost == cost, main.reason


def test_a_full_platform_forces_more_trips_and_the_robot_goal_is_kept(tmp_path):
    objects = {f"m20-{k}": "m20" for k in range(1, 8)}
    world = WorldState(robot_at="start", objects=objects, on=dict.fromkeys(objects, "s1"),
                       goals=tuple(GoalSpec("m20", "s2") for _ in objects))
    problem = _files(tmp_path, world, "(at youbot start)")
    result = plan_files(MAIN, problem, config="routing-compact", time_limit_s=20)
    assert result.status is PlanStatus.SOLVED and result.valid, result.reason
    fluents = load_problem(problem, load_domain(MAIN)).fluents
    dists = {(a, b): v for (name, a, b), v in fluents.items() if name == "path-length"}
    trips = 3  # 7 objects, 3 slots
    moves = [a for a in result.plan if a.name == "move_base_safe"]
    assert moves[-1].args[1] == "start"
    travel = sum(dists[(a.args[0], a.args[1])] for a in moves)
    assert travel >= trips * (dists[("s1", "s2")] + dists[("s2", "s1")]) - dists[("s2", "s1")]
    assert result.cost == travel + trips + 4 * len(objects)


def test_tasks_outside_the_model_are_left_to_fast_downward(tmp_path):
    problem = _files(tmp_path, cost_range_world(seed=1))  # a container and insertions
    _, _, _, _, cprob = _compact(problem)
    assert requests_of(cprob) is None
    with pytest.raises(PlanningError, match="plans only 2016 atwork transport tasks"):
        plan_files(MAIN, problem, config="routing-compact", time_limit_s=5)
    with pytest.raises(PlanningError, match="plans only 2016 atwork transport tasks"):
        plan_files(DATA / "ferry-domain.pddl", DATA / "ferry-problem.pddl",
                   config="routing-compact", time_limit_s=5)
    result = plan_files(MAIN, problem, time_limit_s=5)  # the portfolio without it
    assert result.status is PlanStatus.SOLVED and result.valid
    assert "routing" not in result.config


def test_the_default_portfolio_uses_the_route_on_user_atwork_files(tmp_path):
    problem = _files(tmp_path, random_world(10, seed=5))
    result = plan_files(MAIN, problem, time_limit_s=4)
    assert result.status is PlanStatus.SOLVED and result.valid, result.reason
    alone = plan_files(MAIN, problem, config="routing-compact", time_limit_s=4)
    assert alone.valid and result.cost is not None and alone.cost is not None
    assert result.cost <= alone.cost


def test_a_deadline_before_the_first_route_gives_no_plan_not_a_late_one(tmp_path):
    problem = _files(tmp_path, random_world(12, seed=3))
    *_, cprob = _compact(problem)
    req = requests_of(cprob)
    assert req is not None
    assert solve(req, [f"n{k}" for k in range(4)], time.perf_counter() - 1) == []
