"""Turn a skill's sensor readings (by type) into knowledge-base observations (by instance).

Skills report what they saw in types, because objects of one type are
interchangeable to perception. The fact base reasons about instances. The
mapping uses the current beliefs: a platform slot that shows the type of the
object believed staged there confirms that object; a table that shows `n`
objects of a type confirms the first `n` instances believed there, and a seen
object of a type not believed there stands for an instance of that type
believed on some other table (an object someone moved), or else for a LOST
instance of that type (found again). A sighting of type "unknown" (perception
saw an object but could not tell its type) stands for no instance: it neither
confirms an object believed there nor finds a lost one, so a believed object
that only such a sighting could be is treated like one perception missed.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping

from domains.catalogue import UNKNOWN
from domains.skill_contract import Observation
from domains.world import WorldState


def _type_of(world: WorldState, obj: str) -> str:
    return world.objects.get(obj, "")


def platform_observation(world: WorldState, platform: Mapping[str, str | None]) -> Observation:
    """The believed-staged objects that the platform monitor confirms (slot and type)."""
    seen = [obj for obj, slot in sorted(world.stored.items())
            if platform.get(slot) is not None and platform.get(slot) == _type_of(world, obj)]
    return Observation.platform(*seen)


def location_observation(world: WorldState, location: str, seen_types: list[str],
                         lost: Mapping[str, str] | None = None) -> Observation:
    """Instances at `location` matching the recognised types (see the module docstring);
    `lost` maps LOST instances (not in `world`) to their types."""
    wanted = Counter(t for t in seen_types if t != UNKNOWN)
    here = sorted(o for o, loc in world.on.items() if loc == location)
    names: list[str] = []
    for obj in here:
        kind = _type_of(world, obj)
        if wanted[kind] > 0:
            names.append(obj)
            wanted[kind] -= 1
    elsewhere = sorted(o for o, loc in world.on.items()
                       if loc != location and o not in world.inserted)
    candidates = [(obj, _type_of(world, obj)) for obj in elsewhere]
    candidates += sorted((lost or {}).items())
    for obj, kind in candidates:
        if wanted[kind] > 0:
            names.append(obj)
            wanted[kind] -= 1
    return Observation.seen_at(location, *names)


def gripper_observation(world: WorldState, held_type: str | None, location: str | None = None,
                        lost: Mapping[str, str] | None = None) -> Observation:
    """The gripper by instance: empty when the grasp monitor reads nothing held; else the
    believed-held object if the monitor reads its type. Something held of another type (a
    pick took an object perception had misclassified), or while the beliefs hold nothing,
    is an instance of the held type: a LOST one first (the misclassified object went
    missing where it stood), then one believed at `location` (where the skill ran), then
    one believed on another table. With no such instance the believed-held object stays
    held: the gripper is not free, whatever it holds. `lost` maps LOST instances (not in
    `world`) to their types."""
    if held_type is None:
        return Observation.gripper()
    believed = world.holding
    if believed is not None and held_type == _type_of(world, believed):
        return Observation.gripper(believed)
    tables = sorted((o, loc) for o, loc in world.on.items()
                    if o not in world.inserted and _type_of(world, o) == held_type)
    candidates = [o for o, kind in sorted((lost or {}).items()) if kind == held_type]
    candidates += [o for o, loc in tables if loc == location]
    candidates += [o for o, loc in tables if loc != location]
    if candidates:
        return Observation.gripper(candidates[0])
    return Observation.gripper(believed) if believed is not None else Observation.gripper()
