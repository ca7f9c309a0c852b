"""A reason for every outcome: the one-line message of an episode that did not complete.

`explain` puts together, in this order, why the episode stopped (interrupt, rule
error, budget or wall-clock limit), what the knowledge base said (the task's
message, else the last failed goal's), which goals the simulation's ground truth
shows not achieved, and the last failed skill or planner call. It never returns
an empty string.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

MESSAGE_MAX = 600


def explain(status: str, ending: str, kb_message: str, missing: Iterable[str],
            last_failure: str, planner_reason: str, budget_s: float | None,
            goals: Iterable[Any] = ()) -> str:
    """The message of a non-COMPLETED episode (see the module docstring)."""
    parts: list[str] = []
    if ending:
        parts.append(ending)
    elif status == "TIMEOUT" and budget_s is not None:
        parts.append(f"sim-time budget of {budget_s:g} s spent")
    said = kb_message or next((g.message for g in reversed(list(goals))
                               if g.message and g.outcome in ("FAILED", "REJECTED")), "")
    if said:
        parts.append(said)
    missing = list(missing)
    if missing:
        parts.append("not achieved: " + ", ".join(missing))
    if planner_reason and (status == "UNSOLVABLE" or not said):
        parts.append(f"planner: {planner_reason}")
    if last_failure and not said:
        parts.append(f"last failure: {last_failure.strip()}")
    if not parts:
        parts.append(f"the episode ended {status} with no task goal to judge")
    text = "; ".join(" ".join(p.split()) for p in parts)
    return text if len(text) <= MESSAGE_MAX else text[: MESSAGE_MAX - 3] + "..."
