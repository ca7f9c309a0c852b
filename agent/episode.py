"""One episode: a task run by the CLIPS executive on the PyBullet youBot, sense - reason - act.

Every tick: step the simulation, tick the running skill, turn a finished skill
and its sensor readings into facts, run the rules (bounded firings) when
something entered the fact base, start the next requested skill. Nothing else
decides: every choice is a rule firing, recorded in the trace with every fact
change, skill request and result, plan and observation.

The episode ends when the task fact leaves RUNNING, when the rules stop asking
for actions, or when the sim-time budget is spent. Its status comes from the
simulation's ground truth (which goal objects really stand where they should):
COMPLETED, PARTIAL, FAILED, UNSOLVABLE (the planner proved the task impossible)
or TIMEOUT.
"""

from __future__ import annotations

import re
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from agent.kb.executive import Executive
from agent.kb.observe import gripper_observation, location_observation, platform_observation
from agent.kb.snapshot import planning_world
from agent.trace import TraceWriter
from domains.errors import AgentError
from domains.skill_contract import Observation, SkillRequest
from domains.task import Task

STATUSES: tuple[str, ...] = ("COMPLETED", "PARTIAL", "FAILED", "UNSOLVABLE", "TIMEOUT")
MODES: tuple[str, ...] = ("dynamic", "kinematic")
_WATCH = re.compile(r"^(==>|<==) (f-\d+)\s+(.*)$")
_FIRE = re.compile(r"^FIRE\s+(\d+)\s+([^:]+):\s*(.*)$")


@dataclass(frozen=True)
class EpisodeConfig:
    """What to run: task, arena, strategy, faults, seed, fidelity, budget, output folder."""

    task: str = "default"  # a task string, `default`, or `@file` (see domains.task_files)
    arena: str = "2015"
    strategy: str = "replan-on-failure"
    faults: str = "none"
    seed: int = 0
    mode: str = "dynamic"
    gui: bool = False
    out: Path | None = None
    budget_s: float = 900.0  # sim seconds
    planner_config: str = "bounded"
    planner_time_limit_s: float = 20.0
    pictures: bool = True


