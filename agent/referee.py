"""The referee: judges a run on the simulation's ground truth and scores it by the
RoboCup@Work rules (2024 and 2016), as a referee at the arena would.

What it counts (observed after every finished skill, `Referee.observe`):
  goals achieved  task goals met by where the simulated objects really are (by type:
                  any instance of the type counts); BNT: waypoints the base really
                  reached, in order, facing the right way
  service areas   the task's service areas (its initial and goal places, START and
                  EXIT excepted) where the base stood at a skill's end, each once
  finish          the base stands at the task's final place (EXIT) at a skill's end
  grasps          distinct objects of a wanted type the gripper has held, at most the
                  number of goals of that type
  places          = goals achieved (objects standing where the task wants them)
  lost objects    objects lying on the floor (any cause)
  incorrect       successful `place`/`insert` actions that put an object where the task
                  does not want one more object of its type
The score of a rule set is computed from the last observation at or before its time
limit (a referee stops the run there); a run scores the time bonus only when it
completed the task within the limit (the rulebook: "If a team finishes a test in the
required time frame, the left over time will be added as time bonus"), and never
scores below 0 (the rulebook's ranking section: a team cannot get less than zero
points for one run; applied to both rule sets).

Time limits: 2024 BTT1 6 min, BTT2 8 min. Which one applies is decided from the task
size as in shared/reference/evaluation.md (BTT1: 4 objects on 3 service areas; BTT2:
5 objects plus decoys): a task with at most 4 objects to deliver is a BTT1, a larger
one a BTT2; other tests (BMT, BNT, PPT) get the BTT1 limit. 2016: every run 5 min.
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import asdict, dataclass, field, replace
from typing import Any

from domains.skill_contract import SkillRequest
from domains.task import Task

ARRIVED_M = 0.15  # base within this of a place's navigation pose: it is there
WAYPOINT_M, WAYPOINT_RAD = 0.05, 0.05
BTT1_MAX_OBJECTS = 4


@dataclass(frozen=True)
class Rules:
    """One rulebook's points table and time limit."""

    name: str
    limit_s: float
    service_area: int = 0
    finish: int = 0
    grasp: int = 100
    place: int = 100
    whole_task: int = 0
    perfect_bonus_per_manipulation: int = 0
    time_bonus_per_s: float = 0.0
    time_bonus_needs_perfect: bool = False
    lost_object: int = -100
    incorrect_manipulation: int = 0


def rules_2024(task: Task) -> Rules:
    """RoboCup@Work 2024: 8 min for a BTT2-sized task, 6 min otherwise."""
    return Rules(name="2024", limit_s=480.0 if btt_level(task) == "BTT2" else 360.0,
                 service_area=100, finish=100, perfect_bonus_per_manipulation=10,
                 time_bonus_per_s=1.0, incorrect_manipulation=-50)


def rules_2016(task: Task) -> Rules:
    """RoboCup@Work 2016 (the seed's era): 5 min runs, time bonus on a perfect run."""
    del task  # every 2016 run has the same limit
    return Rules(name="2016", limit_s=300.0, whole_task=100, time_bonus_per_s=0.75,
                 time_bonus_needs_perfect=True)


def btt_level(task: Task) -> str:
    """BTT1 or BTT2 by task size (at most 4 objects to deliver: BTT1); the test name
    (BMT, BNT, PPT) otherwise."""
    if task.test != "BTT":
        return task.test
    return "BTT1" if len(task.goals()) <= BTT1_MAX_OBJECTS else "BTT2"


@dataclass(frozen=True)
class Tally:
    """What the referee has seen by `time_s`."""

    time_s: float = 0.0
    goals_total: int = 0
    goals_achieved: int = 0
    service_areas: tuple[str, ...] = ()
    finish: bool = False
    grasps: int = 0
    lost: int = 0
    incorrect: int = 0

    @property
    def completed(self) -> bool:
        """All goals achieved."""
        return self.goals_total > 0 and self.goals_achieved == self.goals_total


@dataclass(frozen=True)
class Score:
    """A rule set's points for a tally, item by item."""

    rules: str
    limit_s: float
    points: int
    items: dict[str, float] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return asdict(self)


def score(tally: Tally, rules: Rules) -> Score:
    """Points of `tally` under `rules` (the tally taken at or before the limit)."""
    perfect = tally.completed and tally.lost == 0 and tally.incorrect == 0
    items: dict[str, float] = {
        "service_areas": rules.service_area * len(tally.service_areas),
        "finish": rules.finish * int(tally.finish),
        "grasps": rules.grasp * tally.grasps,
        "places": rules.place * tally.goals_achieved,
        "whole_task": rules.whole_task * int(tally.completed),
        "perfect_bonus": (rules.perfect_bonus_per_manipulation
                          * (tally.grasps + tally.goals_achieved) if perfect else 0),
        "time_bonus": 0.0,
        "lost_objects": rules.lost_object * tally.lost,
        "incorrect_manipulation": rules.incorrect_manipulation * tally.incorrect,
    }
    earns_time = perfect if rules.time_bonus_needs_perfect else tally.completed
    if earns_time and tally.time_s <= rules.limit_s:
        items["time_bonus"] = round(rules.time_bonus_per_s * (rules.limit_s - tally.time_s), 4)
    total = max(0, math.floor(sum(items.values())))
    return Score(rules.name, rules.limit_s, total, items)


