"""A routing search for the atwork transport family: pickup and delivery with a 3-slot platform.

On a compact atwork task (planning.reformulate) whose goal is only `(on o l)` atoms
(and perhaps the robot's final place) and whose platform starts empty, a plan is a
route of stops; at each stop the robot unstages and places the objects bound there,
then, when it picks anything, perceives once and picks and stages. Its cost is the
travel (shortest paths over `path-length`), one per stop with picks, and 4 per
moved object (pick_stage 2 + unstage_place 2), the costs of the compact domain.
This is a capacitated single-vehicle pickup-and-delivery problem, which Fast
Downward's heuristics see badly (their plateaus are the stop orders). The search
here: cheapest insertion of every request, then large-neighbourhood search
(remove 2-8 requests: random ones, those of one stop, or related ones; reinsert each
at its cheapest feasible place; accept by simulated annealing), seeded, until the
deadline or `patience` iterations without a better route. Every improvement is
written out as a compact plan; the portfolio validates it like any planner's plan
(planning.pipeline: replayed on the compact task, expanded, replayed on the user's
files), so a modelling mistake here costs a rejected plan, never a wrong one.
"""

from __future__ import annotations

import math
import random
import time
from dataclasses import dataclass
from itertools import pairwise

from planning.pddl_formula import Atom, conjuncts
from planning.pddl_model import Problem
from planning.plan import GroundAction

_ALLOWED_INIT = {"at", "gripper-is-free", "on", "free-slots", "succ"}


@dataclass(frozen=True)
class Requests:
    """What the route must do: objects to move (name, from, to) and the map."""

    robot: str
    gripper: str
    start: str
    end: str | None  # the robot's goal place, if any
    moves: tuple[tuple[str, str, str], ...]
    places: tuple[str, ...]
    dist: dict[tuple[str, str], int]  # shortest travel cost
    hops: dict[tuple[str, str], tuple[str, ...]]  # the places a shortest path passes after a
    capacity: int


def requests_of(problem: Problem) -> Requests | None:
    """The routing view of a compact atwork problem, or None when it does not fit."""
    if any(a[0] not in _ALLOWED_INIT for a in problem.init):
        return None
    robots = [o for o, t in problem.objects.items() if t == "robot"]
    grippers = [o for o, t in problem.objects.items() if t == "gripper"]
    places = tuple(o for o, t in problem.objects.items() if t == "location")
    counts = [o for o, t in problem.objects.items() if t == "count"]
    if len(robots) != 1 or len(grippers) != 1 or ("gripper-is-free", grippers[0]) not in \
            problem.init:
        return None
    at = [a[2] for a in problem.init if a[0] == "at" and a[1] == robots[0]]
    free = [a[1] for a in problem.init if a[0] == "free-slots"]
    if len(at) != 1 or len(free) != 1 or free[0] != f"n{len(counts) - 1}":
        return None  # something stored at the start: not this model
    if sorted(counts) != sorted(f"n{k}" for k in range(len(counts))) or any(
            (f"n{k}", f"n{k + 1}") not in {a[1:] for a in problem.init if a[0] == "succ"}
            for k in range(len(counts) - 1)):
        return None
    on = {a[1]: a[2] for a in problem.init if a[0] == "on"}
    end: str | None = None
    moves = []
    for goal in conjuncts(problem.goal):
        if not isinstance(goal, Atom):
            return None
        if goal.pred == "at" and goal.args[0] == robots[0]:
            end = goal.args[1]
        elif goal.pred == "on" and goal.args[0] in on:
            if on[goal.args[0]] != goal.args[1]:
                moves.append((goal.args[0], on[goal.args[0]], goal.args[1]))
        else:
            return None
    if len({m[0] for m in moves}) != len(moves):
        return None  # one object wanted in two places
    dist, hops = _shortest_paths(places, problem.fluents)
    if dist is None:
        return None
    needed = {at[0], *(m[1] for m in moves), *(m[2] for m in moves), *([end] if end else [])}
    if any((a, b) not in dist for a in needed for b in needed):
        return None
    return Requests(robots[0], grippers[0], at[0], end, tuple(moves), places, dist, hops,
                    len(counts) - 1)


