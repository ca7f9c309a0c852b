"""Reconstruct the beliefs recorded in a trace at any step, and what changed around it.

Beliefs are the facts alive after an event: a dict fact id -> fact text, built from
the `assert` / `retract` events of `agent.trace`. A step is an event's `seq`.
CLIPS prints a modified fact with only its changed slots (`(goal ... (mode SELECTED) ...)`);
replay writes those slots into the fact's full text, so every belief reads in full.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"|[()]|[^\s()"]+')


def _top_level(body: str) -> list[str]:
    """The top-level items of a fact's body: `(slot value...)` groups (strings kept whole)
    and the `...` that CLIPS prints for unchanged slots of a modified fact."""
    items, depth, start = [], 0, None
    for match in _TOKEN.finditer(body):
        token = match.group(0)
        if token == "(":
            if depth == 0:
                start = match.start()
            depth += 1
        elif token == ")":
            depth -= 1
            if depth == 0 and start is not None:
                items.append(body[start:match.end()])
        elif depth == 0:
            items.append(token)
    return items


def _slot_name(group: str) -> str:
    match = re.match(r"\(([^\s()]+)", group)
    return match.group(1) if match else group


def _split(text: str) -> tuple[str, list[str]] | None:
    match = re.match(r"^\(([^\s()]+)\s(.*)\)$", text, re.S)
    return (match.group(1), _top_level(match.group(2))) if match else None


def merge_modified(full: str, modified: str) -> str:
    """`full` with the slots of a modify line (`(t ... (slot v) ...)`) written in; `modified`
    itself if it is not one, or if `full` is not the same template's full text."""
    new, old = _split(modified), _split(full)
    if new is None or old is None or new[0] != old[0] or "..." not in new[1] \
            or "..." in old[1]:
        return modified
    changed = {_slot_name(g): g for g in new[1] if g != "..."}
    merged = [changed.pop(_slot_name(g), g) for g in old[1]]
    return f"({new[0]} {' '.join(merged + list(changed.values()))})"


@dataclass
class Replay:
    """The beliefs after event `seq`, and the fact changes since the last `tick` event."""

    seq: int
    sim_time_s: float
    facts: dict[str, str] = field(default_factory=dict)
    changes: list[tuple[str, str, str]] = field(default_factory=list)  # (+/-, fact id, text)
    event: dict[str, Any] | None = None
    last_seq: int = -1  # the last event in the trace (to tell the user the range)
    _retracted: dict[str, str] = field(default_factory=dict, repr=False)  # fact id -> text

    def apply(self, event: dict[str, Any]) -> None:
        """Advance by one event (the live viewer feeds events one at a time)."""
        seq = int(event.get("seq", self.last_seq + 1))
        self.last_seq = seq
        self.seq = seq
        self.event = event
        self.sim_time_s = float(event.get("sim_time_s", self.sim_time_s))
        kind = event.get("kind")
        if kind == "tick":
            self.changes = []
        elif kind == "assert":
            text = event["text"]
            if event["fact"] in self._retracted:
                text = merge_modified(self._retracted.pop(event["fact"]), text)
            self.facts[event["fact"]] = text
            self.changes.append(("+", event["fact"], text))
        elif kind == "retract":
            text = self.facts.pop(event["fact"], event.get("text", ""))
            self._retracted = {event["fact"]: text}  # a modify re-asserts it next
            self.changes.append(("-", event["fact"], text))


def replay(events: Iterable[dict[str, Any]], step: int | None = None) -> Replay:
    """Apply fact changes up to and including event `step` (None: the whole trace)."""
    state = Replay(seq=-1, sim_time_s=0.0)
    for event in events:
        seq = int(event.get("seq", state.last_seq + 1))
        if step is not None and seq > step:
            state.last_seq = seq
            continue  # keep reading to report the trace's extent
        state.apply(event)
    return state


def fact_number(fact_id: str) -> int:
    """The number of a fact id (`f-12` -> 12), for index order."""
    digits = fact_id.rsplit("-", 1)[-1]
    return int(digits) if digits.isdigit() else 0


def format_replay(state: Replay) -> str:
    """Human-readable beliefs and changes, facts in index order."""
    lines = [f"step {state.seq} of {state.last_seq} (sim time {state.sim_time_s:.3f} s)"]
    if state.event is not None:
        lines.append(f"event: {state.event.get('kind')}")
    lines.append(f"beliefs ({len(state.facts)} facts):")
    for fact_id in sorted(state.facts, key=fact_number):
        lines.append(f"  {fact_id:>7} {state.facts[fact_id]}")
    lines.append(f"changed since the last tick ({len(state.changes)}):")
    for sign, fact_id, text in state.changes:
        lines.append(f"  {sign} {fact_id:>7} {text}")
    return "\n".join(lines)
