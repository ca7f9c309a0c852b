"""Nothing is written outside --out and the cache folder: TMPDIR and HOME stay empty.

Each command runs in a child process whose TMPDIR and HOME are empty folders of their
own and whose cache folder is a third one (`YOUBOT_AGENT_CACHE_DIR`): an episode with
a real planner call, `plan`, `check-rules`, and `run --serve` without --out (its run
goes to the cache folder's `serve/`). Afterwards TMPDIR and HOME must hold nothing:
no planner folder, no matplotlib or fontconfig cache, no PyBullet file, no viewer file.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

pytestmark = pytest.mark.slow
TASK = "BTT<initialsituation(<S1,R20>);goalsituation(<S5,R20>)>"
TIMEOUT_S = 180.0


def _env(root: Path) -> dict[str, str]:
    for name in ("tmp", "home", "cache"):
        (root / name).mkdir(parents=True, exist_ok=True)
    env = {k: v for k, v in os.environ.items()
           if k not in ("MPLCONFIGDIR", "XDG_CACHE_HOME", "XDG_CONFIG_HOME",
                        "YOUBOT_AGENT_NO_CACHE")}
    return {**env, "TMPDIR": str(root / "tmp"), "HOME": str(root / "home"),
            "YOUBOT_AGENT_CACHE_DIR": str(root / "cache"), "PYTHONUNBUFFERED": "1"}


def _left_over(root: Path) -> list[str]:
    return sorted(str(p.relative_to(root)) for name in ("tmp", "home")
                  for p in (root / name).rglob("*"))


def _cli(root: Path, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "agent", *args], capture_output=True,
                          text=True, env=_env(root), cwd=root, timeout=TIMEOUT_S)


def test_an_episode_plan_and_check_rules_leave_nothing_in_tmp_or_home(tmp_path: Path) -> None:
    out = tmp_path / "out"
    episode = _cli(tmp_path, "run", "--mode", "kinematic", "--quiet", "--task", TASK,
                   "--out", str(out))
    assert episode.returncode == 0, episode.stderr
    assert (out / "map.png").is_file()  # matplotlib ran (its font cache: the cache folder)
    planned = _cli(tmp_path, "plan", "--task", TASK)
    assert planned.returncode == 0, planned.stderr
    checked = _cli(tmp_path, "check-rules")
    assert checked.returncode == 0, checked.stderr
    assert _left_over(tmp_path) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cache", "home", "out", "tmp"]


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def test_run_serve_without_out_writes_to_the_cache_folder(tmp_path: Path) -> None:
    proc = subprocess.Popen(
        [sys.executable, "-m", "agent", "run", "--mode", "kinematic", "--quiet", "--task",
         TASK, "--serve", "--port", str(_free_port())],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=_env(tmp_path),
        cwd=tmp_path)
    serve = tmp_path / "cache" / "serve"
    deadline = time.monotonic() + TIMEOUT_S
    summary: dict = {}
    while time.monotonic() < deadline and summary.get("status") in (None, "RUNNING"):
        assert proc.poll() is None, proc.communicate()
        with contextlib.suppress(OSError, ValueError):
            summary = json.loads((serve / "summary.json").read_text(encoding="utf-8"))
        time.sleep(0.1)
    proc.send_signal(signal.SIGINT)  # ends the page that lingers after the episode
    _stdout, stderr = proc.communicate(timeout=TIMEOUT_S)
    assert summary.get("status") == "COMPLETED", stderr
    assert proc.returncode == 0, stderr  # the episode completed; Ctrl-C ended the page
    assert (serve / "trace.jsonl").is_file()
    assert _left_over(tmp_path) == []
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cache", "home", "tmp"]
