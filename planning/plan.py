"""IPC plan files: `(action a b c)` lines and a `; cost = N (general cost)` comment.

`GroundAction` is the one representation of a plan step in the project: the
planner's output, the validator's input and the knowledge base's plan-action facts.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from domains.errors import PlanningError

_COST = re.compile(r";\s*cost\s*=\s*(\d+)")


@dataclass(frozen=True)
class GroundAction:
    """One plan step: an action name and its arguments (PDDL object names, lower case)."""

    name: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return "(" + " ".join((self.name, *self.args)) + ")"

    @classmethod
    def parse(cls, text: str) -> GroundAction:
        """`(pick o1 s1 youbot gripper)` -> GroundAction('pick', ('o1', 's1', ...))."""
        inner = text.strip()
        if not (inner.startswith("(") and inner.endswith(")")):
            raise PlanningError(f"plan step {text!r} is not of the form (action arg ...)")
        parts = inner[1:-1].lower().split()
        if not parts:
            raise PlanningError(f"plan step {text!r} is empty")
        return cls(parts[0], tuple(parts[1:]))


@dataclass(frozen=True)
class ParsedPlan:
    """A plan file's steps and the cost it claims (None when the file has no cost line)."""

    actions: tuple[GroundAction, ...]
    reported_cost: int | None


def parse_plan_text(text: str, source: str = "<plan>") -> ParsedPlan:
    """Parse IPC plan text; a malformed line raises PlanningError naming `source:line`."""
    actions: list[GroundAction] = []
    cost: int | None = None
    for lineno, line in enumerate(text.splitlines(), start=1):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith(";"):
            match = _COST.match(stripped)
            if match:
                cost = int(match.group(1))
            continue
        try:
            actions.append(GroundAction.parse(stripped))
        except PlanningError as exc:
            raise PlanningError(f"{source}:{lineno}: {exc}") from None
    return ParsedPlan(tuple(actions), cost)


def parse_plan_file(path: Path) -> ParsedPlan:
    """Parse an IPC plan file."""
    return parse_plan_text(Path(path).read_text(encoding="utf-8"), str(path))


def format_plan(actions: tuple[GroundAction, ...] | list[GroundAction], cost: int | None) -> str:
    """Write a plan in IPC format (what Fast Downward writes)."""
    lines = [str(a) for a in actions]
    if cost is not None:
        lines.append(f"; cost = {cost} (general cost)")
    return "\n".join(lines) + "\n"