def _shortest_paths(places: tuple[str, ...], fluents: dict[tuple[str, ...], int]):
    """Floyd-Warshall over `path-length` (a place to itself: 0, no move)."""
    dist: dict[tuple[str, str], int] = {(p, p): 0 for p in places}
    nxt: dict[tuple[str, str], str] = {}
    for (name, *args), value in fluents.items():
        if name == "path-length" and len(args) == 2 and args[0] != args[1]:
            if value < 0:
                return None, None
            dist[(args[0], args[1])] = value
            nxt[(args[0], args[1])] = args[1]
    for k in places:
        for i in places:
            if (i, k) not in dist:
                continue
            for j in places:
                if (k, j) in dist and ((i, j) not in dist
                                       or dist[(i, k)] + dist[(k, j)] < dist[(i, j)]):
                    dist[(i, j)] = dist[(i, k)] + dist[(k, j)]
                    nxt[(i, j)] = nxt[(i, k)]
    hops: dict[tuple[str, str], tuple[str, ...]] = {}
    for (i, j) in dist:
        path, here = [], i
        while here != j:
            here = nxt[(here, j)]
            path.append(here)
        hops[(i, j)] = tuple(path)
    return dist, hops


class _Route:
    """Stops [place, picks, drops]; objects are request indices."""

    def __init__(self, req: Requests) -> None:
        self.req = req
        self.stops: list[list] = []

    def copy(self) -> _Route:
        other = _Route(self.req)
        other.stops = [[s[0], list(s[1]), list(s[2])] for s in self.stops]
        return other

    def cost(self) -> int:
        d = self.req.dist
        here, total = self.req.start, 0
        for place, picks, _ in self.stops:
            total += d[(here, place)] + (1 if picks else 0)
            here = place
        if self.req.end is not None:
            total += d[(here, self.req.end)]
        return total + 4 * len(self.req.moves)

    def loads(self) -> list[int]:
        out, load = [], 0
        for _, picks, drops in self.stops:
            load += len(picks) - len(drops)
            out.append(load)
        return out

    def remove(self, requests: set[int]) -> None:
        for stop in self.stops:
            stop[1] = [r for r in stop[1] if r not in requests]
            stop[2] = [r for r in stop[2] if r not in requests]
        self.tidy()

    def tidy(self) -> None:
        """Drop empty stops, merge neighbours at the same place."""
        kept: list[list] = []
        for stop in self.stops:
            if not stop[1] and not stop[2]:
                continue
            if kept and kept[-1][0] == stop[0]:
                kept[-1][1] += stop[1]
                kept[-1][2] += stop[2]
            else:
                kept.append(stop)
        self.stops = kept

    def insert(self, r: int, rng: random.Random) -> bool:
        """Insert request `r` at its cheapest feasible place (ties at random)."""
        _, src, dst = self.req.moves[r]
        d, cap = self.req.dist, self.req.capacity
        stops, loads = self.stops, self.loads()
        n = len(stops)
        place = [self.req.start] + [s[0] for s in stops]  # place[g]: before gap g

        def after(g: int) -> str | None:  # the place after gap g
            return stops[g][0] if g < n else self.req.end

        def gap_cost(g: int, *via: str) -> int:
            a, b = place[g], after(g)
            path = d[(a, via[0])] + sum(d[(x, y)] for x, y in pairwise(via))
            return path + (d[(via[-1], b)] - d[(a, b)] if b is not None else 0)

        best: list[tuple[int, int, int, int]] = []  # (cost, kind, i, j)
        best_cost = math.inf
        for g in range(n + 1):  # pick in a new stop at gap g, or at existing stop g
            for existing in (False, True):
                if existing:
                    if g >= n or stops[g][0] != src:
                        continue
                    pick_delta = 0 if stops[g][1] else 1
                    before = loads[g - 1] if g > 0 else 0
                    if loads[g] + 1 > cap:
                        continue
                    first = g + 1  # the stops after the pick stop
                else:
                    pick_delta = gap_cost(g, src) + 1
                    before = loads[g - 1] if g > 0 else 0
                    if before + 1 > cap:
                        continue
                    first = g
                if pick_delta >= best_cost:
                    continue
                if not existing:  # drop in the same gap right after the new pick stop
                    c = gap_cost(g, src, dst) + 1
                    if c <= best_cost:
                        if c < best_cost:
                            best, best_cost = [], c
                        best.append((c, 0, g, g))
                for j in range(first, n + 1):
                    # drop in a new stop at gap j (before stop j) or at existing stop j
                    c = pick_delta + gap_cost(j, dst)
                    if (existing or j > g) and c <= best_cost:
                        if c < best_cost:
                            best, best_cost = [], c
                        best.append((c, 1 if existing else 2, g, j))
                    if j < n and stops[j][0] == dst and pick_delta <= best_cost:
                        if pick_delta < best_cost:
                            best, best_cost = [], pick_delta
                        best.append((pick_delta, 3 if existing else 4, g, j))
                    if j < n and loads[j] + 1 > cap:
                        break  # carrying r past stop j overfills the platform
        if not best:
            return False
        _, kind, g, j = rng.choice(best)
        pick_existing = kind in (1, 3)
        drop_existing = kind in (3, 4)
        if kind == 0:
            stops[g:g] = [[src, [r], []], [dst, [], [r]]]
        else:
            if drop_existing:
                stops[j][2].append(r)
            else:
                stops.insert(j, [dst, [], [r]])
            if pick_existing:
                stops[g][1].append(r)
            else:
                stops.insert(g, [src, [r], []])
        self.tidy()
        return True

    def actions(self, counts: list[str]) -> tuple[GroundAction, ...]:
        """The compact plan of this route."""
        req, out = self.req, []
        here, free = req.start, req.capacity
        robot, gripper = req.robot, req.gripper

        def go(to: str) -> None:
            nonlocal here
            for step in req.hops[(here, to)]:
                out.append(GroundAction("move_base_safe", (here, step, robot, gripper)))
                here = step

        for place, picks, drops in self.stops:
            go(place)
            for r in drops:
                out.append(GroundAction("unstage_place", (req.moves[r][0], place, robot, gripper,
                                                          counts[free], counts[free + 1])))
                free += 1
            if picks:
                out.append(GroundAction("perceive_location", (place, robot, gripper)))
            for r in picks:
                out.append(GroundAction("pick_stage", (req.moves[r][0], place, robot, gripper,
                                                       counts[free], counts[free - 1])))
                free -= 1
        if req.end is not None:
            go(req.end)
        return tuple(out)


