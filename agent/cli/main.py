"""The `youbot-agent` command line: a registry of subcommands, each in a module of its own.

A command module defines `add_arguments(parser)` and `run(args) -> int`. Only the
chosen command's module is imported, so `youbot-agent parse-task` does not pay
for PyBullet or unified-planning. The CLI is the only place that maps
`AgentError` to an exit code (1); argparse usage errors exit 2; SIGINT and SIGTERM
(`domains.interrupts`) exit 130 and 143. `-v` goes before or after the command.
Files are written only to the folders the user names (--out, ...) and to the cache
folder (`domains.paths.cache_dir`); matplotlib's font cache goes there too
(`MPLCONFIGDIR`, unless the user set it).
"""

from __future__ import annotations

import argparse
import importlib
import logging
import signal
import sys
from collections.abc import Sequence
from types import ModuleType

from agent.cli.args import verbose_parent
from domains import interrupts
from domains.errors import AgentError

# name -> (module, one-line help). Order is the order shown by --help.
COMMANDS: dict[str, tuple[str, str]] = {
    "run": ("agent.cli.run", "run one episode in PyBullet (default: a 3-object BTT, headless)"),
    "plan": ("agent.cli.plan", "plan a task string or a PDDL domain/problem with Fast Downward"),
    "parse-task": ("agent.cli.parse_task", "parse a referee-box task string and print it"),
    "check-rules": ("agent.cli.check_rules", "load .clp files into a fresh CLIPS, report errors"),
    "replay": ("agent.cli.replay", "reconstruct the beliefs at any step of a trace"),
    "trace-diff": ("agent.cli.trace_diff", "compare two traces up to named renames and additions"),
    "bench": ("agent.cli.bench", "benchmarks: planner, kb, sim, strategies"),
    "view": ("agent.cli.view", "a local web page for a run, a trace or a bench folder"),
}

EPILOG = """examples:
  youbot-agent run                                   # the default BTT episode, headless
  youbot-agent parse-task 'BNT<(S5,S,3)(S6,N,3)>' --json
  youbot-agent plan --task 'BTT<initialsituation(<S1,o1>);goalsituation(<S5,o1>)>'
  youbot-agent bench planner --quick
Run 'youbot-agent COMMAND --help' for a command's options."""


def _root_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="youbot-agent",
        description="A CLIPS + Fast Downward agent for a simulated KUKA youBot (RoboCup@Work).",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("-v", "--verbose", action="count", default=0,
                        help="more log output (-v info, -vv debug)")
    return parser



def main(argv: Sequence[str] | None = None) -> int:
    """Parse `argv`, run the chosen command, and return its exit code.

    Signals are held (recorded) until the command runs; one held since start-up
    (`agent.cli.entry`) is raised as the command starts, so the command records it
    (`run --out`: summary.json INTERRUPTED) and the exit code is 128 + signum."""
    argv = list(sys.argv[1:] if argv is None else argv)
    interrupts.install()
    # Find the command word without importing every command module.
    chosen = next((a for a in argv if not a.startswith("-")), None)
    with interrupts.shielded():  # a signal now is raised once the command can record it
        _matplotlib_cache()
        module, parser = _parser(chosen)
        try:
            args = parser.parse_args(argv)
        except SystemExit:  # --help or a usage error: a held signal still decides
            if interrupts.pending() is None:
                raise
            args = None
        if module is None or args is None:
            signum = interrupts.pending()
            if signum is not None:
                interrupts.consume()
                print(f"youbot-agent: interrupted by {signal.Signals(signum).name}",
                      file=sys.stderr)
                return 128 + signum
            parser.print_help()
            return 2
        verbose = args.verbose + getattr(args, "verbose_after", 0)
        level = {0: logging.WARNING, 1: logging.INFO}.get(verbose, logging.DEBUG)
        logging.basicConfig(level=level, format="%(levelname)s %(name)s: %(message)s")
    try:
        with interrupts.unshielded():  # raises a held signal first
            code = int(module.run(args) or 0)
            interrupts.raise_pending()  # a signal whose exception Python dropped
        return code
    except AgentError as exc:
        print(f"youbot-agent {chosen}: error: {exc}", file=sys.stderr)
        return 1
    except KeyboardInterrupt as exc:
        with interrupts.shielded():
            interrupts.consume()
            hook = getattr(module, "on_interrupt", None)
            code = hook(args, exc) if hook is not None else None
            if code is not None:  # the command had finished: its own exit code stands
                return int(code)
            print(f"youbot-agent {chosen}: {str(exc) or 'interrupted'}", file=sys.stderr)
        return getattr(exc, "exit_code", 130)


def _matplotlib_cache() -> None:
    """Keep matplotlib's font cache in our cache folder instead of ~/.cache/matplotlib."""
    import os

    from domains.paths import cache_dir

    folder = cache_dir()
    if folder is not None and "MPLCONFIGDIR" not in os.environ:
        os.environ["MPLCONFIGDIR"] = str(folder / "matplotlib")


def _parser(chosen: str | None) -> tuple[ModuleType | None, argparse.ArgumentParser]:
    """The chosen command's module (None if no known command) and the full parser."""
    module = importlib.import_module(COMMANDS[chosen][0]) if chosen in COMMANDS else None
    parser = _root_parser()
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name, (_module_name, help_text) in COMMANDS.items():
        if name == chosen and module is not None:
            cmd = sub.add_parser(
                name,
                parents=[verbose_parent()],
                help=help_text,
                description=(module.__doc__ or help_text).strip(),
                formatter_class=argparse.RawDescriptionHelpFormatter,
            )
            module.add_arguments(cmd)
        else:
            sub.add_parser(name, help=help_text)
    return module, parser
