"""Compare two episode traces event by event, up to named renames and named additions.

A refactor proves itself by the default episode's trace (DESIGN.md, convention 11):
the traces before and after are identical except for what the change names. This
module makes "except" precise. Both traces are read with `agent.trace.read_trace`;
every event loses its wall-clock keys (`wall*`) and its `seq` (an added event shifts
every later one). Then, on the OLD side:

- `renames` (old word -> new word) are applied to every key and string value, whole
  words only (a CLIPS name may contain `-`), e.g. `parent -> replans` for a slot;

and on BOTH sides:

- `fire` events of `ignore_rules` are dropped (rules the change added),
- `fire` events of `rules_by_name` keep their rule name but not the facts they
  matched (rules whose conditions changed, e.g. a `test` became a `not`),
- `(slot value)` of each `ignore_slots` entry ("template.slot") is cut from fact
  texts, and a fact change that then changes nothing is dropped: under
  `(watch facts)` a modify is `<== f-N (t ... (slot old) ...)` followed by
  `==> f-N (t ... (slot new) ...)`, which becomes a retract and an assert of the same
  text; both go. (A slot the change added, such as a `holds` kept by new rules.)
- a run of consecutive asserts of an `unordered` template is compared as a sorted list
  of texts, the fact ids staying where they are (facts asserted in an order that does
  not matter, e.g. `path-length` facts read from a cache in another order).

What remains must be equal, event for event; `diff_traces` reports the differences.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from agent.trace import read_trace

_FACT_KINDS = ("assert", "retract")


@dataclass(frozen=True)
class TraceRules:
    """What a comparison forgives: renames (old side), added rules, changed rules, added slots."""

    renames: Mapping[str, str] = field(default_factory=dict)
    ignore_rules: frozenset[str] = frozenset()
    rules_by_name: frozenset[str] = frozenset()
    ignore_slots: tuple[tuple[str, str], ...] = ()
    unordered: frozenset[str] = frozenset()

    @staticmethod
    def slot(spec: str) -> tuple[str, str]:
        """Parse "template.slot" (ValueError naming the spec if it has no dot)."""
        template, dot, slot = spec.rpartition(".")
        if not dot or not template or not slot:
            raise ValueError(f"slot {spec!r} is not of the form template.slot")
        return template, slot


@dataclass
class TraceDiff:
    """The outcome: events compared on each side, events dropped, and the differences."""

    compared: tuple[int, int]
    dropped: tuple[int, int]
    differences: list[tuple[int, dict[str, Any] | None, dict[str, Any] | None]]

    @property
    def identical(self) -> bool:
        return not self.differences


def _word_re(words: Iterable[str]) -> re.Pattern[str] | None:
    words = sorted(words, key=len, reverse=True)
    if not words:
        return None
    return re.compile(r"(?<![\w-])(" + "|".join(map(re.escape, words)) + r")(?![\w-])")


def _rename(value: Any, pattern: re.Pattern[str], renames: Mapping[str, str]) -> Any:
    if isinstance(value, str):
        return pattern.sub(lambda m: renames[m.group(1)], value)
    if isinstance(value, list):
        return [_rename(v, pattern, renames) for v in value]
    if isinstance(value, dict):
        return {_rename(k, pattern, renames): _rename(v, pattern, renames)
                for k, v in value.items()}
    return value


def _cut_slots(text: str, slots: Sequence[tuple[str, str]]) -> str:
    for template, slot in slots:
        if text.startswith(f"({template} "):
            text = re.sub(r"\s\(" + re.escape(slot) + r"(\s[^()]*)?\)", "", text)
    return text


def normalise(events: Iterable[dict[str, Any]], rules: TraceRules,
              old: bool = False) -> tuple[list[dict[str, Any]], int]:
    """The comparable events of one trace, and how many were dropped."""
    pattern = _word_re(rules.renames) if old else None
    out: list[dict[str, Any]] = []
    dropped = 0
    for raw in events:
        event = {k: v for k, v in raw.items() if k != "seq" and not k.startswith("wall")}
        if pattern is not None:
            event = _rename(event, pattern, rules.renames)
        kind = event.get("kind")
        if kind == "fire":
            rule = event.get("rule")
            if rule in rules.ignore_rules:
                dropped += 1
                continue
            if rule in rules.rules_by_name:
                event.pop("facts", None)
        elif kind in _FACT_KINDS and rules.ignore_slots:
            event["text"] = _cut_slots(str(event.get("text", "")), rules.ignore_slots)
            prev = out[-1] if out else None
            if (kind == "assert" and prev is not None and prev.get("kind") == "retract"
                    and prev.get("fact") == event.get("fact")
                    and prev.get("text") == event["text"]):
                out.pop()
                dropped += 2
                continue
        out.append(event)
    return _sort_runs(out, rules.unordered), dropped


def _template(event: dict[str, Any]) -> str | None:
    if event.get("kind") != "assert":
        return None
    match = re.match(r"\(([^\s()]+)", str(event.get("text", "")))
    return match.group(1) if match else None


def _sort_runs(events: list[dict[str, Any]], templates: frozenset[str]) -> list[dict[str, Any]]:
    """Sort the texts within each run of consecutive asserts of one of `templates`."""
    if not templates:
        return events
    out = list(events)
    start = 0
    while start < len(out):
        template = _template(out[start])
        end = start + 1
        if template in templates:
            while end < len(out) and _template(out[end]) == template:
                end += 1
            texts = sorted(e["text"] for e in out[start:end])
            out[start:end] = [dict(e, text=x) for e, x in zip(out[start:end], texts, strict=True)]
        start = end
    return out


def diff_traces(old: Path, new: Path, rules: TraceRules, limit: int = 20) -> TraceDiff:
    """Compare trace `old` with trace `new` under `rules`; at most `limit` differences."""
    a, dropped_a = normalise(read_trace(old), rules, old=True)
    b, dropped_b = normalise(read_trace(new), rules)
    differences: list[tuple[int, dict[str, Any] | None, dict[str, Any] | None]] = []
    for index in range(max(len(a), len(b))):
        x = a[index] if index < len(a) else None
        y = b[index] if index < len(b) else None
        if x != y:
            differences.append((index, x, y))
            if len(differences) >= limit:
                break
    return TraceDiff((len(a), len(b)), (dropped_a, dropped_b), differences)
