"""Task files: one referee-box string per line, `#` comments and blank lines ignored.

The shipped files live in `domains/atwork/tasks/` (`default.txt`: the built-in default
task on its first spec line; `reference.txt`: every example of the task-spec
reference; `formats.txt`: every format variant). `task_file_path("reference")` resolves
a shipped name, anything else is taken as a path.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from domains.errors import ConfigError
from domains.files import MAX_BYTES, read_capped
from domains.paths import domain_dir

DEFAULT_TASKS = "default"


@dataclass(frozen=True)
class TaskLine:
    """One spec line of a task file: where it came from (None: the command line)."""

    path: Path | None
    line: int
    spec: str


def tasks_dir() -> Path:
    """The folder of shipped task files."""
    return domain_dir() / "tasks"


def task_file_path(name_or_path: str | Path) -> Path:
    """A shipped task file by name (`reference`) or any path."""
    path = Path(name_or_path)
    if path.exists() or path.suffix:
        return path
    return tasks_dir() / f"{name_or_path}.txt"


def read_task_file(name_or_path: str | Path) -> list[TaskLine]:
    """The spec lines of a task file, with their 1-based line numbers."""
    path = task_file_path(name_or_path)
    try:
        text = read_capped(path, MAX_BYTES).decode("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        why = (exc.strerror if isinstance(exc, OSError) else
               f"not UTF-8 text (byte {exc.start})")
        shipped = ", ".join(sorted(p.stem for p in tasks_dir().glob("*.txt")))
        raise ConfigError(f"cannot read task file {path}: {why}; shipped task files: "
                          f"{shipped}") from None
    out = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if line and not line.startswith("#"):
            out.append(TaskLine(path, number, line))
    return out


def default_task_spec() -> str:
    """The built-in default task: the first spec line of `tasks/default.txt`."""
    lines = read_task_file(DEFAULT_TASKS)
    if not lines:
        raise ConfigError(f"{task_file_path(DEFAULT_TASKS)}: no task line")
    return lines[0].spec


def task_lines(spec: str) -> list[TaskLine]:
    """What a `SPEC` argument names: `default` (the built-in task), `@FILE` (every line of
    a task file, shipped name or path), or else one literal task string."""
    if spec.startswith("@"):
        lines = read_task_file(spec[1:])
        if not lines:
            raise ConfigError(f"{task_file_path(spec[1:])}: no task line")
        return lines
    literal = default_task_spec() if spec == "default" else spec
    return [TaskLine(path=None, line=0, spec=literal)]


def first_task_spec(spec: str) -> str:
    """The one task string a `SPEC` argument names (a task file: its first line)."""
    return task_lines(spec)[0].spec
