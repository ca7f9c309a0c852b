"""Typed RoboCup@Work tasks: what a referee-box string means, independent of its syntax.

`Task` is produced by `domains.taskspec.parse_task`. Places are arena place names
(upper case, `S1`); object types are canonical catalogue names (`R20`, `S40_40_G`)
or generic `o<k>` tokens (see `domains.catalogue`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

TESTS = ("BTT", "BMT", "BNT", "PPT")
CONFIGS = ("line", "zigzag")
ORIENTATIONS = ("N", "E", "S", "W")
PAUSES = (1, 2, 3)


@dataclass(frozen=True)
class Placement:
    """Objects (by type, in string order) on one place, optionally in an arrangement."""

    place: str
    config: str | None  # 'line' | 'zigzag' | None
    object_types: tuple[str, ...]


@dataclass(frozen=True)
class Waypoint:
    """One BNT stop: reach `place`, face `orientation` (N E S W), wait `pause` seconds."""

    place: str
    orientation: str
    pause: int


@dataclass(frozen=True)
class Task:
    """A parsed task. `initial` and `goal` are empty for BNT, `waypoints` empty otherwise.

    BMT: `start`/`final` are its INITIAL and FINAL places; other tests start at START
    and end at EXIT. PPT: `goal` holds the DEST placement; the objects go into the
    cavity plate there (`into_cavities` is True).
    """

    test: str
    spec: str
    initial: tuple[Placement, ...] = ()
    goal: tuple[Placement, ...] = ()
    waypoints: tuple[Waypoint, ...] = ()
    start: str = "START"
    final: str = "EXIT"

    @property
    def into_cavities(self) -> bool:
        """Whether the goal objects are inserted into a cavity plate (PPT)."""
        return self.test == "PPT"

    def places(self) -> list[str]:
        """Every place the task mentions, in first-mention order."""
        seen: dict[str, None] = {self.start: None}
        for p in (*self.initial, *self.goal, *self.waypoints):
            seen[p.place] = None
        seen[self.final] = None
        return list(seen)

    def goals(self) -> list[dict[str, Any]]:
        """One dict per object instance to deliver: place, object_type, config (, into)."""
        out: list[dict[str, Any]] = []
        for p in self.goal:
            for t in p.object_types:
                g: dict[str, Any] = {"place": p.place, "object_type": t, "config": p.config}
                if self.into_cavities:
                    g["into"] = "cavity_plate"
                out.append(g)
        return out

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict: `test`, `spec`, `start`, `final`, then `goals` + `initial`
        (BTT, BMT, PPT) or `waypoints` (BNT)."""
        out: dict[str, Any] = {"test": self.test, "spec": self.spec,
                               "start": self.start, "final": self.final}
        if self.test == "BNT":
            out["waypoints"] = [{"place": w.place, "orientation": w.orientation,
                                 "pause": w.pause} for w in self.waypoints]
        else:
            out["initial"] = [{"place": p.place, "object_type": t}
                              for p in self.initial for t in p.object_types]
            out["goals"] = self.goals()
            out["arrangements"] = [{"place": p.place, "config": p.config,
                                    "object_types": list(p.object_types)} for p in self.goal]
        return out

    def summary(self) -> str:
        """A few human-readable lines describing the task."""
        lines = [f"{self.test} task: start {self.start}, end {self.final}"]
        for w in self.waypoints:
            lines.append(f"  visit {w.place} facing {w.orientation}, pause {w.pause} s")
        for p in self.initial:
            lines.append(f"  initially on {p.place}: {', '.join(p.object_types) or '(unknown)'}")
        for p in self.goal:
            how = f" in {p.config}" if p.config else ""
            verb = "insert at" if self.into_cavities else "deliver to"
            lines.append(f"  {verb} {p.place}{how}: {', '.join(p.object_types) or '(as found)'}")
        return "\n".join(lines)
