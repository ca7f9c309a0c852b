"""The planner child for user PDDL: translate, then become the search, in ONE limited process.

`python -m planning.fd_child DOMAIN PROBLEM SAS DOWNWARD [SEARCH ARGS...]` runs Fast
Downward's translator (its own modules, output to this process's stdout = the
planner log), then `execv`s the `downward` binary with the SAS file as stdin.
Without DOWNWARD it only translates (a portfolio translates once for all its
searches, planning.portfolio).
The CPU-time and address-space limits `planning.fd` sets on this process before
it starts therefore cover the translator and the search together, and a
wall-clock kill of the process group stops either. Exit codes are the driver's:
20 translator out of memory, 30 translator critical error, 31 input error.
Imports nothing of the project, so the child starts in about 0.1 s.
"""

from __future__ import annotations

import copy
import os
import sys

_DEFAULTS: list[object] = []  # the translator's options for two placeholder files, parsed once


def _set_options(domain: str, problem: str, sas_file: str) -> None:
    """`options.set_options([domain, problem, "--sas-file", sas_file])` without building
    the translator's argparse parser for every call (0.7 ms): the defaults parsed once,
    copied, with the three paths set (a path argparse could read as an option is
    parsed as before)."""
    from fast_downward.translate import options

    if any(p.startswith("-") for p in (domain, problem, sas_file)):
        options.set_options([domain, problem, "--sas-file", sas_file])
        return
    if not _DEFAULTS:
        _DEFAULTS.append(options.parse_args(["DOMAIN", "PROBLEM"]))
    parsed = copy.copy(_DEFAULTS[0])
    parsed.domain, parsed.problem, parsed.sas_file = domain, problem, sas_file
    options.options = parsed


def translate(domain: str, problem: str, sas_file: str) -> int:
    """Run the translator here, printing its log; the driver's exit code (0 on success)."""
    try:
        from fast_downward.translate import main as tmain
        from fast_downward.translate import normalize, pddl_parser
        _set_options(domain, problem, sas_file)
        task = pddl_parser.open(domain_filename=domain, problem_filename=problem)
        normalize.normalize(task)
        sas_task = tmain.pddl_to_sas(task)
        with open(sas_file, "w") as handle:
            sas_task.output(handle)
        return 0
    except SystemExit as exc:  # the translator exits on some input errors
        return exc.code if isinstance(exc.code, int) else 31
    except MemoryError:
        return 20
    except Exception as exc:  # a parse error or a translator bug: a code, not a crash
        from fast_downward.translate import pddl_parser as parser
        print(f"translator raised {type(exc).__name__}: {exc}")
        return 31 if isinstance(exc, parser.ParseError) else 30


def main(argv: list[str]) -> int:
    """Translate, then exec the search; returns only when translation failed or when
    no search was given."""
    if len(argv) < 3:
        print("usage: python -m planning.fd_child DOMAIN PROBLEM SAS [DOWNWARD [ARGS...]]")
        return 36
    domain, problem, sas, *rest = argv
    code = translate(domain, problem, sas)
    sys.stdout.flush()
    if code or not rest:
        return code
    downward, *search = rest
    fd = os.open(sas, os.O_RDONLY)
    os.dup2(fd, 0)
    os.close(fd)
    os.execv(downward, [downward, *search])
    return 35  # not reached


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
