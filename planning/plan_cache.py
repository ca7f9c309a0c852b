"""Planner results on disk, so every seed and strategy of a task shares its first plan.

Key: sha256 over the domain text, the problem text, the configuration (its search
arguments, alias and domain variant) and the planner version (the up-fast-downward
wheel's version and the `downward` binary's size). The value is what the planner
wrote (`RunResult`: status, exit code, every plan with its reported cost), never a
verdict: `plan_world` validates a cached plan again before it is used, exactly as a
fresh one.

Only results that do not depend on the time limit or the machine's speed are
stored: configurations that stop by themselves (not `anytime`, no driver
portfolio) whose run ended with exit code 0 (solved, every phase done) or a proof
of unsolvability (10, 11). A run the wall clock or the CPU limit ended is never
stored. Files live under `cache_dir()/plans/` (domains.paths; `YOUBOT_AGENT_CACHE_DIR`
moves it, `YOUBOT_AGENT_NO_CACHE` turns it off) and are written atomically
(temporary file + rename), so parallel workers may race on one key harmlessly.
An unreadable or foreign entry is ignored (the planner runs again).
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import tempfile
import time
from collections.abc import Callable
from functools import cache
from pathlib import Path

from domains.paths import cache_dir
from planning.configs import PlannerConfig
from planning.fd import FoundPlan, PlanStatus, RunResult, locate_planner
from planning.plan import GroundAction

log = logging.getLogger(__name__)

FORMAT = 1  # bump when the stored layout changes
CACHEABLE_EXIT_CODES = (0, 10, 11)


@cache
def planner_version() -> str:
    """The planner's identity: wheel version and `downward` binary size."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        wheel = version("up-fast-downward")
    except PackageNotFoundError:
        wheel = "unknown"
    return f"up-fast-downward {wheel}; downward {locate_planner().downward.stat().st_size} B"


def plan_key(domain_text: str, problem_text: str, config: PlannerConfig) -> str:
    """The cache key of one planner call (hex sha256)."""
    h = hashlib.sha256()
    for part in (f"format {FORMAT}", planner_version(), config.variant, config.alias or "",
                 "\x1f".join(config.search), "\x1f".join(config.command), domain_text,
                 problem_text):
        h.update(part.encode("utf-8"))
        h.update(b"\x00")
    return h.hexdigest()


def cacheable(config: PlannerConfig) -> bool:
    """Whether a configuration's result is independent of time limit and machine speed."""
    return not config.anytime and config.alias is None and not config.command


def _path(key: str) -> Path | None:
    root = cache_dir()
    return None if root is None else root / "plans" / key[:2] / f"{key}.json"


def _encode(run: RunResult) -> str:
    return json.dumps({
        "format": FORMAT, "status": run.status.value, "exit_code": run.exit_code,
        "reason": run.reason, "planning_time_s": run.planning_time_s,
        "plans": [{"actions": [str(a) for a in p.actions], "reported_cost": p.reported_cost,
                   "time_s": p.time_s} for p in run.plans],
    }, sort_keys=True)


def _decode(text: str, lookup_s: float) -> RunResult:
    data = json.loads(text)
    if data.get("format") != FORMAT:
        raise ValueError(f"format {data.get('format')!r}, expected {FORMAT}")
    plans = tuple(FoundPlan(tuple(GroundAction.parse(a) for a in p["actions"]),
                            p["reported_cost"], float(p["time_s"])) for p in data["plans"])
    return RunResult(PlanStatus(data["status"]), plans, data["exit_code"], lookup_s,
                     str(data["reason"]), None, mode="cache")


def read(key: str) -> RunResult | None:
    """The stored result of `key`, or None (absent, unreadable, foreign format)."""
    path = _path(key)
    if path is None or not path.is_file():
        return None
    start = time.perf_counter()
    try:
        return _decode(path.read_text(encoding="utf-8"), time.perf_counter() - start)
    except (OSError, ValueError, KeyError, TypeError) as exc:
        log.warning("ignoring unreadable plan cache entry %s: %s", path, exc)
        return None


def write(key: str, run: RunResult) -> None:
    """Store `run` under `key` if it may be reused (atomic; errors only logged)."""
    path = _path(key)
    if path is None or run.exit_code not in CACHEABLE_EXIT_CODES:
        return
    if run.status not in (PlanStatus.SOLVED, PlanStatus.UNSOLVABLE):
        return
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".plan-", suffix=".tmp")
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(_encode(run))
        os.replace(tmp, path)
    except OSError as exc:
        log.warning("cannot write plan cache entry %s: %s", path, exc)


def cached_run(domain_text: str, problem_text: str, config: PlannerConfig,
               run: Callable[[], RunResult]) -> RunResult:
    """`run()`'s result for this call, from the disk cache when it holds one."""
    if not cacheable(config) or cache_dir() is None:
        return run()
    key = plan_key(domain_text, problem_text, config)
    hit = read(key)
    if hit is not None:
        return hit
    result = run()
    write(key, result)
    return result
