"""Reformulation of user PDDL in the 2016 atwork domain into the compact domain.

The compact domain (`domains/atwork/domain-compact.pddl`) removes the symmetry of
the interchangeable platform slots and the gripper round-trips (see its header);
it is why `default` plans 25-object tasks well. That trick needs the problem in
the compact variant, which the project writes itself from a world state. For a
user's own files this module detects from the parsed domain that it IS the 2016
atwork model (same actions, parameters, conditions, effects and costs as
`domains/atwork/domain.pddl`, whatever the file's layout and comments), and
rewrites the parsed problem: robot-platform objects become a free-slot counter,
`(stored o slot)`/`(occupied slot)` become `(stored o)` and `(free-slots nK)`.
Plans of the compact problem expand back to the user's actions
(`planning.compact.expand_compact_plan`, slots in declaration order) and are then
validated against the user's own files like any plan. Problems that use what
the compact domain lacks (headings, `aligned`) are not reformulated.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from pathlib import Path

from domains.paths import domain_dir
from domains.world import WorldState
from planning.pddl_formula import Atom, conjuncts
from planning.pddl_model import Domain, Problem, load_domain

_DROPPED = {"stored", "occupied"}
_COMPACT_PREDICATES = {"at", "gripper-is-free", "perceived", "on", "holding", "container",
                       "in", "heavy"}
_COMPACT_TYPES = {"location", "robot", "object", "gripper"}


@dataclass(frozen=True)
class CompactTask:
    """A user problem rewritten for the compact domain, and what expansion needs."""

    domain: Path
    problem_text: str
    world: WorldState  # slots (declaration order) and the initially stored objects


def _shape(domain: Domain) -> tuple:
    return (domain.name, tuple(sorted(
        (a.name, tuple(a.params), a.pre, tuple(a.effects), a.cost)
        for a in domain.actions.values())), tuple(sorted(domain.predicates.items())))


@cache
def _atwork_shape() -> tuple:
    return _shape(load_domain(domain_dir() / "domain.pddl"))


def is_atwork_domain(domain: Domain) -> bool:
    """True when `domain` is the 2016 atwork model (structure, not text)."""
    return bool(domain.actions) and _shape(domain) == _atwork_shape()


def _predicates(problem: Problem) -> set[str]:
    out = {a[0] for a in problem.init}
    for g in conjuncts(problem.goal):
        if not isinstance(g, Atom):
            return {"<complex goal>"}
        out.add(g.pred)
    return out


def compact_task(domain: Domain, problem: Problem) -> CompactTask | None:
    """The compact rewrite of `problem`, or None when it does not apply."""
    if not is_atwork_domain(domain):
        return None
    if not _predicates(problem) <= _COMPACT_PREDICATES | _DROPPED:
        return None
    if any(g.pred in _DROPPED for g in conjuncts(problem.goal) if isinstance(g, Atom)):
        return None
    slots = [o for o, t in problem.objects.items() if t == "robot-platform"]
    others = {o: t for o, t in problem.objects.items() if t != "robot-platform"}
    if not slots or not set(others.values()) <= _COMPACT_TYPES:
        return None
    stored = {a[1]: a[2] for a in problem.init if a[0] == "stored"}
    occupied = {a[1] for a in problem.init if a[0] == "occupied"}
    if set(stored.values()) != occupied or len(stored) != len(occupied):
        return None  # an inconsistent platform: plan the user's encoding as it is
    n = len(slots)
    decls = [f"{o} - {t}" for o, t in others.items()] + [f"n{k} - count" for k in range(n + 1)]
    init = ["(" + " ".join(a) + ")" for a in sorted(problem.init) if a[0] not in _DROPPED]
    init += [f"(succ n{k} n{k + 1})" for k in range(n)]
    init += [f"(free-slots n{n - len(occupied)})"] + [f"(stored {o})" for o in sorted(stored)]
    init += [f"(= ({' '.join(term)}) {v})" for term, v in sorted(problem.fluents.items())]
    init.append(f"(= (total-cost) {problem.init_cost})")
    text = "\n".join([
        f"(define (problem {problem.name}-compact)", f"  (:domain {domain.name})",
        "  (:objects", *(f"    {d}" for d in decls), "  )",
        "  (:init", *(f"    {a}" for a in init), "  )",
        f"  (:goal {problem.goal})",
        *(["  (:metric minimize (total-cost))"] if problem.metric else []), ")"])
    world = WorldState("", {}, stored=stored, slots=tuple(slots))
    return CompactTask(domain_dir() / "domain-compact.pddl", text + "\n", world)
