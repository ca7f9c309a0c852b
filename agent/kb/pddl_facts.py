"""PDDL domain file -> the action model as plain data, ready to assert as CLIPS facts.

The executor and the planner read the same domain file. This module parses it
with the Fast Downward translator's own parser (the installed `pddl` 0.5.1
package rejects a domain that declares the type `object`, which ours does) and
reduces every operator to: parameters (name, type), precondition literals,
effect literals and the cost term. Literal arguments are encoded for grounding
in CLIPS: an int `k` is the k-th parameter (1-based), a str is a constant.

Supported: STRIPS with typing, negative preconditions and action costs (a
conjunction of literals as precondition, unconditional literal effects,
`increase total-cost` by a constant or a function term). Anything else is a
`PlanningError` naming the file, the line and the construct.
"""

from __future__ import annotations

import contextlib
import io
import re
from dataclasses import dataclass
from pathlib import Path

from domains.errors import PlanningError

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


def _line_of(text: str, pattern: str) -> int | None:
    match = re.search(pattern, text, flags=re.IGNORECASE)
    return text.count("\n", 0, match.start()) + 1 if match else None


def _where(path: Path, line: int | None) -> str:
    return f"{path}:{line}" if line else str(path)


def _encode(args: tuple[str, ...], index: dict[str, int]) -> tuple[Arg, ...]:
    return tuple(index[a] if a.startswith("?") else a for a in args)


def _literals(parts: list, index: dict[str, int], where: str, what: str) -> tuple[Literal, ...]:
    from fast_downward.translate.pddl import conditions

    out = []
    for part in parts:
        if isinstance(part, conditions.Truth):
            continue
        if not isinstance(part, conditions.Literal):
            raise PlanningError(f"{where}: {what}: unsupported construct "
                                f"{type(part).__name__} (only conjunctions of literals)")
        out.append(Literal(part.predicate, _encode(part.args, index),
                           isinstance(part, conditions.NegatedAtom)))
    return tuple(out)


def _operator(action, text: str, path: Path) -> Operator:
    from fast_downward.translate.pddl import conditions, f_expression

    line = _line_of(text, r"\(:action\s+" + re.escape(action.name) + r"\b")
    where = _where(path, line)
    params = tuple((p.name.lstrip("?"), p.type_name) for p in action.parameters)
    index = {p.name: k + 1 for k, p in enumerate(action.parameters)}
    pre = action.precondition
    parts = list(pre.parts) if isinstance(pre, conditions.Conjunction) else [pre]
    preconditions = _literals(parts, index, where, f"precondition of {action.name}")
    effects = []
    for eff in action.effects:
        if eff.parameters or not isinstance(eff.condition, conditions.Truth):
            raise PlanningError(f"{where}: effect of {action.name}: conditional or "
                                f"universal effects are not supported")
        effects.extend(_literals([eff.literal], index, where, f"effect of {action.name}"))
    # Deletes first, then adds: the PDDL semantics when both touch one atom.
    effects.sort(key=lambda lit: not lit.negated)
    cost = Cost(value=0.0)
    if action.cost is not None:
        expr = action.cost.expression
        if isinstance(expr, f_expression.NumericConstant):
            cost = Cost(value=float(expr.value))
        elif isinstance(expr, f_expression.PrimitiveNumericExpression):
            cost = Cost(function=expr.symbol, args=_encode(expr.args, index))
        else:
            raise PlanningError(f"{where}: cost of {action.name}: unsupported expression {expr}")
    return Operator(action.name, params, preconditions, tuple(effects), cost, line)


def load_domain(path: str | Path) -> DomainModel:
    """Parse a PDDL domain file; raise `PlanningError` naming the file (and line) if it fails."""
    from fast_downward.translate.pddl_parser import lisp_parser, parse_error, parsing_functions

    path = Path(path)
    try:
        text = path.read_text(encoding="latin-1")
    except OSError as exc:
        raise PlanningError(f"{path}: cannot read PDDL domain: {exc.strerror}") from exc
    sink = io.StringIO()
    try:
        with contextlib.redirect_stdout(sink):
            nested = lisp_parser.parse_nested_list(io.StringIO(text))
            (name, _req, types, _td, _consts, predicates, _pd, _funcs, actions,
             axioms) = list(parsing_functions.parse_domain_pddl(parsing_functions.Context(),
                                                               nested))
    except (parse_error.ParseError, SystemExit, ValueError, StopIteration) as exc:
        message = " ".join(str(exc).split())
        token = re.search(r"Got: \(?(\S+)", str(exc))
        line = _line_of(text, re.escape(token.group(1).rstrip(")"))) if token else None
        raise PlanningError(f"{_where(path, line)}: cannot parse PDDL domain: {message}") from exc
    if axioms:
        raise PlanningError(f"{path}: derived predicates (:derived) are not supported")
    operators = {a.name: _operator(a, text, path) for a in actions}
    return DomainModel(
        name=name,
        path=path,
        types={t.name: t.basetype_name for t in types},
        predicates={p.name: tuple(a.type_name for a in p.arguments)
                    for p in predicates if p.name != "="},
        operators=operators,
    )
