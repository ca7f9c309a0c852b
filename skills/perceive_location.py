"""perceive_location ?l ?r ?g: look over the workspace from three views, remember what was seen.

States: LOOK_AT_WORKSPACE -> RECOGNISE -> LOOK_LEFT -> RECOGNISE -> LOOK_RIGHT ->
RECOGNISE -> RECORD. Each view is the arm's `look_at_workspace` configuration
(turned left / right). Views are merged: two reports of one type closer than
`MERGE_M` are one object (the report with more pixels wins). Only objects whose
centre lies over the location's table are kept. RECORD writes the memory and
the outcome's `objects_at` observation (possibly empty: that is a finding, not
a failure).
"""

from __future__ import annotations

import math
from typing import ClassVar

from skills.base import Skill
from skills.memory import Seen

MERGE_M = 0.04
TABLE_MARGIN_M = 0.02
VIEWS = (("LOOK_AT_WORKSPACE", "look_at_workspace"), ("LOOK_LEFT", "look_at_workspace_left"),
         ("LOOK_RIGHT", "look_at_workspace_right"))


def merge(seen: list[Seen], new: list[Seen], radius: float = MERGE_M) -> list[Seen]:
    """`seen` plus the reports of `new` that are not the same object again."""
    out = list(seen)
    for s in new:
        same = [i for i, o in enumerate(out) if o.type == s.type and
                math.hypot(o.pose.x - s.pose.x, o.pose.y - s.pose.y) < radius]
        if not same:
            out.append(s)
        elif out[same[0]].pixels < s.pixels:
            out[same[0]] = s
    return out


class PerceiveLocation(Skill):
    """Recognise the objects on the table in front of the robot."""

    action = "perceive_location"
    arities = (3,)
    budget_s = 20.0
    START = "LOOK_AT_WORKSPACE"
    STATES: ClassVar[dict[str, str]] = {
        "LOOK_AT_WORKSPACE": "_look",
        "LOOK_LEFT": "_look",
        "LOOK_RIGHT": "_look",
        "RECOGNISE": "_recognise",
        "RECORD": "_record",
    }

    def bind(self, args: tuple[str, ...]) -> None:
        self.location = self.place(args[0])
        self.view = 0
        self.seen: list[Seen] = []

    def _look(self) -> None:
        if self.entering:
            self.world.arm.command_config(VIEWS[self.view][1])
            return
        self.advance_when(self.world.arm.status, "ARM_FAILED",
                          f"moving the camera to {VIEWS[self.view][1]}", next_state="RECOGNISE")

    def _recognise(self) -> None:
        reports = [Seen(r.type, r.pose, r.pixels) for r in self.world.perception.perceive()]
        self.seen = merge(self.seen, [s for s in reports if self._over_table(s)])
        self.view += 1
        self.goto(VIEWS[self.view][0] if self.view < len(VIEWS) else "RECORD")

    def _record(self) -> None:
        name = self.location.name.lower()
        seen = tuple(sorted(self.seen, key=lambda s: (s.type, s.pose.x, s.pose.y)))
        self.memory.record(name, seen)
        self.report_seen(name, seen)
        self.succeed()

    def _over_table(self, s: Seen) -> bool:
        t = self.location.table
        if t is None:
            return False
        c, si = math.cos(t.yaw), math.sin(t.yaw)
        u = c * (s.pose.x - t.x) + si * (s.pose.y - t.y)
        v = -si * (s.pose.x - t.x) + c * (s.pose.y - t.y)
        return (abs(u) <= t.size_x / 2 + TABLE_MARGIN_M and
                abs(v) <= t.size_y / 2 + TABLE_MARGIN_M)
