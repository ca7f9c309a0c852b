"""The console script's entry point: the signal handlers come before every other import.

`youbot-agent` (pyproject.toml's console script) and `python -m agent` start here.
Python needs ~20-50 ms to start itself (the interpreter, then `site`) before this
module runs; a signal in that time gets Python's default action (the process ends
by the signal: the shell reports 130 / 143, and nothing is written, because no code
of ours has run and the --out folder does not exist yet). From the first line of
`main()` on:

- SIGINT and SIGTERM are held (recorded, not raised) while the command line is
  imported and its arguments parsed: no traceback from a half-done import;
- a held signal is honoured as soon as the command knows where to record it
  (`agent.cli.main`): `run --out` writes summary.json INTERRUPTED, and every command
  exits 130 (SIGINT) or 143 (SIGTERM) without a traceback;
- once the command has returned, its outcome stands: a later signal (while printing
  or while Python shuts down) changes neither its files nor its exit code.
"""

from __future__ import annotations

from domains import interrupts


def main() -> int:
    """Hold signals, then run the command line; its exit code."""
    interrupts.install(hold=True)
    from agent.cli.main import main as cli_main

    try:
        return cli_main()
    finally:
        interrupts.settle()  # the outcome stands, through Python's shutdown too