def _removal(route: _Route, rng: random.Random) -> set[int]:
    """Requests to take out: random ones, those of one stop, or ones sharing places."""
    req = route.req
    n = len(req.moves)
    k = min(n, rng.randint(2, 8))
    how = rng.random()
    if how < 0.4 or not route.stops:
        return set(rng.sample(range(n), k))
    if how < 0.7:
        out: set[int] = set()
        while len(out) < k and route.stops:
            stop = rng.choice(route.stops)
            out |= set(stop[1]) | set(stop[2])
        return out
    seed = rng.randrange(n)
    _, s, t = req.moves[seed]
    near = sorted(range(n), key=lambda r: (req.dist[(s, req.moves[r][1])]
                                           + req.dist[(t, req.moves[r][2])], rng.random()))
    return set(near[:k])


def solve(req: Requests, counts: list[str], deadline: float, seed: int = 0,
          patience: int = 4000, on_plan=None) -> list[tuple[float, int, tuple[GroundAction, ...]]]:
    """Improving plans (time since the call, cost, compact actions) until `deadline`
    (a `time.perf_counter()` value) or `patience` iterations without improvement."""
    start = time.perf_counter()
    rng = random.Random(seed)
    found: list[tuple[float, int, tuple[GroundAction, ...]]] = []
    route = _Route(req)
    for r in rng.sample(range(len(req.moves)), len(req.moves)):
        if not route.insert(r, rng) or time.perf_counter() > deadline:
            return found  # no first route (a huge task at a short limit): no plan
    current, cost = route, route.cost()
    best, best_cost = route.copy(), cost

    def emit(r: _Route, c: int) -> None:
        found.append((time.perf_counter() - start, c, r.actions(counts)))
        if on_plan is not None:
            on_plan(found[-1])

    emit(route, cost)
    temperature, idle, iteration = 3.0, 0, 0
    while idle < patience and time.perf_counter() < deadline:
        iteration += 1
        trial = current.copy()
        out = _removal(trial, rng)
        trial.remove(out)
        if not all(trial.insert(r, rng) for r in rng.sample(sorted(out), len(out))):
            continue
        c = trial.cost()
        if c < cost or rng.random() < math.exp((cost - c) / max(temperature, 1e-3)):
            current, cost = trial, c
        if c < best_cost:
            best, best_cost, idle = trial.copy(), c, 0
            emit(trial, c)
        else:
            idle += 1
        temperature = max(0.05, temperature * 0.999)
        if idle and idle % 1500 == 0:  # restart from the best with some heat
            current, cost, temperature = best.copy(), best_cost, 1.5
    return found
