"""Redundant actions: steps that can be removed while the plan still reaches the goal.

As in the 2016 work: try removing each single action and then each pair of
actions (pairs only among steps that are not removable alone), re-validating the
shortened plan each time; then greedily remove removable singles and pairs until
none is left, which gives a redundancy-free plan and the number of removed actions.
A removal must keep every precondition true and every goal reached (the cost of
the shorter plan is recomputed, never lower-bounded).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

from planning.pddl_model import Domain, Problem
from planning.plan import GroundAction
from planning.validate import replay


@dataclass(frozen=True)
class RedundancyReport:
    """Removable steps of a plan (indices into the original plan)."""

    singles: tuple[int, ...]
    pairs: tuple[tuple[int, int], ...]
    reduced: tuple[GroundAction, ...]  # the plan after greedy removal
    reduced_cost: int | None
    removed: int  # how many actions greedy removal took out

    @property
    def redundant(self) -> bool:
        return bool(self.singles or self.pairs)


def _without(plan: tuple[GroundAction, ...], drop: set[int]) -> tuple[GroundAction, ...]:
    return tuple(a for i, a in enumerate(plan) if i not in drop)


def find_redundancy(domain: Domain, problem: Problem, plan: tuple[GroundAction, ...],
                    max_pairs: int = 20000) -> RedundancyReport:
    """Single and pair removals that keep `plan` valid, and a greedily reduced plan."""
    base = replay(domain, problem, plan)
    if not base:
        raise ValueError(f"find_redundancy needs a valid plan: {base.reason}")
    singles = tuple(i for i in range(len(plan)) if replay(domain, problem, _without(plan, {i})))
    rest = [i for i in range(len(plan)) if i not in singles]
    pairs: list[tuple[int, int]] = []
    for checked, (i, j) in enumerate(combinations(rest, 2)):
        if checked >= max_pairs:
            break
        if replay(domain, problem, _without(plan, {i, j})):
            pairs.append((i, j))
    current = plan
    changed = True
    while changed:
        changed = False
        for k in range(len(current)):
            if replay(domain, problem, _without(current, {k})):
                current, changed = _without(current, {k}), True
                break
        else:
            for i, j in combinations(range(len(current)), 2):
                if replay(domain, problem, _without(current, {i, j})):
                    current, changed = _without(current, {i, j}), True
                    break
    final = replay(domain, problem, current)
    return RedundancyReport(singles, tuple(pairs), current, final.cost,
                            len(plan) - len(current))
