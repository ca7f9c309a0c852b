"""The one exception hierarchy of the project: `AgentError` and one type per layer.

Messages name the bad value and where it came from (file and line for `.clp`
and PDDL files, column for a task string). Library code raises these; only the
CLI turns them into exit codes.
"""

from __future__ import annotations


class AgentError(Exception):
    """Root of every error this project raises on purpose."""


class TaskSpecError(AgentError):
    """A referee-box task string is malformed or inconsistent (names the column)."""

    def __init__(self, message: str, column: int | None = None, spec: str | None = None) -> None:
        self.column = column
        self.spec = spec
        where = f" at column {column}" if column is not None else ""
        super().__init__(f"{message}{where}")


class ConfigError(AgentError):
    """A YAML catalogue, arena, strategy or fault profile is missing or malformed."""


class PlanningError(AgentError):
    """Misuse of the planning layer: a missing or malformed PDDL file, an unknown config."""


class RulesError(AgentError):
    """A `.clp` file does not load, a rule callback raised, or the CLIPS error state is set."""


class SimError(AgentError):
    """The simulation cannot be built or driven as asked."""


class SkillError(AgentError):
    """A skill was misused (unknown action, bad arguments); skill failures are results, not this."""
