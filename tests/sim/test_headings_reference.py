"""`TurnTable` (a heading's turn columns for all its neighbours at once) gives the columns
of the first version, one turn at a time (kept here as the reference), for heading plans
along grid paths between the arena's places and random free points."""

from __future__ import annotations

import itertools
import math

import numpy as np

from domains.arena import load_arena
from domains.navgraph import grid_path
from sim import base_controller as bc
from sim.angles import wrap
from sim.headings import COARSE_EVERY, FINE, TURN_COST, TURN_PENALTY, TurnTable, resample


def _reference_turns(free_f: np.ndarray, cand: list[float], settle: float, j: int) -> list:
    """The first version: a sweep and a settle column per turn."""
    n, n_c = len(free_f), len(cand)
    fine_idx = [round((h + math.pi) / (2 * math.pi) * FINE) % FINE for h in cand]
    settle_steps = math.ceil(settle / (2 * math.pi / FINE) - 1e-9)

    def sweep_column(a: int, b: int) -> np.ndarray:
        delta = wrap(cand[b] - cand[a])
        steps = round(abs(delta) / (2 * math.pi / FINE))
        sign = 1 if delta > 0 else -1
        idx = [(fine_idx[a] + sign * k) % FINE for k in range(1, steps)]
        return free_f[:, idx].all(axis=1) if idx else np.ones(n, dtype=bool)

    def settle_column(a: int, b: int) -> np.ndarray:
        delta = wrap(cand[b] - cand[a])
        steps = round(abs(delta) / (2 * math.pi / FINE))
        sign = 1 if delta > 0 else -1
        idx = [(fine_idx[b] - sign * k) % FINE for k in range(1, min(settle_steps, steps - 1) + 1)]
        out = np.ones(n, dtype=bool)
        if idx:
            out[:-1] = free_f[1:, idx].all(axis=1)
        return out

    near = [k for k in range(n_c) if k != j and
            (k < 2 or abs(wrap(cand[k] - cand[j])) <= math.radians(31))]
    return [(k, TURN_COST * abs(wrap(cand[k] - cand[j])) + TURN_PENALTY,
             (sweep_column(j, k) & settle_column(j, k)).tolist()) for k in near]


def test_turn_table_is_the_one_turn_at_a_time_reference():
    arena = load_arena("2015")
    fp = bc.Footprint(arena)
    rng = np.random.default_rng(4)
    grid = arena.occupancy(arena.robot.inflate)
    x0, y0, x1, y1 = arena.bounds
    spots = [(p.x, p.y) for p in arena.places.values()]
    while len(spots) < 40:
        x, y = rng.uniform(x0, x1), rng.uniform(y0, y1)
        if grid.is_free(x, y):
            spots.append((float(x), float(y)))
    fine = [-math.pi + 2 * math.pi * k / FINE for k in range(FINE)]
    checked = blocked = 0
    for n, (a, b) in enumerate(itertools.islice(itertools.combinations(spots, 2), 0, None, 9)):
        path = grid_path(arena, a, b)
        if not path:
            continue
        points = resample(path)
        start, goal = (float(h) for h in rng.uniform(-math.pi, math.pi, 2))
        if n % 5 == 0:
            start = fine[COARSE_EVERY * 3]  # the start heading is a coarse candidate's
        cand = [wrap(start), wrap(goal), *fine[::COARSE_EVERY]]
        free_f = fp.free_table(points, fine)
        settle = (0.0, bc.TURN_GATE)[n % 2]
        table = TurnTable(free_f, cand, settle)
        for j in range(len(cand)):
            want = _reference_turns(free_f, cand, settle, j)
            assert table(j) == want
            assert table(j) is table(j)  # computed once
            blocked += sum(not all(col) for _, _, col in want)
            checked += 1
    assert checked > 40 * 26 and blocked > 100
