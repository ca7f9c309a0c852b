"""Derived predicates: stratified axioms evaluated to a fixpoint in a state.

`(:derived (p ?x - t) BODY)` makes `p(o)` true exactly when it follows from the
rules: the least fixpoint, stratum by stratum. A derived predicate that uses
another one negatively lives in a higher stratum, so it only reads completed
lower strata (the semantics of PDDL 2.2 and Fast Downward's translator). A
domain whose negative uses form a cycle is not stratifiable and is rejected
with the file and line of an axiom in the cycle.
"""

from __future__ import annotations

from dataclasses import dataclass

from domains.errors import PlanningError
from planning.pddl_eval import Facts, Universe, bindings
from planning.pddl_formula import And, Atom, Formula, Imply, Not, Or, Param, Quantified, conjuncts


@dataclass(frozen=True)
class Axiom:
    """One `:derived` rule."""

    pred: str
    params: tuple[Param, ...]
    body: Formula
    line: int


def _uses(f: Formula, positive: bool, derived: set[str], out: set[tuple[str, bool]]) -> None:
    """Derived predicates `f` mentions, each with whether the use is positive."""
    if isinstance(f, Atom):
        if f.pred in derived:
            out.add((f.pred, positive))
    elif isinstance(f, Not):
        _uses(f.body, not positive, derived, out)
    elif isinstance(f, And | Or):
        for p in f.parts:
            _uses(p, positive, derived, out)
    elif isinstance(f, Imply):
        _uses(f.cond, not positive, derived, out)
        _uses(f.then, positive, derived, out)
    else:
        # forall x: b == not exists x: not b; polarity of b is unchanged either way
        _uses(f.body, positive, derived, out)


def stratify(axioms: list[Axiom], source: str) -> list[list[Axiom]]:
    """Group axioms by stratum, lowest first; a negative cycle raises PlanningError."""
    derived = {a.pred for a in axioms}
    level = dict.fromkeys(derived, 0)
    uses = {}
    for ax in axioms:
        found: set[tuple[str, bool]] = set()
        _uses(ax.body, True, derived, found)
        uses[id(ax)] = found
    for _ in range(len(derived) + 1):
        changed = False
        for ax in axioms:
            for pred, positive in uses[id(ax)]:
                need = level[pred] + (0 if positive else 1)
                if level[ax.pred] < need:
                    level[ax.pred] = need
                    changed = True
                    if need > len(derived):
                        raise PlanningError(f"{source}:{ax.line}: derived predicate "
                                            f"{ax.pred} is not stratifiable (it depends "
                                            "negatively on itself)")
        if not changed:
            break
    strata: dict[int, list[Axiom]] = {}
    for ax in axioms:
        strata.setdefault(level[ax.pred], []).append(ax)
    return [strata[k] for k in sorted(strata)]


def _rules(ax: Axiom) -> list[tuple[tuple[Param, ...], list[Formula]]]:
    """The axiom as join rules (free variables, conjuncts): a top-level `or` splits into
    one rule per alternative, and an `exists` among the conjuncts lends its variables to
    the rule (when no name clashes), so the join can bind them through the state."""
    alternatives = list(ax.body.parts) if isinstance(ax.body, Or) else [ax.body]
    rules = []
    for alt in alternatives:
        free = list(ax.params)
        parts = conjuncts(alt)
        changed = True
        while changed:
            changed = False
            out: list[Formula] = []
            for part in parts:
                names = {v for v, _ in free}
                if isinstance(part, Quantified) and part.kind == "exists" \
                        and not names & {v for v, _ in part.params}:
                    free += part.params
                    out += conjuncts(part.body)
                    changed = True
                else:
                    out.append(part)
            parts = out
        rules.append((tuple(free), parts))
    return rules


def derive(strata: list[list[Axiom]], facts: Facts, uni: Universe) -> None:
    """Add every derived atom to `facts` (which must hold none yet), stratum by stratum.
    New atoms are visible to the next rule at once; a stratum ends when a pass adds none."""
    for stratum in strata:
        rules = [(ax, free, parts) for ax in stratum for free, parts in _rules(ax)]
        for ax in stratum:
            facts.setdefault(ax.pred, set())
        added = True
        while added:
            added = False
            for ax, free, parts in rules:
                known = facts[ax.pred]
                found = {tuple(b[v] for v, _ in ax.params)
                         for b in bindings(parts, {}, free, facts, uni)}
                if not found <= known:
                    known |= found
                    added = True


def without_derived(facts: Facts, derived: set[str]) -> Facts:
    """A copy of `facts` without the derived predicates (to derive them afresh)."""
    return {p: set(v) for p, v in facts.items() if p not in derived}

