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

A member with a `native` configuration (`routing-compact`, planning.routing) is a
search of this project: it runs in its member thread, in this process, and its
plans are validated like Fast Downward's.

Members that plan the same files with a Fast Downward search share one
translation: the first to need it translates in a limited child
(`planning.fd.translate_isolated`, within the same time limit), the others wait
for it, and every search (and every `then` search) reads that SAS file. Plan
times count from the portfolio's start, translation included.
"""

from __future__ import annotations

import shutil
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

from planning.configs import PlannerConfig, get_config, with_bound
from planning.fd import (
    FoundPlan,
    PlanStatus,
    RunResult,
    Translation,
    run_planner,
    translate_isolated,
)
from planning.pddl_model import Domain, Problem
from planning.plan import GroundAction
from planning.tempdirs import planner_dir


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


class _Translations:
    """One translation per (domain, problem) pair, made by the first member that needs it."""

    def __init__(self, time_limit_s: float, memory_limit_mb: int, log_dir: Path | None) -> None:
        self._limits = (time_limit_s, memory_limit_mb, log_dir)
        self._guard = threading.Lock()
        self._locks: dict[tuple[str, str], threading.Lock] = {}
        self._done: dict[tuple[str, str], Translation] = {}
        self.dirs: list[Path] = []

    def get(self, domain: Path, problem: Path) -> Translation:
        """The pair's translation (made now, or waited for)."""
        key = (str(Path(domain).resolve()), str(Path(problem).resolve()))
        with self._guard:
            lock = self._locks.setdefault(key, threading.Lock())
        with lock:
            if key not in self._done:
                work = planner_dir("sas")
                with self._guard:
                    self.dirs.append(work)
                time_limit_s, memory_limit_mb, log_dir = self._limits
                self._done[key] = translate_isolated(domain, problem, work,
                                                     time_limit_s=time_limit_s,
                                                     memory_limit_mb=memory_limit_mb,
                                                     log_dir=log_dir)
            return self._done[key]


def run_tracks(tracks: list[Track], *, time_limit_s: float, memory_limit_mb: int = 2048,
               log_dir: Path | None = None) -> list[RunResult]:
    """Run every track concurrently; one `RunResult` per track, in order."""
    results: list[RunResult | None] = [None] * len(tracks)
    errors: list[BaseException] = []
    translations = _Translations(time_limit_s, memory_limit_mb, log_dir)
    start = time.perf_counter()

    def work(index: int, track: Track) -> None:
        try:
            results[index] = _run_member(track, start + time_limit_s, memory_limit_mb,
                                         log_dir, translations)
        except BaseException as exc:  # re-raised in the caller's thread
            errors.append(exc)

    threads = [threading.Thread(target=work, args=(i, t), daemon=True)
               for i, t in enumerate(tracks)]
    try:
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join()
    finally:
        for work_dir in translations.dirs:
            shutil.rmtree(work_dir, ignore_errors=True)
    if errors:
        raise errors[0]
    out = [r for r in results if r is not None]
    assert len(out) == len(tracks)
    return out


MIN_TAIL_S = 0.5  # a `then` search gets at least this much time, else it is not started
MIN_SEARCH_S = 0.05  # a search with less time left after translation is not started


def _shares_translation(config: PlannerConfig) -> bool:
    """A Fast Downward search of this project's (not a driver alias, not an external command)."""
    return bool(config.search) and not config.alias and not config.command


def _run_member(track: Track, deadline: float, memory_limit_mb: int,
                log_dir: Path | None, translations: _Translations) -> RunResult:
    """One member: its configuration, then (when it stopped early with a plan) its
    `then` configuration bounded by the best cost found; both on the shared
    translation of the member's files. Plan times count from the portfolio's start
    (`deadline` minus the time limit)."""
    start = time.perf_counter()
    if track.config.native:
        return _run_native(track, deadline)
    cfg = replace(track.config, then=None)
    sas = None
    if _shares_translation(cfg):
        translation = translations.get(track.domain_path, track.problem_path)
        if translation.sas is None:
            return translation.result
        sas = translation.sas
    offset = time.perf_counter() - start
    if deadline - time.perf_counter() < MIN_SEARCH_S:
        return RunResult(PlanStatus.TIMEOUT, (), None, offset,
                         "wall-clock limit reached while translating", None)
    first = run_planner(track.domain_path, track.problem_path, cfg,
                        time_limit_s=deadline - time.perf_counter(),
                        memory_limit_mb=memory_limit_mb, log_dir=log_dir, isolate=True, sas=sas)
    first = replace(first, plans=tuple(replace(p, time_s=p.time_s + offset) for p in first.plans),
                    planning_time_s=offset + first.planning_time_s)
    costs = [p.reported_cost for p in first.plans if p.reported_cost is not None]
    offset = time.perf_counter() - start
    left = deadline - time.perf_counter()
    if track.config.then is None or first.exit_code != 0 or not costs or left < MIN_TAIL_S:
        return first
    tail = with_bound(get_config(track.config.then), min(costs))
    more = run_planner(track.domain_path, track.problem_path, tail, time_limit_s=left,
                       memory_limit_mb=memory_limit_mb, log_dir=log_dir, isolate=True, sas=sas)
    plans = first.plans + tuple(replace(p, time_s=p.time_s + offset) for p in more.plans)
    return replace(first, plans=plans, exit_code=more.exit_code,
                   planning_time_s=offset + more.planning_time_s)


def _run_native(track: Track, deadline: float) -> RunResult:
    """An in-process member (planning.routing): its improving plans as a `RunResult`."""
    from planning.routing import requests_of, solve

    start = time.perf_counter()
    req = requests_of(track.problem)
    if req is None:
        return RunResult(PlanStatus.ERROR, (), None, 0.0,
                         f"{track.config.name}: the task is not a routing task", None,
                         mode="native")
    counts = [f"n{k}" for k in range(req.capacity + 1)]
    found = solve(req, counts, deadline)
    plans = tuple(FoundPlan(actions, cost, t) for t, cost, actions in found)
    if not plans and time.perf_counter() >= deadline:
        return RunResult(PlanStatus.TIMEOUT, (), None, time.perf_counter() - start,
                         "wall-clock limit reached before a first route", None, mode="native")
    status = PlanStatus.SOLVED if plans else PlanStatus.UNSOLVABLE
    return RunResult(status, plans, 0 if plans else 12, time.perf_counter() - start,
                     "" if plans else "no route fits the platform", None, mode="native")


def solved(results: list[RunResult]) -> bool:
    """True when any member wrote a plan."""
    return any(r.status is PlanStatus.SOLVED for r in results)
