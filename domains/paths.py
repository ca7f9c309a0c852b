"""Locations of the data folders (`rules/`, `domains/`), resolved from the installed packages.

Never from the working directory: `youbot-agent` must work from anywhere.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path


def _package_dir(name: str) -> Path:
    return Path(str(resources.files(name)))


def rules_dir() -> Path:
    """The `rules/` folder: `core/` and `strategies/` `.clp` files and `strategies.yaml`."""
    return _package_dir("rules")


def domains_dir() -> Path:
    """The `domains/` folder: one sub-folder per world model (PDDL, arena and object YAML)."""
    return _package_dir("domains")


def domain_dir(name: str = "atwork") -> Path:
    """One world model's folder, e.g. `domains/atwork`."""
    return domains_dir() / name


def cache_dir() -> Path | None:
    """The user cache folder (`$YOUBOT_AGENT_CACHE_DIR`, else `$XDG_CACHE_HOME/youbot-agent`,
    else `~/.cache/youbot-agent`); None when `YOUBOT_AGENT_NO_CACHE` is set."""
    if os.environ.get("YOUBOT_AGENT_NO_CACHE"):
        return None
    if os.environ.get("YOUBOT_AGENT_CACHE_DIR"):
        return Path(os.environ["YOUBOT_AGENT_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "youbot-agent"
