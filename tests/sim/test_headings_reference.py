"""`plan_headings` gives the answer of its first version (kept here as the reference: a
turn's sweep and settle columns one pair at a time, every state pushed on the heap), for
heading plans along grid paths between the arena's places and random free points."""

from __future__ import annotations

import heapq
import itertools
import math

import numpy as np

from domains.arena import load_arena
from domains.navgraph import grid_path
from sim import base_controller as bc
from sim.angles import wrap
from sim.headings import COARSE_EVERY, FINE, TURN_COST, TURN_PENALTY, plan_headings, resample


def _reference(footprint, points: list[tuple[float, float]], start: float,
                  goal: float, lead: int = 1, settle: float = 0.0) -> list[float] | None:
    """Heading after any turn at each point (held while driving on), or None if none is free.

    The first entry may differ from `start` (a turn in place at the start); the last
    entry is `goal`. The first `lead` points count as free at the start heading: the
    robot is where it is (1), or backs out from there at its heading (a back-off leg).
    `settle` (rad): a base that drives on while the last `settle` of a turn is still to
    go (the controller's turn gate) needs the footprint free at the next point at those
    headings too (the fine headings up to `settle` short of the new one).
    """
    fine = [-math.pi + 2 * math.pi * k / FINE for k in range(FINE)]
    cand = [wrap(start), wrap(goal), *fine[::COARSE_EVERY]]
    n, n_c = len(points), len(cand)
    free_f = footprint.free_table(points, fine)
    # The coarse candidates are every COARSE_EVERY-th fine heading (the same floats): only
    # the start and goal headings need a table of their own.
    free_c = np.concatenate([footprint.free_table(points, cand[:2]),
                             free_f[:, ::COARSE_EVERY]], axis=1)
    free_c[:lead, 0] = True  # the robot is where it is (and backs out from there)
    fine_idx = [round((h + math.pi) / (2 * math.pi) * FINE) % FINE for h in cand]

    def sweep_column(a: int, b: int) -> np.ndarray:
        """sweep[i]: turning in place at point i from cand[a] to cand[b] sweeps free space."""
        delta = wrap(cand[b] - cand[a])
        steps = round(abs(delta) / (2 * math.pi / FINE))
        sign = 1 if delta > 0 else -1
        idx = [(fine_idx[a] + sign * k) % FINE for k in range(1, steps)]
        return free_f[:, idx].all(axis=1) if idx else np.ones(n, dtype=bool)

    settle_steps = math.ceil(settle / (2 * math.pi / FINE) - 1e-9)

    def settle_column(a: int, b: int) -> np.ndarray:
        """settle[i]: after turning at point i from cand[a] to cand[b], the next point is free
        at the fine headings up to `settle` short of cand[b] (the turn's last part)."""
        delta = wrap(cand[b] - cand[a])
        steps = round(abs(delta) / (2 * math.pi / FINE))
        sign = 1 if delta > 0 else -1
        idx = [(fine_idx[b] - sign * k) % FINE for k in range(1, min(settle_steps, steps - 1) + 1)]
        out = np.ones(n, dtype=bool)
        if idx:
            out[:-1] = free_f[1:, idx].all(axis=1)
        return out

    # Per candidate j: (k, turn cost, sweep-free column as a list) for every neighbour k;
    # the costs are the same floats the search always added (computed when the search
    # first leaves a state at heading j: many headings it never reaches).
    turns_of: dict[int, list[tuple[int, float, list[bool]]]] = {}

    def turns(j: int) -> list[tuple[int, float, list[bool]]]:
        if j not in turns_of:
            near = [k for k in range(n_c) if k != j and
                    (k < 2 or abs(wrap(cand[k] - cand[j])) <= math.radians(31))]
            turns_of[j] = [(k, TURN_COST * abs(wrap(cand[k] - cand[j])) + TURN_PENALTY,
                            (sweep_column(j, k) & settle_column(j, k)).tolist()) for k in near]
        return turns_of[j]

    free_rows = free_c.tolist()
    # Dijkstra over the states s = i * n_c + j (point i, candidate j): the heap's (d, s)
    # order is its (d, i, j) order.
    goal_state = (n - 1) * n_c + 1
    dist = [math.inf] * (n * n_c)
    dist[0] = 0.0
    prev = [-1] * (n * n_c)
    heap = [(0.0, 0)]
    pop, push = heapq.heappop, heapq.heappush
    while heap:
        d, state = pop(heap)
        if d > dist[state]:
            continue
        if state == goal_state:
            break
        i, j = divmod(state, n_c)
        if i + 1 < n and free_rows[i + 1][j]:
            nxt = state + n_c
            if d < dist[nxt] - 1e-12:
                dist[nxt] = d
                prev[nxt] = state
                push(heap, (d, nxt))
        row = free_rows[i]
        base = state - j
        for k, cost, swept in turns(j):
            if row[k] and swept[i]:
                nd = d + cost
                nxt = base + k
                if nd < dist[nxt] - 1e-12:
                    dist[nxt] = nd
                    prev[nxt] = state
                    push(heap, (nd, nxt))
    if dist[goal_state] == math.inf:
        return None
    chain = [goal_state]
    while prev[chain[-1]] >= 0:
        chain.append(prev[chain[-1]])
    chain = [divmod(state, n_c) for state in chain]
    result = [cand[0]] * n
    for i, j in reversed(chain):
        result[i] = cand[j]
    return result


def _cases() -> list[tuple]:
    arena = load_arena("2015")
    rng = np.random.default_rng(4)
    grid = arena.occupancy(arena.robot.inflate)
    x0, y0, x1, y1 = arena.bounds
    spots = [(p.x, p.y) for p in arena.places.values()]
    while len(spots) < 40:
        x, y = rng.uniform(x0, x1), rng.uniform(y0, y1)
        if grid.is_free(x, y):
            spots.append((float(x), float(y)))
    cases = []
    for a, b in itertools.islice(itertools.combinations(spots, 2), 0, None, 9):
        path = grid_path(arena, a, b)
        if path:
            start, goal = rng.uniform(-math.pi, math.pi, 2)
            cases.append((resample(path), float(start), float(goal), int(rng.integers(1, 4)),
                          (0.0, bc.TURN_GATE)[len(cases) % 2]))
    return cases


def test_plan_headings_is_its_reference():
    fp = bc.Footprint(load_arena("2015"))
    cases = _cases()
    planned = 0
    for points, start, goal, lead, settle in cases:
        want = _reference(fp, points, start, goal, lead, settle)
        assert plan_headings(fp, points, start, goal, lead, settle) == want
        planned += want is not None
    assert len(cases) > 40 and planned > 20
