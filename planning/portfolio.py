"""An anytime portfolio: several planner runs at once, one process each, best valid plan wins.

A `Track` is one member: a configuration and the files it plans (the user's own,
or a reformulation of them), and how its plans become plans of the user's task
(an expansion, then validation against the user's files). `run_tracks` starts
every member at the same time in its own limited child process (the machine has
two cores: two members use both) with the same time and memory limits, and waits
for all of them.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from planning.configs import PlannerConfig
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
            results[index] = run_planner(track.domain_path, track.problem_path, track.config,
                                         time_limit_s=time_limit_s,
                                         memory_limit_mb=memory_limit_mb, log_dir=log_dir,
                                         isolate=True)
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


def solved(results: list[RunResult]) -> bool:
    """True when any member wrote a plan."""
    return any(r.status is PlanStatus.SOLVED for r in results)
