"""One episode: a task run by the CLIPS executive on the PyBullet youBot, sense - reason - act.

Every tick: step the simulation, tick the running skill, turn a finished skill
and its sensor readings into facts, run the rules (bounded firings) when
something entered the fact base, start the next requested skill. Nothing else
decides: every choice is a rule firing, recorded in the trace with every fact
change, skill request and result, plan and observation.

The episode ends when the task fact leaves RUNNING, when the rules stop asking
for actions, or when the sim-time budget or the wall-clock limit is spent. Its
status comes from the simulation's ground truth as the referee (agent.referee) judges
it (which goal objects really stand where they should): COMPLETED, PARTIAL, FAILED,
UNSOLVABLE (the planner proved the task impossible) or TIMEOUT; ERROR when a rule's
actions failed (the rule and its file:line in the message and a `rule-error` trace
event); INTERRUPTED on SIGINT or SIGTERM (`run_episode` writes the summary of what was
achieved so far and raises `EpisodeInterrupted`). Every status but COMPLETED comes with
a message saying which goals were not achieved and why. The referee also scores the run
(RoboCup@Work 2024 and 2016 rules; a `score` trace event after every skill shows the
points so far), and agent.fault_record follows every fault that fired: lost goals,
`goals_ceiling`, recovery and time to recover.

With an output folder, `run_episode` first locks it and writes `summary.json` with
status RUNNING (atomically, `agent.run_folder`), and replaces it at the end, so a
run killed even by SIGKILL leaves a summary and a readable trace prefix.
"""

from __future__ import annotations

import math
import re
import signal
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from agent.fault_record import FaultRecord
from agent.kb.executive import Executive, task_done
from agent.kb.gateway import RuleRuntimeError
from agent.kb.observe import gripper_observation, location_observation, platform_observation
from agent.kb.snapshot import lost_objects, read_rows, world_of
from agent.referee import Referee, btt_level
from agent.run_folder import RunFolder
from agent.trace import TraceWriter
from agent.trace_world import (
    POSE_PERIOD_S,
    PoseSampler,
    arena_fields,
    pose_fields,
    save_camera_frame,
    task_goal_rows,
    truth_fields,
)
from domains import interrupts
from domains.errors import AgentError, RulesError
from domains.experience import Experience
from domains.skill_contract import Observation, SkillRequest
from domains.task import Task

STATUSES: tuple[str, ...] = ("COMPLETED", "PARTIAL", "FAILED", "UNSOLVABLE", "TIMEOUT",
                              "ERROR", "INTERRUPTED")
