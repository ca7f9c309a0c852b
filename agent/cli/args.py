"""Argument types and checks shared by the subcommands: numbers in range, names that exist.

The number and path types are `argparse` types (a bad value is a usage error, exit
2, naming the option and the value; an empty path is refused: it would mean '.').
Seconds are capped at `MAX_SECONDS`. `check_names` runs right after parsing, before
any work, and raises `ConfigError` (exit 1) for an unknown strategy, fault profile or
planner configuration, listing the known ones.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

from domains.errors import ConfigError

QUOTE_MAX = 80
MAX_SECONDS = 1e6  # budgets and time limits: about 11.6 days (larger overflows timers)


def _quoted(text: str) -> str:
    return repr(text if len(text) <= QUOTE_MAX else text[: QUOTE_MAX - 3] + "...")


def verbose_parent() -> argparse.ArgumentParser:
    """`-v` after a command word too (counts add to those given before it)."""
    parent = argparse.ArgumentParser(add_help=False)
    parent.add_argument("-v", "--verbose", action="count", default=argparse.SUPPRESS,
                        dest="verbose_after", help="more log output (-v info, -vv debug)")
    return parent


def seed(text: str) -> int:
    """An integer >= 0."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {_quoted(text)}") \
            from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be >= 0, got {value}")
    return value


def step(text: str) -> int:
    """An event number: an integer >= 0."""
    return seed(text)


def positive_int(text: str) -> int:
    """An integer >= 1."""
    value = seed(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be >= 1, got {value}")
    return value


def port(text: str) -> int:
    """A TCP port, 1..65535."""
    return _port(text, 1)


def any_port(text: str) -> int:
    """A TCP port to listen on, 0..65535 (0: a free one)."""
    return _port(text, 0)


def _port(text: str, low: int) -> int:
    value = seed(text)
    if not low <= value <= 65535:
        raise argparse.ArgumentTypeError(f"must be a port {low}..65535, got {value}")
    return value


def seconds(text: str) -> float:
    """A finite number of seconds > 0, at most `MAX_SECONDS`."""
    value = _positive(text, "a number of seconds")
    if value > MAX_SECONDS:
        raise argparse.ArgumentTypeError(f"must be at most {MAX_SECONDS:,.0f} s, got "
                                         f"{_quoted(text)}")
    return value


def path(text: str) -> Path:
    """A file or folder path; the empty string is refused (it would mean '.')."""
    if not text.strip():
        raise argparse.ArgumentTypeError(f"expected a path, got {_quoted(text)}")
    return Path(text)


def ratio(text: str) -> float:
    """A finite number > 0 that is not a time (e.g. sim seconds per wall second)."""
    return _positive(text, "a number")


def _positive(text: str, what: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected {what}, got {_quoted(text)}") from None
    if not math.isfinite(value) or value <= 0:
        raise argparse.ArgumentTypeError(f"must be a finite number > 0, got {_quoted(text)}")
    return value


def check_names(strategy: str | None = None, faults: str | None = None,
                planner_config: str | None = None) -> None:
    """ConfigError (exit 1) naming the unknown value and the known ones."""
    if strategy is not None:
        from agent.kb.strategies import load_strategies

        known = load_strategies()
        if strategy not in known:
            raise ConfigError(f"--strategy {_quoted(strategy)}: unknown; known: "
                              f"{', '.join(sorted(known))}")
    if faults is not None:
        from sim.faults import profile_names

        names = profile_names()
        if faults not in names:
            raise ConfigError(f"--faults {_quoted(faults)}: unknown fault profile; known: "
                              f"{', '.join(names)}")
    if planner_config is not None:
        from domains.errors import AgentError
        from planning.configs import get_config

        try:
            get_config(planner_config)
        except AgentError as exc:
            raise ConfigError(f"--planner-config: {exc}") from None


def check_display() -> None:
    """ConfigError when --gui is asked for on a machine without a display."""
    if sys.platform.startswith("linux") and not (os.environ.get("DISPLAY")
                                                 or os.environ.get("WAYLAND_DISPLAY")):
        raise ConfigError("--gui needs a display (DISPLAY is not set); run without --gui "
                          "for a headless episode")
