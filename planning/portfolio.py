"""An anytime portfolio: several planner runs at once, one process each, best valid plan wins.

A `Track` is one member: a configuration and the files it plans (the user's own,
or a reformulation of them), and how its plans become plans of the user's task
(an expansion, then validation against the user's files). `run_tracks` starts
every member at the same time in its own limited child process (the machine has
two cores: two members use both) with the same time and memory limits, and waits
for all of them. A member whose configuration names a `then` configuration and
that stops by itself with a plan before the limit (a chain of unbounded phases
does, in 1-3 s at 25 objects) goes on in a second process on the same core: the
`then` search bounded by the member's best cost (Fast Downward's `bound=`), for
the time left; the two runs' plans are one result, timed from the member's start.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

from planning.configs import PlannerConfig, get_config, with_bound
from planning.fd import PlanStatus, RunResult, run_planner
from planning.pddl_model import Domain, Problem
from planning.plan import GroundAction


@dataclass(frozen=True)
class Track:
    """One portfolio member."""

    config: PlannerConfig
    domain_path: Path
    problem_path: Path
    domain: Domain  # what the planner plans
    problem: Problem
    expand: Callable[[tuple[GroundAction, ...]], tuple[GroundAction, ...]] | None = None
    user: tuple[Domain, Problem] | None = None  # validation after `expand`
    label: str = ""


def run_tracks(tracks: list[Track], *, time_limit_s: float, memory_limit_mb: int = 2048,
               log_dir: Path | None = None) -> list[RunResult]:
    """Run every track concurrently; one `RunResult` per track, in order."""
    results: list[RunResult | None] = [None] * len(tracks)
    errors: list[BaseException] = []

    def work(index: int, track: Track) -> None:
        try:
            results[index] = _run_member(track, time_limit_s, memory_limit_mb, log_dir)
        except BaseException as exc:  # re-raised in the caller's thread
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(i, t), daemon=True)
               for i, t in enumerate(tracks)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    if errors:
        raise errors[0]
    out = [r for r in results if r is not None]
    assert len(out) == len(tracks)
    return out


MIN_TAIL_S = 0.5  # a `then` search gets at least this much time, else it is not started


def _run_member(track: Track, time_limit_s: float, memory_limit_mb: int,
                log_dir: Path | None) -> RunResult:
    """One member: its configuration, then (when it stopped early with a plan) its
    `then` configuration bounded by the best cost found."""
    start = time.perf_counter()
    cfg = replace(track.config, then=None)
    first = run_planner(track.domain_path, track.problem_path, cfg, time_limit_s=time_limit_s,
                        memory_limit_mb=memory_limit_mb, log_dir=log_dir, isolate=True)
    costs = [p.reported_cost for p in first.plans if p.reported_cost is not None]
    offset = time.perf_counter() - start
    left = time_limit_s - offset
    if track.config.then is None or first.exit_code != 0 or not costs or left < MIN_TAIL_S:
        return first
    tail = with_bound(get_config(track.config.then), min(costs))
    more = run_planner(track.domain_path, track.problem_path, tail, time_limit_s=left,
                       memory_limit_mb=memory_limit_mb, log_dir=log_dir, isolate=True)
    plans = first.plans + tuple(replace(p, time_s=p.time_s + offset) for p in more.plans)
    return replace(first, plans=plans, exit_code=more.exit_code,
                   planning_time_s=offset + more.planning_time_s)


def solved(results: list[RunResult]) -> bool:
    """True when any member wrote a plan."""
    return any(r.status is PlanStatus.SOLVED for r in results)
