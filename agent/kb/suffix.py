"""Forward simulation of a plan's remaining actions over the fact base's own action model.

`(suffix-check ?plan-id $?edits)` is the Python side of the rules in
`rules/strategies/revalidate-suffix.clp`. It reads, from the fact base and nothing
else, the action model (`domain-precondition` / `domain-effect` facts, asserted from
the PDDL domain file by `agent.kb.snapshot.assert_domain`), the beliefs (`wm-fact`),
the plan's PENDING actions in order, and the OPEN task goals with an assigned
instance. It then applies, on a copy of the beliefs:

1. the edits (strings, so CLIPS can pass them as one multifield):
   - `"-ID"`: leave plan action ID out,
   - `"<ID name a b"`: insert a grounded action before plan action ID (several before
     one ID keep their order),
   - `"!pred a b"`: assume the atom false (e.g. `!perceived s3` before perceiving again),
   - `"+pred a b"`: assume the atom true (a hypothesis a splice will verify by sensing,
     e.g. `+on r20-1 s3`: perception may have missed the object),
   - `"=old new"`: rename an object or location in the remaining actions and goals,
   - anything else, `"name a b c"`: a grounded action run before the remaining ones;
2. every PENDING action of the plan not left out, in `order`, with the insertions;

checking each action's grounded preconditions before applying its effects
(deletes first, then adds: PDDL semantics), and at the end that every checked
task goal holds (`on` its assigned instance at its place, `in` a container for
goals with `into`). The result is "" when the whole suffix is valid, else one
line naming the first action and literal that fail (for the trace).

Why Python and not CLIPS rules: the simulation runs on hypothetical states that
must not touch the beliefs. As rules, every simulated step would assert and
retract shadow facts, flooding the trace and the fact-change log with states
nobody believes, and a half-finished simulation would be visible to every other
rule. As a function over a copy of the atoms it is side-effect free, O(actions x
literals), and the model it reads is the fact base's, so it cannot drift from the
PDDL file the planner and the executor use.

`plan_difference(old, new)` counts the actions that differ between two action
sequences (multiset symmetric difference): the plan-stability measure of the
plan-repair literature, used for repairs and replans alike.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence
from typing import Any

from agent.kb.gateway import Gateway
from agent.kb.snapshot import beliefs

Atom = tuple[str, tuple[str, ...]]
Literal = tuple[str, tuple[Any, ...], bool]


def _model(gw: Gateway) -> tuple[dict[str, list[Literal]], dict[str, list[Literal]]]:
    """(preconditions, effects) per operator, read from the domain-* facts."""
    pre: dict[str, list[Literal]] = {}
    eff: dict[str, list[Literal]] = {}
    for template, out in (("domain-precondition", pre), ("domain-effect", eff)):
        for f in gw.facts(template):
            args = tuple(a if isinstance(a, int) else str(a) for a in f["args"])
            out.setdefault(str(f["operator"]), []).append(
                (str(f["predicate"]), args, str(f["negated"]) == "TRUE"))
    for literals in eff.values():
        literals.sort(key=lambda lit: not lit[2])  # deletes first
    return pre, eff


def _ground(literals: Iterable[Literal], values: Sequence[str]) -> list[tuple[str, tuple[str, ...],
                                                                               bool]]:
    out = []
    for pred, args, negated in literals:
        grounded = tuple(values[a - 1] if isinstance(a, int) else a for a in args)
        out.append((pred, grounded, negated))
    return out


def _fmt(pred: str, args: tuple[str, ...], negated: bool = False) -> str:
    atom = "(" + " ".join((pred, *args)) + ")"
    return f"(not {atom})" if negated else atom


def remaining_actions(gw: Gateway, plan_id: int,
                      states: tuple[str, ...] = ("PENDING",)) -> list[tuple[int, tuple[str, ...]]]:
    """The actions of a plan in `states`, in order, each as (id, (name, *args))."""
    rows = [(float(f["order"]), int(f["id"]), (str(f["action-name"]),
                                               *(str(v) for v in f["param-values"])))
            for f in gw.facts("plan-action")
            if int(f["plan-id"]) == plan_id and str(f["state"]) in states]
    return [(ident, action) for _o, ident, action in sorted(rows)]


def _goals(gw: Gateway) -> list[tuple[str, str, bool]]:
    """(assigned instance, place, has into) of OPEN task goals with an assigned instance."""
    return [(str(f["assigned"]), str(f["place"]), str(f["into"]) != "nil")
            for f in gw.facts("task-goal")
            if str(f["state"]) == "OPEN" and str(f["assigned"]) != "nil"]


def simulate(state: set[Atom], actions: Sequence[tuple[str, ...]],
             model: tuple[dict[str, list[Literal]], dict[str, list[Literal]]],
             goals: Sequence[tuple[str, str, bool]] = ()) -> str:
    """Run `actions` on `state` (modified in place); "" if all apply and `goals` hold."""
    pre, eff = model
    for step, (name, *values) in enumerate(actions, start=1):
        if name not in pre and name not in eff:
            return f"step {step} ({name} {' '.join(values)}): no operator {name}"
        for pred, args, negated in _ground(pre.get(name, ()), values):
            if ((pred, args) in state) == negated:
                return (f"step {step} ({name} {' '.join(values)}): precondition "
                        f"{_fmt(pred, args, negated)} does not hold")
        for pred, args, negated in _ground(eff.get(name, ()), values):
            if negated:
                state.discard((pred, args))
            else:
                state.add((pred, args))
    for obj, place, into in goals:
        if ("on", (obj, place)) not in state:
            return f"end: goal (on {obj} {place}) does not hold"
        if into and not any(p == "in" and a[0] == obj for p, a in state):
            return f"end: goal (in {obj} ?container) does not hold"
    return ""


def suffix_check(gw: Gateway, plan_id: int, edits: Sequence[str]) -> str:
    """The rules' `(suffix-check ...)`: see the module docstring."""
    state = set(beliefs(gw))
    prefix: list[tuple[str, ...]] = []
    rename: dict[str, str] = {}
    skip: set[int] = set()
    before: dict[int, list[tuple[str, ...]]] = {}
    for edit in edits:
        words = str(edit).split()
        if not words:
            continue
        head = words[0]
        if head.startswith("-") and head[1:].isdigit():
            skip.add(int(head[1:]))
        elif head.startswith("<") and head[1:].isdigit() and len(words) > 1:
            before.setdefault(int(head[1:]), []).append(tuple(words[1:]))
        elif head.startswith("!"):
            state.discard((head[1:], tuple(words[1:])))
        elif head.startswith("+"):
            state.add((head[1:], tuple(words[1:])))
        elif head.startswith("=") and len(words) == 2:
            rename[head[1:]] = words[1]
        else:
            prefix.append(tuple(words))
    rest: list[tuple[str, ...]] = []
    for ident, action in remaining_actions(gw, plan_id):
        rest += before.pop(ident, [])
        if ident not in skip:
            rest.append(tuple(rename.get(w, w) for w in action))
    if before:
        return f"edit: no PENDING plan action {min(before)} to insert before"
    goals = [(rename.get(o, o), rename.get(p, p), into) for o, p, into in _goals(gw)]
    return simulate(state, [*prefix, *rest], _model(gw), goals)


def plan_difference(old: Sequence[tuple[str, ...]], new: Sequence[tuple[str, ...]]) -> int:
    """Actions in one sequence and not the other, counted with multiplicity."""
    a, b = Counter(old), Counter(new)
    return sum((a - b).values()) + sum((b - a).values())
