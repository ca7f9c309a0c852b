"""What the faults of one episode did: which goals they made unachievable (the ceiling),
which the strategy recovered from, and how long that took.

Every fault that fired is one `FaultOutcome`:
  lost         it put its object on the floor or out of the arena (sim.world judges
               that a second after the fault): no strategy can deliver that object
  no-stake     it hit an object of a type no goal wants (nothing to recover)
  recovered    object faults (slip, drop, moved, missed, misclassified): every goal
               of the object's type was achieved at a skill's end after the fault;
               blocked path: the base later stood at the place it was driving to.
               `time_to_recover_s` is the sim time from the fault to that skill end
  unrecovered  none of the above by the episode's end
`goals_ceiling` = the goals still achievable after the lost objects: per object type,
min(goals of that type, objects of that type not lost to a fault), summed (BNT: every
waypoint). The recovery rate of an episode is recovered / (recovered + unrecovered).
"""

from __future__ import annotations

import math
from collections import Counter
from dataclasses import asdict, dataclass
from typing import Any

OUTCOMES = ("lost", "no-stake", "recovered", "unrecovered")


@dataclass
class FaultOutcome:
    """One fault that fired and what became of it."""

    kind: str
    at_s: float
    obj: str
    goal: str
    detail: str
    outcome: str = "unrecovered"
    time_to_recover_s: float | None = None

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return asdict(self)

    def code(self) -> str:
        """Compact form for results.csv: kind:target:outcome[+seconds]."""
        target = self.obj or self.goal
        text = f"{self.kind}:{target}:{self.outcome}"
        if self.time_to_recover_s is not None:
            text += f"+{self.time_to_recover_s:.1f}"
        return text


class FaultRecord:
    """Follows the world's fault events through an episode (a referee judges recovery)."""

    def __init__(self, world: Any, referee: Any) -> None:
        self.world = world
        self.referee = referee
        self.outcomes: list[FaultOutcome] = []
        self._events: list[Any] = []  # the world's FaultEvent behind each outcome

    def update(self) -> None:
        """Take in new fault events; mark the open ones recovered where they now are."""
        for e in self.world.events[len(self._events):]:
            self._events.append(e)
            self.outcomes.append(FaultOutcome(e.kind, float(e.time), e.obj, e.goal, e.detail))
        now = float(self.world.time)
        for f, event in zip(self.outcomes, self._events, strict=True):
            if f.outcome != "unrecovered":
                continue
            if event.unachievable:
                f.outcome = "lost"
            elif f.obj:
                otype = self.world.objects[f.obj].type
                achieved, wanted = self.referee.achieved_of_type(otype)
                if wanted == 0:
                    f.outcome = "no-stake"
                elif achieved == wanted and event.unachievable is not None:
                    f.outcome, f.time_to_recover_s = "recovered", round(now - f.at_s, 4)
            elif f.goal and self.referee.at_place(f.goal):
                f.outcome, f.time_to_recover_s = "recovered", round(now - f.at_s, 4)

    def finish(self) -> None:
        """At the episode's end: judge every pending loss now, then update once more."""
        self.world.judge_fault_losses(now=True)
        self.update()

    def lost_objects(self) -> list[str]:
        """Objects lost to faults (sorted, each once)."""
        return sorted({f.obj for f in self.outcomes if f.outcome == "lost"})

    def goals_ceiling(self) -> int:
        """Goals still achievable after the objects lost to faults."""
        task = self.referee.task
        if task.test == "BNT":
            return len(task.waypoints)
        lost = set(self.lost_objects())
        available = Counter(o.type for n, o in self.world.objects.items() if n not in lost)
        return sum(min(n, available[t]) for t, n in self.referee.wanted_types.items())

    def counts(self) -> dict[str, int]:
        """Faults per outcome."""
        counts = Counter(f.outcome for f in self.outcomes)
        return {k: counts[k] for k in OUTCOMES}

    def recovery_rate(self) -> float:
        """recovered / (recovered + unrecovered); nan without a recoverable fault."""
        c = self.counts()
        open_ = c["recovered"] + c["unrecovered"]
        return c["recovered"] / open_ if open_ else math.nan

    def mean_time_to_recover(self) -> float:
        """Mean sim seconds from a fault to its recovery; nan when none recovered."""
        times = [f.time_to_recover_s for f in self.outcomes if f.time_to_recover_s is not None]
        return round(math.fsum(times) / len(times), 4) if times else math.nan

    def log(self) -> str:
        """Every fault as `kind:target:outcome[+s]`, `;`-separated, in firing order."""
        return ";".join(f.code() for f in self.outcomes)