WALL_LIMIT_S = 1800.0  # default wall-clock limit of one episode (`run --wall-limit`)
MODES: tuple[str, ...] = ("dynamic", "kinematic")
TRACE_JUMP_STEPS = 24  # kinematic jumps while the base drives and a trace is written (0.1 s)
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
    wall_limit_s: float = WALL_LIMIT_S  # wall-clock seconds, world building included
    planner_config: str = "bounded"
    planner_time_limit_s: float = 20.0
    pictures: bool = True
    video: Path | None = None  # .gif or .mp4 from the overhead camera (agent.episode_video)
    experience: Experience | None = None  # counts the fact base starts from (--experience)
    pace: float | None = None  # at most this many sim seconds per wall second (to watch live)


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
    repairs: int  # failures / mismatches handled without a replan (plan-repair facts)
    plan_changed: int  # actions differing between old and new remaining plans, summed
    task: str
    strategy: str
    faults: str
    seed: int
    mode: str
    message: str = ""
    kb_state: str = ""
    trace_events: int = 0
    fault_events: int = 0
    goals_ceiling: int = 0
    score: int = 0  # RoboCup@Work 2024 rules
    score_2016: int = 0
    test_level: str = ""  # BTT1 / BTT2 (decides the 2024 time limit), or the test name
    faults_lost: int = 0  # faults that made a goal unachievable
    faults_recovered: int = 0
    faults_unrecovered: int = 0
    recovery_rate: float = math.nan  # recovered / (recovered + unrecovered)
    time_to_recover_s: float = math.nan  # mean over the recovered faults
    fault_log: str = ""  # kind:target:outcome[+s];... (agent.fault_record)
    faults_fired: list[dict[str, Any]] = field(default_factory=list)
    score_items: dict[str, dict[str, Any]] = field(default_factory=dict)
    files: dict[str, str] = field(default_factory=dict)
    # this episode's own attempt / failure counts, one dict per (action, place, kind)
    experience: list[dict[str, Any]] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict (wall-clock keys start with `wall`; nan becomes null)."""
        return {k: (None if isinstance(v, float) and math.isnan(v) else v)
                for k, v in asdict(self).items()}

    def format(self) -> str:
        """The human-readable summary block."""
        rows = [
            ("status", f"{self.status}  ({self.message})" if self.message else self.status),
            ("goals achieved", f"{self.goals_achieved} / {self.goals_total}"
                               f" (ceiling {self.goals_ceiling})"),
            ("score", f"{self.score} (RoboCup@Work 2024, {self.test_level}); "
                      f"{self.score_2016} (2016 rules)"),
            ("faults", f"{self.fault_events} fired: {self.faults_lost} lost a goal, "
                       f"{self.faults_recovered} recovered, {self.faults_unrecovered} not"),
            ("sim time", f"{self.sim_time_s:.1f} s"),
            ("wall time", f"{self.wall_time_s:.1f} s"),
            ("distance driven", f"{self.distance_m:.2f} m"),
            ("actions executed", str(self.actions)),
            ("failed actions", str(self.failed_actions)),
            ("plans / replans", f"{self.plans} / {self.replans}"),
            ("repairs / plan changes", f"{self.repairs} / {self.plan_changed} actions"),
            ("planning time", f"{self.planning_time_s:.2f} s"),
            ("rules time", f"{self.rules_time_s:.2f} s"),
        ]
        rows += [(name, path) for name, path in self.files.items()]
        width = max(len(r[0]) for r in rows)
        return "\n".join(f"{name:<{width}}  {value}" for name, value in rows)


class EpisodeInterrupted(interrupts.Interrupted):
    """SIGINT or SIGTERM ended an episode; `summary` is what it had achieved (also in
    summary.json when the episode had an output folder)."""

    def __init__(self, signum: int, summary: EpisodeSummary) -> None:
        super().__init__(signum)
        self.summary = summary


def starting_summary(config: EpisodeConfig, status: str = "RUNNING",
                     message: str = "") -> EpisodeSummary:
    """The summary of an episode that has not played yet (RUNNING, or INTERRUPTED while
    the world was being built)."""
    return EpisodeSummary(status=status, goals_total=0, goals_achieved=0, sim_time_s=0.0,
                          wall_time_s=0.0, distance_m=0.0, actions=0, failed_actions=0,
                          replans=0, planning_time_s=0.0, rules_time_s=0.0, plans=0, repairs=0,
                          plan_changed=0,
                          task=config.task, strategy=config.strategy, faults=config.faults,
                          seed=config.seed, mode=config.mode, message=message)


def load_task(spec: str, arena: Any) -> Task:
    """A task from a string, `default`, or `@FILE` (its first task)."""
    from domains.task_files import first_task_spec
    from domains.taskspec import parse_task

    return parse_task(first_task_spec(spec), arena)


# What the loop would otherwise import on first use: the skills, the planning pipeline
# (Fast Downward's driver, the plan cache, the validator) and scipy's graph and image code
# (navigation costs, the base's clearance map) and Fast Downward's translator, which
# translates our own problems in this process. Imported while the episode is set up, so an
# episode's wall time is the episode's own work, not the process's start-up
# (tests/agent/test_loop_imports.py keeps the list complete).
LOOP_MODULES = ("skills.registry", "skills.runner", "planning.pipeline", "planning.navcost",
                "planning.plan_cache", "planning.portfolio", "planning.validate",
                "fast_downward.translate.main", "fast_downward.translate.normalize",
                "fast_downward.translate.pddl_parser", "fast_downward.translate.greedy_join",
                "fast_downward.translate.split_rules", "scipy.ndimage")


def _preload_loop_modules() -> None:
    import importlib

    for name in LOOP_MODULES:
        importlib.import_module(name)


class Episode:
    """Builds the world, the executive and the trace for one config; `run()` plays it."""

    def __init__(self, config: EpisodeConfig,
                 progress: Callable[[str], None] | None = None,
                 folder: RunFolder | None = None) -> None:
        from domains.arena import load_arena

        if config.mode not in MODES:
            raise AgentError(f"unknown mode {config.mode!r}; known: {', '.join(MODES)}")
        self._created = time.perf_counter()
        self.config = config
        self._own_folder = folder is None and config.out is not None
        self.folder = (RunFolder(Path(config.out)).open() if self._own_folder
                       else folder)
        self.progress = progress or (lambda _line: None)
        self.arena = load_arena(config.arena)
        self.task = load_task(config.task, self.arena)
        from sim.world import World  # after the task: a bad one is one line, no PyBullet banner
        interrupts.raise_pending()
        self.world = World(arena=self.arena, mode=config.mode, seed=config.seed,
                           faults=config.faults, gui=config.gui, start=self.task.start)
        # One placement at a time, in task order, so the sim names instances exactly as
        # domains.task_world does for the fact base (k counts per type across placements).
        for placement in self.task.initial:
            self.world.populate({placement.place: list(placement.object_types)})
        if self.task.into_cavities and self.task.goal:
            self.world.populate({self.task.goal[0].place: [self.world.catalogue.cavity_plate()]})
        interrupts.raise_pending()
        _preload_loop_modules()
        self.executive = Executive(config.strategy, arena=self.arena,
                                   planner_config=config.planner_config,
                                   time_limit_s=config.planner_time_limit_s,
                                   experience=config.experience)
        self.out = Path(config.out) if config.out is not None else None
        self.video = None
        if config.video is not None:
            from agent.episode_video import VideoRecorder

            self.video = VideoRecorder(self.world, config.video)
        self.trace: TraceWriter | None = None
        if self.out is not None:
            self.trace = TraceWriter(self.out / "trace.jsonl")
            self.executive.gateway.watch(self._on_watch)
        self._poses = PoseSampler()
        self._pose_due_s = 0.0
        self._task_goals: list[dict[str, Any]] = []
        self._plans_seen = 0
        self._faults_seen = 0
        self.referee = Referee(self.task, self.arena, self.world)
        self.fault_record = FaultRecord(self.world, self.referee)
        self.actions = 0
        self.failed_actions = 0
        self.rules_wall_s = 0.0
        self._wall_start: float | None = None
        self._last_failure = ""
        self._finished: EpisodeSummary | None = None

    # ---- trace ----
    def _emit(self, kind: str, **fields: Any) -> None:
        if self.trace is not None and not self.trace.closed:
            self.trace.emit(kind, **fields)

    def _on_watch(self, line: str) -> None:
        # KB events (goal modes, plan-action states) go out before the next fact change,
        # so the trace keeps them next to the rule firing that caused them.
        self._drain_kb_events()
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
                       reason=call.reason, changed=call.changed,
                       wall_planning_s=round(call.wall_s, 4))
        events = self.world.events
        while self._faults_seen < len(events):
            fault = events[self._faults_seen]
            self._faults_seen += 1
            self._emit("fault", kind_=fault.kind, detail=fault.detail, at_s=fault.time,
                       obj=fault.obj, goal=fault.goal)

    def _emit_world(self, request: SkillRequest | None = None) -> None:
        """Ground truth after a skill (and the arm-camera frame after a perception)."""
        if self.trace is None:
            return
        self.trace.emit("truth", **truth_fields(self.world))
        if request is not None and request.action == "perceive_location" and self.out:
            frame = save_camera_frame(self.world, self.out, self.trace.events_written)
            if frame is not None:
                self.trace.emit("camera-frame", file=frame, location=request.args[0])

    def _sample_pose(self) -> None:
        if self.world.time < self._pose_due_s:
            return
        self._pose_due_s = self.world.time + POSE_PERIOD_S
        x, y, theta = self.world.robot.base_pose()
        if self.trace is not None and self._poses.due(x, y, theta):
            self.trace.emit("pose", **pose_fields(self.world))

    def _trace_jump(self) -> int | None:
        """The longest kinematic jump while a trace is written and the base drives: 0.1 s
        along a track (the track's rows land where they would in one jump). None: no
        limit -- also where the base's law is stepped: its jumps end at every 10 Hz check
        anyway, and cutting them at the pose samples moved the law's steps, so a traced
        episode was not the untraced one (a blocked wait ended 0.1 s earlier)."""
        world = self.world
        if self.trace is None or not world.base.status.running:
            return None
        if not world.base.stepped():
            return TRACE_JUMP_STEPS
        return None

    def _emit_task_goals(self) -> None:
        rows = task_goal_rows(self.executive.gateway)
        if rows != self._task_goals:
            self._task_goals = rows
            self._emit("task-goals", goals=rows)

    # ---- reason ----
    def _reason(self) -> list[SkillRequest]:
        start = time.perf_counter()
        if self.trace is not None:
            self.trace.sim_time_s = self.world.time
            self.trace.emit("tick", step=self.world.steps)
        requests = self.executive.step()
        self.rules_wall_s += time.perf_counter() - start
        self._drain_kb_events()
        if self.trace is not None:
            self._emit_task_goals()
        for request in requests:
            self._emit("skill-request", id=request.id, action=request.action,
                       args=list(request.args), goal=request.goal_id)
        return requests

    # ---- sense ----
    def _sense(self, outcome: Any) -> list[Observation]:
        """The skill's readings as observations, mapped onto the beliefs after its effects."""
        rows = read_rows(self.executive.gateway)
        beliefs, _ = world_of(rows)
        obs = outcome.observations
        observations: list[Observation] = []
        lost: dict[str, str] | None = None
        if obs.objects_at is not None and obs.location is not None:
            lost = lost_objects(rows)
            observations.append(location_observation(
                beliefs, obs.location, [seen.type for seen in obs.objects_at], lost))
        if beliefs.stored or any(obs.platform.values()):
            observations.append(platform_observation(beliefs, obs.platform))
        if beliefs.holding is not None or obs.holding is not None:
            if lost is None and obs.holding is not None:
                lost = lost_objects(rows)
            observations.append(gripper_observation(beliefs, obs.holding, obs.location, lost))
        for observation in observations:
            self._emit("observation", obs_kind=observation.kind, location=observation.location,
                       objects=list(observation.objects))
        return observations

    # ---- ground truth ----
    def goals_achieved(self) -> tuple[int, int]:
        """(achieved, total) task goals, judged by the referee on the simulation's truth."""
        return self.referee.goals_achieved()

    # ---- the loop ----
    def run(self) -> EpisodeSummary:
        """Play the episode to its end and write the summary, scene and timeline."""
        wall_start = self._wall_start = time.perf_counter()
        try:
            ending = self._loop()
        except RulesError as exc:  # a rule failed: an outcome, with the rule named
            fields = ({"rule": exc.rule, "where": exc.where, "detail": exc.detail}
                      if isinstance(exc, RuleRuntimeError) else {"detail": str(exc)})
            self._emit("rule-error", **fields)
            return self._finish(wall_start, False, ("ERROR", str(exc)))
        return self._finish(wall_start, ending == "TIMEOUT",
                            None if ending in ("", "TIMEOUT") else ("TIMEOUT", ending))

    def interrupted(self, signum: int) -> EpisodeSummary:
        """The summary after SIGINT/SIGTERM: what was achieved so far (written to the
        output folder); the caller raises `EpisodeInterrupted`."""
        name = signal.Signals(signum).name
        where = "" if self._wall_start is not None else " before the episode started"
        start = self._wall_start if self._wall_start is not None else self._created
        return self._finish(start, False, ("INTERRUPTED", f"interrupted by {name}{where}"))

    def _loop(self) -> str:
        """Play until the end; '' (rules done), 'TIMEOUT' (sim budget) or the wall-limit
        message."""
        from skills.registry import create
        from skills.runner import advance_world

        cfg = self.config
        self.executive.start(self.task)
        self._emit("episode-start", task=self.task.spec, strategy=cfg.strategy,
                   faults=cfg.faults, seed=cfg.seed, mode=cfg.mode, arena=cfg.arena)
        if self.trace is not None:
            self._emit("arena", **arena_fields(self.arena))
            self._sample_pose()
            self._emit_world()
        queue = self._reason()
        running: tuple[SkillRequest, Any] | None = None
        wall_end = self._created + cfg.wall_limit_s
        while True:
            interrupts.raise_pending()  # the safe point: a signal since the last tick
            if running is None and queue:
                request = queue.pop(0)
                skill = create(request.action, self.world)
                skill.initialise(request.args)
                self.referee.skill_started(request)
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
                    self._emit_world(request)
                    tally = self.referee.observe(request, outcome.succeeded)
                    self.fault_record.update()
                    self._emit("score", **self.referee.score_so_far(),
                               goals_achieved=tally.goals_achieved,
                               goals_ceiling=self.fault_record.goals_ceiling(),
                               lost=tally.lost)
                    if not outcome.succeeded:
                        self._last_failure = (f"{request.action} {' '.join(request.args)} "
                                              f"failed: {outcome.reason} {outcome.message}")
                        self.progress(f"[{self.world.time:7.1f} s]   failed: "
                                      f"{outcome.reason} {outcome.message}")
                    self.executive.report(outcome.to_result(request.id),
                                          sense=lambda o=outcome: self._sense(o))
                    queue.extend(self._reason())
                    if task_done(self.executive.task_state()):
                        return ""
                    continue
            elif not queue:
                return ""  # the rules ask for nothing more
            if self.world.time >= cfg.budget_s or time.perf_counter() >= wall_end:
                if running is not None:
                    running[1].stop()
                if self.world.time >= cfg.budget_s:
                    return "TIMEOUT"
                return f"wall-clock limit of {cfg.wall_limit_s:g} s reached"
            # kinematic jumps stay short while the trace samples the path being driven
            advance_world(self.world, running[1] if running else None, cfg.budget_s,
                          self._trace_jump())
            if self.trace is not None:
                self.trace.sim_time_s = self.world.time
                self._sample_pose()
            if self.video is not None:
                self.video.capture()
            if cfg.pace is not None:
                self._keep_pace(cfg.pace)

    def _keep_pace(self, pace: float) -> None:
        """Sleep until the wall clock has caught up with `world.time / pace` (only ever slows
        the loop down: the same ticks, the same trace, just watchable)."""
        start = self._wall_start if self._wall_start is not None else self._created
        ahead = start + self.world.time / pace - time.perf_counter()
        if ahead > 0:
            time.sleep(min(ahead, 1.0))  # short naps: signals reach the safe point soon

    def _finish(self, wall_start: float, timed_out: bool,
                ending: tuple[str, str] | None = None) -> EpisodeSummary:
        """The summary (written to the output folder); `ending` = (status, message) for an
        episode that did not end by itself (ERROR, INTERRUPTED, wall-clock TIMEOUT)."""
        if self._finished is not None and ending is None:
            return self._finished
        cfg = self.config
        self._drain_kb_events()
        self.fault_record.finish()
        achieved, total = self.goals_achieved()
        kb = self.executive.status()
        calls = self.executive.expansion.calls
        unsolvable = any(c.status == "unsolvable" for c in calls)
        if ending is not None:
            status = ending[0]
        elif total and achieved == total:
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
            replans=sum(1 for g in kb.goals if g.replans is not None),
            planning_time_s=round(planning_s, 4),
            rules_time_s=round(max(self.rules_wall_s - planning_s, 0.0), 4),
            plans=sum(1 for c in calls if c.outcome == "EXPANDED"),
            repairs=kb.repairs,
            plan_changed=kb.repair_changed + sum(c.changed or 0 for c in calls),
            task=self.task.spec,
            strategy=cfg.strategy, faults=cfg.faults, seed=cfg.seed, mode=cfg.mode,
            message=kb.message, kb_state=kb.state, fault_events=len(self.world.events),
            experience=self._experience_delta())
        self._judge(summary)
        video = self.video.close() if self.video is not None else None
        if video is not None:
            summary.files["video"] = str(video)
        if status != "COMPLETED":
            from agent.outcome import explain

            summary.message = explain(
                status, ending[1] if ending else "", kb.message,
                self.missing_goals(), self._last_failure,
                next((c.reason for c in reversed(calls) if c.outcome != "EXPANDED"), ""),
                cfg.budget_s if timed_out else None, kb.goals)
        if self.out is not None:
            summary.files = self._write_outputs(summary)
        self._finished = summary
        return summary

    def _experience_delta(self) -> list[dict[str, Any]]:
        """What this episode added to the experience counts, sorted."""
        start = self.config.experience or Experience()
        delta = self.executive.experience_now().minus(start)
        return [{"action": a, "place": p, "kind": k, "attempts": n, "failures": f}
                for (a, p, k), (n, f) in sorted(delta.items())]

    def _judge(self, summary: EpisodeSummary) -> None:
        """The referee's scores and the fault record into the summary."""
        record = self.fault_record
        score_2024, score_2016 = self.referee.scores()
        counts = record.counts()
        summary.goals_ceiling = record.goals_ceiling()
        summary.score, summary.score_2016 = score_2024.points, score_2016.points
        summary.score_items = {"2024": score_2024.to_json(), "2016": score_2016.to_json()}
        summary.test_level = btt_level(self.task)
        summary.faults_lost = counts["lost"]
        summary.faults_recovered = counts["recovered"]
        summary.faults_unrecovered = counts["unrecovered"]
        summary.recovery_rate = record.recovery_rate()
        summary.time_to_recover_s = record.mean_time_to_recover()
        summary.fault_log = record.log()
        summary.faults_fired = [f.to_json() for f in record.outcomes]

    def _write_outputs(self, summary: EpisodeSummary) -> dict[str, str]:
        from agent.episode_map import plot_episode_map
        from agent.timeline import plot_timeline
        from agent.trace import read_trace

        assert self.out is not None and self.trace is not None and self.folder is not None
        self._emit("episode-end", status=summary.status, goals_achieved=summary.goals_achieved,
                   goals_total=summary.goals_total, goals_ceiling=summary.goals_ceiling,
                   score=summary.score, score_2016=summary.score_2016, message=summary.message)
        summary.trace_events = self.trace.events_written
        self.trace.close()
        files = {"trace": str(self.out / "trace.jsonl")}
        if self.config.pictures and summary.status != "INTERRUPTED":
            title = (f"{self.task.test} {self.config.strategy} faults={self.config.faults} "
                     f"seed={self.config.seed}: {summary.status}")
            events = list(read_trace(self.out / "trace.jsonl"))
            files["map"] = str(plot_episode_map(events, self.out / "map.png", title))
            files["timeline"] = str(plot_timeline(events, self.out / "timeline.png", title))
        summary.files = {**files, **summary.files, "summary": str(self.out / "summary.json")}
        self.folder.write_summary(summary.to_json())
        return summary.files

    def missing_goals(self) -> list[str]:
        """The task goals the sim's ground truth does not show achieved ('2 x R20 at S5')."""
        if self.task.test == "BNT":
            reached = self.referee.waypoints_reached
            left = self.task.waypoints[reached:]
            return [f"waypoint {reached + 1 + k} ({wp.place} facing "
                    f"{wp.orientation})" for k, wp in enumerate(left[:3])] + (
                        [f"{len(left) - 3} more waypoints"] if len(left) > 3 else [])
        wanted, present = self.referee.wanted, self.referee.present()
        return [f"{n - present[key]} x {key[1]} at {key[0]}" for key, n in wanted.items()
                if present[key] < n]

    def close(self) -> None:
        """Release the physics client, the trace file, the output folder's lock and the
        knowledge base (its rules loaded, it may serve the next episode: Executive.close)."""
        if self.trace is not None:
            self.trace.close()
        self.executive.close()
        self.world.close()
        if self._own_folder and self.folder is not None:
            self.folder.close()


