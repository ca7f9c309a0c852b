"""Fact base <-> world: beliefs from a `WorldState`, a `WorldState` for the planner, JSON dumps.

- `assert_domain(gw, model)`: the PDDL action model as domain-* facts.
- `assert_world(gw, world, costs)`: objects, atoms (wm-facts), task goals, path lengths.
  Both assert in one crossing into CLIPS when exact (agent.kb.fact_batch); `domain_rows`
  and `world_rows` are their facts, for a caller that batches more.
- `planning_world(gw)`: the beliefs as a `WorldState` for `plan_world`, leaving out
  objects that are LOST or GIVEN-UP (unless held or staged); goals are the OPEN task
  goals, returned with their task-goal ids in the same order. It reads the facts with
  ONE query into CLIPS (`read_rows`; the slot-by-slot `read_rows_plain` is its
  reference and its fallback): a snapshot is taken after every skill.
- `dump(gw)` / `restore(gw, data)`: every fact as JSON-ready data and back; a
  restored dump dumps to the same data.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import clips

from agent.kb.fact_batch import Row, assert_rows
from agent.kb.gateway import Gateway
from agent.kb.pddl_facts import DomainModel
from domains.world import GRIPPER, ROBOT, GoalSpec, WorldState
from planning.problem import world_atoms


def domain_rows(model: DomainModel) -> list[Row]:
    """The facts `assert_domain` asserts: operators, preconditions, effects and costs."""
    rows: list[Row] = []
    for op in model.operators.values():
        rows.append(("domain-operator", {"name": op.name,
                                         "param_names": [p for p, _ in op.params],
                                         "param_types": [t for _, t in op.params]}))
        for lit in op.preconditions:
            rows.append(("domain-precondition", {"operator": op.name, "predicate": lit.predicate,
                                                 "args": list(lit.args),
                                                 "negated": lit.negated}))
        for lit in op.effects:
            rows.append(("domain-effect", {"operator": op.name, "predicate": lit.predicate,
                                           "args": list(lit.args), "negated": lit.negated}))
        rows.append(("domain-cost", {"operator": op.name, "value": op.cost.value,
                                     "function": op.cost.function,
                                     "args": list(op.cost.args)}))
    return rows


def assert_domain(gw: Gateway, model: DomainModel) -> None:
    """Assert operators, preconditions, effects and costs of `model`."""
    assert_rows(gw, domain_rows(model))


def _locations(world: WorldState, costs: Mapping[tuple[str, str], float] | None) -> list[str]:
    locs = [world.robot_at, *world.on.values(), *(g.place for g in world.goals),
            *sorted(world.perceived)]
    if costs:
        locs += sorted({a.lower() for a, _ in costs} | {b.lower() for _, b in costs})
    return list(dict.fromkeys(locs))


def world_rows(world: WorldState,
               costs: Mapping[tuple[str, str], float] | None = None) -> list[Row]:
    """The facts `assert_world` asserts: objects, beliefs, task goals, navigation costs."""
    rows: list[Row] = [("domain-object", {"name": ROBOT, "type": "robot"}),
                       ("domain-object", {"name": GRIPPER, "type": "gripper"})]
    rows += [("domain-object", {"name": slot, "type": "robot-platform"})
             for slot in world.slots]
    rows += [("domain-object", {"name": loc, "type": "location"})
             for loc in _locations(world, costs)]
    rows += [("domain-object", {"name": name, "type": "object", "kind": kind})
             for name, kind in world.objects.items()]
    rows += [("wm-fact", {"predicate": pred, "args": list(args)})
             for pred, args in world_atoms(world)]
    rows += [("task-goal", {"id": k + 1, "object_type": goal.object_type, "place": goal.place,
                            "into": goal.into, "obj": goal.obj})
             for k, goal in enumerate(world.goals)]
    rows += [("path-length", {"from": a.lower(), "to": b.lower(), "cost": cost})
             for (a, b), cost in (costs or {}).items()]
    return rows


def assert_world(gw: Gateway, world: WorldState,
                 costs: Mapping[tuple[str, str], float] | None = None) -> None:
    """Assert the objects, beliefs, task goals and navigation costs of `world`."""
    assert_rows(gw, world_rows(world, costs))


# ---- reading the beliefs ----
@dataclass(frozen=True)
class BeliefRows:
    """The slots `planning_world` reads, every value as text, each template in fact order."""

    atoms: tuple[tuple[str, tuple[str, ...]], ...]  # wm-fact: (predicate, args)
    statuses: tuple[tuple[str, str], ...]  # object-status: (name, status)
    objects: tuple[tuple[str, str, str], ...]  # domain-object: (name, type, kind)
    goals: tuple[tuple[int, str, str, str, str, str], ...]  # task-goal: (id, state,
    #                                                  object-type, place, into, obj)


# One crossing into CLIPS for all of them: every fact's slots as one string (fields
# separated by single spaces, each template's rows after their count; a wm-fact's args
# after theirs). `read_rows` checks that the text splits back into exactly these fields.
_ROWS_QUERY = "kb-belief-rows"
_ROWS_SOURCE = """(deffunction kb-belief-rows ()
  "The slots agent/kb/snapshot.py planning_world reads, as one string."
  (bind ?w (create$)) (bind ?nw 0)
  (do-for-all-facts ((?f wm-fact)) TRUE
    (bind ?w (create$ ?w ?f:predicate (length$ ?f:args) ?f:args)) (bind ?nw (+ ?nw 1)))
  (bind ?s (create$)) (bind ?ns 0)
  (do-for-all-facts ((?f object-status)) TRUE
    (bind ?s (create$ ?s ?f:name ?f:status)) (bind ?ns (+ ?ns 1)))
  (bind ?d (create$)) (bind ?nd 0)
  (do-for-all-facts ((?f domain-object)) TRUE
    (bind ?d (create$ ?d ?f:name ?f:type ?f:kind)) (bind ?nd (+ ?nd 1)))
  (bind ?g (create$)) (bind ?ng 0)
  (do-for-all-facts ((?f task-goal)) TRUE
    (bind ?g (create$ ?g ?f:id ?f:state ?f:object-type ?f:place ?f:into ?f:obj))
    (bind ?ng (+ ?ng 1)))
  (bind ?o (create$ ?nw ?w ?ns ?s ?nd ?d ?ng ?g))
  (str-cat (length$ ?o) " " (implode$ ?o)))"""
_NOT_PLAIN = frozenset('"<[')  # a STRING, fact or instance address: printed unlike str()


def _plain_field(token: str) -> bool:
    """Whether `token` as printed by `implode$` is what `str()` of the slot value gives:
    a symbol or an integer (a float may print differently; text, addresses do)."""
    if token[0] in _NOT_PLAIN:
        return False
    return not (token[0] in "0123456789+-." and not token.lstrip("+-").isdigit())


def read_rows(gw: Gateway) -> BeliefRows:
    """The beliefs `planning_world` needs, read with one query; the plain slot-by-slot
    reading (`read_rows_plain`) whenever the text could stand for other values (a field
    with white space in it, a string, a float)."""
    text = gw.query(_ROWS_QUERY, _ROWS_SOURCE)
    count, _, body = text.partition(" ")
    fields = body.split()
    if len(fields) != int(count) or " ".join(fields) != body \
            or not all(map(_plain_field, fields)):
        return read_rows_plain(gw)
    pos = 0

    def take(n: int) -> list[str]:
        nonlocal pos
        out = fields[pos:pos + n]
        pos += n
        return out

    atoms = []
    for _ in range(int(take(1)[0])):
        pred, k = take(2)
        atoms.append((pred, tuple(take(int(k)))))
    statuses = [tuple(take(2)) for _ in range(int(take(1)[0]))]
    objects = [tuple(take(3)) for _ in range(int(take(1)[0]))]
    goals = []
    for _ in range(int(take(1)[0])):
        ident, *rest = take(6)
        if not ident.lstrip("+-").isdigit():
            return read_rows_plain(gw)
        goals.append((int(ident), *rest))
    return BeliefRows(tuple(atoms), tuple(statuses), tuple(objects), tuple(goals))


def read_rows_plain(gw: Gateway) -> BeliefRows:
    """`read_rows` slot by slot through clipspy (the reference `read_rows` must equal)."""
    return BeliefRows(
        atoms=tuple((str(f["predicate"]), tuple(str(a) for a in f["args"]))
                    for f in gw.facts("wm-fact")),
        statuses=tuple((str(f["name"]), str(f["status"])) for f in gw.facts("object-status")),
        objects=tuple((str(f["name"]), str(f["type"]), str(f["kind"]))
                      for f in gw.facts("domain-object")),
        goals=tuple((int(f["id"]), str(f["state"]), str(f["object-type"]), str(f["place"]),
                     str(f["into"]), str(f["obj"])) for f in gw.facts("task-goal")),
    )


def beliefs(gw: Gateway) -> set[tuple[str, tuple[str, ...]]]:
    """Every believed atom as (predicate, args)."""
    return set(read_rows(gw).atoms)


def planning_world(gw: Gateway) -> tuple[WorldState, list[int]]:
    """The beliefs as a `WorldState` (goals: OPEN task goals) and those goals' task-goal ids."""
    return world_of(read_rows(gw))


