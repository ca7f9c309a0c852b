"""SIGINT and SIGTERM at many moments after `youbot-agent` is spawned, for real.

`run` gets each signal at delays from 0 to 1.5 s after the spawn (Python starting,
imports, argument parsing, world building, planning, the first skills), and at a few
delays after its handlers exist (the same moments on a slow, loaded machine): whenever
the CLI's handlers were in place when the signal was sent (`/proc/PID/status`,
SigCgt: Python itself never catches SIGTERM), the run must exit 130 / 143 with no
traceback and leave summary.json INTERRUPTED (or, had the episode already ended,
its own COMPLETED summary and exit 0). Before that, Python is still starting (the
interpreter, `site`): the signal takes Python's default action and nothing of ours
has run, so nothing may be written. The other commands get an early SIGINT too.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import pytest

from agent.replay import replay
from agent.trace import read_trace

pytestmark = pytest.mark.slow
TIMEOUT_S = 120.0
# (counted from, seconds): from the spawn, dense where start-up happens (the first 0.2 s)
# and sparser later; and from the moment the handlers exist, so the handled moments are
# reached however slowly a loaded machine starts Python.
MOMENTS = tuple(("spawn", d) for d in (0.0, 0.01, 0.02, 0.03, 0.045, 0.06, 0.08, 0.1, 0.13,
                                       0.17, 0.22, 0.3, 0.4, 0.55, 0.75, 1.0, 1.25, 1.5)) + \
    tuple(("handlers", d) for d in (0.0, 0.02, 0.1, 0.4))
TASK = "BTT<initialsituation(<S1,R20>);goalsituation(<S5,R20>)>"


def _script() -> Path:
    script = Path(sys.executable).with_name("youbot-agent")
    assert script.is_file(), f"the console script is not installed next to {sys.executable}"
    return script


def _handlers_installed(pid: int) -> bool:
    """True once the CLI handles SIGTERM (its handlers exist); Python alone never does."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    mask = next(line.split()[1] for line in status.splitlines() if line.startswith("SigCgt:"))
    return bool(int(mask, 16) & (1 << (signal.SIGTERM - 1)))


def _wait(procs: Sequence[subprocess.Popen[str]], since: str, delay_s: float) -> None:
    """Sleep `delay_s` after the spawn, or after every process's handlers exist."""
    deadline = time.monotonic() + TIMEOUT_S
    while since == "handlers" and not all(_handlers_installed(p.pid) or p.poll() is not None
                                          for p in procs):
        assert time.monotonic() < deadline, "the handlers never appeared"
        time.sleep(0.001)
    time.sleep(delay_s)


def _spawn(args: Sequence[str], cache: Path) -> subprocess.Popen[str]:
    env = {**os.environ, "YOUBOT_AGENT_CACHE_DIR": str(cache), "PYTHONUNBUFFERED": "1"}
    return subprocess.Popen([str(_script()), *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)


def _finish(proc: subprocess.Popen[str]) -> tuple[int, str, str]:
    try:
        stdout, stderr = proc.communicate(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        pytest.fail(f"{proc.args}: no exit within {TIMEOUT_S:g} s of the signal (hang)")
    return proc.returncode, stdout, stderr


def _check_run(out: Path, signum: int, ours: bool, rc: int, stderr: str) -> str:
    """Check one interrupted run; the phase it was in ('python', 'setup', 'episode', 'done')."""
    name = signal.Signals(signum).name
    if not ours and rc in (-signum, 1):
        # Python was still starting: its default action (killed by the signal; SIGINT
        # as Python's own KeyboardInterrupt in `site`). Nothing of ours ran.
        assert rc == -signum or (signum == signal.SIGINT and "KeyboardInterrupt" in stderr), \
            stderr
        assert not out.exists(), f"{out} was written before the handlers existed"
        return "python"
    assert "Traceback" not in stderr, f"{name}: {stderr}"
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    if rc == 0:  # the episode had ended before the signal arrived: its outcome stands
        assert summary["status"] == "COMPLETED", summary
        return "done"
    assert rc == 128 + signum, f"{name}: rc {rc}: {stderr}"
    assert summary["status"] == "INTERRUPTED", summary
    assert name in summary["message"]
    trace = out / "trace.jsonl"
    if trace.is_file():
        assert replay(read_trace(trace)).last_seq >= 0
    return "setup" if summary["actions"] == 0 else "episode"


def test_run_survives_signals_at_any_moment(tmp_path: Path) -> None:
    phases: dict[str, int] = {}
    for k, (since, delay) in enumerate(MOMENTS):
        # Both signals at once, each to its own run (halves the wall time).
        runs = []
        for signum in (signal.SIGINT, signal.SIGTERM):
            out = tmp_path / f"{k}-{signum}" / "out"
            proc = _spawn(["run", "--mode", "kinematic", "--quiet", "--task", TASK,
                           "--out", str(out)], tmp_path / "cache")
            runs.append((signum, out, proc))
        _wait([proc for _s, _o, proc in runs], since, delay)
        sent = []
        for signum, out, proc in runs:
            ours = _handlers_installed(proc.pid)
            os.kill(proc.pid, signum)
            sent.append((signum, out, proc, ours))
        for signum, out, proc, ours in sent:
            rc, _stdout, stderr = _finish(proc)
            phase = _check_run(out, signum, ours, rc, stderr)
            phases[phase] = phases.get(phase, 0) + 1
    # How many trials fall in Python's own start-up depends on the machine's load (~0.05 s
    # when quiet: 14 of 44); those counted from the handlers are always handled.
    assert phases.get("setup", 0) + phases.get("episode", 0) >= 8, phases


@pytest.mark.parametrize("command", [
    ["plan", "--task", TASK],
    ["replay", "TRACE"],
    ["view", "TRACE", "--port", "0"],
    ["bench", "strategies", "--task", TASK, "--strategies", "rules-only", "--faults", "none",
     "--seeds", "1", "--workers", "1", "--mode", "kinematic", "--no-plots", "--quiet",
     "--out", "OUT"],
    ["check-rules"],
    ["parse-task", TASK],
], ids=lambda c: "-".join(c[:2]))
def test_other_commands_take_an_early_sigint_without_a_traceback(
        tmp_path: Path, command: list[str]) -> None:
    trace = tmp_path / "trace.jsonl"
    trace.write_text('{"seq":0,"kind":"tick","t":0.0,"step":0}\n', encoding="utf-8")
    args = [str(trace) if a == "TRACE" else str(tmp_path / "bench") if a == "OUT" else a
            for a in command]
    for since, delay in (("spawn", 0.0), ("spawn", 0.03), ("handlers", 0.0),
                         ("handlers", 0.05), ("handlers", 0.3)):
        proc = _spawn(args, tmp_path / "cache")
        _wait([proc], since, delay)
        ours = _handlers_installed(proc.pid)
        os.kill(proc.pid, signal.SIGINT)
        rc, _stdout, stderr = _finish(proc)
        if not ours and rc in (-signal.SIGINT, 1):
            assert since == "spawn", stderr
            assert rc == -signal.SIGINT or "KeyboardInterrupt" in stderr, stderr
            continue  # Python was still starting (see the run test)
        assert "Traceback" not in stderr, stderr
        assert rc in (0, 130), f"rc {rc}: {stderr}"  # 0: it had finished (or view's end)
