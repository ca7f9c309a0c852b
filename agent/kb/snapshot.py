"""Fact base <-> world: beliefs from a `WorldState`, a `WorldState` for the planner, JSON dumps.

- `assert_domain(gw, model)`: the PDDL action model as domain-* facts.
- `assert_world(gw, world, costs)`: objects, atoms (wm-facts), task goals, path lengths.
- `planning_world(gw)`: the beliefs as a `WorldState` for `plan_world`, leaving out
  objects that are LOST or GIVEN-UP (unless held or staged); goals are the OPEN task
  goals, returned with their task-goal ids in the same order.
- `dump(gw)` / `restore(gw, data)`: every fact as JSON-ready data and back; a
  restored dump dumps to the same data.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import clips

from agent.kb.gateway import Gateway
from agent.kb.pddl_facts import DomainModel
from domains.world import GRIPPER, ROBOT, GoalSpec, WorldState
from planning.problem import world_atoms


def assert_domain(gw: Gateway, model: DomainModel) -> None:
    """Assert operators, preconditions, effects and costs of `model`."""
    for op in model.operators.values():
        gw.assert_fact("domain-operator", name=op.name,
                       param_names=[p for p, _ in op.params],
                       param_types=[t for _, t in op.params])
        for lit in op.preconditions:
            gw.assert_fact("domain-precondition", operator=op.name, predicate=lit.predicate,
                           args=list(lit.args), negated=lit.negated)
        for lit in op.effects:
            gw.assert_fact("domain-effect", operator=op.name, predicate=lit.predicate,
                           args=list(lit.args), negated=lit.negated)
        gw.assert_fact("domain-cost", operator=op.name, value=op.cost.value,
                       function=op.cost.function, args=list(op.cost.args))


def _locations(world: WorldState, costs: Mapping[tuple[str, str], float] | None) -> list[str]:
    locs = [world.robot_at, *world.on.values(), *(g.place for g in world.goals),
            *sorted(world.perceived)]
    if costs:
        locs += sorted({a.lower() for a, _ in costs} | {b.lower() for _, b in costs})
    return list(dict.fromkeys(locs))


def assert_world(gw: Gateway, world: WorldState,
                 costs: Mapping[tuple[str, str], float] | None = None) -> None:
    """Assert the objects, beliefs, task goals and navigation costs of `world`."""
    gw.assert_fact("domain-object", name=ROBOT, type="robot")
    gw.assert_fact("domain-object", name=GRIPPER, type="gripper")
    for slot in world.slots:
        gw.assert_fact("domain-object", name=slot, type="robot-platform")
    for loc in _locations(world, costs):
        gw.assert_fact("domain-object", name=loc, type="location")
    for name, kind in world.objects.items():
        gw.assert_fact("domain-object", name=name, type="object", kind=kind)
    for pred, args in world_atoms(world):
        gw.assert_fact("wm-fact", predicate=pred, args=list(args))
    for k, goal in enumerate(world.goals):
        gw.assert_fact("task-goal", id=k + 1, object_type=goal.object_type, place=goal.place,
                       into=goal.into, obj=goal.obj)
    for (a, b), cost in (costs or {}).items():
        gw.assert_fact("path-length", **{"from": a.lower()}, to=b.lower(), cost=cost)


def beliefs(gw: Gateway) -> set[tuple[str, tuple[str, ...]]]:
    """Every believed atom as (predicate, args)."""
    return {(str(f["predicate"]), tuple(str(a) for a in f["args"])) for f in gw.facts("wm-fact")}


def planning_world(gw: Gateway) -> tuple[WorldState, list[int]]:
    """The beliefs as a `WorldState` (goals: OPEN task goals) and those goals' task-goal ids."""
    atoms = beliefs(gw)
    unusable = {str(f["name"]) for f in gw.facts("object-status")}
    given_up = {str(f["name"]) for f in gw.facts("object-status") if f["status"] == "GIVEN-UP"}
    by_pred: dict[str, list[tuple[str, ...]]] = {}
    for pred, args in atoms:
        by_pred.setdefault(pred, []).append(args)
    holding = next((o for _g, o in by_pred.get("holding", [])), None)
    stored = {o: s for o, s in by_pred.get("stored", [])}
    # An unusable object on the platform keeps its slot (a LOST one seen again is usable
    # again by then); a GIVEN-UP one stays there for good: the planner gets neither it nor
    # its slot, or it would plan to unstage it out of the way, as often as it fails. A slot
    # believed occupied by nothing believed stored (core/monitor.clp: monitor-slot-occupied)
    # is left out too.
    taken = {s for o, s in stored.items() if o in given_up}
    taken |= {s for (s,) in by_pred.get("occupied", []) if s not in stored.values()}
    keep = {o for o in stored if o not in given_up} | ({holding} if holding else set())
    # An object that achieved a task goal stays where it is: the planner does not get it
    # (it took an R20 the task had put on its goal table for another R20 goal; core
    # task.clp's task-goal-undone reopens a goal whose object was moved all the same).
    done = {str(f["achieved-by"]) for f in gw.facts("task-goal") if f["state"] == "ACHIEVED"}
    objects = {str(f["name"]): str(f["kind"]) for f in gw.facts("domain-object")
               if f["type"] == "object" and (str(f["name"]) not in unusable | done
                                              or str(f["name"]) in keep)}
    robot_at = next(loc for r, loc in by_pred.get("at", []) if r == ROBOT)
    goals: list[GoalSpec] = []
    ids: list[int] = []
    for f in sorted(gw.facts("task-goal"), key=lambda f: f["id"]):
        if f["state"] != "OPEN":
            continue
        goals.append(GoalSpec(object_type=str(f["object-type"]), place=str(f["place"]),
                              into=None if f["into"] == "nil" else str(f["into"]),
                              obj=None if f["obj"] == "nil" else str(f["obj"])))
        ids.append(int(f["id"]))
    slots = tuple(str(f["name"]) for f in gw.facts("domain-object")
                  if f["type"] == "robot-platform" and str(f["name"]) not in taken)
    world = WorldState(
        robot_at=robot_at,
        objects=objects,
        on={o: loc for o, loc in by_pred.get("on", []) if o in objects},
        stored={o: s for o, s in stored.items() if o in objects},
        holding=holding,
        inserted={p: h for p, h in by_pred.get("in", [])},
        containers=frozenset(o for (o,) in by_pred.get("container", []) if o in objects),
        perceived=frozenset(loc for (loc,) in by_pred.get("perceived", [])),
        goals=tuple(goals),
        slots=slots,
    )
    return world, ids


