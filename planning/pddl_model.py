"""A small exact reader for STRIPS PDDL with typing, negative preconditions and action costs.

It reads the fragment the atwork domains and IPC-style STRIPS benchmarks with
action costs use: `:types` (with parents), `:constants`, `:predicates`,
`:functions`, actions whose precondition is a conjunction of atoms, negated
atoms and `(= ?a ?b)` (or their negation), whose effect is a conjunction of
add/delete atoms and at most one `(increase (total-cost) X)` where X is a
non-negative integer or a function term given in `:init`. Problems: typed
`:objects`, `:init` atoms and `(= (f a b) N)`, a conjunctive `:goal`, and the
metric.

Every node keeps the line it came from, so a malformed file is reported as
`PlanningError("file:line: what")`. Anything outside the fragment raises
`UnsupportedPDDL` (a `PlanningError`), which lets the validator hand such
files to unified-planning instead of guessing.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from domains.errors import PlanningError

Atom = tuple[str, ...]  # (predicate, arg, ...) lower-cased


class UnsupportedPDDL(PlanningError):
    """Valid PDDL that uses a feature outside the fragment this reader handles."""


@dataclass
class Node:
    """An S-expression node: a token (str) or a list, with the source line."""

    value: str | list[Node]
    line: int

    @property
    def is_list(self) -> bool:
        return isinstance(self.value, list)

    def items(self) -> list[Node]:
        assert isinstance(self.value, list)
        return self.value

    def token(self) -> str:
        assert isinstance(self.value, str)
        return self.value


_TOKEN = re.compile(r"\(|\)|[^\s()]+")


def read_sexpr(text: str, source: str) -> Node:
    """Parse one top-level S-expression; errors name `source:line`."""
    stack: list[list[Node]] = [[]]
    opened: list[int] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        line = line.split(";", 1)[0]
        for match in _TOKEN.finditer(line):
            tok = match.group(0)
            if tok == "(":
                stack.append([])
                opened.append(lineno)
            elif tok == ")":
                if len(stack) == 1:
                    raise PlanningError(f"{source}:{lineno}: unbalanced ')'")
                items = stack.pop()
                stack[-1].append(Node(items, opened.pop()))
            else:
                stack[-1].append(Node(tok.lower(), lineno))
    if len(stack) > 1:
        raise PlanningError(f"{source}:{opened[-1]}: '(' opened here is never closed")
    top = stack[0]
    if len(top) != 1 or not top[0].is_list:
        raise PlanningError(f"{source}:1: expected exactly one (define ...) form")
    return top[0]


@dataclass(frozen=True)
class Literal:
    """An atom or its negation; `pred == "="` is equality of two terms."""

    atom: Atom
    positive: bool = True


@dataclass
class Action:
    """An action schema: typed parameters, literal precondition, add/delete effects, cost term."""

    name: str
    params: list[tuple[str, str]]  # (?var, type)
    pre: list[Literal]
    add: list[Atom]
    delete: list[Atom]
    cost: int | Atom | None  # constant, function term over params, or None (no increase)
    line: int


@dataclass
class Domain:
    """A parsed domain file."""

    name: str
    types: dict[str, str]  # type -> parent
    constants: dict[str, str]
    predicates: dict[str, int]  # name -> arity
    functions: dict[str, int]
    actions: dict[str, Action]
    source: str

    def is_subtype(self, sub: str, sup: str) -> bool:
        """True when `sub` equals `sup` or descends from it."""
        seen = set()
        while sub not in seen:
            if sub == sup:
                return True
            seen.add(sub)
            sub = self.types.get(sub, "object")
        return sup == "object"


@dataclass
class Problem:
    """A parsed problem file."""

    name: str
    domain_name: str
    objects: dict[str, str]  # name -> type
    init: set[Atom]
    fluents: dict[Atom, int]
    goal: list[Literal]
    metric: bool  # (:metric minimize (total-cost)) present
    source: str
    init_cost: int = 0
    extra: dict[str, str] = field(default_factory=dict)


def _err(source: str, node: Node, msg: str) -> PlanningError:
    return PlanningError(f"{source}:{node.line}: {msg}")


def _typed_list(nodes: list[Node], source: str) -> list[tuple[str, str]]:
    """`a b - t c - u d` -> [(a,t),(b,t),(c,u),(d,object)]."""
    out: list[tuple[str, str]] = []
    pending: list[str] = []
    i = 0
    while i < len(nodes):
        node = nodes[i]
        if node.is_list:
            raise UnsupportedPDDL(f"{source}:{node.line}: unsupported type expression (either?)")
        tok = node.token()
        if tok == "-":
            if i + 1 >= len(nodes) or nodes[i + 1].is_list:
                raise _err(source, node, "expected a type name after '-'")
            out.extend((name, nodes[i + 1].token()) for name in pending)
            pending = []
            i += 2
            continue
        pending.append(tok)
        i += 1
    out.extend((name, "object") for name in pending)
    return out


def _atom(node: Node, source: str) -> Atom:
    if not node.is_list or not node.items():
        raise _err(source, node, "expected an atom like (pred arg ...)")
    parts = node.items()
    if any(p.is_list for p in parts):
        raise UnsupportedPDDL(f"{source}:{node.line}: nested term in atom")
    return tuple(p.token() for p in parts)


def _conjunction(node: Node, source: str) -> list[Node]:
    if node.is_list and node.items() and not node.items()[0].is_list \
            and node.items()[0].token() == "and":
        return node.items()[1:]
    if node.is_list and not node.items():
        return []
    return [node]


def _literal(node: Node, source: str) -> Literal:
    if not node.is_list or not node.items() or node.items()[0].is_list:
        raise _err(source, node, "expected a literal")
    head = node.items()[0].token()
    if head == "not":
        if len(node.items()) != 2:
            raise _err(source, node, "(not ...) takes one argument")
        inner = _literal(node.items()[1], source)
        if not inner.positive:
            raise UnsupportedPDDL(f"{source}:{node.line}: double negation")
        return Literal(inner.atom, False)
    if head in {"or", "imply", "forall", "exists", "when", "and"}:
        raise UnsupportedPDDL(f"{source}:{node.line}: '{head}' is outside the STRIPS fragment")
    return Literal(_atom(node, source))


def _sections(root: Node, source: str, kind: str) -> tuple[str, dict[str, list[Node]], list[Node]]:
    items = root.items()
    if len(items) < 2 or items[0].is_list or items[0].token() != "define":
        raise _err(source, root, "expected (define ...)")
    head = items[1]
    if not head.is_list or len(head.items()) != 2 or head.items()[0].token() != kind:
        raise _err(source, head, f"expected ({kind} NAME)")
    sections: dict[str, list[Node]] = {}
    actions: list[Node] = []
    for sec in items[2:]:
        if not sec.is_list or not sec.items() or sec.items()[0].is_list:
            raise _err(source, sec, "expected a (:section ...)")
        key = sec.items()[0].token()
        if key == ":action":
            actions.append(sec)
        elif key == ":derived" or key == ":durative-action":
            raise UnsupportedPDDL(f"{source}:{sec.line}: {key} is outside the STRIPS fragment")
        else:
            sections[key] = sec.items()[1:]
    return head.items()[1].token(), sections, actions


def _cost_effect(node: Node, source: str) -> int | Atom:
    parts = node.items()
    if len(parts) != 3 or not parts[1].is_list or _atom(parts[1], source) != ("total-cost",):
        raise UnsupportedPDDL(f"{source}:{node.line}: only (increase (total-cost) X) is supported")
    amount = parts[2]
    if amount.is_list:
        return _atom(amount, source)
    try:
        value = int(amount.token())
    except ValueError:
        raise _err(source, amount, f"cost {amount.token()!r} is not an integer") from None
    if value < 0:
        raise _err(source, amount, f"negative cost {value}")
    return value


def _parse_action(node: Node, source: str) -> Action:
    parts = node.items()
    if len(parts) < 2 or parts[1].is_list:
        raise _err(source, node, "expected (:action NAME ...)")
    name = parts[1].token()
    fields: dict[str, Node] = {}
    i = 2
    while i < len(parts):
        key = parts[i]
        if key.is_list or not key.token().startswith(":") or i + 1 >= len(parts):
            raise _err(source, key, f"action {name}: expected :parameters/:precondition/:effect")
        fields[key.token()] = parts[i + 1]
        i += 2
    params_node = fields.get(":parameters", Node([], node.line))
    if not params_node.is_list:
        raise _err(source, params_node, f"action {name}: :parameters must be a list")
    params = _typed_list(params_node.items(), source)
    pre = [_literal(n, source) for n in _conjunction(fields.get(":precondition",
                                                               Node([], node.line)), source)]
    add: list[Atom] = []
    delete: list[Atom] = []
    cost: int | Atom | None = None
    for eff in _conjunction(fields.get(":effect", Node([], node.line)), source):
        if eff.is_list and eff.items() and not eff.items()[0].is_list \
                and eff.items()[0].token() == "increase":
            if cost is not None:
                raise UnsupportedPDDL(f"{source}:{eff.line}: two cost effects")
            cost = _cost_effect(eff, source)
            continue
        lit = _literal(eff, source)
        (add if lit.positive else delete).append(lit.atom)
    return Action(name, params, pre, add, delete, cost, node.line)


def parse_domain(text: str, source: str = "<domain>") -> Domain:
    """Parse domain text; `source` names the file in error messages."""
    root = read_sexpr(text, source)
    name, sections, action_nodes = _sections(root, source, "domain")
    types = {t: parent for t, parent in _typed_list(sections.get(":types", []), source)}
    constants = dict(_typed_list(sections.get(":constants", []), source))
    predicates: dict[str, int] = {}
    for p in sections.get(":predicates", []):
        atom = _atom(p, source) if p.is_list else None
        if atom is None:
            raise _err(source, p, "expected (pred ?x - type ...)")
        predicates[atom[0]] = len(_typed_list(p.items()[1:], source))
    functions: dict[str, int] = {}
    fnodes = sections.get(":functions", [])
    for f in fnodes:
        if f.is_list:
            functions[f.items()[0].token()] = len(_typed_list(f.items()[1:], source))
        elif f.token() not in {"-", "number"}:
            raise _err(source, f, "expected (function ?x - type ...)")
    actions: dict[str, Action] = {}
    for node in action_nodes:
        action = _parse_action(node, source)
        if action.name in actions:
            raise _err(source, node, f"action {action.name} defined twice")
        for lit in action.pre:
            _check_atom(lit.atom, predicates, action, source, node)
        for atom in action.add + action.delete:
            _check_atom(atom, predicates, action, source, node)
        actions[action.name] = action
    return Domain(name, types, constants, predicates, functions, actions, source)


def _check_atom(atom: Atom, predicates: dict[str, int], action: Action, source: str,
                node: Node) -> None:
    if atom[0] == "=":
        if len(atom) != 3:
            raise _err(source, node, f"action {action.name}: (= a b) takes two terms")
        return
    if atom[0] not in predicates:
        raise PlanningError(f"{source}:{node.line}: action {action.name} uses undeclared "
                            f"predicate {atom[0]!r}")
    if len(atom) - 1 != predicates[atom[0]]:
        raise PlanningError(f"{source}:{node.line}: action {action.name}: {atom[0]} takes "
                            f"{predicates[atom[0]]} arguments, got {len(atom) - 1}")


def parse_problem(text: str, source: str = "<problem>") -> Problem:
    """Parse problem text; `source` names the file in error messages."""
    root = read_sexpr(text, source)
    name, sections, _ = _sections(root, source, "problem")
    dom = sections.get(":domain")
    if not dom or dom[0].is_list:
        raise _err(source, root, "missing (:domain NAME)")
    objects = dict(_typed_list(sections.get(":objects", []), source))
    init: set[Atom] = set()
    fluents: dict[Atom, int] = {}
    init_cost = 0
    for node in sections.get(":init", []):
        if node.is_list and node.items() and not node.items()[0].is_list \
                and node.items()[0].token() == "=":
            parts = node.items()
            if len(parts) != 3 or not parts[1].is_list or parts[2].is_list:
                raise _err(source, node, "expected (= (function args) NUMBER)")
            try:
                value = int(parts[2].token())
            except ValueError:
                raise _err(source, parts[2], f"{parts[2].token()!r} is not an integer") from None
            term = _atom(parts[1], source)
            if term == ("total-cost",):
                init_cost = value
            else:
                fluents[term] = value
        else:
            init.add(_atom(node, source))
    goal_nodes = sections.get(":goal")
    if not goal_nodes:
        raise _err(source, root, "missing (:goal ...)")
    goal = [_literal(n, source) for n in _conjunction(goal_nodes[0], source)]
    metric = False
    if ":metric" in sections:
        m = sections[":metric"]
        if len(m) == 2 and not m[0].is_list and m[0].token() == "minimize" and m[1].is_list \
                and _atom(m[1], source) == ("total-cost",):
            metric = True
        else:
            raise UnsupportedPDDL(f"{source}:{root.line}: only (:metric minimize (total-cost))")
    return Problem(name, dom[0].token(), objects, init, fluents, goal, metric, source, init_cost)


def read_file(path: Path) -> str:
    """Read a PDDL file or raise PlanningError naming it."""
    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise PlanningError(f"cannot read PDDL file {path}: {exc.strerror}") from None


def load_domain(path: Path) -> Domain:
    """Parse a domain file."""
    return parse_domain(read_file(path), str(path))


def load_problem(path: Path) -> Problem:
    """Parse a problem file."""
    return parse_problem(read_file(path), str(path))
