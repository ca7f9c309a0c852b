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
into single slots, slot names the template has. Any other batch (or `plain=True`, the
tests' reference), and every batch into a watched gateway (its watch lines go through
the router), is asserted row by row with `Gateway.assert_fact`, as before, so its
errors read the same.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from typing import Any

import clips

from agent.kb.gateway import Gateway, _String

Row = tuple[str, Mapping[str, Any]]  # (template, slots as Gateway.assert_fact takes them)

_SYMBOL = re.compile(r"[A-Za-z][A-Za-z0-9_\-]*\Z")
_FLOAT = re.compile(r"-?[0-9]+\.[0-9]+\Z")
_INT_RANGE = range(-(2 ** 63), 2 ** 63)


def _atom(value: Any) -> str | None:
    """The CLIPS text of one single-field value, or None when it has no exact one."""
    kind = type(value)
    if kind is str or kind is clips.Symbol:
        return value if _SYMBOL.match(value) else None
    if kind is int:
        return str(value) if value in _INT_RANGE else None
    if kind is float:
        text = repr(value)
        return text if _FLOAT.match(text) else None
    if kind is _String:
        return None if '"' in value or "\\" in value else f'"{value}"'
    if value is None:
        return "nil"
    if kind is bool:
        return "TRUE" if value else "FALSE"
    return None


def _multislots(gw: Gateway, template: str, cache: dict[str, dict[str, bool]]
                ) -> dict[str, bool]:
    slots = cache.get(template)
    if slots is None:
        slots = {s.name: s.multifield for s in gw.template(template).slots}
        cache[template] = slots
    return slots


def fact_text(gw: Gateway, rows: Iterable[Row]) -> str | None:
    """All `rows` as one text `LoadFactsFromString` asserts exactly as `assert_fact` would,
    or None when any value lacks an exact text form."""
    cache: dict[str, dict[str, bool]] = {}
    parts: list[str] = []
    for template, slots in rows:
        if not _SYMBOL.match(template):
            return None
        multi = _multislots(gw, template, cache)
        parts.append(f"({template}")
        for key, value in slots.items():
            name = key.replace("_", "-")
            many = multi.get(name)
            if many is None:
                return None
            if type(value) is list or type(value) is tuple:
                if not many:
                    return None
                texts = [_atom(v) for v in value]
                if None in texts:
                    return None
                parts.append(f" ({name}{''.join(' ' + t for t in texts)})")  # type: ignore[operator]
            else:
                text = _atom(value)
                if text is None or many:
                    return None
                parts.append(f" ({name} {text})")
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