def path_costs(gw: Gateway) -> dict[tuple[str, str], float]:
    """The path-length facts as (from, to) -> cost."""
    return {(str(f["from"]), str(f["to"])): f["cost"] for f in gw.facts("path-length")}


# ---- JSON ----
def _encode(value: Any) -> Any:
    if isinstance(value, tuple | list):
        return [_encode(v) for v in value]
    if isinstance(value, clips.Symbol):
        return str(value)
    if isinstance(value, str):
        return {"string": value}
    return value


def _decode(value: Any) -> Any:
    if isinstance(value, list):
        return [_decode(v) for v in value]
    if isinstance(value, dict):
        return str(value["string"])  # a CLIPS STRING (symbols are clips.Symbol)
    if isinstance(value, str):
        return clips.Symbol(value)
    return value


def dump(gw: Gateway) -> dict[str, Any]:
    """Every template fact as {"template", "slots"}, in fact order, plus the id counter."""
    facts = [{"template": f.template.name, "slots": {k: _encode(v) for k, v in dict(f).items()}}
             for f in gw.facts() if isinstance(f, clips.TemplateFact)]
    return {"id_counter": gw.id_counter, "facts": facts}


def restore(gw: Gateway, data: Mapping[str, Any]) -> None:
    """Assert every fact of a `dump` into `gw` (expected to hold no facts yet)."""
    for fact in data["facts"]:
        slots = {k: _decode(v) for k, v in fact["slots"].items()}
        gw.template(fact["template"]).assert_fact(**slots)
    gw.id_counter = max(gw.id_counter, int(data.get("id_counter", 0)))
