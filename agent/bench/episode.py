"""`youbot-agent bench episode [--json]`: real-time factor of whole episodes, both modes.

Each run is one `youbot-agent run --json --quiet` in a fresh process (nothing
cached in memory), on the first task of `--task` (default the shipped `bench-5`
set's first 5-object task), for a planner strategy and for rules-only:

- cold: an empty `YOUBOT_AGENT_CACHE_DIR` of its own (navigation costs and the
  first plan are computed inside the episode);
- warm: the cache directory the first cold run filled (what every later seed and
  strategy of a sweep meets).

Figures per (mode, strategy, cache), medians over `--runs`: simulated seconds,
episode wall seconds (the loop; `wall_time_s` of the summary), real-time factor
(sim s / wall s), CPU seconds of the whole process and its planner children
(what an idle core would need, start-up and imports included), and the process's
wall seconds. The last column of the table is the factor against dynamic mode's
real-time factor measured in the same run (the baseline), because on a shared
machine only ratios measured together mean something.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from agent.cli import args as types

STRATEGIES = ("replan-on-failure", "rules-only")
MODES = ("kinematic", "dynamic")
CACHES = ("cold", "warm")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the episode benchmark."""
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--runs", type=types.positive_int, default=3,
                        help="runs per figure (median)")
    parser.add_argument("--task", default="@bench-5",
                        help="task string, 'default' or @FILE (first task; default @bench-5)")
    parser.add_argument("--modes", default=",".join(MODES),
                        help="comma-separated fidelity modes (default kinematic,dynamic)")
    parser.add_argument("--strategies", default=",".join(STRATEGIES),
                        help="comma-separated strategies (default replan-on-failure,rules-only)")


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def run_once(task: str, mode: str, strategy: str, cache: Path) -> dict[str, Any]:
    """One episode in a fresh process with `cache` as its cache directory."""
    cache.parent.mkdir(parents=True, exist_ok=True)
    env = {**os.environ, "YOUBOT_AGENT_CACHE_DIR": str(cache)}
    env.pop("YOUBOT_AGENT_NO_CACHE", None)
    cmd = [sys.executable, "-c", "import sys; from agent.cli.main import main; "
           "sys.exit(main(sys.argv[1:]))", "run", "--json", "--quiet", "--task", task,
           "--mode", mode, "--strategy", strategy]
    cpu0, t0 = _children_cpu(), time.perf_counter()
    # cwd: the cache's parent, so `python -c` imports the installed packages, not a checkout
    done = subprocess.run(cmd, env=env, capture_output=True, text=True, check=False,
                          cwd=cache.parent)
    wall, cpu = time.perf_counter() - t0, _children_cpu() - cpu0
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} exited {done.returncode}: {done.stderr[-2000:]}")
    summary = json.loads(done.stdout.strip().splitlines()[-1])
    return {"status": summary["status"], "sim_s": summary["sim_time_s"],
            "wall_s": summary["wall_time_s"], "planning_s": summary["planning_time_s"],
            "process_wall_s": round(wall, 3), "cpu_s": round(cpu, 3)}


def _median(rows: list[dict[str, Any]], key: str) -> float:
    return float(statistics.median(r[key] for r in rows))


def measure(task: str, modes: list[str], strategies: list[str], runs: int,
            progress=None) -> list[dict[str, Any]]:
    """One row per (mode, strategy, cache) with the medians over `runs`."""
    rows = []
    with tempfile.TemporaryDirectory(prefix="youbot-bench-episode-") as tmp:
        root = Path(tmp)
        for mode in modes:
            for strategy in strategies:
                warm = root / f"cold-{mode}-{strategy}-0"  # the first cold run fills it
                for cache in CACHES:
                    results = []
                    for k in range(runs):
                        where = warm if cache == "warm" else root / f"cold-{mode}-{strategy}-{k}"
                        results.append(run_once(task, mode, strategy, where))
                        if progress is not None:
                            progress(f"{mode} {strategy} {cache} {k + 1}/{runs}: "
                                     f"{results[-1]['wall_s']:.2f} s wall")
                    sim, wall = _median(results, "sim_s"), _median(results, "wall_s")
                    rows.append({
                        "mode": mode, "strategy": strategy, "cache": cache, "runs": runs,
                        "statuses": sorted({r["status"] for r in results}),
                        "sim_s": round(sim, 2), "wall_s": round(wall, 3),
                        "rtf": round(statistics.median(r["sim_s"] / max(r["wall_s"], 1e-9)
                                                       for r in results), 1),
                        "planning_s": round(_median(results, "planning_s"), 3),
                        "cpu_s": round(_median(results, "cpu_s"), 3),
                        "process_wall_s": round(_median(results, "process_wall_s"), 3),
                    })
    baseline = {(r["strategy"], r["cache"]): r["rtf"] for r in rows if r["mode"] == "dynamic"}
    for r in rows:
        base = baseline.get((r["strategy"], r["cache"]))
        r["x_dynamic"] = round(r["rtf"] / base, 1) if base else None
    return rows


def _table(rows: list[dict[str, Any]]) -> str:
    head = ("mode", "strategy", "cache", "sim s", "wall s", "real-time x", "planning s",
            "CPU s (process)", "process wall s", "x dynamic")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        lines.append("| " + " | ".join(str(v) for v in (
            r["mode"], r["strategy"], r["cache"], r["sim_s"], r["wall_s"], r["rtf"],
            r["planning_s"], r["cpu_s"], r["process_wall_s"],
            "" if r["x_dynamic"] is None else r["x_dynamic"])) + " |")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Measure and print the table (or JSON)."""
    from domains.errors import ConfigError

    if args.runs < 1:
        raise ConfigError(f"--runs must be >= 1, got {args.runs}")
    modes = [m for m in args.modes.split(",") if m]
    bad = [m for m in modes if m not in MODES]
    if bad:
        raise ConfigError(f"unknown mode {bad[0]!r}; known: {', '.join(MODES)}")
    strategies = [s for s in args.strategies.split(",") if s]
    load = os.getloadavg()[0]
    progress = None if args.json else (lambda line: print(line, file=sys.stderr, flush=True))
    rows = measure(args.task, modes, strategies, args.runs, progress)
    if args.json:
        print(json.dumps({"task": args.task, "runs": args.runs, "load_avg_1min": round(load, 2),
                          "cpus": os.cpu_count(), "rows": rows}, indent=2))
    else:
        print(f"task {args.task}, medians of {args.runs} runs, load average {load:.1f} on "
              f"{os.cpu_count()} CPUs at the start")
        print(_table(rows))
    return 0
