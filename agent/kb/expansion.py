"""The planner expansion: the Python side of `(plan-goal ?id)` (rules/core/expand-planner.clp).

Snapshot the beliefs (`agent.kb.snapshot.planning_world`), call
`planning.pipeline.plan_world`, and on a validated plan assert a `plan` fact and
one `plan-action` per step (order = step index), and record which instance each
task goal was assigned. Every planning outcome becomes a value for the rule:
`EXPANDED`, or `REJECTED` (unsolvable) / `FAILED` (timeout, out of memory,
error, invalid plan, a planning-layer error) with a message. Never an exception.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import clips

from agent.kb.gateway import Gateway, clips_string
from agent.kb.snapshot import planning_world
from agent.kb.suffix import plan_difference
from domains.errors import AgentError


def experience_counts(gw: Gateway) -> dict[tuple[str, str, str], tuple[int, int]]:
    """The experience facts as (action, place, kind) -> (attempts, failures)."""
    return {(str(f["action"]), str(f["place"]), str(f["kind"])):
            (int(f["attempts"]), int(f["failures"])) for f in gw.facts("experience")}


log = logging.getLogger(__name__)

# PlanStatus value -> goal outcome when there is no usable plan.
OUTCOMES: dict[str, str] = {
    "unsolvable": "REJECTED",
    "timeout": "FAILED",
    "memout": "FAILED",
    "error": "FAILED",
    "solved": "FAILED",  # solved but not valid
}


@dataclass
class PlanCall:
    """One expansion: which goal, the planner's status, cost, length, times."""

    goal_id: int
    status: str
    outcome: str
    cost: float | None
    length: int
    planning_time_s: float
    wall_s: float
    reason: str = ""
    config: str = ""
    changed: int | None = None  # a replan after a FAILED goal: actions differing (plan stability)


@dataclass
class PlannerExpansion:
    """Callable installed as the `plan-goal` handler of a gateway."""

    gateway: Gateway
    costs: Mapping[tuple[str, str], int] | None = None
    arena: Any = None
    config: str = "default"
    replan_config: str | None = "fast"  # for goals that replan another; None: `config`
    time_limit_s: float = 10.0
    domain: Path | None = None
    cost_model: str = "plain"  # "expected": navigation costs from the experience facts
    failure_cost: float = 10.0
    # Above `large_objects` objects every call plans with `large_config` (None: never):
    # a strategy's exhaustive config (cost-aware's w = 1 phase) may not finish in the
    # episode's limit on large tasks; the switch depends on the task alone, not on time.
    large_config: str | None = None
    large_objects: int = 10
    calls: list[PlanCall] = field(default_factory=list)

    def __call__(self, goal_id: Any) -> list[Any]:
        start = time.perf_counter()
        goal_id = int(goal_id)
        try:
            outcome, message, call = self._expand(goal_id, start)
        except AgentError as exc:
            outcome, message = "FAILED", f"planning error: {exc}"
            call = PlanCall(goal_id, "error", outcome, None, 0, 0.0,
                            time.perf_counter() - start, str(exc))
        self.calls.append(call)
        log.info("goal %d: %s %s", goal_id, outcome, message)
        return [clips.Symbol(outcome), clips_string(message)]

    def _expand(self, goal_id: int, start: float) -> tuple[str, str, PlanCall]:
        from planning.pipeline import plan_world

        world, task_goal_ids = planning_world(self.gateway)
        goal = self.gateway.find("goal", id=goal_id)
        replan = bool(goal) and goal[0]["replans"] != "nil"
        config = self.replan_config if replan and self.replan_config else self.config
        if self.large_config and len(world.objects) > self.large_objects:
            config = self.large_config
        result = plan_world(world, arena=self.arena, costs=self._costs(), config=config,
                            time_limit_s=self.time_limit_s, domain=self.domain,
                            serve_costs=self._serve_costs(world))
        status = getattr(result.status, "value", str(result.status)).lower()
        wall = time.perf_counter() - start
        if status == "solved" and result.valid:
            old = self._failed_parent_suffix(goal[0]["replans"]) if replan else None
            self._assert_plan(goal_id, result, task_goal_ids)
            new = [(a.name, *a.args) for a in result.plan]
            call = PlanCall(goal_id, status, "EXPANDED", result.cost, len(result.plan),
                            result.planning_time_s, wall, config=config,
                            changed=None if old is None else plan_difference(old, new))
            return "EXPANDED", f"plan of {len(result.plan)} actions, cost {result.cost}", call
        outcome = OUTCOMES.get(status, "FAILED")
        reason = result.reason or ("plan failed validation" if status == "solved" else status)
        call = PlanCall(goal_id, status, outcome, None, 0, result.planning_time_s, wall, reason,
                        config)
        return outcome, f"planner {status}: {reason}", call

    def _costs(self) -> Mapping[tuple[str, str], int] | None:
        """The navigation costs for this call: as given, or (cost model `expected`) turned
        into expected costs from the fact base's experience counts."""
        if self.cost_model != "expected" or self.costs is None:
            return self.costs
        from planning.problem import expected_costs

        return expected_costs(self.costs, experience_counts(self.gateway), self.failure_cost)

    def _serve_costs(self, world: Any) -> dict[tuple[str, str], int] | None:
        """Cost model `expected`: the choice encoding's price of using each instance for a
        goal place, from the manipulation counts (planning.problem.serve_costs)."""
        if self.cost_model != "expected":
            return None
        from planning.problem import serve_costs

        return serve_costs(world, experience_counts(self.gateway), self.failure_cost)

    def _failed_parent_suffix(self, parent: Any) -> list[tuple[str, ...]] | None:
        """The actions of the plans of the goal this one replans (`parent`) that never
        reached FINAL, when that goal FAILED (None otherwise, e.g. a continuation after a
        completed goal)."""
        gw = self.gateway
        if not any(f["outcome"] == "FAILED" for f in gw.find("goal", id=int(parent))):
            return None
        rows = sorted((float(f["order"]), int(f["id"]),
                       (str(f["action-name"]), *(str(v) for v in f["param-values"])))
                      for f in gw.facts("plan-action")
                      if int(f["goal-id"]) == int(parent) and f["state"] != "FINAL")
        return [action for _o, _i, action in rows]

    def _assert_plan(self, goal_id: int, result: Any, task_goal_ids: list[int]) -> None:
        gw = self.gateway
        plan_id = gw.next_id()
        gw.assert_fact("plan", id=plan_id, goal_id=goal_id, cost=result.cost or 0)
        for index, action in enumerate(result.plan):
            gw.assert_fact("plan-action", id=gw.next_id(), plan_id=plan_id, goal_id=goal_id,
                           order=index + 1, action_name=action.name,
                           param_values=list(action.args))
        assigned = {task_goal_ids[k]: obj for k, obj in result.assignment.items()
                    if 0 <= k < len(task_goal_ids)}
        for fact in list(gw.facts("task-goal")):
            obj = assigned.get(int(fact["id"]))
            if obj is not None:
                gw.modify(fact, assigned=obj)
