"""World state + integer navigation costs -> a PDDL problem for the atwork domains.

The problem lists every location the costs know (plus the robot's, the objects' and
the goals' places), the robot, the gripper, the platform slots (main domain) or a
free-slot counter (compact domain), the objects; `:init` holds the belief atoms,
`(= (path-length a b) N)` for EVERY ordered pair including a location to itself
(Fast Downward silently drops a move whose cost is missing), `(= (total-cost) 0)`;
the metric is `(:metric minimize (total-cost))`.

Goals by type -> instance goals (`assign_goals`). Choice: an up-front assignment,
not a choice encoded for the planner. A STRIPS encoding of "any R20 on S4" needs
one goal per instance or a counter with per-type bookkeeping actions, which
multiplies the search space the planner already struggles with at 25 objects.
The assignment is made in this order:
1. goals that pin an instance (`GoalSpec.obj`) get it;
2. a goal an instance already satisfies keeps that instance there (nothing moves);
3. the rest are matched greedily by the cheapest pair (navigation cost from the
   instance's current location - the robot's for a held or staged object - to the
   goal place), ties broken by goal order then instance name, so it is
   deterministic. Every object has to be fetched from its source anyway, so the
   source-to-goal leg is the part of the travel the assignment can change; when
   object counts per type balance (the task parser enforces it) only the pairing of
   equal-type objects with their goal places is chosen, and the cheapest-pair greedy
   keeps each object's delivery leg short. Inserted (heavy) instances are never
   chosen to move.
The mapping goal index -> instance is returned with the problem text.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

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


def assign_goals(world: WorldState, costs: Costs) -> tuple[dict[int, str], dict[int, str]]:
    """Goal index -> object instance and goal index -> container (see module docstring)."""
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
    open_goals = [i for i in range(len(world.goals)) if i not in assignment]
    pairs: list[tuple[int, int, str]] = []
    for index in open_goals:
        goal = world.goals[index]
        place = pddl_name(goal.place)
        for obj, typ in world.objects.items():
            if typ != goal.object_type or obj in used or obj in world.inserted \
                    or obj in world.containers:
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
    missing = [i for i in range(len(world.goals)) if i not in assignment]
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
                  name: str = "atwork-task", prune_locations: bool = True) -> ProblemText:
    """The PDDL problem for `world` (see the module docstring); `prune_locations` keeps
    only the places the task touches (see `_locations`)."""
    norm = normalise_costs(costs)
    locations = _locations(world, norm, prune_locations)
    missing = [(a, b) for a in locations for b in locations if (a, b) not in norm]
    if missing:
        a, b = missing[0]
        raise PlanningError(f"no navigation cost for {a}->{b} ({len(missing)} pairs missing): "
                            "every ordered pair, self pairs included, needs one")
    assignment, containers = assign_goals(world, norm)
    slot_decls = _slot_decls(world, variant)
    objs = sorted(world.objects)
    decls = [f"{loc} - location" for loc in locations]
    decls += [f"{ROBOT} - robot", f"{GRIPPER} - gripper", *slot_decls]
    decls += [f"{o} - object" for o in objs]
    init = _init_atoms(world, variant)
    init += [f"(= (path-length {a} {b}) {norm[(a, b)]})" for a in locations for b in locations]
    init.append("(= (total-cost) 0)")
    goals: list[str] = []
    for index, goal in enumerate(world.goals):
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
    return ProblemText(body + "\n", assignment, containers, locations)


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
    Only moves carry a function cost in the domain, so only they can be priced; the
    assignment of instances to goals is unchanged (in a balanced BTT every instance is
    needed anyway)."""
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
        value = cost * (1 - p0) / (1 - p) + failure_cost * (p / (1 - p) - p0 / (1 - p0))
        out[(a, b)] = max(int(value + 0.5), 0)
    return out
