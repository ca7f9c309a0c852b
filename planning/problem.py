"""World state + integer navigation costs -> a PDDL problem for the atwork domains.

The problem lists every location the costs know (plus the robot's, the objects' and
the goals' places), the robot, the gripper, the platform slots (main domain) or a
free-slot counter (compact domain), the objects; `:init` holds the belief atoms,
`(= (path-length a b) N)` for EVERY ordered pair including a location to itself
(Fast Downward silently drops a move whose cost is missing), `(= (total-cost) 0)`;
the metric is `(:metric minimize (total-cost))`.

Goals by type -> instance goals. Two ways, per object type:
1. goals that pin an instance (`GoalSpec.obj`) get it; a goal an instance already
   satisfies keeps that instance there (nothing moves);
2. **choice** (`choice=True`, the default): a type with more free instances than open
   goals (a task that lists extra instances, as referee strings do) and only plain
   goals (no `into`) leaves the choice to the planner. Each such goal becomes a
   `goal-slot` object `goal-K` (K = the goal's index), with `(slot-at goal-K place)`
   and `(may-serve o goal-K)` for every free instance of its type; the goal is
   `(served goal-K)`. `choice_domain` adds one bookkeeping action to the domain,
   `deliver ?o ?s ?l`: an object on the slot's place serves it, costs
   `(serve-cost ?o ?s)` (the expected manipulation overhead of using that instance,
   `manipulation_costs`; 0 without experience) and becomes `heavy`, the domain's own
   mark for an object that never moves again (pick needs `(not (heavy ?o))`), so one
   object serves one slot and stays there. `planning.pipeline` strips the `deliver`
   steps from the plan, reads the assignment off them and validates the executable
   plan again on the plain domain with that assignment pinned (`pin_assignment`);
3. every other goal (balanced types, insertion goals, or `choice=False`) is assigned
   up front, greedily by the cheapest pair (navigation cost from the instance's
   current location - the robot's for a held or staged object - to the goal place),
   ties broken by goal order then instance name, so it is deterministic. When the
   counts balance, every instance has to be fetched from its source anyway and only
   the pairing of equal-type objects with their goal places is chosen; the
   cheapest-pair greedy keeps each delivery leg short. Inserted (heavy) instances are
   never chosen to move.
The mapping goal index -> instance (up-front part) and the choice slots are returned
with the problem text.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field, replace

from domains.errors import PlanningError
from domains.world import GRIPPER, ROBOT, GoalSpec, WorldState

Costs = Mapping[tuple[str, str], int]


@dataclass(frozen=True)
class ProblemText:
    """A generated problem and how its goals were made concrete."""

    text: str
    assignment: dict[int, str]  # goal index in world.goals -> object instance
    containers: dict[int, str]  # goal index -> container instance (goals with `into`)
    locations: tuple[str, ...]
    slots: dict[str, int] = field(default_factory=dict)  # choice: goal-slot name -> goal index


def pddl_name(name: str) -> str:
    """Arena/task names (`S1`, `START`) -> PDDL object names (`s1`, `start`)."""
    return name.strip().lower()


def normalise_costs(costs: Costs) -> dict[tuple[str, str], int]:
    """Lower-case keys; reject non-integer or negative costs (Fast Downward exit 31)."""
    out: dict[tuple[str, str], int] = {}
    for (a, b), value in costs.items():
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise PlanningError(f"navigation cost {a}->{b} = {value!r}: need an integer >= 0")
        out[(pddl_name(a), pddl_name(b))] = value
    return out


def _object_place(world: WorldState, obj: str) -> str:
    if obj in world.on:
        return pddl_name(world.on[obj])
    return pddl_name(world.robot_at)  # held or staged: it travels with the robot


def _satisfies(world: WorldState, obj: str, goal: GoalSpec, container: str | None) -> bool:
    if world.on.get(obj) is None or pddl_name(world.on[obj]) != pddl_name(goal.place):
        return False
    if goal.into is None:
        return obj not in world.inserted
    return container is not None and world.inserted.get(obj) == container


def _container_for(world: WorldState, goal: GoalSpec, taken: set[str]) -> str | None:
    """The container instance a goal with `into` uses: one on the goal place first."""
    if goal.into is None:
        return None
    if goal.into in world.objects:
        return goal.into
    candidates = sorted(c for c in world.containers
                        if world.objects.get(c) == goal.into and c not in taken)
    if not candidates:
        raise PlanningError(f"goal {goal}: no container of type {goal.into!r} in the world")
    at_place = [c for c in candidates if pddl_name(world.on.get(c, "")) == pddl_name(goal.place)]
    return (at_place or candidates)[0]


def _free(world: WorldState, obj: str, used: set[str]) -> bool:
    """Whether `obj` may be moved to serve a goal: not used, not inserted, no container."""
    return obj not in used and obj not in world.inserted and obj not in world.containers


def choice_goals(world: WorldState, assignment: Mapping[int, str]) -> dict[int, list[str]]:
    """Goal index -> candidate instances, for the open goals the planner chooses for:
    those of a type with more free instances than open goals, all of them plain."""
    used = set(assignment.values())
    open_by_type: dict[str, list[int]] = {}
    for index, goal in enumerate(world.goals):
        if index not in assignment:
            open_by_type.setdefault(goal.object_type, []).append(index)
    out: dict[int, list[str]] = {}
    for typ, indexes in open_by_type.items():
        if any(world.goals[i].into is not None for i in indexes):
            continue
        free = sorted(o for o, t in world.objects.items() if t == typ and _free(world, o, used))
        if len(free) > len(indexes):
            out.update({i: free for i in indexes})
    return out


def assign_goals(world: WorldState, costs: Costs, choice: bool = False
                 ) -> tuple[dict[int, str], dict[int, str]]:
    """Goal index -> object instance and goal index -> container (see module docstring);
    with `choice`, the goals `choice_goals` names stay unassigned (the planner's)."""
    costs = normalise_costs(costs)
    containers: dict[int, str] = {}
    for index, goal in enumerate(world.goals):
        chosen = _container_for(world, goal, set())
        if chosen is not None:
            containers[index] = chosen
    assignment: dict[int, str] = {}
    used: set[str] = set()
    for index, goal in enumerate(world.goals):
        if goal.obj is not None:
            if goal.obj not in world.objects:
                raise PlanningError(f"goal {index} pins unknown object {goal.obj!r}")
            if goal.obj in used:
                raise PlanningError(f"object {goal.obj!r} is pinned by two goals")
            assignment[index] = goal.obj
            used.add(goal.obj)
    for index, goal in enumerate(world.goals):
        if index in assignment:
            continue
        keep = sorted(o for o, t in world.objects.items() if t == goal.object_type
                      and o not in used and _satisfies(world, o, goal, containers.get(index)))
        if keep:
            assignment[index] = keep[0]
            used.add(keep[0])
    chosen_later = choice_goals(world, assignment) if choice else {}
    open_goals = [i for i in range(len(world.goals))
                  if i not in assignment and i not in chosen_later]
    pairs: list[tuple[int, int, str]] = []
    for index in open_goals:
        goal = world.goals[index]
        place = pddl_name(goal.place)
        for obj, typ in world.objects.items():
            if typ != goal.object_type or not _free(world, obj, used):
                continue
            src = _object_place(world, obj)
            leg = 0 if src == place else costs.get((src, place), 10**9)
            pairs.append((leg, index, obj))
    pairs.sort()
    for _leg, index, obj in pairs:
        if index in assignment or obj in used:
            continue
        assignment[index] = obj
        used.add(obj)
    missing = [i for i in range(len(world.goals)) if i not in assignment
               and i not in chosen_later]
    if missing:
        goal = world.goals[missing[0]]
        raise PlanningError(f"no free object of type {goal.object_type!r} for goal {missing[0]} "
                            f"({goal.object_type} to {goal.place}): the task is inconsistent")
    return assignment, containers


def _locations(world: WorldState, costs: dict[tuple[str, str], int],
               prune: bool = False) -> tuple[str, ...]:
    """The problem's locations: every place in `costs`, or with `prune` only the places
    the task touches (robot, objects, goals). Pruning is safe when the costs obey the
    triangle inequality up to the +1 offset, as rounded shortest-path lengths do: a
    detour through an empty place never pays. It keeps a 17-place arena from blowing
    up the search (5 objects: 30 s -> 0.2 s for the bounded config)."""
    names = set() if prune else {a for a, _ in costs} | {b for _, b in costs}
    names.add(pddl_name(world.robot_at))
    names.update(pddl_name(p) for p in world.perceived)
    names.update(pddl_name(p) for p in world.on.values() if p not in world.objects)
    names.update(pddl_name(g.place) for g in world.goals)
    return tuple(sorted(names))


def world_atoms(world: WorldState) -> list[tuple[str, tuple[str, ...]]]:
    """The PDDL atoms (main domain) a `WorldState` stands for, each once, in belief order:
    the robot, the gripper, objects on places, stored objects with their slots,
    containers, insertions with the heavy marks, perceived places. The fact base
    asserts them in this order; `write_problem` writes them in its own order."""
    atoms: list[tuple[str, tuple[str, ...]]] = [("at", (ROBOT, world.robot_at))]
    atoms.append(("holding", (GRIPPER, world.holding)) if world.holding
                 else ("gripper-is-free", (GRIPPER,)))
    atoms += [("on", (o, loc)) for o, loc in world.on.items()]
    for o, slot in world.stored.items():
        atoms += [("stored", (o, slot)), ("occupied", (slot,))]
    atoms += [("container", (c,)) for c in sorted(world.containers)]
    for peg, hole in world.inserted.items():
        atoms += [("in", (peg, hole)), ("heavy", (peg,)), ("heavy", (hole,))]
    atoms += [("perceived", (loc,)) for loc in sorted(world.perceived)]
    return list(dict.fromkeys(atoms))


_INIT_GROUP = {"at": 0, "holding": 1, "gripper-is-free": 1, "perceived": 2, "on": 3,
               "stored": 4, "occupied": 5, "container": 6, "in": 7, "heavy": 7}


def _init_atoms(world: WorldState, variant: str) -> list[str]:
    """`world_atoms` as `:init` lines: robot, gripper, perceived, on, platform, containers,
    insertions (each peg's `in` followed by its heavy marks), names as PDDL names."""
    first: dict[str, tuple[str, int]] = {}  # heavy object -> (peg, rank) of its insertion
    for peg, hole in sorted(world.inserted.items()):
        first.setdefault(peg, (peg, 1))
        first.setdefault(hole, (peg, 2))

    def key(atom: tuple[str, tuple[str, ...]]) -> tuple:
        pred, args = atom
        if pred == "in":
            return (7, args[0], 0)
        if pred == "heavy":
            return (7, *first[args[0]])
        return (_INIT_GROUP[pred], *args)

    atoms = sorted(world_atoms(world), key=key)
    lines = ["(" + " ".join((p, *(pddl_name(a) for a in args))) + ")" for p, args in atoms
             if variant == "main" or p not in ("stored", "occupied")]
    if variant == "main":
        return lines
    if variant != "compact":
        raise PlanningError(f"unknown domain variant {variant!r} (main, compact)")
    n = len(world.slots)
    platform = [f"(succ n{k} n{k + 1})" for k in range(n)]
    platform.append(f"(free-slots n{n - len(world.occupied_slots())})")
    platform += [f"(stored {o})" for o in sorted(world.stored)]
    cut = sum(1 for p, _ in atoms if _INIT_GROUP[p] < 4)
    return lines[:cut] + platform + lines[cut:]


def _slot_decls(world: WorldState, variant: str) -> list[str]:
    """Object declarations of the platform: its slots (main) or a free-slot counter."""
    if variant == "main":
        return [f"{s} - robot-platform" for s in world.slots]
    if variant == "compact":
        return [f"n{k} - count" for k in range(len(world.slots) + 1)]
    raise PlanningError(f"unknown domain variant {variant!r} (main, compact)")


def write_problem(world: WorldState, costs: Costs, *, variant: str = "main",
                  name: str = "atwork-task", prune_locations: bool = True,
                  choice: bool = False,
                  serve_costs: Mapping[tuple[str, str], int] | None = None) -> ProblemText:
    """The PDDL problem for `world` (see the module docstring); `prune_locations` keeps
    only the places the task touches (see `_locations`); `choice` lets the planner choose
    instances where a type has extra ones (the problem is then for `choice_domain`);
    `serve_costs` maps (instance, goal place) -> the `serve-cost` of that pair (default 0,
    see `serve_costs`)."""
    norm = normalise_costs(costs)
    locations = _locations(world, norm, prune_locations)
    missing = [(a, b) for a in locations for b in locations if (a, b) not in norm]
    if missing:
        a, b = missing[0]
        raise PlanningError(f"no navigation cost for {a}->{b} ({len(missing)} pairs missing): "
                            "every ordered pair, self pairs included, needs one")
    assignment, containers = assign_goals(world, norm, choice)
    chosen = choice_goals(world, assignment) if choice else {}
    slots = {f"goal-{index}": index for index in sorted(chosen)}
    slot_decls = _slot_decls(world, variant)
    objs = sorted(world.objects)
    decls = [f"{loc} - location" for loc in locations]
    decls += [f"{ROBOT} - robot", f"{GRIPPER} - gripper", *slot_decls]
    decls += [f"{o} - object" for o in objs]
    decls += [f"{slot} - goal-slot" for slot in slots]
    init = _init_atoms(world, variant)
    init += [f"(= (path-length {a} {b}) {norm[(a, b)]})" for a in locations for b in locations]
    for slot, index in slots.items():
        place = pddl_name(world.goals[index].place)
        init.append(f"(slot-at {slot} {place})")
        for obj in chosen[index]:
            init.append(f"(may-serve {obj} {slot})")
            value = (serve_costs or {}).get((obj, place), 0)
            init.append(f"(= (serve-cost {obj} {slot}) {value})")
    init.append("(= (total-cost) 0)")
    goals: list[str] = [f"(served {slot})" for slot in slots]
    for index, goal in enumerate(world.goals):
        if index in chosen:
            continue
        obj = assignment[index]
        goals.append(f"(on {obj} {pddl_name(goal.place)})")
        if index in containers:
            goals.append(f"(in {obj} {containers[index]})")
    body = "\n".join([
        f"(define (problem {name})",
        "  (:domain atwork)",
        "  (:objects",
        *(f"    {d}" for d in decls),
        "  )",
        "  (:init",
        *(f"    {a}" for a in init),
        "  )",
        "  (:goal (and",
        *(f"    {g}" for g in sorted(set(goals))),
        "  ))",
        "  (:metric minimize (total-cost))",
        ")",
    ])
    return ProblemText(body + "\n", assignment, containers, locations, slots)


# ---- the choice extension of a domain (see the module docstring) ----
DELIVER = "deliver"
_CHOICE_PREDICATES = ("(served ?s - goal-slot) (slot-at ?s - goal-slot ?l - location)\n"
                      "    (may-serve ?o - object ?s - goal-slot)")
_CHOICE_ACTION = f"""
  ; choice extension (planning/problem.py): object ?o on the slot's place serves goal slot ?s
  ; and never moves again (heavy: no pick takes it); the plan's deliver steps are bookkeeping
  (:action {DELIVER}
    :parameters (?o - object ?s - goal-slot ?l - location)
    :precondition (and (may-serve ?o ?s) (slot-at ?s ?l) (on ?o ?l) (not (served ?s))
                       (not (heavy ?o)))
    :effect (and (served ?s) (heavy ?o) (increase (total-cost) (serve-cost ?o ?s))))
"""


def choice_domain(text: str) -> str:
    """An atwork domain's text with the choice extension: type `goal-slot`, predicates
    `served`, `slot-at`, `may-serve`, function `serve-cost`, action `deliver`."""
    out, n_types = re.subn(r"\(:types([^)]*)\)", r"(:types\1 goal-slot)", text, count=1)
    out, n_pred = re.subn(r"\(:predicates", "(:predicates\n    " + _CHOICE_PREDICATES, out,
                          count=1)
    out, n_fun = re.subn(r"\(:functions", "(:functions\n    (serve-cost ?o - object "
                         "?s - goal-slot)", out, count=1)
    body = out.rstrip()
    if not (n_types and n_pred and n_fun and body.endswith(")")) or "(heavy" not in out:
        raise PlanningError("choice_domain: the domain needs :types, :predicates, "
                            ":functions and a heavy predicate")
    return body[:-1].rstrip() + "\n" + _CHOICE_ACTION + ")\n"


def pin_assignment(world: WorldState, slots: Mapping[str, int],
                   delivers: list[tuple[str, ...]]) -> tuple[WorldState, dict[int, str]]:
    """`world` with every choice goal pinned to the instance the plan's `deliver` steps
    (args: object, slot, place) chose, and that assignment (goal index -> instance)."""
    chosen: dict[int, str] = {}
    for args in delivers:
        if args[1] not in slots:
            raise PlanningError(f"deliver {' '.join(args)}: no such goal slot")
        chosen[slots[args[1]]] = args[0]
    goals = tuple(replace(g, obj=chosen[i]) if i in chosen else g
                  for i, g in enumerate(world.goals))
    return replace(world, goals=goals), chosen


# ---- failure-aware costs ----
PRIOR_FAILURES = 0.25  # Beta prior: a pseudo-failures, b pseudo-successes: mean 5 %, weight 5
PRIOR_SUCCESSES = 4.75
FAILURE_COST = 10  # cost units one failed move costs beyond its attempt (waiting, recovery)


def failure_rate(attempts: int, failures: int, prior: tuple[float, float] = (
        PRIOR_FAILURES, PRIOR_SUCCESSES)) -> float:
    """The posterior mean failure probability under a Beta(a, b) prior."""
    a, b = prior
    return (failures + a) / (attempts + a + b)


def expected_costs(costs: Costs, counts: Mapping[tuple[str, str, str], tuple[int, int]],
                   failure_cost: float = FAILURE_COST,
                   prior: tuple[float, float] = (PRIOR_FAILURES, PRIOR_SUCCESSES),
                   ) -> dict[tuple[str, str], int]:
    """Navigation costs turned into expected costs from experience counts.

    `counts` maps (action, place, kind) -> (attempts, failures) (domains.experience).
    A move into place `b` fails with the posterior mean p of the `move_base_safe`
    counts at `b` (pooled over kinds); retried until it succeeds it takes 1 / (1 - p)
    attempts on average, each failure costing `failure_cost` on top. The domain's
    path lengths stand for a place that fails at the prior mean p0, so

        cost(a -> b) = path(a, b) * (1 - p0) / (1 - p)
                       + failure_cost * (p / (1 - p) - p0 / (1 - p0))

    rounded to an integer >= 0 (Fast Downward's costs are integers; halves round up).
    A place without counts has p = p0 and keeps its cost exactly, so the planner only
    changes its plans where experience says a place fails more (or less) than the
    prior expects. Self moves keep their cost.
    Manipulation is priced where there is a choice: `serve_costs` (the choice
    encoding's `serve-cost` of using one instance for a goal)."""
    norm = normalise_costs(costs)
    p0 = failure_rate(0, 0, prior)
    pooled: dict[str, tuple[int, int]] = {}
    for (action, place, _kind), (attempts, failures) in counts.items():
        if action != "move_base_safe":
            continue
        n, f = pooled.get(pddl_name(place), (0, 0))
        pooled[pddl_name(place)] = (n + int(attempts), f + int(failures))
    out: dict[tuple[str, str], int] = {}
    for (a, b), cost in norm.items():
        if a == b:
            out[(a, b)] = cost
            continue
        p = failure_rate(*pooled.get(b, (0, 0)), prior=prior)
        out[(a, b)] = max(int(_expected(cost, p, p0, failure_cost) + 0.5), 0)
    return out


def _expected(cost: float, p: float, p0: float, failure_cost: float) -> float:
    """An action of plain cost `cost` that fails with p, retried until it succeeds, scaled
    so that p = p0 (the prior mean, which the plain costs stand for) keeps `cost`."""
    return cost * (1 - p0) / (1 - p) + failure_cost * (p / (1 - p) - p0 / (1 - p0))


# Manipulation around one delivery: taking the object from its source table, putting it
# down at the goal (the plan's primitive actions, as the fact base counts them).
TAKE_ACTIONS = ("pick", "stage")
PUT_ACTIONS = ("unstage", "place")


def manipulation_costs(counts: Mapping[tuple[str, str, str], tuple[int, int]],
                       actions: tuple[str, ...], failure_cost: float = FAILURE_COST,
                       prior: tuple[float, float] = (PRIOR_FAILURES, PRIOR_SUCCESSES),
                       kinds: tuple[str, ...] = ()) -> dict[tuple[str, str], float]:
    """(place, kind) -> the expected overhead of running `actions` (each of plain cost 1)
    on an object of `kind` at `place`, beyond their plain cost: per action the posterior
    failure rate p of its (action, place, kind) counts (pooled over kinds at the place
    when the kind has none there), priced as moves are (`expected_costs`): 0 at p = p0,
    negative below. Keys: every counted place (lower case) with every counted kind and
    every kind in `kinds`."""
    p0 = failure_rate(0, 0, prior)
    exact: dict[tuple[str, str, str], tuple[int, int]] = {}
    pooled: dict[tuple[str, str], tuple[int, int]] = {}
    for (action, place, kind), (attempts, failures) in counts.items():
        if action not in actions or kind == "-":
            continue
        key = (action, pddl_name(place), str(kind))
        n, f = exact.get(key, (0, 0))
        exact[key] = (n + int(attempts), f + int(failures))
        n, f = pooled.get(key[:2], (0, 0))
        pooled[key[:2]] = (n + int(attempts), f + int(failures))
    out: dict[tuple[str, str], float] = {}
    all_kinds = sorted({k for _a, _p, k in exact} | set(kinds))
    for place, kind in sorted({(p, k) for _a, p in pooled for k in all_kinds}):
        total = 0.0
        for action in actions:
            n, f = exact.get((action, place, kind), (0, 0))
            if n == 0:
                n, f = pooled.get((action, place), (0, 0))
            total += _expected(1, failure_rate(n, f, prior), p0, failure_cost) - 1
        out[(place, kind)] = total
    return out


def serve_costs(world: WorldState, counts: Mapping[tuple[str, str, str], tuple[int, int]],
                failure_cost: float = FAILURE_COST,
                prior: tuple[float, float] = (PRIOR_FAILURES, PRIOR_SUCCESSES),
                ) -> dict[tuple[str, str], int]:
    """(instance, goal place) -> `serve-cost` for the choice encoding: the expected
    overhead of taking the instance from its table (`TAKE_ACTIONS` at its place and kind;
    nothing for a held or staged one) plus putting it down at the goal place
    (`PUT_ACTIONS`), rounded, at least 0. Empty counts give 0 everywhere."""
    kinds = tuple(sorted(set(world.objects.values())))
    take = manipulation_costs(counts, TAKE_ACTIONS, failure_cost, prior, kinds)
    put = manipulation_costs(counts, PUT_ACTIONS, failure_cost, prior, kinds)
    places = sorted({pddl_name(g.place) for g in world.goals})
    out: dict[tuple[str, str], int] = {}
    for obj, kind in sorted(world.objects.items()):
        src = world.on.get(obj)
        cost_take = take.get((pddl_name(src), kind), 0.0) if src is not None else 0.0
        for place in places:
            value = cost_take + put.get((place, kind), 0.0)
            if value:
                out[(obj, place)] = max(int(value + 0.5), 0)
    return out
