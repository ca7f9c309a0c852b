"""Load `.clp` files into a fresh CLIPS environment and report problems as `file:line: message`.

With no FILES, checks every strategy of rules/strategies.yaml (core files, the
expansion, the strategy's files, in load order). With FILES, loads the core
templates and functions first (so rules may use the vocabulary), then each FILE
in order. Exit status 1 if any file fails to load.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from domains.errors import AgentError, RulesError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """FILES and --bare."""
    parser.add_argument("files", nargs="*", type=Path, metavar="FILES",
                        help=".clp files to check (default: every strategy's files)")
    parser.add_argument("--bare", action="store_true",
                        help="do not load the core templates and functions before FILES")


def check_files(files: list[Path], bare: bool = False) -> list[str]:
    """Problems found loading `files` (after the core vocabulary unless `bare`)."""
    from agent.kb.gateway import Gateway
    from agent.kb.strategies import CORE_FILES
    from domains.paths import rules_dir

    gw = Gateway()
    prefix = [] if bare else [rules_dir() / f for f in CORE_FILES[:2]]
    problems: list[str] = []
    try:
        gw.load(prefix)
    except RulesError as exc:
        return [str(exc)]
    for path in files:
        if path.resolve() in {p.resolve() for p in prefix}:
            continue
        try:
            gw.load([path])
        except RulesError as exc:
            problems.append(str(exc))
    return problems


def check_strategies() -> list[str]:
    """Problems found loading each strategy's full file list into its own environment."""
    from agent.kb.gateway import Gateway
    from agent.kb.strategies import load_strategies

    problems = []
    for name, strategy in load_strategies().items():
        try:
            Gateway().load(strategy.rule_files())
        except AgentError as exc:
            problems.append(f"strategy {name}: {exc}")
    return problems


def run(args: argparse.Namespace) -> int:
    """Print problems (or a summary) and return 1 if there were any."""
    problems = check_files(list(args.files), args.bare) if args.files else check_strategies()
    for problem in problems:
        print(problem, file=sys.stderr)
    if problems:
        return 1
    checked = f"{len(args.files)} file(s)" if args.files else "every strategy"
    print(f"check-rules: {checked} loaded without errors")
    return 0
