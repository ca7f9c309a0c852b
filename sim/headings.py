"""Heading schedule along a base path: which way the 0.58 x 0.38 m base faces at each point.

The grid path is planned for the base's half width, so the rectangle fits only
with a suitable heading. `plan_headings` resamples the path and searches
(Dijkstra over sample x heading) for the headings with the least turning such
that the footprint is free at every sample and every in-place turn sweeps free
space (checked every 5 degrees), starting at the current heading and ending at
the goal heading.
"""

from __future__ import annotations

import heapq
import itertools
import math

import numpy as np

from sim.angles import wrap

SAMPLE_STEP = 0.05  # m between path samples
FINE = 72  # sweep check resolution (5 degrees)
COARSE_EVERY = 3  # candidate headings every 15 degrees
TURN_COST = 0.3  # cost per radian turned (metres-equivalent), plus a constant per turn
TURN_PENALTY = 0.05


def resample(path: list[tuple[float, float]],
             step: float = SAMPLE_STEP) -> list[tuple[float, float]]:
    """Points every `step` metres along the polyline, every vertex kept."""
    out = [path[0]]
    for a, b in itertools.pairwise(path):
        seg = math.dist(a, b)
        n = max(1, math.ceil(seg / step))
        for k in range(1, n + 1):
            t = k / n
            out.append((a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])))
    return out


def plan_headings(footprint, points: list[tuple[float, float]], start: float,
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
