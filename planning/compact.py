"""Map plans of `domain-compact.pddl` back to executable actions of `domain.pddl`.

Macros expand to their two primitive actions; the slot counter becomes a concrete
slot chosen at dispatch: a stage takes the first free slot in `world.slots` order,
an unstage takes the slot the object sits in. Robot and gripper names come from
the macro's own arguments, so the expansion needs only the initial slot occupancy.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from domains.errors import PlanningError
from domains.world import WorldState
from planning.plan import GroundAction


class _Platform:
    """Slot occupancy while expanding a plan."""

    def __init__(self, world: WorldState) -> None:
        self.slots = tuple(world.slots)
        self.where = dict(world.stored)  # object -> slot

    def stage(self, obj: str) -> str:
        taken = set(self.where.values())
        free = [s for s in self.slots if s not in taken]
        if not free:
            raise PlanningError(f"compact plan stages {obj} on a full platform")
        self.where[obj] = free[0]
        return free[0]

    def unstage(self, obj: str) -> str:
        if obj not in self.where:
            raise PlanningError(f"compact plan unstages {obj}, which is not on the platform")
        return self.where.pop(obj)


def _pick_stage(a: tuple[str, ...], p: _Platform) -> list[GroundAction]:
    o, loc, r, g = a[:4]
    return [GroundAction("pick", (o, loc, r, g)), GroundAction("stage", (o, p.stage(o), g))]


def _pick_insert(a: tuple[str, ...], p: _Platform) -> list[GroundAction]:
    peg, hole, loc, r, g = a
    return [GroundAction("pick", (peg, loc, r, g)), GroundAction("insert", (peg, hole, g, r, loc))]


def _unstage_place(a: tuple[str, ...], p: _Platform) -> list[GroundAction]:
    o, loc, r, g = a[:4]
    return [GroundAction("unstage", (o, p.unstage(o), g)), GroundAction("place", (o, loc, r, g))]


def _unstage_insert(a: tuple[str, ...], p: _Platform) -> list[GroundAction]:
    peg, hole, loc, r, g = a[:5]
    return [GroundAction("unstage", (peg, p.unstage(peg), g)),
            GroundAction("insert", (peg, hole, g, r, loc))]


def _stage(a: tuple[str, ...], p: _Platform) -> list[GroundAction]:
    o, g = a[:2]
    return [GroundAction("stage", (o, p.stage(o), g))]


def _same(name: str) -> Callable[[tuple[str, ...], _Platform], list[GroundAction]]:
    return lambda a, p: [GroundAction(name, a)]


EXPANSIONS: dict[str, Callable[[tuple[str, ...], _Platform], list[GroundAction]]] = {
    "move_base_safe": _same("move_base_safe"),
    "perceive_location": _same("perceive_location"),
    "place": _same("place"),
    "insert": _same("insert"),
    "pick_stage": _pick_stage,
    "pick_insert": _pick_insert,
    "unstage_place": _unstage_place,
    "unstage_insert": _unstage_insert,
    "stage": _stage,
}


def expand_compact_plan(plan: Iterable[GroundAction],
                        world: WorldState) -> tuple[GroundAction, ...]:
    """The main-domain plan that executes `plan` (a compact-domain plan) from `world`."""
    platform = _Platform(world)
    out: list[GroundAction] = []
    for step in plan:
        expand = EXPANSIONS.get(step.name)
        if expand is None:
            raise PlanningError(f"compact plan step {step} has no main-domain expansion")
        out.extend(expand(step.args, platform))
    return tuple(out)
