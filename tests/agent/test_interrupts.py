"""SIGINT / SIGTERM / SIGKILL sent for real to `youbot-agent run` at several moments.

Each test starts the CLI in a child process (kinematic mode, the default BTT), waits
for a moment (during setup, while Fast Downward runs, after the first skill), sends
the signal with `os.kill`, and checks the exit code (130 / 143), summary.json
(INTERRUPTED with what was achieved, or RUNNING after SIGKILL) and that `replay`
reads the trace prefix. Also: a second run on a locked --out refuses in one line.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

from agent.replay import replay
from agent.trace import read_trace

pytestmark = pytest.mark.slow
TIMEOUT_S = 120.0


def _start(out: Path, *extra: str) -> subprocess.Popen[str]:
    cmd = [sys.executable, "-m", "agent", "run", "--mode", "kinematic", "--quiet",
           "--out", str(out), *extra]
    # A fresh cache folder: with a cached first plan there would be no planner to interrupt.
    env = {**os.environ, "PYTHONUNBUFFERED": "1",
           "YOUBOT_AGENT_CACHE_DIR": str(out.parent / "cache")}
    return subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=env)


def _children(pid: int) -> list[int]:
    kids = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
            kids.append(int(entry.name))
    return kids


def _wait_for(proc: subprocess.Popen[str], ready: Callable[[], bool], what: str) -> None:
    deadline = time.monotonic() + TIMEOUT_S
    while not ready():
        if proc.poll() is not None:
            pytest.fail(f"the run ended (rc {proc.returncode}) before {what}: "
                        f"{proc.stderr.read() if proc.stderr else ''}")
        if time.monotonic() > deadline:
            proc.kill()
            pytest.fail(f"timed out waiting for {what}")
        time.sleep(0.005)


def _trace_has(out: Path, kind: str) -> Callable[[], bool]:
    def ready() -> bool:
        path = out / "trace.jsonl"
        return path.is_file() and f'"kind":"{kind}"' in path.read_text(encoding="utf-8")
    return ready


def _finish(proc: subprocess.Popen[str]) -> tuple[int, str, str]:
    try:
        stdout, stderr = proc.communicate(timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        proc.kill()
        pytest.fail("the interrupted run did not exit (hang)")
    return proc.returncode, stdout, stderr


def _check_interrupted(out: Path, rc: int, stderr: str, signum: int) -> dict:
    assert rc == 128 + signum, stderr
    assert "Traceback" not in stderr, stderr
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["status"] == "INTERRUPTED"
    assert signal.Signals(signum).name in summary["message"]
    trace = out / "trace.jsonl"
    if trace.is_file():
        state = replay(read_trace(trace))
        assert state.last_seq >= 0
    return summary


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_signal_during_planning(tmp_path: Path, signum: int) -> None:
    out = tmp_path / "out"
    proc = _start(out)
    _wait_for(proc, lambda: bool(_children(proc.pid)), "the planner child process")
    planners = _children(proc.pid)
    os.kill(proc.pid, signum)
    rc, _stdout, stderr = _finish(proc)
    summary = _check_interrupted(out, rc, stderr, signum)
    assert summary["actions"] == 0  # nothing was executed yet: planning was cut short
    assert summary["goals_total"] == 3
    # The planner (in a session of its own, out of reach of a terminal's Ctrl-C) was
    # killed, not left running as an orphan.
    deadline = time.monotonic() + 10
    while (alive := [pid for pid in planners if _running(pid)]) and \
            time.monotonic() < deadline:
        time.sleep(0.05)
    assert not alive, f"planner processes left running: {alive}"


def _running(pid: int) -> bool:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return False
    return stat.rsplit(")", 1)[1].split()[0] not in ("Z", "X")


def test_sigterm_after_the_first_skill_keeps_what_was_done(tmp_path: Path) -> None:
    out = tmp_path / "out"
    proc = _start(out)
    _wait_for(proc, _trace_has(out, "skill-result"), "the first skill result")
    os.kill(proc.pid, signal.SIGTERM)
    rc, stdout, stderr = _finish(proc)
    summary = _check_interrupted(out, rc, stderr, signal.SIGTERM)
    assert summary["actions"] >= 1
    assert "INTERRUPTED" in stdout  # the summary is printed as well
    events = list(read_trace(out / "trace.jsonl"))
    assert events[-1]["kind"] == "episode-end" and events[-1]["status"] == "INTERRUPTED"


def _catches_sigterm(pid: int) -> Callable[[], bool]:
    """True once the process handles SIGTERM itself (the CLI installed its handlers):
    before that, Python is still starting and the default action applies."""
    def ready() -> bool:
        try:
            status = Path(f"/proc/{pid}/status").read_text()
        except OSError:
            return False
        mask = next(line.split()[1] for line in status.splitlines()
                    if line.startswith("SigCgt:"))
        return bool(int(mask, 16) & (1 << (signal.SIGTERM - 1)))
    return ready


@pytest.mark.parametrize("delay_s", [0.0, 0.5])
def test_sigint_during_setup(tmp_path: Path, delay_s: float) -> None:
    out = tmp_path / "out"
    proc = _start(out)
    _wait_for(proc, _catches_sigterm(proc.pid), "the signal handlers")
    time.sleep(delay_s)
    os.kill(proc.pid, signal.SIGINT)
    rc, _stdout, stderr = _finish(proc)
    _check_interrupted(out, rc, stderr, signal.SIGINT)


def test_sigkill_leaves_a_running_summary_and_a_readable_trace(tmp_path: Path) -> None:
    out = tmp_path / "out"
    proc = _start(out)
    _wait_for(proc, _trace_has(out, "skill-request"), "the first skill request")
    os.kill(proc.pid, signal.SIGKILL)
    _finish(proc)
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["status"] == "RUNNING"
    assert replay(read_trace(out / "trace.jsonl")).last_seq > 0


def test_a_second_run_on_a_busy_folder_refuses(tmp_path: Path) -> None:
    out = tmp_path / "out"
    first = _start(out)
    _wait_for(first, lambda: (out / "summary.json").is_file(), "the RUNNING summary")
    second = subprocess.run([sys.executable, "-m", "agent", "run", "--mode", "kinematic",
                             "--out", str(out)], capture_output=True, text=True,
                            timeout=TIMEOUT_S)
    os.kill(first.pid, signal.SIGTERM)
    _finish(first)
    assert second.returncode == 1
    lines = second.stderr.strip().splitlines()
    assert len(lines) == 1 and "in use by another run" in lines[0], second.stderr


def test_sigint_to_bench_strategies_keeps_finished_episodes(tmp_path: Path) -> None:
    out = tmp_path / "bench"
    proc = subprocess.Popen(
        [sys.executable, "-m", "agent", "bench", "strategies", "--task",
         "BTT<initialsituation(<S1,R20>);goalsituation(<S5,R20>)>", "--strategies",
         "rules-only", "--faults", "none", "--seeds", "4", "--workers", "1", "--mode",
         "kinematic", "--no-plots", "--quiet", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    log = out / "episodes.jsonl"
    _wait_for(proc, lambda: log.is_file() and log.read_text(encoding="utf-8").count("\n") >= 1,
              "the first finished episode")
    os.kill(proc.pid, signal.SIGINT)
    rc, _stdout, stderr = _finish(proc)
    assert rc == 130, stderr
    assert "Traceback" not in stderr, stderr
    summary = (out / "summary.md").read_text(encoding="utf-8")
    assert "INCOMPLETE: interrupted after" in summary
    rows = (out / "results.csv").read_text(encoding="utf-8").strip().splitlines()
    assert 2 <= len(rows) <= 4  # the header and the finished episodes, not all four


@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_after_the_command_returned_leaves_its_exit_code(signum: int) -> None:
    """The console script's main has returned (the command's outcome stands): a signal
    then, even late in Python's shutdown (after it disabled its signal handling, when
    module globals are torn down), changes neither the exit code nor stderr."""
    script = ("import os, sys\n"
              "from agent.cli.entry import main\n"
              "class LateSignal:\n"
              "    def __del__(self):\n"
              f"        os.kill(os.getpid(), {int(signum)})\n"
              "late = LateSignal()  # deleted while the interpreter finalises its modules\n"
              "sys.argv = ['youbot-agent', 'parse-task', 'BTT<initialsituation(<S1,M20>);"
              "goalsituation(<S2,M20>)>']\n"
              "code = main()\n"
              f"os.kill(os.getpid(), {int(signum)})  # and one while still running\n"
              "sys.exit(code)\n")
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
    assert "M20" in done.stdout
