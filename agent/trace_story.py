"""What happened in an episode, read from its trace one event at a time: for maps and viewers.

`Story.apply(event)` folds one event in: the arena, the robot's path, ground truth, task
goals, CX goals with their lifecycle modes, plan actions with their states, plans,
executed skills and faults (each with the robot's position when it happened), camera
frames, the referee score (any event whose kind contains `score`) and a bounded log of
the recent non-fact events. The beliefs themselves come from `agent.replay`.
"""

from __future__ import annotations

import re
from collections import deque
from dataclasses import dataclass, field
from typing import Any

LOG_EVENTS = 300  # the event log keeps this many recent events
FACT_KINDS = frozenset({"assert", "retract"})
QUIET_KINDS = frozenset({"assert", "retract", "pose", "tick"})  # not in the event log
_WM_FACT = re.compile(r"^\(wm-fact \(predicate (\S+)\) \(args ?([^)]*)\)\)$")
_PRECOND = re.compile(r"^\(pa-precondition \(action-id (\d+)\) \(predicate (\S+)\) "
                      r"\(args ?([^)]*)\) \(negated (TRUE|FALSE)\)(?: \(holds (TRUE|FALSE)\))?\)$")


@dataclass
class Story:
    """The episode so far (see the module docstring)."""

    start: dict[str, Any] | None = None
    end: dict[str, Any] | None = None
    arena: dict[str, Any] | None = None
    path: list[list[float]] = field(default_factory=list)  # [t, x, y, theta]
    first_truth: dict[str, Any] | None = None
    truth: dict[str, Any] | None = None
    task: dict[str, Any] | None = None  # the latest kb-task event
    task_goals: list[dict[str, Any]] = field(default_factory=list)
    goals: dict[int, dict[str, Any]] = field(default_factory=dict)
    actions: dict[int, dict[str, Any]] = field(default_factory=dict)
    plans: list[dict[str, Any]] = field(default_factory=list)
    skills: list[dict[str, Any]] = field(default_factory=list)
    running: dict[str, Any] | None = None  # the skill requested and not finished yet
    faults: list[dict[str, Any]] = field(default_factory=list)
    frame: dict[str, Any] | None = None
    score: dict[str, Any] | None = None
    log: deque = field(default_factory=lambda: deque(maxlen=LOG_EVENTS))

    def robot_xy(self) -> list[float] | None:
        """The robot's last known (x, y)."""
        if self.path:
            return self.path[-1][1:3]
        if self.truth is not None:
            robot = self.truth["robot"]
            return [robot["x"], robot["y"]]
        return None

    def apply(self, event: dict[str, Any]) -> None:
        """Fold one trace event into the story."""
        kind = str(event.get("kind"))
        if kind in FACT_KINDS:
            return
        if kind not in QUIET_KINDS:
            self.log.append(event)
        if kind == "pose":
            self.path.append([event["t"], event["x"], event["y"], event["theta"]])
        elif kind == "truth":
            self.truth = event
            if self.first_truth is None:
                self.first_truth = event
        elif kind == "episode-start":
            self.start = event
        elif kind == "episode-end":
            self.end = event
        elif kind == "arena":
            self.arena = event
        elif kind == "kb-task":
            self.task = event
        elif kind == "task-goals":
            self.task_goals = list(event.get("goals", []))
        elif kind == "kb-goal":
            self.goals[int(event["id"])] = event
        elif kind == "kb-plan-action":
            self.actions[int(event["id"])] = event
        elif kind == "plan":
            self.plans.append(event)
        elif kind == "skill-request":
            self.running = {**event, "xy": self.robot_xy()}
        elif kind == "skill-result":
            self.skills.append({**event, "xy": self.robot_xy()})
            self.running = None
        elif kind == "fault":
            self.faults.append({**event, "xy": self.robot_xy()})
        elif kind == "camera-frame":
            self.frame = event
        elif "score" in kind:
            self.score = event

    def failures(self) -> list[dict[str, Any]]:
        """Failed skills and fired faults in time order, each with where the robot was."""
        out = []
        for s in self.skills:
            if s.get("outcome") != "SUCCEEDED":
                out.append({"t": float(s.get("end_s", s.get("sim_time_s", 0.0))),
                            "what": f"{s['action']} {' '.join(s.get('args', [])[:2])}",
                            "why": str(s.get("reason", "")), "message": s.get("message", ""),
                            "xy": s.get("xy"), "kind": "skill"})
        for f in self.faults:
            out.append({"t": float(f.get("at_s", f.get("sim_time_s", 0.0))),
                        "what": str(f.get("kind_", "fault")), "why": str(f.get("detail", "")),
                        "message": "", "xy": f.get("xy"), "kind": "fault"})
        return sorted(out, key=lambda r: r["t"])


