"""Seeded random transport worlds for tests and the planner benchmark (the 2016 set-up).

Objects stand on random service areas, each must go to another random service area,
the robot starts at START with a free gripper and an empty platform. The cost-range
world adds containers on goal places and insertion goals.
"""

from __future__ import annotations

import random

from domains.world import GoalSpec, WorldState

SERVICE_AREAS: tuple[str, ...] = ("s1", "s2", "s3", "s4", "s5", "s6")
OBJECT_TYPES: tuple[str, ...] = (
    "f20_20_b", "r20", "m20", "m30", "bearing", "axis", "distance_tube")


def random_world(n_objects: int, seed: int, places: tuple[str, ...] = SERVICE_AREAS,
                 start: str = "start") -> WorldState:
    """`n_objects` objects on random places, each wanted on another random place."""
    rng = random.Random(seed)
    counts: dict[str, int] = {}
    objects: dict[str, str] = {}
    on: dict[str, str] = {}
    goals: list[GoalSpec] = []
    for _ in range(n_objects):
        typ = rng.choice(OBJECT_TYPES)
        counts[typ] = counts.get(typ, 0) + 1
        name = f"{typ}-{counts[typ]}"
        src = rng.choice(places)
        dst = rng.choice([p for p in places if p != src])
        objects[name] = typ
        on[name] = src
        goals.append(GoalSpec(typ, dst))
    return WorldState(robot_at=start, objects=objects, on=on, goals=tuple(goals))


def cost_range_world(seed: int = 0, n_in_kb: int = 15, n_transport: int = 9, n_insert: int = 4,
                     places: tuple[str, ...] = SERVICE_AREAS) -> WorldState:
    """The 2016 cost-range set-up: 15 objects known, 9 to transport, 4 of them into a container."""
    rng = random.Random(seed)
    base = random_world(n_in_kb, seed, places)
    names = list(base.objects)
    moved = names[:n_transport]
    goals = [g for g, o in zip(base.goals, names, strict=True) if o in moved]
    container_place = rng.choice(places)
    objects = dict(base.objects)
    on = dict(base.on)
    objects["container_b-1"] = "container_b"
    on["container_b-1"] = container_place
    pinned = [GoalSpec(objects[o], container_place if k < n_insert else g.place,
                       into="container_b-1" if k < n_insert else None, obj=o)
              for k, (o, g) in enumerate(zip(moved, goals, strict=True))]
    return WorldState(robot_at="start", objects=objects, on=on, goals=tuple(pinned),
                      containers=frozenset({"container_b-1"}))


def uniform_costs(places: tuple[str, ...], cost: int, self_cost: int | None = None
                  ) -> dict[tuple[str, str], int]:
    """Every move costs `cost` (a location to itself `self_cost`, default the same)."""
    return {(a, b): (cost if a != b else (self_cost if self_cost is not None else cost))
            for a in places for b in places}
