"""Check `.clp` files without trusting them: read them first, then load them in a child.

`check(sets, time_limit_s)` takes load sets (a label, files loaded only as context,
the files under check) and returns problems as `file:line: message` lines:

1. In this process, each checked file is only *read* (`agent.kb.clp_source`): an
   unbalanced construct, a string that never ends, or a call of a forbidden
   function (`system`, `open`, `save`, `batch`, `load`, `eval`, ...) refuses the
   file; a refused file is never handed to CLIPS.
2. The rest is loaded by `python -m agent.kb.clp_check` in a child process with a
   wall-clock and CPU time limit, an address-space limit, no right to write files
   (`RLIMIT_FSIZE` 0) and a private temporary working folder. The child loads with
   the project's `Gateway`, so a rule, template or function defined twice across
   the set is reported with both places. A file whose loading does not finish in
   time (a `defglobal` that loops forever) is named in the problem.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import tempfile
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from agent.kb.clp_source import read_clp
from domains import interrupts
from domains.errors import RulesError

TIME_LIMIT_S = 20.0
MEMORY_LIMIT_B = 2 * 1024**3
_LOADING = "loading "
NO_FILE_YET = "check-rules (before the first file)"


@dataclass(frozen=True)
class LoadSet:
    """Files loaded into one fresh environment: `context` first (not reported on unless
    they fail), then `files`; `label` prefixes the problems (e.g. 'strategy rules-only')."""

    label: str = ""
    context: tuple[str, ...] = ()
    files: tuple[str, ...] = ()
    keep_going: bool = True  # after a file fails, still load the next ones
    refused: tuple[str, ...] = field(default=(), compare=False)


def _static(path: Path) -> list[str]:
    try:
        source = read_clp(path)
    except RulesError as exc:
        return [str(exc)]
    return source.problems + source.forbidden()


def check(sets: list[LoadSet], time_limit_s: float = TIME_LIMIT_S) -> list[str]:
    """Problems of every load set (empty: all files loaded)."""
    problems: list[str] = []
    to_load: list[LoadSet] = []
    for load_set in sets:
        label = f"{load_set.label}: " if load_set.label else ""
        refused, kept = [], []
        for name in (*load_set.context, *load_set.files):
            path = Path(name)
            found = [f"{path}: rule file not found"] if not path.is_file() else _static(path)
            if found:
                refused.append(name)
                problems += [label + p for p in found]
            else:
                kept.append(name)
        if refused and not load_set.keep_going:
            continue
        context = tuple(f for f in load_set.context if f in kept)
        files = tuple(f for f in load_set.files if f in kept)
        if len(context) < len(load_set.context):
            continue  # the vocabulary itself is broken: loading the rest says nothing new
        to_load.append(LoadSet(load_set.label, context, files, load_set.keep_going))
    if to_load:
        problems += _in_child(to_load, time_limit_s)
    return problems


def _limits(time_limit_s: float) -> None:
    import resource

    os.setsid()
    cpu = int(time_limit_s) + 2
    resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu + 1))
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT_B, MEMORY_LIMIT_B))
    resource.setrlimit(resource.RLIMIT_FSIZE, (0, 0))


def _in_child(sets: list[LoadSet], time_limit_s: float) -> list[str]:
    """Load the sets in the sandboxed child; problems name the files as the caller did."""
    given = {str(Path(f).resolve()): f for s in sets for f in (*s.context, *s.files)}
    absolute = [LoadSet(s.label, tuple(str(Path(f).resolve()) for f in s.context),
                        tuple(str(Path(f).resolve()) for f in s.files), s.keep_going)
                for s in sets]
    problems: list[str] = []
    while absolute:
        found, stuck = _run_child(absolute, time_limit_s)
        problems += found
        if stuck is None:
            break
        # Go on without the file that did not finish (the sets before it are done).
        index = next((k for k, s in enumerate(absolute) if stuck in (*s.context, *s.files)),
                     None)
        if index is None:  # stopped before it started a file (a tiny time limit)
            break
        rest = absolute[index]
        absolute = absolute[index + 1:]
        if stuck in rest.files and rest.keep_going:
            after = rest.files[rest.files.index(stuck) + 1:]
            if after:
                absolute.insert(0, LoadSet(rest.label, rest.context, after, True))
    for path, name in sorted(given.items(), key=lambda kv: -len(kv[0])):
        if path != name:
            problems = [p.replace(path, name) for p in problems]
    return problems


def _run_child(sets: list[LoadSet], time_limit_s: float) -> tuple[list[str], str | None]:
    """(problems, the file the child was stuck loading when stopped, or None)."""
    job = json.dumps([asdict(s) for s in sets])
    env = {**{k: v for k, v in os.environ.items() if k != "PYTHONSTARTUP"},
           "PYTHONDONTWRITEBYTECODE": "1"}  # no file may grow in the child (RLIMIT_FSIZE 0)
    with tempfile.TemporaryDirectory(prefix="youbot-check-rules-") as tmp:
        proc: subprocess.Popen[str] | None = None
        try:
            with interrupts.deferred():  # no signal inside fork/exec: `proc` must be known
                proc = subprocess.Popen(
                    [sys.executable, "-m", "agent.kb.clp_check"], stdin=subprocess.PIPE,
                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp,
                    env=env, preexec_fn=lambda: _limits(time_limit_s))
            out, err = proc.communicate(job, timeout=time_limit_s)
        except subprocess.TimeoutExpired:
            _kill(proc)
            out, err = proc.communicate()
            stuck = _last_loading(err)
            return [f"{stuck}: loading did not finish within {time_limit_s:g} s "
                    f"(a construct that runs forever?); stopped"], stuck
        except BaseException:
            if proc is not None:
                _kill(proc)
            raise
    if proc.returncode != 0:
        stuck = _last_loading(err)
        if proc.returncode in (-signal.SIGXCPU, -signal.SIGKILL):
            return [f"{stuck}: loading used more than {time_limit_s:g} s of CPU "
                    f"(a construct that runs forever?); stopped"], stuck
        tail = " ".join(err.strip().splitlines()[-1:])[:200]
        return [f"{stuck}: the checking process failed (exit {proc.returncode}): "
                f"{tail}"], stuck
    try:
        problems = json.loads(out)
    except json.JSONDecodeError:
        return [f"{_last_loading(err)}: the checking process printed no result"], None
    return [str(p) for p in problems], None


def _kill(proc: subprocess.Popen[str]) -> None:
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)


def _last_loading(err: str) -> str:
    names = [line[len(_LOADING):] for line in err.splitlines() if line.startswith(_LOADING)]
    return names[-1] if names else NO_FILE_YET


def _load_sets(sets: list[dict[str, Any]]) -> list[str]:
    """In the child: load each set into a fresh Gateway, collect the problems."""
    from agent.kb.gateway import Gateway

    problems: list[str] = []
    for raw in sets:
        label = f"{raw['label']}: " if raw["label"] else ""
        gw = Gateway()
        for index, name in enumerate([*raw["context"], *raw["files"]]):
            print(_LOADING + name, file=sys.stderr, flush=True)
            try:
                gw.load([name])
            except RulesError as exc:
                problems.append(label + str(exc))
                if index < len(raw["context"]) or not raw["keep_going"]:
                    break
    return problems


def main() -> int:
    """The child: a JSON list of load sets on stdin, a JSON list of problems on stdout."""
    sets = json.loads(sys.stdin.read())
    print(json.dumps(_load_sets(sets)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
