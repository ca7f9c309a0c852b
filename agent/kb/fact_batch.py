"""Many facts asserted in ONE crossing into CLIPS, with exactly the fact base one-by-one gives.

`Executive.start` asserts ~400 facts (the action model, the world, ~290 path lengths);
through `Gateway.assert_fact` each costs a clipspy fact builder and a conversion per
slot (5 ms a start). `assert_rows(gw, rows)` writes them as one fact text for
`LoadFactsFromString` instead (`Gateway.load_fact_text`: with the Python routers off,
which CLIPS would ask about every character; 2.8 ms a start with the text), which
asserts them in the given order (so fact indexes, default and
dynamic-default slots and the agenda are the same), but only when every value has a
text CLIPS reads back as exactly that value: symbols of letters, digits, `_` and
`-` starting with a letter, integers, floats whose `repr` is plain digits with one
point, strings without `"` or backslash, flat lists into multislots, single values
into single slots, slot names the template has, values of the slot's types and
allowed symbols (a value load-facts rejects would end the load there silently). Any
other batch (or `plain=True`, the tests' reference), and every batch into a watched
gateway (its watch lines go through the router), is asserted row by row with
`Gateway.assert_fact`, as before, so its errors read the same.
"""

from __future__ import annotations

import re
import weakref
from collections.abc import Iterable, Mapping
from typing import Any

import clips

from agent.kb.gateway import ClipsString, Gateway

Row = tuple[str, Mapping[str, Any]]  # (template, slots as Gateway.assert_fact takes them)

_SYMBOL = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")
_FLOAT = re.compile(r"-?[0-9]+\.[0-9]+\Z")
_INT_RANGE = range(-(2 ** 63), 2 ** 63)


def _atom(value: Any) -> tuple[str, str] | None:
    """The CLIPS text and type of one single-field value, or None without an exact text."""
    kind = type(value)
    if kind is str or kind is clips.Symbol:
        return (value, "SYMBOL") if _SYMBOL.match(value) else None
    if kind is int:
        return (str(value), "INTEGER") if value in _INT_RANGE else None
    if kind is float:
        text = repr(value)
        return (text, "FLOAT") if _FLOAT.match(text) else None
    if kind is ClipsString:
        return None if '"' in value or "\\" in value else (f'"{value}"', "STRING")
    if value is None:
        return ("nil", "SYMBOL")
    if kind is bool:
        return ("TRUE" if value else "FALSE", "SYMBOL")
    return None


class _Slot:
    """What a slot accepts, as far as a batch may rely on it: its types, and its allowed
    symbols (None: any). `plain`: a constraint this module does not check (a range, a
    cardinality, allowed values of other types), so rows naming it are not batched."""

    def __init__(self, slot: clips.TemplateSlot) -> None:
        self.many = bool(slot.multifield)
        self.types = frozenset(slot.types)
        allowed, bounds, cardinality = slot.allowed_values, slot.range, slot.cardinality
        self.allowed = None if allowed == "FALSE" else frozenset(map(str, allowed))
        self.plain = (bounds not in ("FALSE", ("-oo", "+oo"))
                      or cardinality not in ((), (0, "+oo"))
                      or (self.allowed is not None and self.types != {"SYMBOL"}))

    def accepts(self, atom: tuple[str, str]) -> bool:
        """Whether CLIPS stores `atom` here without a constraint error (conservative)."""
        text, kind = atom
        return kind in self.types and (self.allowed is None or text in self.allowed)


# gateway -> template -> its slots (a gateway's templates stay as loaded, like its
# `Gateway.template` wrappers)
_SLOTS: weakref.WeakKeyDictionary[Gateway, dict[str, dict[str, _Slot]]] = \
    weakref.WeakKeyDictionary()


def _slots(gw: Gateway, template: str) -> dict[str, _Slot]:
    known = _SLOTS.get(gw)
    if known is None:
        known = _SLOTS[gw] = {}
    slots = known.get(template)
    if slots is None:
        slots = known[template] = {s.name: _Slot(s) for s in gw.template(template).slots}
    return slots


def fact_text(gw: Gateway, rows: Iterable[Row]) -> str | None:
    """All `rows` as one text `LoadFactsFromString` asserts exactly as `assert_fact` would,
    or None when any value lacks an exact text form or might break a slot's constraints
    (load-facts would stop there without an error to see; `assert_fact` raises)."""
    parts: list[str] = []
    for template, values in rows:
        if not _SYMBOL.match(template):
            return None
        slots = _slots(gw, template)
        parts.append(f"({template}")
        for key, value in values.items():
            name = key.replace("_", "-")
            slot = slots.get(name)
            if slot is None or slot.plain:
                return None
            if type(value) is list or type(value) is tuple:
                if not slot.many:
                    return None
                atoms = [_atom(v) for v in value]
                if not all(a is not None and slot.accepts(a) for a in atoms):
                    return None
                parts.append(f" ({name}{''.join(' ' + a[0] for a in atoms)})")  # type: ignore[index]
            else:
                atom = _atom(value)
                if atom is None or slot.many or not slot.accepts(atom):
                    return None
                parts.append(f" ({name} {atom[0]})")
        parts.append(")\n")
    return "".join(parts)


def assert_rows(gw: Gateway, rows: Iterable[Row], *, plain: bool = False) -> None:
    """Assert `rows` in order: one `load_facts` when exact (module docstring), else one
    `Gateway.assert_fact` each (always with `plain`)."""
    rows = list(rows)
    text = None if plain or not rows else fact_text(gw, rows)
    if text is not None and gw.load_fact_text(text):
        return
    for template, slots in rows:
        gw.assert_fact(template, **slots)
