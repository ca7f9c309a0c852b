"""`Executive`: the thin facade the episode loop drives (start, step, report, observe, status).

    ex = Executive("replan-on-failure", costs=costs)
    ex.start(task_or_world)
    while not ex.status().done:
        for request in ex.step():          # rules run to quiescence (bounded)
            ...start the skill for request.action / request.args...
        ex.report(SkillResult(request.id, "SUCCEEDED"))   # when a skill finishes
        ex.observe(Observation.platform("o1-1"))          # whenever a sensor reads

Construction loads the rule files of the strategy (core, expansion, strategy)
into a fresh `Gateway`; `start` asserts the PDDL action model (from the same
domain file the planner reads), the strategy and its params, the world and the
task goals. Every lifecycle change of goals, plan actions and the task is kept
in `events` (the trace).
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from agent.kb.expansion import PlannerExpansion, experience_counts
from agent.kb.fact_batch import Row, assert_rows
from agent.kb.gateway import Gateway, clips_string
from agent.kb.pddl_facts import DomainModel, load_domain
from agent.kb.snapshot import domain_rows, dump, restore, world_rows
from agent.kb.strategies import Strategy, get_strategy
from agent.kb.suffix import suffix_check
from domains.errors import PlanningError, RulesError, SkillError
from domains.experience import Experience
from domains.paths import domain_dir
from domains.skill_contract import Observation, SkillRequest, SkillResult
from domains.world import WorldState
from planning.configs import get_config

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class GoalRecord:
    """One goal fact as it stands now."""

    id: int
    mode: str
    outcome: str
    replans: int | None  # the goal whose plan this one replaces (nil: the first goal)
    message: str


@dataclass(frozen=True)
class ExecutiveStatus:
    """Where the agent is: task state, goals, task goals, outstanding requests."""

    state: str  # NOT-STARTED, RUNNING, COMPLETED, PARTIAL, FAILED
    message: str
    goals: tuple[GoalRecord, ...]
    task_goals: tuple[dict[str, Any], ...]
    pending: tuple[SkillRequest, ...]
    actions_final: int
    repairs: int = 0  # plan-repair facts whose path is not REPLAN (replans avoided)
    repair_changed: int = 0  # actions those repairs changed (plan stability)

    @property
    def done(self) -> bool:
        return task_done(self.state)


def task_done(state: str) -> bool:
    """Whether a task in `state` has ended."""
    return state not in ("NOT-STARTED", "RUNNING")


def _sym(value: Any) -> str | None:
    text = str(value)
    return None if text == "nil" else text


class _Closed:
    """The gateway of a closed executive: every use says so."""

    def __getattr__(self, name: str) -> Any:
        raise RulesError("this executive was closed (Executive.close); its fact base "
                         "is gone")


class Executive:
    """A knowledge base running one strategy over one task."""

    def __init__(self, strategy: str | Strategy = "replan-on-failure", *,
                 domain: str | Path | None = None,
                 costs: Mapping[tuple[str, str], int] | None = None,
                 arena: Any = None, planner_config: str = "default",
                 replan_config: str | None = "fast",
                 time_limit_s: float = 10.0, run_limit: int = 100_000,
                 strategies_path: str | Path | None = None,
                 experience: Experience | None = None) -> None:
        self.strategy = strategy if isinstance(strategy, Strategy) else get_strategy(
            strategy, strategies_path)
        self.domain_path = Path(domain) if domain is not None else domain_dir() / "domain.pddl"
        self.model: DomainModel = load_domain(self.domain_path)
        self.costs = dict(costs) if costs is not None else None
        self.arena = arena
        self.run_limit = run_limit
        self.events: list[dict[str, Any]] = []
        self._last_event: dict[tuple[str, int], dict[str, Any]] = {}
        self._cursor = 0
        params = self.strategy.params
        cost_model = str(params.get("cost-model", "plain"))
        if cost_model not in ("plain", "expected"):
            raise RulesError(f"strategy {self.strategy.name}: param cost-model must be plain "
                             f"or expected, got {cost_model!r}")
        failure_cost = float(params.get("failure-cost", 10))
        configs = self._strategy_configs(params)
        self.gateway = Gateway.with_files(self.strategy.rule_files(),
                                          {"trace-event": self._trace})
        self.expansion = PlannerExpansion(self.gateway, costs=self.costs, arena=arena,
                                          config=planner_config, replan_config=replan_config,
                                          time_limit_s=time_limit_s)
        self.expansion.cost_model = cost_model
        self.expansion.failure_cost = failure_cost
        for attr, value in configs.items():
            setattr(self.expansion, attr, value)
        self.experience = experience if experience is not None else Experience()
        self.gateway.set_handler("plan-goal", self.expansion)
        self.gateway.set_handler("suffix-check", self._suffix_check)
        self._issued: dict[int, SkillRequest] = {}
        self._started = False
        self.plain_start = False  # True: `start` asserts fact by fact (agent.kb.fact_batch)

    def _strategy_configs(self, params: Mapping[str, Any]) -> dict[str, Any]:
        """A strategy's own planner configurations (params `planner-config`, first plans,
        and `replan-config`, replans) win over the caller's: learned costs mean nothing to
        a unit-cost search, so `learned-costs` names a cost-aware one for both. Param
        `large-config` (with `large-objects`, default 10) replaces both on tasks with more
        objects than that (cost-aware's exhaustive w = 1 phase took 13-45 s at 25).
        Returns the expansion's attributes to set."""
        out: dict[str, Any] = {}
        if "large-objects" in params:
            out["large_objects"] = int(params["large-objects"])
        for key, attr in (("planner-config", "config"), ("replan-config", "replan_config"),
                          ("large-config", "large_config")):
            if key not in params:
                continue
            name = str(params[key])
            try:
                config = get_config(name)
            except PlanningError as exc:
                raise RulesError(f"strategy {self.strategy.name}: param {key}: {exc}") from None
            if config.anytime or config.members or config.alias or config.command:
                raise RulesError(f"strategy {self.strategy.name}: param {key}: {name!r} runs "
                                 "until its time limit, so its plans depend on machine speed; "
                                 "name a configuration that stops by itself")
            out[attr] = name
        return out

    def close(self) -> None:
        """Done with this executive: its gateway (rules loaded, facts reset) may serve the
        next executive of the same rule files (`Gateway.release`). The executive's events
        and results stay readable; its fact base does not."""
        gateway, self.gateway = self.gateway, _Closed()
        if not isinstance(gateway, _Closed):
            gateway.release()

    # ---- trace ----
    def _trace(self, kind: Any, ident: Any, *rest: Any) -> None:
        kind = str(kind)
        event: dict[str, Any] = {"kind": kind, "id": int(ident)}
        if kind == "goal":
            mode, outcome, replans, message = rest
            event.update(mode=str(mode), outcome=str(outcome), replans=_sym(replans),
                         message=str(message))
        elif kind == "plan-action":
            state, goal, reason, message, name, *values = rest
            event.update(state=str(state), goal=int(goal), reason=_sym(reason),
                         message=str(message),
                         action="(" + " ".join([str(name), *map(str, values)]) + ")")
        else:
            state, message = rest
            event.update(state=str(state), message=str(message))
        # A fact version that changes no traced field (e.g. plan-action grounded) is no event.
        key = (kind, event["id"])
        if self._last_event.get(key) == event:
            return
        self._last_event[key] = event
        self.events.append(event)

    def _suffix_check(self, plan_id: Any, *edits: Any) -> str:
        """`(suffix-check ?plan-id $?edits)`: edits arrive as strings or multifields."""
        flat: list[str] = []
        for edit in edits:
            flat.extend(str(e) for e in edit) if isinstance(edit, list | tuple) else \
                flat.append(str(edit))
        return clips_string(suffix_check(self.gateway, int(plan_id), flat))

    # ---- lifecycle ----
    def start(self, task_or_world: Any) -> None:
        """Assert the action model, the strategy, the world and its task goals."""
        if self._started:
            raise RulesError("Executive.start called twice; make a new Executive per task")
        if isinstance(task_or_world, WorldState):
            world, kind, spec = task_or_world, "WORLD", ""
        else:
            from domains.task_world import task_world

            world = task_world(task_or_world, self.arena)
            kind, spec = task_or_world.test, task_or_world.spec
        if self.costs is None:  # the planner and the rules-only nearest-source choice need them
            from planning.pipeline import world_costs

            self.costs = world_costs(self.arena)
            self.expansion.costs = self.costs
        rows: list[Row] = domain_rows(self.model)
        rows.append(("strategy", {"name": self.strategy.name,
                                  "expansion": self.strategy.expansion}))
        rows += [("strategy-param", {"name": name, "value": value})
                 for name, value in self.strategy.params.items()]
        rows += world_rows(world, self.costs)
        rows += [("experience", {"action": action, "place": place, "kind": kind,
                                 "attempts": attempts, "failures": failures})
                 for (action, place, kind), (attempts, failures)
                 in sorted(self.experience.counts.items())]
        rows += [("task-waypoint", {"index": index, "place": wp.place.lower(),
                                    "heading": f"heading-{wp.orientation.lower()}",
                                    "pause": f"pause-{wp.pause}"})
                 for index, wp in enumerate(getattr(task_or_world, "waypoints", ()), start=1)]
        rows.append(("task", {"kind": kind, "spec": clips_string(spec)}))
        assert_rows(self.gateway, rows, plain=self.plain_start)
        self._started = True

    def step(self) -> list[SkillRequest]:
        """Run the rules (at most `run_limit` firings); return the skill requests new since
        the last step."""
        fired = self.gateway.run(self.run_limit)
        if fired >= self.run_limit:
            log.warning("rule engine stopped after %d firings without quiescence", fired)
        new = []
        for fact in self.gateway.facts("skill-request"):
            sid = int(fact["id"])
            if sid not in self._issued:
                request = SkillRequest(sid, str(fact["action-name"]),
                                       tuple(str(a) for a in fact["args"]),
                                       int(fact["plan-action-id"]), int(fact["goal-id"]))
                self._issued[sid] = request
                new.append(request)
        return new

    def report(self, result: SkillResult,
               sense: Callable[[], Iterable[Observation]] | None = None) -> None:
        """A skill finished: its result enters the fact base (rules run at the next step).

        With `sense`, the readings taken at the end of the skill are compared with the
        beliefs *after* the action's effects: the rules run first with a barrier
        (`sensing-pending`: no goal selected, no action dispatched) until the result and
        effects are applied, then `sense()` is called (it may read `planning_world`)
        and its observations enter the fact base; the next `step` goes on from there.
        """
        if result.id not in self._issued:
            raise SkillError(f"result for unknown skill request #{result.id}")
        self._issued.pop(result.id)
        gw = self.gateway
        barrier = gw.assert_fact("sensing-pending") if sense is not None else None
        gw.assert_fact("skill-result", id=result.id, outcome=result.outcome,
                       reason=result.reason, message=clips_string(result.message))
        if barrier is None:
            return
        gw.run(self.run_limit)
        for observation in sense():
            self.observe(observation)
        gw.retract(barrier)

    def observe(self, observation: Observation) -> None:
        """A sensor reading enters the fact base (monitor rules compare it with beliefs)."""
        self.gateway.assert_fact("observation", id=self.gateway.next_id(),
                                 kind=observation.kind, location=observation.location,
                                 objects=list(observation.objects))

    def task_state(self) -> str:
        """The task fact's state alone (NOT-STARTED before `start`): what the loop polls
        after every skill, cheaper than `status()`."""
        task = next(iter(self.gateway.facts("task")), None)
        return str(task["state"]) if task is not None else "NOT-STARTED"

    def status(self) -> ExecutiveStatus:
        """The task's state, the goals, the task goals and the outstanding requests."""
        gw = self.gateway
        task = next(iter(gw.facts("task")), None)
        goals = tuple(GoalRecord(int(f["id"]), str(f["mode"]), str(f["outcome"]),
                                 None if f["replans"] == "nil" else int(f["replans"]),
                                 str(f["message"])) for f in gw.facts("goal"))
        task_goals = tuple({k: (v if not hasattr(v, "strip") else str(v))
                            for k, v in dict(f).items()} for f in gw.facts("task-goal"))
        finals = sum(1 for f in gw.facts("plan-action") if f["state"] == "FINAL")
        local = [int(f["changed"]) for f in gw.facts("plan-repair") if f["path"] != "REPLAN"]
        return ExecutiveStatus(
            state=str(task["state"]) if task is not None else "NOT-STARTED",
            message=str(task["message"]) if task is not None else "",
            goals=tuple(sorted(goals, key=lambda g: g.id)),
            task_goals=tuple(sorted(task_goals, key=lambda t: t["id"])),
            pending=tuple(self._issued.values()),
            actions_final=finals, repairs=len(local), repair_changed=sum(local),
        )

    def new_events(self) -> list[dict[str, Any]]:
        """Trace events since the previous call (for the episode trace writer)."""
        start, self._cursor = self._cursor, len(self.events)
        return self.events[start:]

    def experience_now(self) -> Experience:
        """The loaded experience plus this episode's counts (the experience facts)."""
        return Experience(experience_counts(self.gateway), list(self.experience.sources))

    # ---- results for comparisons ----
    def executed_actions(self) -> list[str]:
        """Actions that reached FINAL, in execution order."""
        return [e["action"] for e in self.events
                if e["kind"] == "plan-action" and e["state"] == "FINAL"]

    def executed_cost(self) -> float:
        """Cost of the executed actions under the domain's cost terms and the path lengths."""
        costs = {(a.lower(), b.lower()): c for (a, b), c in (self.costs or {}).items()}
        total = 0.0
        for text in self.executed_actions():
            name, *args = text.strip("()").split()
            cost = self.model.operators[name].cost
            if cost.function == "path-length":
                a, b = (args[i - 1] if isinstance(i, int) else i for i in cost.args)
                total += costs.get((a, b), 0)
            else:
                total += cost.value
        return total

    # ---- snapshots ----
    def dump(self) -> dict[str, Any]:
        """Every fact as JSON-ready data (see agent.kb.snapshot.dump)."""
        return dump(self.gateway)

    def restore(self, data: Mapping[str, Any]) -> None:
        """Load a `dump` into this (not yet started) executive."""
        if self._started:
            raise RulesError("restore needs a fresh Executive (this one was started)")
        restore(self.gateway, data)
        self._started = True
        for fact in self.gateway.facts("skill-request"):
            sid = int(fact["id"])
            self._issued[sid] = SkillRequest(sid, str(fact["action-name"]),
                                             tuple(str(a) for a in fact["args"]),
                                             int(fact["plan-action-id"]), int(fact["goal-id"]))
