"""What `run --serve` costs the episode: kinematic episodes with and without the live viewer.

Runs the same kinematic episode (`youbot-agent run --mode kinematic`, its own process
each time) in rounds of three conditions: plain; with `--serve` and nobody watching; with
`--serve` and a headless Chromium page (Playwright, the system's browser) following the
live feed from before the episode starts. The order of the three rotates from round to
round, and one plain episode before the first round (not counted) fills the plan cache
(a folder of the bench's own), so no condition pays for the first plan. Reports each
condition's median episode wall time (the run loop, `wall_time_s` of the summary; set-up
excluded) and the median over rounds of its time divided by the plain time of the same
round (the paired ratio), with the rounds' range. The issue's bound is 5 %.

examples:
  youbot-agent bench view --runs 15 --task @bench-5
  youbot-agent bench view --runs 5 --json
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from tqdm import tqdm

from domains.errors import AgentError

CONDITIONS = ("plain", "serve", "serve+page")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `youbot-agent bench view`."""
    parser.add_argument("--runs", type=int, default=5, help="rounds (default 5)")
    parser.add_argument("--task", default="default",
                        help="task as `run --task` takes it (default: the default BTT)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def _wait_port(port: int, proc: subprocess.Popen, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.5).close()
            return
        except OSError:
            if proc.poll() is not None:
                raise AgentError("the run with --serve ended before its viewer listened") from None
            time.sleep(0.05)
    raise AgentError(f"no viewer on port {port} after {timeout_s:g} s")


def _episode(task: str, out: Path, condition: str, browser: Any,
             env: dict[str, str]) -> float:
    """One episode under `condition`; its wall time in seconds."""
    cmd = [sys.executable, "-m", "agent", "run", "--mode", "kinematic", "--task", task,
           "--out", str(out), "--quiet", "--json"]
    port = _free_port()
    if condition != "plain":
        cmd += ["--serve", "--port", str(port)]
        if condition == "serve+page":
            cmd += ["--serve-wait", "60"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True,
                            env=env)
    page = None
    try:
        if condition == "serve+page":
            _wait_port(port, proc)
            page = browser.new_page()
            page.goto(f"http://127.0.0.1:{port}/")
        assert proc.stdout is not None
        for line in proc.stdout:
            if line.startswith("{"):
                return float(json.loads(line)["wall_time_s"])
        raise AgentError(f"`{' '.join(cmd)}` printed no summary")
    finally:
        if page is not None:
            page.close()
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)  # a served run keeps its page up until Ctrl-C
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def measure(runs: int, task: str) -> dict[str, Any]:
    """Per condition: the episode wall times, their median and the paired ratio to plain."""
    from playwright.sync_api import sync_playwright

    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    if chromium is None:
        raise AgentError("bench view needs Chromium: apt-get install chromium")
    times: dict[str, list[float]] = {c: [] for c in CONDITIONS}
    with sync_playwright() as pw, tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "YOUBOT_AGENT_CACHE_DIR": str(Path(tmp) / "cache")}
        browser = pw.chromium.launch(executable_path=chromium, headless=True,
                                     args=["--no-sandbox", "--disable-gpu"])
        _episode(task, Path(tmp) / "warm-up", "plain", browser, env)
        for k in tqdm(range(runs), desc="bench view", unit="round", file=sys.stderr):
            for j in range(len(CONDITIONS)):
                condition = CONDITIONS[(k + j) % len(CONDITIONS)]
                times[condition].append(_episode(task, Path(tmp) / f"{condition}-{k}",
                                                 condition, browser, env))
        browser.close()
    base = statistics.median(times["plain"])
    result: dict[str, Any] = {"runs": runs, "task": task, "conditions": {}}
    for c in CONDITIONS:
        paired = [t / p for t, p in zip(times[c], times["plain"], strict=True)]
        result["conditions"][c] = {
            "wall_s": times[c], "median_s": statistics.median(times[c]),
            "ratio": statistics.median(times[c]) / base,
            "paired_ratio": statistics.median(paired),
            "paired_ratio_range": [min(paired), max(paired)]}
    return result


def run(args: argparse.Namespace) -> int:
    """Measure and print."""
    if args.runs < 1:
        raise AgentError(f"--runs must be at least 1 (got {args.runs})")
    result = measure(args.runs, args.task)
    if args.json:
        print(json.dumps(result))
        return 0
    print(f"kinematic episode wall time ({args.task}), {args.runs} rounds: median, "
          "paired ratio to plain (median of the rounds' ratios) and its range:")
    for name, row in result["conditions"].items():
        low, high = row["paired_ratio_range"]
        print(f"  {name:<11} {row['median_s']:6.2f} s  x{row['paired_ratio']:.3f}"
              f"  (rounds x{low:.3f} .. x{high:.3f})")
    return 0
