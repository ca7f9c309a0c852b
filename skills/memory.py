"""Perception memory: what the robot recognised where; perceive writes, pick and insert read.

Entries are by location (PDDL name, lower case) and hold recognised objects as
type + estimated pose (perception's, from the camera's pixels: no skill reads a
true pose; objects of one type are interchangeable, so nothing is keyed by an
instance name). A move forgets everything (the PDDL effect: no location stays
perceived after a move). Pick takes its object out of the memory; place and
insert add what they put down, so a later place avoids it. The memory also
keeps the grasp offset of the held object (TCP height above the object's
centre), which place and insert need to set the object down gently, and the type
believed staged on each platform slot (stage writes what its action named, unstage
clears it; a move does not forget it): unstage checks the slot against this belief
and the platform monitor's occupancy, never against the true type.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from sim.robot import Pose


@dataclass(frozen=True)
class Seen:
    """One recognised object: reported type ("unknown" when perception could not tell) and
    estimated world pose (centre, yaw of the long axis), pixel count, confidence 0..1 and
    position covariance (xx, xy, yy in m^2) as perception reported them."""

    type: str
    pose: Pose
    pixels: int = 0
    confidence: float = 1.0
    cov_xy: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass
class _Location:
    perceived: bool
    objects: list[Seen]


class PerceptionMemory:
    """Recognised objects per location, plus the grasp offset of the held object."""

    def __init__(self) -> None:
        self._at: dict[str, _Location] = {}
        self.grasp_offset_z: float = 0.0
        self.staged: dict[str, str] = {}  # platform slot -> type believed staged there

    def record(self, location: str, seen: list[Seen] | tuple[Seen, ...]) -> None:
        """Perception of `location` finished: replace what was known there."""
        self._at[location.lower()] = _Location(True, list(seen))

    def perceived(self, location: str) -> bool:
        """Whether `location` was perceived since the last move."""
        entry = self._at.get(location.lower())
        return entry is not None and entry.perceived

    def at(self, location: str) -> tuple[Seen, ...]:
        """Everything known to be at `location` (perceived or put there)."""
        entry = self._at.get(location.lower())
        return tuple(entry.objects) if entry else ()

    def of_type(self, location: str, object_type: str) -> list[Seen]:
        """Known objects of one type at `location`, most clearly seen first."""
        return sorted((s for s in self.at(location) if s.type == object_type),
                      key=lambda s: -s.pixels)

    def remove(self, location: str, seen: Seen) -> None:
        """An object left `location` (picked)."""
        entry = self._at.get(location.lower())
        if entry is not None and seen in entry.objects:
            entry.objects.remove(seen)

    def add(self, location: str, seen: Seen) -> None:
        """An object was put at `location` (placed, inserted); does not mark it perceived."""
        entry = self._at.setdefault(location.lower(), _Location(False, []))
        entry.objects.append(seen)

    def near(self, location: str, x: float, y: float, radius: float) -> list[Seen]:
        """Known objects at `location` whose centre is within `radius` of (x, y)."""
        return [s for s in self.at(location) if math.hypot(s.pose.x - x, s.pose.y - y) <= radius]

    def forget(self) -> None:
        """The robot moved: nothing is perceived any more."""
        self._at.clear()

    def locations(self) -> list[str]:
        """Locations with entries."""
        return sorted(self._at)


_MEMORIES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def memory_for(world: object) -> PerceptionMemory:
    """The perception memory shared by every skill on one world (made on first use, and
    made afresh after `world.rebuild()`: a rebuilt world has new arena bodies)."""
    build = getattr(world, "bodies", None)
    entry = _MEMORIES.get(world)
    if entry is None or entry[0] is not build:
        entry = (build, PerceptionMemory())
        _MEMORIES[world] = entry
    return entry[1]
