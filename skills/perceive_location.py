"""perceive_location ?l ?r ?g: look over the workspace from three views, remember what was seen.

States: LOOK_AT_WORKSPACE -> RECOGNISE -> LOOK_LEFT -> RECOGNISE -> LOOK_RIGHT ->
RECOGNISE -> RECORD. Each view is the arm's `look_at_workspace` configuration
(turned left / right). Perception estimates every pose from the camera's pixels
(`sim.perception`); the skill never sees a true pose. Views are merged
(`same_object`): two reports closer than `MERGE_M` are one object, whatever
types they name (no two objects' centres stand that close: each keeps room for
the open fingers), and so is an "unknown" report (a part cut off at a view's
border) within a named report's catalogue footprint. The better report by
`sim.perception.preference` wins (a named type, then the higher confidence,
then more pixels), so an object cut off in one view and seen whole in another
counts once, with the whole view's type and pose. Only objects whose centre
lies over the location's table are kept; one that stays "unknown" in every view
is remembered as such (pick never takes it, the fact base maps it to no
instance). RECORD writes the memory and the outcome's `objects_at` observation
(possibly empty: that is a finding, not a failure).
"""

from __future__ import annotations

import math
from typing import ClassVar

from sim.classify import UNKNOWN
from sim.perception import preference
from skills.base import Skill
from skills.memory import Seen

MERGE_M = 0.04
TABLE_MARGIN_M = 0.02
VIEWS = (("LOOK_AT_WORKSPACE", "look_at_workspace"), ("LOOK_LEFT", "look_at_workspace_left"),
         ("LOOK_RIGHT", "look_at_workspace_right"))


def same_object(a: Seen, b: Seen, catalogue=None, radius: float = MERGE_M) -> bool:
    """Whether two reports are one object: centres closer than `radius`, or one "unknown"
    (a part of an object cut off in one view) within the other's catalogue footprint."""
    d = math.hypot(a.pose.x - b.pose.x, a.pose.y - b.pose.y)
    if d < radius:
        return True
    if catalogue is None or (a.type == UNKNOWN) == (b.type == UNKNOWN):
        return False
    known = a if b.type == UNKNOWN else b
    return known.type in catalogue and d < catalogue[known.type].size[0] / 2 + radius / 2


def merge(seen: list[Seen], new: list[Seen], radius: float = MERGE_M,
          catalogue=None) -> list[Seen]:
    """`seen` (the earlier views' objects) plus one view's reports `new`: a report that is
    the same object as an earlier one (`same_object`) replaces it when preferred, others are
    added. Two masks of one view are two objects, so each earlier object takes at most one
    report of the view, nearest pairs first (a crowded table: an unnamed neighbour does not
    claim the named object's earlier report)."""
    out = list(seen)
    pairs = sorted((math.hypot(o.pose.x - s.pose.x, o.pose.y - s.pose.y), i, j)
                   for j, s in enumerate(new) for i, o in enumerate(seen)
                   if same_object(o, s, catalogue, radius))
    taken: set[int] = set()
    matched: set[int] = set()
    for _, i, j in pairs:
        if i in taken or j in matched:
            continue
        taken.add(i)
        matched.add(j)
        if preference(out[i]) < preference(new[j]):
            out[i] = new[j]
    out.extend(s for j, s in enumerate(new) if j not in matched)
    return out


class LookAround(Skill):
    """The three workspace views and their merge (`self.seen`): perceive_location's states,
    shared with place (which looks at a table it has not perceived since arriving). After
    the last view the skill goes to `AFTER_LOOKING`."""

    AFTER_LOOKING = "RECORD"
    LOOK_STATES: ClassVar[dict[str, str]] = {
        "LOOK_AT_WORKSPACE": "_look",
        "LOOK_LEFT": "_look",
        "LOOK_RIGHT": "_look",
        "RECOGNISE": "_recognise",
    }

    def start_looking(self) -> None:
        """Forget the views so far; the next state to go to is LOOK_AT_WORKSPACE."""
        self.view = 0
        self.seen: list[Seen] = []

    def _look(self) -> None:
        if self.entering:
            self.world.arm.command_config(VIEWS[self.view][1])
            return
        self.advance_when(self.world.arm.status, "ARM_FAILED",
                          f"moving the camera to {VIEWS[self.view][1]}", next_state="RECOGNISE")

    def _recognise(self) -> None:
        table = self.location.table
        support = table.height if table is not None else None
        reports = [Seen(r.type, r.pose, r.pixels, r.confidence, r.cov_xy)
                   for r in self.world.perception.perceive(support_z=support)]
        self.seen = merge(self.seen, [s for s in reports if self._over_table(s)],
                          catalogue=self.world.catalogue)
        self.view += 1
        self.goto(VIEWS[self.view][0] if self.view < len(VIEWS) else self.AFTER_LOOKING)

    def _over_table(self, s: Seen) -> bool:
        t = self.location.table
        if t is None:
            return False
        c, si = math.cos(t.yaw), math.sin(t.yaw)
        u = c * (s.pose.x - t.x) + si * (s.pose.y - t.y)
        v = -si * (s.pose.x - t.x) + c * (s.pose.y - t.y)
        return (abs(u) <= t.size_x / 2 + TABLE_MARGIN_M and
                abs(v) <= t.size_y / 2 + TABLE_MARGIN_M)


class PerceiveLocation(LookAround):
    """Recognise the objects on the table in front of the robot."""

    action = "perceive_location"
    arities = (3,)
    budget_s = 20.0
    START = "LOOK_AT_WORKSPACE"
    STATES: ClassVar[dict[str, str]] = {**LookAround.LOOK_STATES, "RECORD": "_record"}

    def bind(self, args: tuple[str, ...]) -> None:
        self.location = self.place(args[0])
        self.start_looking()

    def _record(self) -> None:
        name = self.location.name.lower()
        seen = tuple(sorted(self.seen, key=lambda s: (s.type, s.pose.x, s.pose.y)))
        self.memory.record(name, seen)
        self.report_seen(name, seen)
        self.succeed()
