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
    turns = TurnTable(free_f, cand, settle)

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


class TurnTable:
    """The turns the heading search may take from each candidate heading j of a plan.

    `table(j)`: (k, turn cost, turn-free column as a list) for every neighbour k (the
    start and goal headings, and the candidates within 31 degrees); the costs are the same
    floats the search always added. Computed when the search first leaves a state at
    heading j (many headings it never reaches). Turn-free at point i: turning in place
    from cand[j] to cand[k] sweeps free space (the fine headings between), and the next
    point is free at the fine headings up to `settle` short of cand[k] (the turn's last
    part, driven on); one gather and `reduceat` per column kind for all k at once.
    """

    def __init__(self, free_f: np.ndarray, cand: list[float], settle: float) -> None:
        n = len(free_f)
        self.cand = cand
        self.fine_idx = [round((h + math.pi) / (2 * math.pi) * FINE) % FINE for h in cand]
        self.settle_steps = math.ceil(settle / (2 * math.pi / FINE) - 1e-9)
        # free_f with a column FINE that is all free (an empty turn sweeps nothing); next:
        # the next point's row (the last point's is all free)
        self.here = np.ones((n, FINE + 1), dtype=bool)
        self.here[:, :FINE] = free_f
        self.next = np.ones((n, FINE + 1), dtype=bool)
        self.next[:-1, :FINE] = free_f[1:]
        self._of: dict[int, list[tuple[int, float, list[bool]]]] = {}

    def __call__(self, j: int) -> list[tuple[int, float, list[bool]]]:
        turns = self._of.get(j)
        if turns is None:
            turns = self._of[j] = self._turns(j)
        return turns

    def _turns(self, j: int) -> list[tuple[int, float, list[bool]]]:
        cand, fine_idx = self.cand, self.fine_idx
        near = [k for k in range(len(cand)) if k != j and
                (k < 2 or abs(wrap(cand[k] - cand[j])) <= math.radians(31))]
        sweep: list[int] = []
        settle_at: list[int] = []
        sweep_starts: list[int] = []
        settle_starts: list[int] = []
        for k in near:
            delta = wrap(cand[k] - cand[j])
            steps = round(abs(delta) / (2 * math.pi / FINE))
            sign = 1 if delta > 0 else -1
            sweep_starts.append(len(sweep))
            sweep += [(fine_idx[j] + sign * i) % FINE for i in range(1, steps)] or [FINE]
            settle_starts.append(len(settle_at))
            settle_at += [(fine_idx[k] - sign * i) % FINE
                          for i in range(1, min(self.settle_steps, steps - 1) + 1)] or [FINE]
        ok = np.logical_and.reduceat(self.here[:, sweep], sweep_starts, axis=1)
        ok &= np.logical_and.reduceat(self.next[:, settle_at], settle_starts, axis=1)
        return [(k, TURN_COST * abs(wrap(cand[k] - cand[j])) + TURN_PENALTY, col)
                for k, col in zip(near, ok.T.tolist(), strict=True)]
