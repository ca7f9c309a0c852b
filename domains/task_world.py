"""A parsed `Task` -> the planner's `WorldState` (robot at the start, objects on tables, goals).

Names follow `domains/world.py`: locations are lower-case arena place names
(`s1`), object instances `<type lower>-<k>` counting from 1 per type in the order
the task string lists them (`r20-1`, `r20-2`, `o1-1`), types are canonical catalogue
names (`R20`) or generic tokens (`o1`). One `GoalSpec` per object instance to
deliver, by type (no pinned instance: the problem generator assigns them).
PPT: a cavity-plate instance (the catalogue's `cavity_plate: true` type) is put on
DEST and every goal is `GoalSpec(into=<that instance>)`. BNT has no objects and no
goals (its waypoints are executed by the navigation skill, not planned).
"""

from __future__ import annotations

from collections import Counter

from domains.arena import Arena, load_arena
from domains.catalogue import load_catalogue
from domains.errors import TaskSpecError
from domains.task import Task
from domains.world import GoalSpec, WorldState


def instance_name(object_type: str, k: int) -> str:
    """The PDDL name of the k-th (1-based) instance of a type: `r20-1`."""
    return f"{object_type.lower()}-{k}"


def task_world(task: Task, arena: Arena | None = None) -> WorldState:
    """The initial world state of a task, with its goals, on `arena` (default 2015)."""
    arena = arena or load_arena()
    for place in task.places():
        if place not in arena.places:
            raise TaskSpecError(f"unknown place '{place}' (arena {arena.name} has: "
                                f"{', '.join(arena.places)})", None, task.spec)
    catalogue = load_catalogue()
    counts: Counter[str] = Counter()
    objects: dict[str, str] = {}
    on: dict[str, str] = {}
    for placement in task.initial:
        for object_type in placement.object_types:
            counts[object_type] += 1
            name = instance_name(object_type, counts[object_type])
            objects[name] = object_type
            on[name] = placement.place.lower()
    containers: set[str] = {n for n, t in objects.items() if catalogue[t].container}
    into: str | None = None
    if task.into_cavities and task.goal:
        plate = catalogue.cavity_plate()
        counts[plate] += 1
        into = instance_name(plate, counts[plate])
        objects[into] = plate
        on[into] = task.goal[0].place.lower()
        containers.add(into)
    goals = tuple(GoalSpec(object_type=p_type, place=p.place.lower(), into=into)
                  for p in task.goal for p_type in p.object_types)
    return WorldState(robot_at=task.start.lower(), objects=objects, on=on,
                      containers=frozenset(containers), goals=goals)
