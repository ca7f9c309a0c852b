"""A BTT with extra instances of its goal types: the rule that makes `bench-choice-5`.

Referee strings list more objects in the initial situation than the goal situation
places; any instance of a type then serves its goal, and a planner that chooses
instances has something to choose. The rule, applied to each task of a task set:

    every object of the initial situation gets one twin of its type, on the first
    service area after its own in `SERVICE_AREAS` order (cyclic) that is neither its
    own table, nor a goal place of its type, nor already holding `MAX_PER_TABLE`
    objects (originals and the twins placed so far, in string order).

So every goal type has twice the instances it needs, on two different tables, and no
twin stands where its type is wanted (it would satisfy a goal without a move).
`youbot-agent`'s shipped `domains/atwork/tasks/bench-choice-5.txt` is `bench-5` under
this rule (`tests/domains/test_extra_instances.py` regenerates and compares it).
"""

from __future__ import annotations

from domains.errors import TaskSpecError
from domains.task import Placement
from domains.taskspec import parse_task

SERVICE_AREAS: tuple[str, ...] = ("S1", "S2", "S3", "S4", "S5", "S6", "S7")
MAX_PER_TABLE = 3  # objects the sim places within reach on a table for every seed (4 failed: S3)


def _entry(placement: Placement) -> str:
    types = placement.object_types
    inner = types[0] if len(types) == 1 and placement.config is None else \
        f"{placement.config or ''}({','.join(types)})"
    return f"<{placement.place},{inner}>"


def with_extra_instances(spec: str) -> str:
    """`spec` (a BTT string) with one twin per initial object (see the module docstring)."""
    task = parse_task(spec)
    if task.test != "BTT":
        raise TaskSpecError(f"extra instances: only a BTT has an initial situation, got "
                            f"{task.test}", None, spec)
    goal_places: dict[str, set[str]] = {}
    for p in task.goal:
        for t in p.object_types:
            goal_places.setdefault(t, set()).add(p.place)
    tables: dict[str, list[str]] = {p.place: list(p.object_types) for p in task.initial}
    twins: dict[str, list[str]] = {}
    for p in task.initial:
        for t in p.object_types:
            start = SERVICE_AREAS.index(p.place) if p.place in SERVICE_AREAS else -1
            ring = [SERVICE_AREAS[(start + k) % len(SERVICE_AREAS)]
                    for k in range(1, len(SERVICE_AREAS) + 1)]
            target = next((s for s in ring if s != p.place and s not in goal_places[t]
                           and len(tables.get(s, [])) + len(twins.get(s, [])) < MAX_PER_TABLE),
                          None)
            if target is None:
                raise TaskSpecError(f"extra instances: no table left for a twin of {t}", None,
                                    spec)
            twins.setdefault(target, []).append(t)
    initial = [Placement(p.place, p.config, (*p.object_types, *twins.pop(p.place, ())))
               for p in task.initial]
    initial += [Placement(s, None, tuple(twins[s])) for s in SERVICE_AREAS if s in twins]
    head = spec.strip()
    goal_part = head[head.index(";goalsituation"):]
    out = "BTT<initialsituation(" + "".join(_entry(p) for p in initial) + ")" + goal_part
    parse_task(out)  # the result is a valid task string
    return out
