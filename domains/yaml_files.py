"""Reading the project's YAML files (arena, catalogue, strategies, faults, cost tables).

One place turns an unreadable or malformed file into a `ConfigError` that names
the file, the line and the column where the YAML parser stopped.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from domains.errors import ConfigError


def parse_yaml(text: str, path: str | Path) -> Any:
    """The data of YAML `text` read from `path`; ConfigError with file:line:column."""
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark is not None else str(path)
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError(f"{where}: not valid YAML: {problem}") from None


def load_yaml(path: str | Path, what: str = "file") -> Any:
    """The data of the YAML file at `path` (`what` names it in the error, e.g. 'arena')."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise ConfigError(f"cannot read {what} {path}: {exc.strerror}") from None
    return parse_yaml(text, path)