@dataclass
class EpisodeSummary:
    """What `youbot-agent run` prints and writes to `summary.json`."""

    status: str
    goals_total: int
    goals_achieved: int
    sim_time_s: float
    wall_time_s: float
    distance_m: float
    actions: int
    failed_actions: int
    replans: int
    planning_time_s: float
    rules_time_s: float
    plans: int
    task: str
    strategy: str
    faults: str
    seed: int
    mode: str
    message: str = ""
    kb_state: str = ""
    trace_events: int = 0
    fault_events: int = 0
    files: dict[str, str] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict (wall-clock keys start with `wall`)."""
        return asdict(self)

    def format(self) -> str:
        """The human-readable summary block."""
        rows = [
            ("status", f"{self.status}  ({self.message})" if self.message else self.status),
            ("goals achieved", f"{self.goals_achieved} / {self.goals_total}"),
            ("sim time", f"{self.sim_time_s:.1f} s"),
            ("wall time", f"{self.wall_time_s:.1f} s"),
            ("distance driven", f"{self.distance_m:.2f} m"),
            ("actions executed", str(self.actions)),
            ("failed actions", str(self.failed_actions)),
            ("plans / replans", f"{self.plans} / {self.replans}"),
            ("planning time", f"{self.planning_time_s:.2f} s"),
            ("rules time", f"{self.rules_time_s:.2f} s"),
        ]
        rows += [(name, path) for name, path in self.files.items()]
        width = max(len(r[0]) for r in rows)
        return "\n".join(f"{name:<{width}}  {value}" for name, value in rows)


def load_task(spec: str, arena: Any) -> Task:
    """A task from a string, `default`, or `@FILE` (its first task)."""
    from domains.task_files import first_task_spec
    from domains.taskspec import parse_task

    return parse_task(first_task_spec(spec), arena)


class Episode:
    """Builds the world, the executive and the trace for one config; `run()` plays it."""

    def __init__(self, config: EpisodeConfig,
                 progress: Callable[[str], None] | None = None) -> None:
        from domains.arena import load_arena
        from sim.world import World

        if config.mode not in MODES:
            raise AgentError(f"unknown mode {config.mode!r}; known: {', '.join(MODES)}")
        self.config = config
        self.progress = progress or (lambda _line: None)
        self.arena = load_arena(config.arena)
        self.task = load_task(config.task, self.arena)
        self.world = World(arena=config.arena, mode=config.mode, seed=config.seed,
                           faults=config.faults, gui=config.gui, start=self.task.start)
        # One placement at a time, in task order, so the sim names instances exactly as
        # domains.task_world does for the fact base (k counts per type across placements).
        for placement in self.task.initial:
            self.world.populate({placement.place: list(placement.object_types)})
        if self.task.into_cavities and self.task.goal:
            self.world.populate({self.task.goal[0].place: [self.world.catalogue.cavity_plate()]})
        self.executive = Executive(config.strategy, arena=self.arena,
                                   planner_config=config.planner_config,
                                   time_limit_s=config.planner_time_limit_s)
        self.out = Path(config.out) if config.out is not None else None
        self.trace: TraceWriter | None = None
        if self.out is not None:
            self.trace = TraceWriter(self.out / "trace.jsonl")
            self.executive.gateway.watch(self._on_watch)
        self._skill_events: list[dict[str, Any]] = []
        self._plans_seen = 0
        self._faults_seen = 0
        self.actions = 0
        self.waypoints_reached = 0
        self.failed_actions = 0
        self.rules_wall_s = 0.0

    # ---- trace ----
    def _emit(self, kind: str, **fields: Any) -> None:
        if kind in ("skill-result", "plan"):
            self._skill_events.append({"kind": kind, "sim_time_s": self.world.time, **fields})
        if self.trace is not None:
            self.trace.emit(kind, **fields)

    def _on_watch(self, line: str) -> None:
        match = _WATCH.match(line)
        if match:
            kind = "assert" if match.group(1) == "==>" else "retract"
            self._emit(kind, fact=match.group(2), text=match.group(3).strip())
            return
        match = _FIRE.match(line)
        if match:
            self._emit("fire", rule=match.group(2).strip(), facts=match.group(3).strip())

    def _drain_kb_events(self) -> None:
        for event in self.executive.new_events():
            kind = str(event.get("kind"))
            fields = {k: v for k, v in event.items() if k != "kind"}
            self._emit(f"kb-{kind}", **fields)
        calls = self.executive.expansion.calls
        while self._plans_seen < len(calls):
            call = calls[self._plans_seen]
            self._plans_seen += 1
            self._emit("plan", goal=call.goal_id, status=call.status, outcome=call.outcome,
                       cost=call.cost, length=call.length, config=call.config,
                       reason=call.reason, wall_planning_s=round(call.wall_s, 4))
        events = self.world.events
        while self._faults_seen < len(events):
            fault = events[self._faults_seen]
            self._faults_seen += 1
            self._emit("fault", kind_=fault.kind, detail=fault.detail, at_s=fault.time)

    # ---- reason ----
    def _reason(self) -> list[SkillRequest]:
        start = time.perf_counter()
        if self.trace is not None:
            self.trace.sim_time_s = self.world.time
            self.trace.emit("tick", step=self.world.steps)
        requests = self.executive.step()
        self.rules_wall_s += time.perf_counter() - start
        self._drain_kb_events()
        for request in requests:
            self._emit("skill-request", id=request.id, action=request.action,
                       args=list(request.args), goal=request.goal_id)
        return requests

    # ---- sense ----
    def _sense(self, outcome: Any) -> list[Observation]:
        """The skill's readings as observations, mapped onto the beliefs after its effects."""
        beliefs, _ = planning_world(self.executive.gateway)
        obs = outcome.observations
        observations: list[Observation] = []
        if obs.objects_at is not None and obs.location is not None:
            gw = self.executive.gateway
            lost_names = {str(f["name"]) for f in gw.facts("object-status")
                          if str(f["status"]) == "LOST"}
            lost = {str(f["name"]): str(f["kind"]) for f in gw.facts("domain-object")
                    if str(f["name"]) in lost_names}
            observations.append(location_observation(
                beliefs, obs.location, [seen.type for seen in obs.objects_at], lost))
        if beliefs.stored or any(obs.platform.values()):
            observations.append(platform_observation(beliefs, obs.platform))
        if beliefs.holding is not None or obs.holding is not None:
            observations.append(gripper_observation(beliefs, obs.holding))
        for observation in observations:
            self._emit("observation", obs_kind=observation.kind, location=observation.location,
                       objects=list(observation.objects))
        return observations

    # ---- ground truth ----
    def _check_waypoint(self, request: SkillRequest) -> None:
        """Count a BNT waypoint when the real base pose is at the next one, facing its way."""
        import math

        from sim.angles import wrap
        from skills.align_base import HEADINGS

        if self.waypoints_reached >= len(self.task.waypoints):
            return
        wp = self.task.waypoints[self.waypoints_reached]
        if request.args[:2] != (wp.place.lower(), f"heading-{wp.orientation.lower()}"):
            return
        place = self.arena.places[wp.place]
        x, y, theta = self.world.robot.base_pose()
        turn = wrap(HEADINGS[wp.orientation.lower()] - theta)
        if math.hypot(place.x - x, place.y - y) <= 0.05 and abs(turn) <= 0.05:
            self.waypoints_reached += 1

    def goals_achieved(self) -> tuple[int, int]:
        """(achieved, total) task goals, judged on where the simulated objects really are
        (BNT: waypoints the base really reached, in order, facing the right way)."""
        if self.task.test == "BNT":
            return self.waypoints_reached, len(self.task.waypoints)
        wanted = Counter((g["place"], g["object_type"]) for g in self.task.goals())
        present: Counter[tuple[str, str]] = Counter()
        for name, obj in self.world.objects.items():
            place = self.world.object_place(name)
            if place is not None:
                present[(place, obj.type)] += 1
        achieved = sum(min(n, present[key]) for key, n in wanted.items())
        return achieved, sum(wanted.values())

    # ---- the loop ----
    def run(self) -> EpisodeSummary:
        """Play the episode to its end and write the summary, scene and timeline."""
        from skills.registry import create

        wall_start = time.perf_counter()
        cfg = self.config
        self.executive.start(self.task)
        self._emit("episode-start", task=self.task.spec, strategy=cfg.strategy,
                   faults=cfg.faults, seed=cfg.seed, mode=cfg.mode)
        queue = self._reason()
        running: tuple[SkillRequest, Any] | None = None
        timed_out = False
        while True:
            if running is None and queue:
                request = queue.pop(0)
                skill = create(request.action, self.world)
                skill.initialise(request.args)
                running = (request, skill)
                self.progress(f"[{self.world.time:7.1f} s] goal {request.goal_id} "
                              f"{request}")
            if running is not None:
                request, skill = running
                if skill.update().value != "RUNNING":
                    outcome = skill.outcome
                    running = None
                    self.actions += 1
                    self.failed_actions += 0 if outcome.succeeded else 1
                    self._emit("skill-result", id=request.id, action=request.action,
                               args=list(request.args), outcome=outcome.outcome,
                               reason=outcome.reason, message=outcome.message,
                               start_s=round(outcome.sim_start, 6),
                               end_s=round(outcome.sim_end, 6), states=list(outcome.states),
                               wall_s=round(outcome.wall_s, 4))
                    if outcome.succeeded and request.action == "align_base":
                        self._check_waypoint(request)
                    if not outcome.succeeded:
                        self.progress(f"[{self.world.time:7.1f} s]   failed: "
                                      f"{outcome.reason} {outcome.message}")
                    self.executive.report(outcome.to_result(request.id),
                                          sense=lambda o=outcome: self._sense(o))
                    queue.extend(self._reason())
                    if self.executive.status().done:
                        break
                    continue
            elif not queue:
                break  # the rules ask for nothing more
            if self.world.time >= cfg.budget_s:
                timed_out = True
                if running is not None:
                    running[1].stop()
                break
            self.world.step()
        return self._finish(wall_start, timed_out)

    def _finish(self, wall_start: float, timed_out: bool) -> EpisodeSummary:
        cfg = self.config
        achieved, total = self.goals_achieved()
        kb = self.executive.status()
        calls = self.executive.expansion.calls
        unsolvable = any(c.status == "unsolvable" for c in calls)
        if total and achieved == total:
            status = "COMPLETED"
        elif timed_out:
            status = "TIMEOUT"
        elif unsolvable and achieved == 0:
            status = "UNSOLVABLE"
        elif achieved > 0:
            status = "PARTIAL"
        else:
            status = "FAILED" if total else ("COMPLETED" if kb.state == "COMPLETED"
                                             else "FAILED")
        planning_s = sum(c.wall_s for c in calls)
        summary = EpisodeSummary(
            status=status, goals_total=total, goals_achieved=achieved,
            sim_time_s=round(self.world.time, 4),
            wall_time_s=round(time.perf_counter() - wall_start, 3),
            distance_m=round(self.world.odometry.distance_m, 3), actions=self.actions,
            failed_actions=self.failed_actions,
            replans=sum(1 for g in kb.goals if g.parent is not None),
            planning_time_s=round(planning_s, 4),
            rules_time_s=round(max(self.rules_wall_s - planning_s, 0.0), 4),
            plans=sum(1 for c in calls if c.outcome == "EXPANDED"), task=self.task.spec,
            strategy=cfg.strategy, faults=cfg.faults, seed=cfg.seed, mode=cfg.mode,
            message=kb.message, kb_state=kb.state, fault_events=len(self.world.events))
        if self.out is not None:
            summary.files = self._write_outputs(summary)
        return summary

    def _write_outputs(self, summary: EpisodeSummary) -> dict[str, str]:
        import json

        from agent.timeline import plot_timeline

        assert self.out is not None and self.trace is not None
        self._emit("episode-end", status=summary.status, goals_achieved=summary.goals_achieved,
                   goals_total=summary.goals_total)
        summary.trace_events = self.trace.events_written
        self.trace.close()
        files = {"trace": str(self.out / "trace.jsonl")}
        if self.config.pictures:
            files["scene"] = str(self.world.snapshot(self.out / "scene.png", view="overview"))
            files["timeline"] = str(plot_timeline(
                self._skill_events, self.out / "timeline.png",
                f"{self.task.test} {self.config.strategy} faults={self.config.faults} "
                f"seed={self.config.seed}: {summary.status}"))
        summary.files = {**files, "summary": str(self.out / "summary.json")}
        data = summary.to_json()
        (self.out / "summary.json").write_text(json.dumps(data, indent=2) + "\n")
        return summary.files

    def close(self) -> None:
        """Release the physics client and the trace file."""
        if self.trace is not None:
            self.trace.close()
        self.world.close()


def run_episode(config: EpisodeConfig,
                progress: Callable[[str], None] | None = None) -> EpisodeSummary:
    """Build, play and close one episode."""
    episode = Episode(config, progress)
    try:
        return episode.run()
    finally:
        episode.close()
