"""The page's view of a trace at one step: beliefs (via `agent.replay`), goals, plans, map.

`state_at(events, step)` is the state after event `step`; its facts are exactly those
of `youbot-agent replay TRACE --step step`, because both come from `agent.replay.replay`.
`Cursor` keeps the same state up to date one event at a time for the live feed.
`render(replay, story)` turns it into JSON-ready data; sizes are capped (facts, path
points, log) so no message grows without bound.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from agent.replay import Replay, fact_number, replay
from agent.trace_story import Story, believed_places, object_moves, preconditions

MAX_FACTS = 20_000
MAX_PATH_POINTS = 4_000
MAX_LOG = 200
FINAL_MODES = frozenset({"FINISHED", "EVALUATED", "RETRACTED"})


@dataclass
class Cursor:
    """A replay and a story advanced together, one event at a time."""

    replay: Replay = field(default_factory=lambda: Replay(seq=-1, sim_time_s=0.0))
    story: Story = field(default_factory=Story)

    def apply(self, event: dict[str, Any]) -> None:
        """Advance both by one event."""
        self.replay.apply(event)
        self.story.apply(event)


def _index_after(events: Sequence[dict[str, Any]], step: int) -> int:
    """How many events have seq <= step (events are in seq order)."""
    lo, hi = 0, len(events)
    while lo < hi:
        mid = (lo + hi) // 2
        if int(events[mid].get("seq", mid)) <= step:
            lo = mid + 1
        else:
            hi = mid
    return lo


def step_at_time(events: Sequence[dict[str, Any]], sim_time_s: float) -> int:
    """The last step whose sim time is at most `sim_time_s` (-1 before the first event)."""
    step = -1
    for event in events:
        if float(event.get("sim_time_s", 0.0)) > sim_time_s:
            break
        step = int(event.get("seq", step + 1))
    return step


def state_at(events: Sequence[dict[str, Any]], step: int | None = None) -> tuple[Replay, Story]:
    """The replay (facts) and the story after event `step` (None: the last event)."""
    facts = replay(events, step)
    story = Story()
    for event in events[:len(events) if step is None else _index_after(events, step)]:
        story.apply(event)
    return facts, story


def _strip(event: dict[str, Any] | None) -> dict[str, Any] | None:
    if event is None:
        return None
    return {k: v for k, v in event.items() if not k.startswith("wall")}


def _plans(story: Story, facts: dict[str, str]) -> list[dict[str, Any]]:
    pre = preconditions(facts)
    by_goal: dict[int, list[dict[str, Any]]] = {}
    for aid in sorted(story.actions):
        a = story.actions[aid]
        by_goal.setdefault(int(a["goal"]), []).append({
            "id": aid, "action": a["action"], "state": a["state"], "reason": a.get("reason"),
            "message": a.get("message", ""), "preconditions": pre.get(aid, [])})
    out = []
    for goal_id in sorted(by_goal):
        goal = story.goals.get(goal_id, {})
        out.append({"goal": goal_id, "mode": goal.get("mode"), "replans": goal.get("replans"),
                    "actions": by_goal[goal_id]})
    return out


def _replans(plans: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Each plan made for a goal that replans another, with the failed action of the goal it
    replans (the one that caused it)."""
    by_goal = {p["goal"]: p for p in plans}
    out = []
    for p in plans:
        if p["replans"] is None:
            continue
        before = by_goal.get(int(p["replans"])) if str(p["replans"]).isdigit() else None
        failed = [a for a in (before or {}).get("actions", []) if a["state"] == "FAILED"]
        out.append({"goal": p["goal"], "replans": p["replans"],
                    "failed": failed[-1] if failed else None})
    return out


def _place_xy(story: Story) -> dict[str, tuple[float, float]]:
    if story.arena is None:
        return {}
    return {pl["name"].lower(): (pl["x"], pl["y"]) for pl in story.arena["places"]}


