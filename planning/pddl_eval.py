"""Truth of PDDL conditions in a state, the bindings that satisfy them, and why one fails.

A state is `Facts`: predicate -> set of argument tuples (closed world: what is
absent is false). `=` compares objects; a type name used as a predicate is true
of the objects of that type (or a subtype). Quantifiers range over the typed
objects of the task (problem objects and domain constants). `bindings` finds
the bindings of free variables that satisfy a conjunction by joining its
positive atoms with the state before it falls back to enumerating objects, so
`exists` and derived-predicate bodies cost what their matches cost, not the
product of all object types.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

from planning.pddl_formula import (
    And,
    Atom,
    Formula,
    Imply,
    Not,
    Or,
    Param,
    Quantified,
    TypeSpec,
    conjuncts,
    format_params,
    free_vars,
)

Facts = dict[str, set[tuple[str, ...]]]
Binding = dict[str, str]


@dataclass
class Universe:
    """The task's objects and type hierarchy (what quantifiers range over)."""

    objects: dict[str, str]  # name -> type
    parents: dict[str, str]  # type -> parent type
    predicates: set[str]  # declared predicates (a type name that is one is no type test)
    _by_type: dict[TypeSpec, tuple[str, ...]] = field(default_factory=dict)

    def is_subtype(self, sub: str, sup: TypeSpec) -> bool:
        """True when type `sub` equals `sup` (one of them, for either) or descends from it."""
        if not isinstance(sup, str):
            return any(self.is_subtype(sub, s) for s in sup)
        seen = set()
        while sub not in seen:
            if sub == sup:
                return True
            seen.add(sub)
            sub = self.parents.get(sub, "object")
        return sup == "object"

    def is_a(self, obj: str, typ: TypeSpec) -> bool:
        """True when object `obj` exists and has type `typ`."""
        return obj in self.objects and self.is_subtype(self.objects[obj], typ)

    def of_type(self, typ: TypeSpec) -> tuple[str, ...]:
        """The objects of type `typ`, sorted."""
        if typ not in self._by_type:
            self._by_type[typ] = tuple(sorted(o for o in self.objects if self.is_a(o, typ)))
        return self._by_type[typ]


def ground(atom: Atom, binding: Binding) -> tuple[str, ...]:
    """The atom's arguments with variables replaced."""
    return tuple(binding.get(a, a) for a in atom.args)


def holds(f: Formula, facts: Facts, binding: Binding, uni: Universe) -> bool:
    """Is `f` true in `facts` under `binding`?"""
    if isinstance(f, Atom):
        args = ground(f, binding)
        if f.pred == "=":
            return args[0] == args[1]
        if f.pred not in uni.predicates:  # a type used as a predicate
            return uni.is_a(args[0], f.pred)
        return args in facts.get(f.pred, ())
    if isinstance(f, Not):
        return not holds(f.body, facts, binding, uni)
    if isinstance(f, And):
        return all(holds(p, facts, binding, uni) for p in f.parts)
    if isinstance(f, Or):
        return any(holds(p, facts, binding, uni) for p in f.parts)
    if isinstance(f, Imply):
        return not holds(f.cond, facts, binding, uni) or holds(f.then, facts, binding, uni)
    if f.kind == "exists":
        return next(bindings(conjuncts(f.body), binding, f.params, facts, uni), None) is not None
    return counterexample(f, facts, binding, uni) is None


def counterexample(f: Quantified, facts: Facts, binding: Binding, uni: Universe
                   ) -> Binding | None:
    """A binding of a `forall`'s variables under which its body is false, or None."""
    if isinstance(f.body, Imply):  # forall x: a -> b  ==  not exists x: a and not b
        parts = [*conjuncts(f.body.cond), Not(f.body.then)]
    else:
        parts = [Not(f.body)]
    return next(bindings(parts, binding, f.params, facts, uni), None)


def _joinable(f: Formula, uni: Universe) -> bool:
    return isinstance(f, Atom) and f.pred != "=" and f.pred in uni.predicates


def bindings(parts: list[Formula], binding: Binding, free: tuple[Param, ...] | list[Param],
             facts: Facts, uni: Universe) -> Iterator[Binding]:
    """Every extension of `binding` to the typed variables `free` under which all `parts` hold."""
    names = {v for v, _ in free}
    if names & binding.keys():  # a quantifier's variable shadows an outer one
        binding = {k: v for k, v in binding.items() if k not in names}
    rest: list[Formula] = []
    for p in parts:  # parts without open variables prune at once
        if names & free_vars(p):
            rest.append(p)
        elif not holds(p, facts, binding, uni):
            return
    if not free:
        yield binding
        return
    best, score = -1, None
    for index, p in enumerate(rest):  # join on the atom with most bound terms, fewest facts
        if not _joinable(p, uni):
            continue
        assert isinstance(p, Atom)
        bound = sum(1 for a in p.args if a not in names)
        key = (-bound, len(facts.get(p.pred, ())))
        if score is None or key < score:
            best, score = index, key
    if best >= 0:
        p = rest[best]
        assert isinstance(p, Atom)
        others = rest[:best] + rest[best + 1:]
        types = dict(free)
        for args in list(facts.get(p.pred, ())):
            new = dict(binding)
            ok = True
            for term, value in zip(p.args, args, strict=True):
                bound = new.get(term)
                if bound is not None:
                    ok = bound == value
                elif term in types:
                    ok = uni.is_a(value, types[term])
                    new[term] = value
                else:
                    ok = term == value
                if not ok:
                    break
            if ok:
                yield from bindings(others, new, [(v, t) for v, t in free if v not in new],
                                    facts, uni)
        return
    var, typ = free[0]
    for obj in uni.of_type(typ):
        yield from bindings(rest, {**binding, var: obj}, free[1:], facts, uni)


def render(f: Formula, binding: Binding) -> str:
    """`f` as PDDL text with the bound variables replaced."""
    if isinstance(f, Atom):
        return "(" + " ".join((f.pred, *ground(f, binding))) + ")"
    if isinstance(f, Not):
        return f"(not {render(f.body, binding)})"
    if isinstance(f, And | Or):
        word = "and" if isinstance(f, And) else "or"
        return f"({word} " + " ".join(render(p, binding) for p in f.parts) + ")"
    if isinstance(f, Imply):
        return f"(imply {render(f.cond, binding)} {render(f.then, binding)})"
    inner = {k: v for k, v in binding.items() if k not in {p for p, _ in f.params}}
    return f"({f.kind} ({format_params(f.params)}) {render(f.body, inner)})"


def explain(f: Formula, facts: Facts, binding: Binding, uni: Universe) -> str:
    """The smallest false part of `f` (which must be false), as ground PDDL text."""
    if isinstance(f, And):
        for p in f.parts:
            if not holds(p, facts, binding, uni):
                return explain(p, facts, binding, uni)
    if isinstance(f, Imply) and holds(f.cond, facts, binding, uni):
        return explain(f.then, facts, binding, uni)
    if isinstance(f, Quantified) and f.kind == "forall":
        bad = counterexample(f, facts, binding, uni)
        if bad is not None:
            where = ", ".join(f"{v}={bad[v]}" for v, _ in f.params)
            return f"{explain(f.body, facts, bad, uni)} (forall fails for {where})"
    return render(f, binding)
