"""Strategies by name, from `rules/strategies.yaml`: expansion, rule files, parameters.

A strategy = how goals are expanded (`planner`: Fast Downward on the beliefs;
`rules`: rules choose the next action) + the `.clp` files that decide what a
failure or a mismatch means. Adding a strategy is adding a `.clp` file under
`rules/strategies/` and an entry in the YAML; nothing in Python changes.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from domains.errors import ConfigError
from domains.paths import rules_dir
from domains.yaml_files import load_yaml, user_file

# The salience register, the fact vocabulary and the shared functions: what any rule file
# needs loaded before it (paths relative to rules/).
VOCABULARY_FILES: tuple[str, ...] = (
    "core/saliences.clp",
    "core/templates.clp",
    "core/functions.clp",
)

# Loaded first, in this order, for every strategy (paths relative to rules/).
CORE_FILES: tuple[str, ...] = (
    *VOCABULARY_FILES,
    "core/experience.clp",
    "core/trace.clp",
    "core/monitor.clp",
    "core/task.clp",
    "core/goals.clp",
    "core/navigation.clp",
    "core/search.clp",
    "core/plan-execution.clp",
)

# expansion -> the files that implement it (before the strategy's own files).
EXPANSIONS: dict[str, tuple[str, ...]] = {
    "planner": ("core/expand-planner.clp",),
    "rules": (),  # the strategy's files expand (e.g. strategies/rules-only.clp)
}


@dataclass(frozen=True)
class Strategy:
    """One named strategy."""

    name: str
    expansion: str
    files: tuple[str, ...]
    params: dict[str, Any] = field(default_factory=dict)
    description: str = ""
    root: Path | None = None  # the folder the strategy's files are relative to

    def rule_files(self) -> list[Path]:
        """Every `.clp` file to load, in order: core, expansion, the strategy's own."""
        core = rules_dir()
        own = self.root or core
        return [*(core / f for f in (*CORE_FILES, *EXPANSIONS[self.expansion])),
                *(own / f for f in self.files)]


def strategies_file() -> Path:
    """The strategy registry: `$YOUBOT_AGENT_DATA/strategies.yaml` if there, else the
    shipped `rules/strategies.yaml`."""
    return user_file("strategies.yaml", rules_dir() / "strategies.yaml")


def load_strategies(path: str | Path | None = None) -> dict[str, Strategy]:
    """Parse the registry; `ConfigError` naming the file and the entry if malformed."""
    path = Path(path) if path is not None else strategies_file()
    data = load_yaml(path, "strategies")
    if not isinstance(data, dict) or not data:
        raise ConfigError(f"{path}: expected a mapping name -> strategy")
    root = path.parent
    out: dict[str, Strategy] = {}
    for name, entry in data.items():
        where = f"{path}: strategy {name!r}"
        if not isinstance(entry, dict):
            raise ConfigError(f"{where}: expected a mapping with expansion, files, params")
        expansion = entry.get("expansion")
        if expansion not in EXPANSIONS:
            raise ConfigError(f"{where}: expansion {expansion!r} is not one of "
                              f"{', '.join(EXPANSIONS)}")
        files = entry.get("files", [])
        if not isinstance(files, list) or not all(isinstance(f, str) for f in files):
            raise ConfigError(f"{where}: files must be a list of paths relative to {root}")
        missing = [f for f in files if not (root / f).is_file()]
        if missing:
            raise ConfigError(f"{where}: rule file(s) not found: {', '.join(missing)}")
        params = entry.get("params", {}) or {}
        if not isinstance(params, dict):
            raise ConfigError(f"{where}: params must be a mapping")
        for key, value in params.items():
            if not isinstance(value, int | float | str) or isinstance(value, bool):
                raise ConfigError(f"{where}: param {key!r} must be a number or a word, "
                                  f"got {value!r}")
        out[str(name)] = Strategy(str(name), expansion, tuple(files), dict(params),
                                  str(entry.get("description", "")), root)
    return out


_REGISTRIES: dict[tuple[str, int, int], dict[str, Strategy]] = {}


def get_strategy(name: str, path: str | Path | None = None) -> Strategy:
    """The strategy called `name`; `ConfigError` listing the known ones otherwise. The
    registry is parsed once per version of its file (path, modification time, size)."""
    path = Path(path) if path is not None else strategies_file()
    try:
        stat = path.stat()
        key: tuple[str, int, int] | None = (str(path.resolve()), stat.st_mtime_ns,
                                            stat.st_size)
    except OSError:
        key = None  # load_strategies says what is wrong with it
    known = _REGISTRIES.get(key) if key is not None else None
    if known is None:
        known = load_strategies(path)
        if key is not None:
            _REGISTRIES.clear()
            _REGISTRIES[key] = known
    if name not in known:
        raise ConfigError(f"unknown strategy {name!r}; known strategies: "
                          f"{', '.join(sorted(known))}")
    return known[name]