def _objects(story: Story, facts: dict[str, str]) -> list[dict[str, Any]]:
    """Beliefs next to ground truth per object, with the believed map position."""
    believed = believed_places(facts)
    truth = story.truth["objects"] if story.truth else {}
    places = _place_xy(story)
    robot = story.robot_xy()
    # Believed objects go on their table's centre, spread along its long side.
    tables: dict[str, tuple[float, float, float, float]] = {}
    if story.arena is not None:
        for pl in story.arena["places"]:
            if pl["table"]:
                (ax, ay), (bx, by), _, (dx, dy) = pl["table"][:4]
                cx = sum(c[0] for c in pl["table"]) / len(pl["table"])
                cy = sum(c[1] for c in pl["table"]) / len(pl["table"])
                ux, uy = (bx - ax, by - ay) if math.hypot(bx - ax, by - ay) >= math.hypot(
                    dx - ax, dy - ay) else (dx - ax, dy - ay)
                norm = math.hypot(ux, uy) or 1.0
                tables[pl["name"].lower()] = (cx, cy, ux / norm, uy / norm)
    out = []
    seen_at: dict[str, int] = {}
    for name in sorted(set(truth) | set(believed)):
        where = believed.get(name)
        true = truth.get(name)
        true_place = (true or {}).get("place")
        xy = None
        if where in ("gripper",) or (where or "").startswith("platform"):
            xy = robot
        elif where is not None:
            k = seen_at.get(where, 0)
            seen_at[where] = k + 1
            shift = 0.12 * ((k + 1) // 2) * (1 if k % 2 else -1)
            if where in tables:
                cx, cy, ux, uy = tables[where]
                xy = [round(cx + ux * shift, 3), round(cy + uy * shift, 3)]
            elif where in places:
                xy = [places[where][0] + shift, places[where][1]]
        same = (where is not None and true_place is not None
                and where.lower() == str(true_place).lower())
        out.append({"name": name, "type": (true or {}).get("type"), "believed": where,
                    "believed_xy": xy, "true": true_place,
                    "true_xy": [true["x"], true["y"]] if true else None,
                    "match": same if true is not None else None})
    return out


def _thin(path: list[list[float]]) -> list[list[float]]:
    if len(path) <= MAX_PATH_POINTS:
        return path
    stride = len(path) / MAX_PATH_POINTS
    return [path[int(i * stride)] for i in range(MAX_PATH_POINTS)] + [path[-1]]


def ordered_facts(facts: dict[str, str]) -> list[list[str]]:
    """[fact id, text] in fact-index order, at most MAX_FACTS of them."""
    ordered = sorted(facts.items(), key=lambda kv: fact_number(kv[0]))
    return [[fid, text] for fid, text in ordered[:MAX_FACTS]]


def facts_delta(before: dict[str, str], now: dict[str, str]) -> dict[str, Any]:
    """What turns the fact list `before` into `now`: facts to set, fact ids to drop."""
    return {"set": [[fid, text] for fid, text in now.items() if before.get(fid) != text],
            "del": [fid for fid in before if fid not in now]}


def render(facts: Replay, story: Story, total_steps: int | None = None,
           with_facts: bool = True) -> dict[str, Any]:
    """The JSON the page draws for one step (`with_facts=False`: all but the fact list)."""
    plans = _plans(story, facts.facts)
    live_goals = [p for p in plans if story.goals.get(p["goal"], {}).get("mode")
                  not in FINAL_MODES]
    current = (live_goals or plans or [{"goal": None}])[-1]["goal"]
    return {
        "step": facts.seq, "last_step": total_steps if total_steps is not None
        else facts.last_seq, "sim_time_s": facts.sim_time_s, "event": _strip(facts.event),
        **({"facts": ordered_facts(facts.facts)} if with_facts else {}),
        "facts_total": len(facts.facts), "changes": [list(c) for c in facts.changes],
        "episode": _strip(story.start), "end": _strip(story.end),
        "task": _strip(story.task), "task_goals": story.task_goals,
        "goals": [{k: g.get(k) for k in ("id", "mode", "outcome", "replans", "message")}
                  for _, g in sorted(story.goals.items())],
        "plans": plans, "current_goal": current, "replans": _replans(plans),
        "objects": _objects(story, facts.facts),
        "map": {"arena": _strip(story.arena), "path": _thin(story.path),
                "failures": story.failures()},
        "frame": story.frame.get("file") if story.frame else None,
        "frame_location": story.frame.get("location") if story.frame else None,
        "log": [_strip(e) for e in list(story.log)[-MAX_LOG:]],
        "timeline": {
            "skills": [{k: s.get(k) for k in ("action", "args", "start_s", "end_s", "outcome",
                                              "reason", "message")} for s in story.skills],
            "running": ({"action": story.running.get("action"),
                         "args": story.running.get("args"),
                         "start_s": story.running.get("sim_time_s")}
                        if story.running else None),
            "plans": [{"t": p.get("sim_time_s"), "goal": p.get("goal"),
                       "length": p.get("length"), "status": p.get("status")}
                      for p in story.plans],
        },
        "moves": object_moves(story),
        "score": _strip(story.score),
    }