class Referee:
    """Watches one episode's world and tallies what a referee would score."""

    def __init__(self, task: Task, arena: Any, world: Any) -> None:
        self.task = task
        self.arena = arena
        self.world = world
        self.rules = (rules_2024(task), rules_2016(task))
        self.wanted = Counter((g["place"], g["object_type"]) for g in task.goals())
        self.wanted_types = Counter(g["object_type"] for g in task.goals())
        self.areas = [p for p in task.places()
                      if p not in (task.start, task.final) and p in arena.places]
        self.waypoints_reached = 0
        self._areas: dict[str, None] = {}
        self._finish = False
        self._incorrect = 0
        self._held_at_start: str | None = None
        self.tallies: list[Tally] = [Tally(goals_total=self.goals_achieved()[1])]

    # ---- ground truth ----
    def goals_achieved(self, places: dict[str, str | None] | None = None) -> tuple[int, int]:
        """(achieved, total) task goals on where the simulated objects really are (`places`:
        `World.object_places()` now, when the caller has it)."""
        if self.task.test == "BNT":
            return self.waypoints_reached, len(self.task.waypoints)
        present = self.present(places)
        achieved = sum(min(n, present[key]) for key, n in self.wanted.items())
        return achieved, sum(self.wanted.values())

    def present(self, places: dict[str, str | None] | None = None) -> Counter[tuple[str, str]]:
        """(place, type) -> objects there now (places: tables, slots, gripper, floor;
        `places` as in `goals_achieved`)."""
        present: Counter[tuple[str, str]] = Counter()
        if places is None:
            places = self.world.object_places()
        for name, obj in self.world.objects.items():
            place = places[name]
            if place is not None:
                present[(place, obj.type)] += 1
        return present

    def achieved_of_type(self, object_type: str) -> tuple[int, int]:
        """(achieved, wanted) goals of one object type."""
        present = self.present()
        achieved = sum(min(n, present[key]) for key, n in self.wanted.items()
                       if key[1] == object_type)
        return achieved, self.wanted_types[object_type]

    def _at(self, place_name: str, tolerance: float = ARRIVED_M) -> bool:
        place = self.arena.places[place_name]
        x, y, _ = self.world.robot.base_pose()
        return math.hypot(place.x - x, place.y - y) <= tolerance

    def at_place(self, place_name: str) -> bool:
        """Whether the base stands at a place's navigation pose now."""
        return place_name in self.arena.places and self._at(place_name)

    # ---- watching ----
    def skill_started(self, request: SkillRequest) -> None:
        """Note what the gripper holds as a place or insert begins."""
        self._held_at_start = self.world.gripper.holding

    def observe(self, request: SkillRequest, succeeded: bool) -> Tally:
        """After a finished skill: update the tally from the world; returns it."""
        if succeeded and request.action == "align_base":
            self._check_waypoint(request)
        if succeeded and request.action in ("place", "insert") and self._held_at_start:
            self._judge_placement(self._held_at_start)
        for area in self.areas:
            if area not in self._areas and self._at(area):
                self._areas[area] = None
        if self.task.final in self.arena.places and self._at(self.task.final):
            self._finish = True
        places = self.world.object_places()  # nothing moves while the tally is taken
        achieved, total = self.goals_achieved(places)
        tally = Tally(time_s=round(float(self.world.time), 6), goals_total=total,
                      goals_achieved=achieved, service_areas=tuple(self._areas),
                      finish=self._finish, grasps=self._grasps(), lost=self._lost(places),
                      incorrect=self._incorrect)
        self.tallies.append(tally)
        return tally

    def _judge_placement(self, name: str) -> None:
        place = self.world.object_place(name)
        otype = self.world.objects[name].type
        if place is None or place in ("floor", "gripper") or place.startswith("platform"):
            return  # not a placement on a table (the skill's own check failed it)
        if self.present()[(place, otype)] > self.wanted[(place, otype)]:
            self._incorrect += 1

    def _grasps(self) -> int:
        held = Counter(self.world.objects[n].type for n in self.world.handled
                       if n in self.world.objects)
        return sum(min(n, self.wanted_types[t]) for t, n in held.items())

    def _lost(self, places: dict[str, str | None]) -> int:
        return sum(1 for place in places.values() if place == "floor")

    def _check_waypoint(self, request: SkillRequest) -> None:
        """Count a BNT waypoint when the real base pose is at the next one, facing its way."""
        from sim.angles import wrap
        from skills.align_base import HEADINGS

        if self.waypoints_reached >= len(self.task.waypoints):
            return
        wp = self.task.waypoints[self.waypoints_reached]
        if request.args[:2] != (wp.place.lower(), f"heading-{wp.orientation.lower()}"):
            return
        theta = self.world.robot.base_pose()[2]
        turn = wrap(HEADINGS[wp.orientation.lower()] - theta)
        if self._at(wp.place, WAYPOINT_M) and abs(turn) <= WAYPOINT_RAD:
            self.waypoints_reached += 1

    # ---- scoring ----
    def tally_at(self, limit_s: float) -> Tally:
        """The last tally taken at or before `limit_s` (the run as stopped there)."""
        before = [t for t in self.tallies if t.time_s <= limit_s]
        return before[-1] if before else replace(self.tallies[0], time_s=0.0)

    def scores(self) -> tuple[Score, Score]:
        """(2024, 2016) scores of the run, each judged at its own time limit."""
        return tuple(score(self.tally_at(r.limit_s), r) for r in self.rules)  # type: ignore

    def score_so_far(self) -> dict[str, int]:
        """Points of the latest tally under both rule sets (for the trace)."""
        last = self.tallies[-1]
        return {f"score_{r.name}": score(self.tally_at(r.limit_s) if last.time_s > r.limit_s
                                         else last, r).points for r in self.rules}