def failure_lines(failures: list[dict[str, Any]]) -> list[str]:
    """One line per run of identical consecutive failures, numbered as in `failures` (from 1).

    `2-11. t= 19.8- 41.8 s  failed pick r20-1 s1 (10 times): GRASP_FAILED (message)`
    """
    runs: list[list[Any]] = []
    for n, f in enumerate(failures, start=1):
        key = (f["kind"], f["what"], f["why"], f["message"])
        if runs and runs[-1][0] == key:
            runs[-1][2] = n
            runs[-1][4] = f["t"]
        else:
            runs.append([key, n, n, f["t"], f["t"]])
    lines = []
    for (kind, what, why, message), first, last, t0, t1 in runs:
        label = "fault" if kind == "fault" else "failed"
        count = last - first + 1
        numbers = f"{first}" if count == 1 else f"{first}-{last}"
        when = f"t={t0:6.1f} s" if count == 1 else f"t={t0:.1f}-{t1:.1f} s"
        times = f" ({count} times)" if count > 1 else ""
        text = f"{numbers:>5}. {when}  {label} {what}{times}: {why}"
        lines.append(text + (f" ({message})" if message else ""))
    return lines


def wm_facts(facts: dict[str, str]) -> set[tuple[str, tuple[str, ...]]]:
    """The (predicate, args) of every `wm-fact` among the beliefs."""
    out = set()
    for text in facts.values():
        match = _WM_FACT.match(text)
        if match:
            out.add((match.group(1), tuple(match.group(2).split())))
    return out


def preconditions(facts: dict[str, str]) -> dict[int, list[dict[str, Any]]]:
    """Plan action id -> its grounded preconditions, each with whether it holds: the fact's
    `holds` slot, which the rules keep while the action is PENDING or WAITING (and which
    keeps its value at dispatch or failure); traces without the slot: against the beliefs."""
    held = wm_facts(facts)
    out: dict[int, list[dict[str, Any]]] = {}
    for text in facts.values():
        match = _PRECOND.match(text)
        if not match:
            continue
        action, predicate, args, negated, holds = match.groups()
        key = (predicate, tuple(args.split()))
        neg = negated == "TRUE"
        out.setdefault(int(action), []).append({
            "text": ("not " if neg else "") + f"({predicate} {args})".replace(" )", ")"),
            "held": holds == "TRUE" if holds is not None else (key in held) != neg})
    return out


def believed_places(facts: dict[str, str]) -> dict[str, str]:
    """Object -> where the beliefs put it: a place, a platform slot, or `gripper`."""
    out: dict[str, str] = {}
    for predicate, args in wm_facts(facts):
        if predicate in ("on", "stored") and len(args) == 2:
            out[args[0]] = args[1]
        elif predicate == "holding" and len(args) == 2:
            out[args[1]] = "gripper"
    return out


def object_moves(story: Story) -> list[dict[str, Any]]:
    """Each object's true start and end (type, place, x, y) from the first and last truth."""
    if story.first_truth is None or story.truth is None:
        return []
    start, end = story.first_truth["objects"], story.truth["objects"]
    return [{"name": name, "type": start[name]["type"], "start": start[name],
             "end": end.get(name, start[name])} for name in sorted(start)]
