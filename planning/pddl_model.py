"""The one PDDL reader of the project: domain and problem files as data.

It reads what Fast Downward's translator reads: `:types` (with parents),
`:constants`, `:predicates` (`either` argument types), `:functions`, actions
with ADL conditions (`and or not imply forall exists`, `=`, type names as
unary predicates) and effects (`forall`, `when`, add/delete) plus at most one
`(increase (total-cost) X)`, X a non-negative integer or a function term;
`:derived` predicates (stratified, see `planning.axioms`). Problems: typed
`:objects`, `:init` atoms (`(not ...)` allowed) and `(= (f a b) N)`, any
condition as `:goal`, `(:metric minimize (total-cost))`. The conditions and
effects are `planning.pddl_formula` data.

The validator, the problem generator's domain checks and the knowledge base's
action model (`strips_literals`) all use this one parse. Errors name
`file:line`; valid PDDL beyond this fragment (numeric fluents, durative
actions, ...) raises `UnsupportedPDDL` naming the construct.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from domains.errors import PlanningError
from domains.files import read_capped
from planning.axioms import Axiom, stratify
from planning.pddl_formula import (
    And,
    Atom,
    EffectRule,
    Formula,
    Not,
    Param,
    Scope,
    UnsupportedPDDL,
    conjuncts,
    parse_atom,
    parse_effect,
    parse_formula,
    typed_list,
)
from planning.pddl_sexpr import Node, read_sexpr

MAX_PDDL_BYTES = 64 * 1024 * 1024  # a PDDL file larger than this is not read
REQUIREMENTS = frozenset({
    ":strips", ":typing", ":negative-preconditions", ":disjunctive-preconditions",
    ":equality", ":existential-preconditions", ":universal-preconditions",
    ":quantified-preconditions", ":conditional-effects", ":fluents", ":numeric-fluents",
    ":object-fluents", ":adl", ":durative-actions", ":duration-inequalities",
    ":continuous-effects", ":derived-predicates", ":timed-initial-literals",
    ":preferences", ":constraints", ":action-costs"})

__all__ = [
    "Action",
    "Domain",
    "Problem",
    "UnsupportedPDDL",
    "load_domain",
    "load_problem",
    "parse_domain",
    "parse_problem",
    "read_file",
    "shared_domain",
]

Cost = int | Atom | None  # constant, function term over params, or None (no increase)


@dataclass
class Action:
    """An action schema: typed parameters, precondition, flattened effects, cost term."""

    name: str
    params: list[Param]
    pre: Formula
    effects: list[EffectRule]
    cost: Cost
    line: int

    def strips_literals(self, source: str = "") -> tuple[list[tuple[Atom, bool]],
                                                          list[tuple[Atom, bool]]]:
        """(precondition, effect) as (atom, positive) lists, deletes before adds; an
        action beyond STRIPS (disjunction, quantifier, conditional effect) raises."""
        pre: list[tuple[Atom, bool]] = []
        for part in conjuncts(self.pre):
            if isinstance(part, Not) and isinstance(part.body, Atom):
                pre.append((part.body, False))
            elif isinstance(part, Atom):
                pre.append((part, True))
            else:
                raise UnsupportedPDDL(f"{source}:{self.line}: action {self.name}: precondition "
                                      f"{part} is not a literal (only conjunctions of literals)")
        eff: list[tuple[Atom, bool]] = []
        for rule in self.effects:
            if rule.params or rule.condition != And(()):
                raise UnsupportedPDDL(f"{source}:{self.line}: action {self.name}: conditional "
                                      "or universal effects are not supported here")
            eff.append((rule.atom, rule.positive))
        eff.sort(key=lambda item: item[1])
        return pre, eff


@dataclass
class Domain:
    """A parsed domain file."""

    name: str
    types: dict[str, str]  # type -> parent
    constants: dict[str, str]
    predicates: dict[str, int]  # name -> arity ("=" excluded)
    functions: dict[str, int]
    actions: dict[str, Action]
    source: str
    axioms: list[Axiom] = field(default_factory=list)
    strata: list[list[Axiom]] = field(default_factory=list)
    predicate_types: dict[str, tuple] = field(default_factory=dict)  # name -> arg types
    lines: dict[str, int] = field(default_factory=dict)  # predicate/type -> declaring line

    @property
    def derived(self) -> set[str]:
        """Names of the derived predicates."""
        return {a.pred for a in self.axioms}


@dataclass
class Problem:
    """A parsed problem file."""

    name: str
    domain_name: str
    objects: dict[str, str]  # name -> type
    init: set[tuple[str, ...]]  # (pred, arg, ...)
    fluents: dict[tuple[str, ...], int]
    goal: Formula
    metric: bool  # (:metric minimize (total-cost)) present
    source: str
    init_cost: int = 0


def _err(source: str, node: Node, msg: str) -> PlanningError:
    return PlanningError(f"{source}:{node.line}: {msg}")


def _sections(root: Node, source: str, kind: str) -> tuple[str, dict[str, Node], list[Node]]:
    items = root.items()
    if len(items) < 2 or items[0].is_list or items[0].token() != "define":
        raise _err(source, root, "expected (define ...)")
    head = items[1]
    if not head.is_list or len(head.items()) != 2 or head.head() != kind \
            or head.items()[1].is_list:
        raise _err(source, head, f"expected ({kind} NAME)")
    sections: dict[str, Node] = {}
    entries: list[Node] = []
    for sec in items[2:]:
        key = sec.head()
        if key is None or not key.startswith(":"):
            raise _err(source, sec, f"expected a (:section ...), got {sec.text()[:60]}")
        if key in (":action", ":derived"):
            entries.append(sec)
        elif key in (":durative-action", ":process", ":event", ":constraints"):
            raise UnsupportedPDDL(f"{source}:{sec.line}: {key} is not supported "
                                  "(Fast Downward reads classical PDDL only)")
        elif key in sections:
            raise _err(source, sec, f"two {key} sections")
        else:
            sections[key] = sec
    return head.items()[1].token(), sections, entries


def _body(sections: dict[str, Node], key: str) -> list[Node]:
    return sections[key].items()[1:] if key in sections else []


def _cost(node: Node, scope: Scope, params: list[Param]) -> int | Atom:
    parts = node.items()
    if len(parts) != 3 or not parts[1].is_list or parts[1].text() != "(total-cost)":
        raise scope.unsupported(node, f"only (increase (total-cost) X) is supported, got "
                                f"{node.text()}")
    amount = parts[2]
    if amount.is_list:
        if amount.head() is None or any(p.is_list for p in amount.items()):
            raise scope.unsupported(amount, f"cost expression {amount.text()} (only a number "
                                    "or a function term)")
        term = Atom(amount.items()[0].token(), tuple(p.token() for p in amount.items()[1:]),
                    amount.line)
        for a in term.args:
            if a.startswith("?") and a not in {v for v, _ in params}:
                raise scope.err(amount, f"variable {a} is not a parameter")
        return term
    tok = amount.token()
    if tok.startswith("-"):
        raise scope.err(amount, f"negative cost {tok}")
    if not tok.isdigit():
        if tok.replace(".", "", 1).isdigit():
            raise scope.unsupported(amount, f"fractional cost {tok}")
        raise scope.err(amount, f"cost {tok!r} is not an integer")
    return int(tok)


def _parse_action(node: Node, scope: Scope) -> Action:
    parts = node.items()
    if len(parts) < 2 or parts[1].is_list:
        raise scope.err(node, "expected (:action NAME ...)")
    name = parts[1].token()
    fields: dict[str, Node] = {}
    i = 2
    while i < len(parts):
        key = parts[i]
        if key.is_list or key.token() not in (":parameters", ":precondition", ":effect") \
                or i + 1 >= len(parts):
            raise scope.err(key, f"action {name}: expected :parameters/:precondition/:effect, "
                            f"got {key.text()[:40]}")
        fields[key.token()] = parts[i + 1]
        i += 2
    params_node = fields.get(":parameters", Node([], node.line))
    if not params_node.is_list:
        raise scope.err(params_node, f"action {name}: :parameters must be a list")
    params = typed_list(params_node.items(), scope.source, variables=True)
    inner = scope.with_vars(params)
    pre = parse_formula(fields.get(":precondition", Node([], node.line)), inner)
    effects, cost_nodes = parse_effect(fields.get(":effect", Node([], node.line)), inner)
    if len(cost_nodes) > 1:
        raise scope.unsupported(cost_nodes[1], f"action {name}: two cost effects")
    cost = _cost(cost_nodes[0], inner, params) if cost_nodes else None
    return Action(name, params, pre, effects, cost, node.line)


def _check_requirements(nodes: list[Node], source: str) -> None:
    """Every requirement flag is one PDDL defines (3.1), at its line if not."""
    for node in nodes:
        flag = node.text()
        if node.is_list or flag not in REQUIREMENTS:
            raise _err(source, node, f"unknown requirement {flag[:60]!r} (not one of "
                                     f"PDDL 3.1's)")


def parse_domain(text: str, source: str = "<domain>") -> Domain:
    """Parse domain text; `source` names the file in error messages."""
    root = read_sexpr(text, source)
    name, sections, entries = _sections(root, source, "domain")
    for key in sections:
        if key not in (":requirements", ":types", ":constants", ":predicates", ":functions"):
            raise _err(source, sections[key], f"unknown domain section {key}")
    _check_requirements(_body(sections, ":requirements"), source)
    lines: dict[str, int] = {}
    types: dict[str, str] = {}
    for node_type in typed_list(_body(sections, ":types"), source):
        t, parent = node_type
        if t == "number":
            raise _err(source, sections[":types"], "type 'number' is reserved")
        types[t] = parent if isinstance(parent, str) else "object"
    constants = {c: str(t) for c, t in typed_list(_body(sections, ":constants"), source)}
    predicates: dict[str, int] = {}
    predicate_types: dict[str, tuple] = {}
    for p in _body(sections, ":predicates"):
        if p.head() is None:
            raise _err(source, p, f"expected (pred ?x - type ...), got {p.text()}")
        args = typed_list(p.items()[1:], source, variables=True, either=True)
        predicates[p.head() or ""] = len(args)
        predicate_types[p.head() or ""] = tuple(t for _, t in args)
        lines[p.head() or ""] = p.line
    functions: dict[str, int] = {}
    fnodes = _body(sections, ":functions")
    for f in fnodes:
        if f.is_list:
            if f.head() is None:
                raise _err(source, f, f"expected (function ?x - type ...), got {f.text()}")
            functions[f.head() or ""] = len(typed_list(f.items()[1:], source))
        elif f.token() not in {"-", "number"}:
            raise _err(source, f, f"expected (function ?x - type ...), got {f.text()}")
    type_names = set(types) | {"object"} | {t for t in types.values()}
    scope = Scope(source, {**predicates, "=": 2}, type_names,
                  set(constants) if constants else set())
    derived_nodes = [e for e in entries if e.head() == ":derived"]
    derived = frozenset(n.items()[1].head() or "" for n in derived_nodes
                        if len(n.items()) == 3 and n.items()[1].is_list)
    scope.derived = derived
    axioms: list[Axiom] = []
    for node in derived_nodes:
        items = node.items()
        if len(items) != 3 or not items[1].is_list or items[1].head() is None:
            raise _err(source, node, "expected (:derived (pred ?x - t ...) CONDITION)")
        head = items[1].head() or ""
        if head not in predicates:
            raise _err(source, node, f"derived predicate {head!r} is not declared "
                       "in :predicates")
        params = tuple(typed_list(items[1].items()[1:], source, variables=True))
        if len(params) != predicates[head]:
            raise _err(source, node, f"{head} takes {predicates[head]} arguments, "
                       f"got {len(params)}")
        axioms.append(Axiom(head, params, parse_formula(items[2], scope.with_vars(params)),
                            node.line))
    actions: dict[str, Action] = {}
    for node in entries:
        if node.head() != ":action":
            continue
        action = _parse_action(node, scope)
        if action.name in actions:
            raise _err(source, node, f"action {action.name} defined twice")
        if action.cost is not None and not isinstance(action.cost, int) \
                and action.cost.pred not in functions:
            raise _err(source, node, f"action {action.name}: undeclared function "
                       f"{action.cost.pred!r}")
        actions[action.name] = action
    return Domain(name, types, constants, predicates, functions, actions, source, axioms,
                  stratify(axioms, source), predicate_types, lines)


def _number(node: Node, source: str) -> int:
    tok = node.text()
    if node.is_list or not tok.isdigit():
        if tok.replace(".", "", 1).isdigit():
            raise UnsupportedPDDL(f"{source}:{node.line}: fractional value {tok}")
        raise _err(source, node, f"{tok!r} is not an integer")
    return int(tok)


def parse_problem(text: str, source: str = "<problem>",
                  domain: Domain | None = None) -> Problem:
    """Parse problem text; `source` names the file in error messages. With `domain`,
    atoms and goal are checked against its predicates and the objects."""
    root = read_sexpr(text, source)
    name, sections, entries = _sections(root, source, "problem")
    if entries:
        raise _err(source, entries[0], f"{entries[0].head()} belongs in the domain file")
    dom = _body(sections, ":domain")
    if len(dom) != 1 or dom[0].is_list:
        raise _err(source, root, "missing (:domain NAME)")
    objects = {o: str(t) for o, t in typed_list(_body(sections, ":objects"), source)}
    if domain is not None:
        objects = {**domain.constants, **objects}
        scope = Scope(source, {**domain.predicates, "=": 2},
                      set(domain.types) | {"object", *domain.types.values()}, set(objects))
    else:
        scope = Scope(source, _Anything(), _AnyTypes(), None)
    init: set[tuple[str, ...]] = set()
    negative: set[tuple[str, ...]] = set()
    fluents: dict[tuple[str, ...], int] = {}
    init_cost = 0
    for node in _body(sections, ":init"):
        if node.head() == "=":
            parts = node.items()
            if len(parts) != 3 or not parts[1].is_list or parts[1].head() is None:
                raise _err(source, node, f"expected (= (function args) NUMBER), got "
                           f"{node.text()}")
            value = _number(parts[2], source)
            term = tuple(p.text() for p in parts[1].items())
            if term == ("total-cost",):
                init_cost = value
            elif term in fluents and fluents[term] != value:
                raise _err(source, node, f"conflicting values for {parts[1].text()}")
            else:
                fluents[term] = value
        elif node.head() == "not":
            if len(node.items()) != 2:
                raise _err(source, node, "(not ...) takes one atom")
            a = parse_atom(node.items()[1], scope)
            negative.add((a.pred, *a.args))
        else:
            a = parse_atom(node, scope)
            init.add((a.pred, *a.args))
    clash = init & negative
    if clash:
        raise _err(source, sections[":init"], f"({' '.join(sorted(clash)[0])}) is true and false")
    goal_nodes = _body(sections, ":goal")
    if len(goal_nodes) != 1:
        raise _err(source, sections.get(":goal", root), "expected (:goal CONDITION)")
    goal = parse_formula(goal_nodes[0], scope)
    metric = False
    if ":metric" in sections:
        m = sections[":metric"]
        if m.text() == "(:metric minimize (total-cost))":
            metric = True
        else:
            raise UnsupportedPDDL(f"{source}:{m.line}: metric {m.text()} (only "
                                  "(:metric minimize (total-cost)))")
    for key in sections:
        if key not in (":domain", ":requirements", ":objects", ":init", ":goal", ":metric"):
            raise _err(source, sections[key], f"unknown problem section {key}")
    return Problem(name, dom[0].token(), objects, init, fluents, goal, metric, source, init_cost)


class _Anything(dict):
    """Predicate table for a problem parsed without its domain: any name, arity as written."""

    def __contains__(self, key: object) -> bool:
        return True

    def __getitem__(self, key: str) -> int:
        raise KeyError(key)


class _AnyTypes(set):
    """No type names known (a problem parsed without its domain)."""


def read_file(path: Path) -> str:
    """Read a PDDL file or raise PlanningError naming it (missing, unreadable, not UTF-8)."""
    try:
        data = read_capped(path, MAX_PDDL_BYTES)
    except OSError as exc:
        raise PlanningError(f"cannot read PDDL file {path}: {exc.strerror}") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise PlanningError(f"{path}:{line}: not UTF-8 text (byte {data[exc.start]:#04x} at "
                            f"offset {exc.start})") from None


def load_domain(path: Path) -> Domain:
    """Parse a domain file."""
    return parse_domain(read_file(path), str(path))


_SHARED: dict[tuple[str, str], Domain] = {}
SHARED_KEPT = 32  # parsed domains kept per process, by path and content


def shared_domain(path: Path) -> Domain:
    """`load_domain(path)`, parsed once per path and content for every caller in this
    process (the knowledge base's action model, the validator): the same object, not
    to be changed. An edited file is parsed again."""
    text = read_file(path)
    key = (str(path), text)
    domain = _SHARED.get(key)
    if domain is None:
        domain = parse_domain(text, str(path))
        if len(_SHARED) >= SHARED_KEPT:
            _SHARED.pop(next(iter(_SHARED)))
        _SHARED[key] = domain
    return domain


def load_problem(path: Path, domain: Domain | None = None) -> Problem:
    """Parse a problem file (checked against `domain` when given)."""
    return parse_problem(read_file(path), str(path), domain)