def run_episode(config: EpisodeConfig,
                progress: Callable[[str], None] | None = None) -> EpisodeSummary:
    """Build, play and close one episode; `EpisodeInterrupted` on SIGINT/SIGTERM (after
    writing the summary of what was achieved).

    With `config.out`, the folder is checked and locked and a RUNNING summary written
    before anything else."""
    folder = RunFolder(Path(config.out)).open() if config.out is not None else None
    episode: Episode | None = None
    try:
        if folder is not None:
            folder.write_summary(starting_summary(config).to_json())
        episode = Episode(config, progress, folder)
        summary = episode.run()
        interrupts.raise_pending()
        return summary
    except KeyboardInterrupt as exc:
        signum = getattr(exc, "signum", signal.SIGINT)
        with interrupts.shielded():
            interrupts.consume()
            if episode is not None:
                summary = episode.interrupted(signum)
            else:
                summary = starting_summary(config, "INTERRUPTED", "interrupted by "
                                           f"{signal.Signals(signum).name} while the "
                                           f"episode was being set up")
                if folder is not None:
                    folder.write_summary(summary.to_json())
        raise EpisodeInterrupted(signum, summary) from None
    except AgentError as exc:  # bad input found while building: not left as RUNNING
        if folder is not None and episode is None:
            with interrupts.shielded():
                folder.write_summary(starting_summary(config, "ERROR", str(exc)).to_json())
        raise
    finally:
        with interrupts.shielded():
            if episode is not None:
                episode.close()
            if folder is not None:
                folder.close()