def world_of(rows: BeliefRows) -> tuple[WorldState, list[int]]:
    """`planning_world` of the rows read."""
    atoms = set(rows.atoms)
    unusable = {name for name, _status in rows.statuses}
    given_up = {name for name, status in rows.statuses if status == "GIVEN-UP"}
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
    objects = {name: kind for name, kind_of, kind in rows.objects
               if kind_of == "object" and (name not in unusable or name in keep)}
    robot_at = next(loc for r, loc in by_pred.get("at", []) if r == ROBOT)
    goals: list[GoalSpec] = []
    ids: list[int] = []
    for ident, state, object_type, place, into, obj in sorted(rows.goals, key=lambda g: g[0]):
        if state != "OPEN":
            continue
        goals.append(GoalSpec(object_type=object_type, place=place,
                              into=None if into == "nil" else into,
                              obj=None if obj == "nil" else obj))
        ids.append(ident)
    slots = tuple(name for name, kind_of, _kind in rows.objects
                  if kind_of == "robot-platform" and name not in taken)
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


def lost_objects(rows: BeliefRows) -> dict[str, str]:
    """The LOST instances and their kinds (they have no location in the beliefs)."""
    names = {name for name, status in rows.statuses if status == "LOST"}
    return {name: kind for name, _type, kind in rows.objects if name in names}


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
