"""Check `.clp` files without running them: structure, forbidden calls, then a sandboxed load.

With no FILES, checks every strategy of the strategy registry (core files, the
expansion, the strategy's files, in load order, one environment each). With FILES,
loads the core salience register, templates and functions first (so rules may use
them), then each FILE in order into one environment.

Each file is first only read: an unbalanced construct (reported at the line where
it starts), a string that never ends, or a call of a function that runs programs,
touches files or builds code (system, open, fprintout, save, bsave, batch, load,
eval, build, funcall, remove, ...) refuses it before anything runs. The others are
loaded in a child process with a time limit (--time-limit), a memory limit and no
right to write files; a rule, template or function defined twice across the
loaded set is reported with both places (a strategy rule named like a core rule
would otherwise silently replace it). Exit status 1 if any file has a problem.

examples:
  youbot-agent check-rules                          # every shipped strategy
  youbot-agent check-rules my-recovery.clp          # core vocabulary + my file
  youbot-agent check-rules --bare standalone.clp --time-limit 5
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from agent.cli import args as types


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """FILES, --bare and --time-limit."""
    parser.add_argument("files", nargs="*", type=types.path, metavar="FILES",
                        help=".clp files to check (default: every strategy's files)")
    parser.add_argument("--bare", action="store_true",
                        help="do not load the core saliences, templates and functions before FILES")
    parser.add_argument("--time-limit", type=types.seconds, default=20.0, metavar="S",
                        help="seconds the loading may take in the child (default 20)")


def check_files(files: list[Path], bare: bool = False,
                time_limit_s: float = 20.0) -> list[str]:
    """Problems found loading `files` (after the core vocabulary unless `bare`)."""
    from agent.kb.clp_check import LoadSet, check
    from agent.kb.strategies import VOCABULARY_FILES
    from domains.paths import rules_dir

    prefix = [] if bare else [rules_dir() / f for f in VOCABULARY_FILES]
    resolved = {p.resolve() for p in prefix}
    own = [str(p) for p in files if p.resolve() not in resolved]
    clashes = [] if bare else _core_clashes([Path(p) for p in own])
    return clashes + check([LoadSet("", tuple(map(str, prefix)), tuple(own))], time_limit_s)


def _core_clashes(files: list[Path]) -> list[str]:
    """Constructs of `files` named like one of any core rule file (read, not loaded): a
    strategy rule named like a core rule would replace it when the strategy loads."""
    from agent.kb.clp_source import ConstructIndex, read_clp
    from agent.kb.strategies import CORE_FILES, EXPANSIONS
    from domains.errors import RulesError
    from domains.paths import rules_dir

    core = ConstructIndex()
    names = dict.fromkeys([*CORE_FILES, *(f for fs in EXPANSIONS.values() for f in fs)])
    for name in names:
        core.add(read_clp(rules_dir() / name))
    problems = []
    for path in files:
        try:
            problems += core.clashes(read_clp(path))
        except RulesError:
            continue  # reported by the check itself
    return problems


def check_strategies(time_limit_s: float = 20.0) -> list[str]:
    """Problems found loading each strategy's full file list into its own environment."""
    from agent.kb.clp_check import LoadSet, check
    from agent.kb.strategies import load_strategies

    sets = [LoadSet(f"strategy {name}", (), tuple(map(str, strategy.rule_files())),
                    keep_going=False)
            for name, strategy in load_strategies().items()]
    return check(sets, time_limit_s)


def run(args: argparse.Namespace) -> int:
    """Print problems (or a summary) and return 1 if there were any."""
    problems = (check_files(list(args.files), args.bare, args.time_limit) if args.files
                else check_strategies(args.time_limit))
    for problem in dict.fromkeys(problems):
        print(problem, file=sys.stderr)
    if problems:
        return 1
    checked = f"{len(args.files)} file(s)" if args.files else "every strategy"
    print(f"check-rules: {checked} loaded without errors")
    return 0
