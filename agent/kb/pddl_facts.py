"""The parsed PDDL domain -> the action model as plain data, ready to assert as CLIPS facts.

The executor and the planner read the same domain file with the same reader
(`planning.pddl_model`, which the problem generator and the validator use too).
This module reduces every operator to: parameters (name, type), precondition
literals, effect literals (deletes before adds) and the cost term. Literal
arguments are encoded for grounding in CLIPS: an int `k` is the k-th parameter
(1-based), a str is a constant.

The fact base grounds only STRIPS with typing, negative preconditions and action
costs (a conjunction of literals as precondition, unconditional literal effects,
`increase total-cost` by a constant or a function term). Anything else is a
`PlanningError` naming the file, the line and the construct.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from domains.errors import PlanningError
from planning import pddl_model
from planning.pddl_formula import Atom

Arg = int | str  # 1-based parameter index, or a constant name


@dataclass(frozen=True)
class Literal:
    """One precondition or effect literal with encoded arguments."""

    predicate: str
    args: tuple[Arg, ...]
    negated: bool = False


@dataclass(frozen=True)
class Cost:
    """`(increase (total-cost) ...)`: a constant `value`, or `function` over encoded `args`."""

    value: float = 0.0
    function: str | None = None
    args: tuple[Arg, ...] = ()


@dataclass(frozen=True)
class Operator:
    """One PDDL action schema."""

    name: str
    params: tuple[tuple[str, str], ...]  # (name without '?', type)
    preconditions: tuple[Literal, ...]
    effects: tuple[Literal, ...]
    cost: Cost
    line: int | None = None

    def ground(self, values: tuple[str, ...], literals: tuple[Literal, ...]) -> list[tuple]:
        """Ground `literals` with parameter `values`: [(predicate, args, negated)]."""
        if len(values) != len(self.params):
            raise PlanningError(
                f"action {self.name} takes {len(self.params)} arguments, got {len(values)}: "
                f"{' '.join(values)}")
        return [(lit.predicate,
                 tuple(values[a - 1] if isinstance(a, int) else a for a in lit.args),
                 lit.negated) for lit in literals]


@dataclass(frozen=True)
class DomainModel:
    """The parsed domain: name, types (name -> supertype), predicates, operators."""

    name: str
    path: Path
    types: dict[str, str | None]
    predicates: dict[str, tuple[str, ...]]  # name -> parameter types
    operators: dict[str, Operator]


def _encode(args: tuple[str, ...], index: dict[str, int]) -> tuple[Arg, ...]:
    return tuple(index[a] if a.startswith("?") else a for a in args)


def _operator(action: pddl_model.Action, source: str) -> Operator:
    index = {var: k + 1 for k, (var, _) in enumerate(action.params)}
    pre, eff = action.strips_literals(source)
    cost = Cost(value=0.0)
    if isinstance(action.cost, int):
        cost = Cost(value=float(action.cost))
    elif isinstance(action.cost, Atom):
        cost = Cost(function=action.cost.pred, args=_encode(action.cost.args, index))

    def literals(items: list[tuple[Atom, bool]]) -> tuple[Literal, ...]:
        return tuple(Literal(a.pred, _encode(a.args, index), not positive)
                     for a, positive in items)
    return Operator(action.name, tuple((v.lstrip("?"), str(t)) for v, t in action.params),
                    literals(pre), literals(eff), cost, action.line)


_MODELS: dict[tuple[str, str], DomainModel] = {}
MODELS_KEPT = 32  # action models kept per process, by path and content


def load_domain(path: str | Path) -> DomainModel:
    """Parse a PDDL domain file; raise `PlanningError` naming the file (and line) if it fails.
    Made once per path and content (every executive of a sweep worker reads the same
    file): the same model, not to be changed; an edited file is read anew."""
    path = Path(path)
    key = (str(path), pddl_model.read_file(path))
    model = _MODELS.get(key)
    if model is None:
        model = _model(path, pddl_model.shared_domain(path))
        if len(_MODELS) >= MODELS_KEPT:
            _MODELS.pop(next(iter(_MODELS)))
        _MODELS[key] = model
    return model


def _model(path: Path, domain: pddl_model.Domain) -> DomainModel:
    if domain.axioms:
        raise PlanningError(f"{path}:{domain.axioms[0].line}: derived predicates (:derived) "
                            "are not supported by the fact base")
    types: dict[str, str | None] = {"object": None, **domain.types}
    return DomainModel(
        name=domain.name,
        path=path,
        types=types,
        predicates={p: tuple(t if isinstance(t, str) else ["either", *t]
                             for t in domain.predicate_types[p]) for p in domain.predicates},
        operators={a.name: _operator(a, str(path)) for a in domain.actions.values()},
    )
