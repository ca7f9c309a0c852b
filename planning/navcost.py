"""Navigation costs for the planner: integer `path-length` costs from the arena's path lengths.

`integer_costs` turns lengths (metres, from `domains.navgraph.path_lengths`) into the
planner's integers: round-half-up(scale * length) + offset, `self_cost` for a place to
itself, every ordered pair present (Fast Downward silently drops a move whose cost is
missing).
"""

from __future__ import annotations

import math

from domains.arena import Arena
from domains.errors import ConfigError
from domains.navgraph import path_lengths


def _round_half_up(value: float) -> int:
    return math.floor(value + 0.5)


def integer_costs(lengths: dict[tuple[str, str], float], scale: float = 1.0, offset: int = 1,
                  self_cost: int = 100) -> dict[tuple[str, str], int]:
    """Planner costs: round-half-up(scale * length) + offset; self pairs `self_cost`.

    Every ordered pair of the places named in `lengths` is present (missing pairs
    raise ConfigError rather than silently vanishing from the planner's moves).
    """
    if scale < 0 or offset < 0 or self_cost < 0:
        raise ConfigError(f"navigation costs need scale, offset, self_cost >= 0, got "
                          f"{scale}, {offset}, {self_cost}")
    places = list(dict.fromkeys([p for pair in lengths for p in pair]))
    costs: dict[tuple[str, str], int] = {}
    for a in places:
        for b in places:
            if a == b:
                costs[(a, b)] = int(self_cost)
                continue
            length = lengths.get((a, b), lengths.get((b, a)))
            if length is None:
                raise ConfigError(f"no path length for {a} -> {b}")
            costs[(a, b)] = _round_half_up(scale * length) + int(offset)
    return costs


def arena_costs(arena: Arena, scale: float = 1.0, offset: int = 1,
                self_cost: int = 100) -> dict[tuple[str, str], int]:
    """`integer_costs(path_lengths(arena), ...)`: what the problem generator needs."""
    return integer_costs(path_lengths(arena), scale=scale, offset=offset, self_cost=self_cost)
