"""PDDL conditions and effects as data: the ADL fragment Fast Downward's translator reads.

Conditions: atoms (a predicate, `=`, or a type name used as a unary predicate),
`not`, `and`, `or`, `imply`, `forall`, `exists`, nested freely. Effects: atoms
and negated atoms under any nesting of `and`, `forall` and `when`, flattened to
`EffectRule`s (parameters, condition, literal) as the translator does, and at
most one unconditional `(increase (total-cost) X)` with X a non-negative integer
or a function term. Parsing checks what the translator checks (declared
predicates, arities, variables in scope, known constants) and names `file:line`;
constructs beyond this fragment raise `UnsupportedPDDL` naming the construct.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import cache

from domains.errors import PlanningError
from planning.pddl_sexpr import Node

TypeSpec = str | tuple[str, ...]  # a type name, or the members of (either ...)
Param = tuple[str, TypeSpec]  # (?var, type)


class UnsupportedPDDL(PlanningError):
    """Valid PDDL that uses a feature outside the fragment this reader handles."""


@dataclass(frozen=True)
class Atom:
    """`(pred t1 t2 ...)`; terms are variables (`?x`) or object names."""

    pred: str
    args: tuple[str, ...]
    line: int = field(default=0, compare=False)

    def __str__(self) -> str:
        return "(" + " ".join((self.pred, *self.args)) + ")"


@dataclass(frozen=True)
class Not:
    """Negation."""

    body: Formula

    def __str__(self) -> str:
        return f"(not {self.body})"


@dataclass(frozen=True)
class And:
    """Conjunction (the empty one is true)."""

    parts: tuple[Formula, ...]

    def __str__(self) -> str:
        return "(and " + " ".join(map(str, self.parts)) + ")"


@dataclass(frozen=True)
class Or:
    """Disjunction."""

    parts: tuple[Formula, ...]

    def __str__(self) -> str:
        return "(or " + " ".join(map(str, self.parts)) + ")"


@dataclass(frozen=True)
class Imply:
    """`(imply cond then)`."""

    cond: Formula
    then: Formula

    def __str__(self) -> str:
        return f"(imply {self.cond} {self.then})"


@dataclass(frozen=True)
class Quantified:
    """`(forall (params) body)` or `(exists (params) body)`."""

    kind: str  # "forall" | "exists"
    params: tuple[Param, ...]
    body: Formula

    def __str__(self) -> str:
        return f"({self.kind} ({format_params(self.params)}) {self.body})"


Formula = Atom | Not | And | Or | Imply | Quantified
TRUE = And(())


@dataclass(frozen=True)
class EffectRule:
    """One flattened effect: for every binding of `params` where `condition` holds,
    add (`positive`) or delete `atom`."""

    params: tuple[Param, ...]
    condition: Formula
    atom: Atom
    positive: bool


def format_params(params: Iterable[Param]) -> str:
    """`?x - t ?y - (either a b)` for messages."""
    out = []
    for var, typ in params:
        out.append(f"{var} - {typ if isinstance(typ, str) else '(either ' + ' '.join(typ) + ')'}")
    return " ".join(out)


@cache
def free_vars(f: Formula) -> frozenset[str]:
    """Variables of `f` not bound by a quantifier inside it."""
    if isinstance(f, Atom):
        return frozenset(a for a in f.args if a.startswith("?"))
    if isinstance(f, Not):
        return free_vars(f.body)
    if isinstance(f, And | Or):
        return frozenset().union(*(free_vars(p) for p in f.parts))
    if isinstance(f, Imply):
        return free_vars(f.cond) | free_vars(f.then)
    return free_vars(f.body) - {v for v, _ in f.params}


def conjuncts(f: Formula) -> list[Formula]:
    """The parts of nested conjunctions, flattened."""
    if isinstance(f, And):
        return [q for p in f.parts for q in conjuncts(p)]
    return [f]


@dataclass
class Scope:
    """What a formula may mention: its file, predicates, types, constants, variables."""

    source: str
    predicates: dict[str, int]  # name -> arity ("=" included)
    types: set[str]
    names: set[str] | None  # known constants/objects; None: do not check
    variables: frozenset[str] = frozenset()
    derived: frozenset[str] = frozenset()

    def err(self, node: Node, msg: str) -> PlanningError:
        return PlanningError(f"{self.source}:{node.line}: {msg}")

    def unsupported(self, node: Node, msg: str) -> UnsupportedPDDL:
        return UnsupportedPDDL(f"{self.source}:{node.line}: {msg}")

    def with_vars(self, params: Iterable[Param]) -> Scope:
        return Scope(self.source, self.predicates, self.types, self.names,
                     self.variables | {v for v, _ in params}, self.derived)


def typed_list(nodes: list[Node], source: str, *, variables: bool = False,
               either: bool = False) -> list[Param]:
    """`a b - t c - (either u v) d` -> [(a,t),(b,t),(c,(u,v)),(d,object)]."""
    out: list[Param] = []
    pending: list[str] = []
    i = 0
    while i < len(nodes):
        node = nodes[i]
        if node.is_list:
            raise PlanningError(f"{source}:{node.line}: expected a name, got {node.text()}")
        tok = node.token()
        if tok == "-":
            if i + 1 >= len(nodes):
                raise PlanningError(f"{source}:{node.line}: expected a type name after '-'")
            typ = nodes[i + 1]
            spec: TypeSpec
            if typ.is_list:
                parts = typ.items()
                if not either or typ.head() != "either" or any(p.is_list for p in parts[1:]):
                    raise PlanningError(f"{source}:{typ.line}: type {typ.text()} is not a "
                                        "single word" + ("" if either else
                                                         " ((either ...) only in predicates)"))
                spec = tuple(p.token() for p in parts[1:])
            else:
                spec = typ.token()
            out.extend((name, spec) for name in pending)
            pending = []
            i += 2
            continue
        if variables and not tok.startswith("?"):
            raise PlanningError(f"{source}:{node.line}: expected a variable (?x), got {tok!r}")
        pending.append(tok)
        i += 1
    out.extend((name, "object") for name in pending)
    return out


def parse_atom(node: Node, scope: Scope, *, effect: bool = False) -> Atom:
    """An atom; checks the predicate (or type name), its arity and its terms."""
    parts = node.items() if node.is_list else []
    if not parts or parts[0].is_list:
        raise scope.err(node, f"expected an atom like (pred arg ...), got {node.text()}")
    for p in parts[1:]:
        if p.is_list:
            raise scope.unsupported(p, f"nested term {p.text()} (object fluents)")
    pred, args = parts[0].token(), tuple(p.token() for p in parts[1:])
    if pred in scope.predicates:
        arity = scope.predicates.get(pred)  # None: a problem read without its domain
        if arity is not None and len(args) != arity:
            raise scope.err(node, f"{pred} takes {scope.predicates[pred]} arguments, "
                            f"got {len(args)} in {node.text()}")
        if effect and pred in scope.derived:
            raise scope.err(node, f"derived predicate {pred} cannot be an effect")
        if effect and pred == "=":
            raise scope.err(node, "(= ...) cannot be an effect")
    elif pred in scope.types and not effect:
        if len(args) != 1:
            raise scope.err(node, f"type {pred} used as a predicate takes 1 argument")
    else:
        raise scope.err(node, f"undeclared predicate {pred!r}")
    for a in args:
        if a.startswith("?"):
            if a not in scope.variables:
                raise scope.err(node, f"variable {a} is not bound in {node.text()}")
        elif scope.names is not None and a not in scope.names:
            raise scope.err(node, f"unknown object {a!r} in {node.text()}")
    return Atom(pred, args, node.line)


def parse_formula(node: Node, scope: Scope) -> Formula:
    """A condition (precondition, goal, axiom body)."""
    if not node.is_list:
        raise scope.err(node, f"expected a condition, got {node.text()}")
    if not node.items():
        return TRUE
    head = node.head()
    args = node.items()[1:]
    if head in ("and", "or"):
        parts = tuple(parse_formula(a, scope) for a in args)
        return And(parts) if head == "and" else Or(parts)
    if head == "not":
        if len(args) != 1:
            raise scope.err(node, "(not ...) takes one argument")
        return Not(parse_formula(args[0], scope))
    if head == "imply":
        if len(args) != 2:
            raise scope.err(node, "(imply ...) takes two arguments")
        return Imply(parse_formula(args[0], scope), parse_formula(args[1], scope))
    if head in ("forall", "exists"):
        if len(args) != 2 or not args[0].is_list or not args[0].items():
            raise scope.err(node, f"({head} (VARIABLES) CONDITION) expected")
        params = tuple(typed_list(args[0].items(), scope.source, variables=True))
        return Quantified(head, params, parse_formula(args[1], scope.with_vars(params)))
    if head in ("<", ">", "<=", ">=") or (head == "=" and any(a.is_list for a in args)):
        raise scope.unsupported(node, f"numeric condition {node.text()}")
    if head is None:
        raise scope.err(node, f"expected a condition, got {node.text()}")
    return parse_atom(node, scope)


def parse_effect(node: Node, scope: Scope, params: tuple[Param, ...] = (),
                 cond: tuple[Formula, ...] = (), top: bool = True
                 ) -> tuple[list[EffectRule], list[Node]]:
    """Flattened effect rules and the `increase` nodes found at the top level."""
    if not node.is_list:
        raise scope.err(node, f"expected an effect, got {node.text()}")
    if not node.items():
        return [], []
    head = node.head()
    args = node.items()[1:]
    condition: Formula = cond[0] if len(cond) == 1 else And(cond)
    if head == "and":
        rules: list[EffectRule] = []
        costs: list[Node] = []
        for a in args:
            r, c = parse_effect(a, scope, params, cond, top)
            rules += r
            costs += c
        return rules, costs
    if head == "forall":
        if len(args) != 2 or not args[0].is_list:
            raise scope.err(node, "(forall (VARIABLES) EFFECT) expected")
        new = tuple(typed_list(args[0].items(), scope.source, variables=True))
        return parse_effect(args[1], scope.with_vars(new), params + new, cond, False)
    if head == "when":
        if len(args) != 2:
            raise scope.err(node, "(when CONDITION EFFECT) expected")
        return parse_effect(args[1], scope, params, (*cond, parse_formula(args[0], scope)),
                            False)
    if head == "increase":
        if not top:
            raise scope.unsupported(node, "a cost effect inside forall/when")
        return [], [node]
    if head in ("decrease", "assign", "scale-up", "scale-down"):
        raise scope.unsupported(node, f"numeric effect ({head} ...)")
    if head == "not":
        if len(args) != 1:
            raise scope.err(node, "(not ...) takes one argument")
        return [EffectRule(params, condition, parse_atom(args[0], scope, effect=True), False)], []
    return [EffectRule(params, condition, parse_atom(node, scope, effect=True), True)], []
