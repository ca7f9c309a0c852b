"""World state -> validated plan: the one call the knowledge base and the CLI make.

`plan_world` writes the PDDL problem (goals by type assigned to instances), runs
Fast Downward with a named configuration, validates every plan it wrote against
the domain and problem (cost recomputed and compared with the planner's), maps
compact-domain plans back to executable main-domain actions and validates those
again against `domain.pddl`. A solved-but-invalid plan is returned as ERROR with
the reason, never as SOLVED. Only misuse raises `PlanningError`.

Runs of configurations that stop by themselves are cached on disk (planning.plan_cache,
key: domain + problem text + config + planner version; not when a `workdir` asks for
the planner's log); a cached plan is validated like a fresh one.

`plan_files` does the same for any domain/problem pair Fast Downward reads
(the own validator covers ADL, derived predicates and action costs).
"""

from __future__ import annotations

import json
import logging
import shutil
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from functools import cache
from pathlib import Path
from typing import Any

from domains.errors import PlanningError
from domains.paths import domain_dir
from domains.world import WorldState
from planning.compact import expand_compact_plan
from planning.configs import PlannerConfig, get_config
from planning.fd import PlanStatus, RunResult, run_planner
from planning.pddl_model import (
    Domain,
    Problem,
    load_domain,
    load_problem,
    parse_domain,
    parse_problem,
    shared_domain,
)
from planning.plan import GroundAction
from planning.plan_cache import cached_run
from planning.portfolio import Track, run_tracks
from planning.problem import DELIVER, Costs, choice_domain, pin_assignment, write_problem
from planning.reformulate import compact_task
from planning.routing import requests_of
from planning.tempdirs import planner_dir
from planning.validate import replay

log = logging.getLogger(__name__)

# domain variant -> file in domains/atwork
VARIANT_DOMAINS: dict[str, str] = {"main": "domain.pddl", "compact": "domain-compact.pddl"}


@dataclass(frozen=True)
class PlanResult:
    """The validated outcome of one planning call."""

    status: PlanStatus
    plan: tuple[GroundAction, ...] = ()
    cost: int | None = None
    valid: bool = False
    planning_time_s: float = 0.0
    reason: str = ""
    log_path: Path | None = None
    anytime: tuple[tuple[float, int], ...] = ()  # (seconds since the call, cost) per plan
    assignment: dict[int, str] = field(default_factory=dict)  # goal index -> object
    config: str = ""
    exit_code: int | None = None
    problem_path: Path | None = None
    metric: int | None = None  # initial total-cost + cost (problems with a metric)

    def to_json(self) -> str:
        """One JSON object (status, valid, cost, plan, planning_time_s, ...)."""
        return json.dumps(self.as_dict(), sort_keys=True)

    def as_dict(self) -> dict[str, Any]:
        """The fields as JSON-ready values."""
        return {
            "status": self.status.value,
            "valid": self.valid,
            "cost": self.cost,
            "metric": self.metric,
            "length": len(self.plan),
            "plan": [str(a) for a in self.plan],
            "planning_time_s": round(self.planning_time_s, 4),
            "reason": self.reason,
            "log_path": str(self.log_path) if self.log_path else None,
            "anytime": [[round(t, 4), c] for t, c in self.anytime],
            "assignment": {str(k): v for k, v in self.assignment.items()},
            "config": self.config,
            "exit_code": self.exit_code,
            "problem_path": str(self.problem_path) if self.problem_path else None,
        }


def _domain(path: Path) -> Domain:
    """Parsed domain, shared and cached by path and content (pddl_model.shared_domain)."""
    return shared_domain(Path(path).resolve())


@cache
def _domain_text_at(path: str, mtime: float) -> str:
    return Path(path).read_text(encoding="utf-8")


def _domain_text(path: Path) -> str:
    """A domain file's text (the plan cache key includes it), read once per version."""
    return _domain_text_at(str(Path(path).resolve()), Path(path).stat().st_mtime)


def default_domain(variant: str = "main") -> Path:
    """The atwork domain file of a variant."""
    try:
        return domain_dir() / VARIANT_DOMAINS[variant]
    except KeyError:
        raise PlanningError(f"unknown domain variant {variant!r}; known: "
                            + ", ".join(VARIANT_DOMAINS)) from None


def world_costs(arena: Any = None) -> dict[tuple[str, str], int]:
    """Integer navigation costs of `arena` (an Arena, a name or a YAML path; default 2015)."""
    from domains.arena import load_arena
    from planning.navcost import arena_costs

    if arena is None or isinstance(arena, str | Path):
        arena = load_arena(arena or "2015")
    return arena_costs(arena)


def _validated(run: RunResult, domain: Domain, problem: Problem, config: str,
               expand=None, main: tuple[Domain, Problem] | None = None,
               choose=None) -> PlanResult:
    """Validate every plan of `run`; expand compact plans and validate them on `main` too.
    `choose` (choice problems): plan -> (plan without its deliver steps, the assignment
    they chose, the main domain and problem with it pinned), validated there as well; the
    result keeps the planner's metric (with the serve costs) to rank plans."""
    base = PlanResult(run.status, planning_time_s=run.planning_time_s, reason=run.reason,
                      log_path=run.log_path, config=config, exit_code=run.exit_code)
    if run.status is not PlanStatus.SOLVED:
        return base
    anytime: list[tuple[float, int]] = []
    best: tuple[tuple[GroundAction, ...], int, int | None] | None = None
    rejected: list[str] = []
    chosen: dict[int, dict[int, str]] = {}
    for index, found in enumerate(run.plans):
        verdict = replay(domain, problem, found.actions, found.reported_cost)
        actions = found.actions
        if verdict and choose is not None:
            actions, chosen[index], pinned = choose(actions)
            if expand is not None:
                actions = expand(actions)
            rank = verdict.cost
            verdict = replay(*pinned, actions)
            if verdict:
                verdict = replace(verdict, cost=rank)
        elif verdict and expand is not None and main is not None:
            actions = expand(found.actions)
            verdict = replay(main[0], main[1], actions, found.reported_cost)
        if not verdict:
            where = f" at step {verdict.step} {verdict.action}" if verdict.step is not None \
                and verdict.action is not None else ""
            rejected.append(f"plan {index + 1} of {len(run.plans)} is invalid{where}: "
                            f"{verdict.reason}")
            log.error(rejected[-1])
            continue
        assert verdict.cost is not None
        anytime.append((found.time_s, verdict.cost))
        if best is None or verdict.cost <= best[1]:
            best = (actions, verdict.cost, verdict.metric, chosen.get(index, {}))
    if best is None:  # no valid plan: never SOLVED
        return replace(base, status=PlanStatus.ERROR, reason="; ".join(rejected))
    return replace(base, plan=best[0], cost=best[1], metric=best[2], valid=True,
                   anytime=tuple(anytime), reason="; ".join(rejected), assignment=best[3])


def plan_world(world: WorldState, *, arena: Any = None, costs: Costs | None = None,
               config: str | PlannerConfig = "default", time_limit_s: float = 10.0,
               domain: Path | None = None, workdir: Path | None = None,
               serve_costs: Mapping[tuple[str, str], int] | None = None) -> PlanResult:
    """Plan `world` with the named `config`; the plan is in executable domain.pddl actions.

    `costs` maps (place, place) -> integer cost for every ordered pair (default: the
    arena's navigation costs); `domain` overrides the config's domain file (the
    problem is still written for the config's variant, with every goal assigned up
    front); without it a type with extra instances leaves the choice of instance to
    the planner (planning.problem: the choice encoding), priced by `serve_costs`
    ((instance, goal place) -> cost, default 0); `workdir` keeps the problem file and
    the planner log there.
    """
    cfg: PlannerConfig = get_config(config)
    costs = world_costs(arena) if costs is None else costs
    domain_path = Path(domain) if domain is not None else default_domain(cfg.variant)
    if not domain_path.is_file():
        raise PlanningError(f"domain file not found: {domain_path}")
    written = write_problem(world, costs, variant=cfg.variant, choice=domain is None,
                            serve_costs=serve_costs)
    own_dir = workdir is None
    work = planner_dir("plan") if own_dir else Path(workdir)
    work.mkdir(parents=True, exist_ok=True)
    try:
        choose = None
        if written.slots:
            domain_text, dom = _choice(domain_path)
            domain_path = work / f"choice-{domain_path.name}"
            domain_path.write_text(domain_text, encoding="utf-8")

            def choose(plan: tuple[GroundAction, ...]):
                return _chosen(plan, world, costs, written.slots)
        else:
            domain_text, dom = _domain_text(domain_path), _domain(domain_path)
        problem_path = work / "problem.pddl"
        problem_path.write_text(written.text, encoding="utf-8")
        problem = parse_problem(written.text, str(problem_path))
        def plan() -> RunResult:
            return run_planner(domain_path, problem_path, cfg, time_limit_s=time_limit_s,
                               log_dir=None if own_dir else work)
        # A caller's workdir asks for the planner's own log: no cache then.
        run = cached_run(domain_text, written.text, cfg, plan) if own_dir \
            else plan()
        expand = main = None
        if cfg.variant == "compact" and domain is None and choose is not None:
            def expand(plan: tuple[GroundAction, ...]) -> tuple[GroundAction, ...]:
                return expand_compact_plan(plan, world)
        elif cfg.variant == "compact" and domain is None:
            main_text = write_problem(world, costs, variant="main").text
            if not own_dir:
                (work / "problem-main.pddl").write_text(main_text, encoding="utf-8")
            main = (_domain(default_domain("main")), parse_problem(main_text, "problem-main"))

            def expand(plan: tuple[GroundAction, ...]) -> tuple[GroundAction, ...]:
                return expand_compact_plan(plan, world)
        result = _validated(run, dom, problem, cfg.name, expand, main, choose)
        return replace(result, assignment={**written.assignment, **result.assignment},
                       problem_path=None if own_dir else problem_path)
    finally:
        if own_dir:
            shutil.rmtree(work, ignore_errors=True)


@cache
def _choice_at(path: str, mtime: float) -> tuple[str, Domain]:
    text = choice_domain(_domain_text_at(path, mtime))
    return text, parse_domain(text, f"{path} (choice extension)")


def _choice(base: Path) -> tuple[str, Domain]:
    """`base` with the choice extension (planning.problem.choice_domain): text and parse,
    made once per version of the file."""
    return _choice_at(str(Path(base).resolve()), Path(base).stat().st_mtime)


def _chosen(plan: tuple[GroundAction, ...], world: WorldState, costs: Costs,
            slots: Mapping[str, int]):
    """A choice plan -> (its steps without `deliver`, the assignment the delivers chose,
    the main domain and a main problem with that assignment pinned) for validation."""
    delivers = [a.args for a in plan if a.name == DELIVER]
    pinned, chosen = pin_assignment(world, slots, delivers)
    text = write_problem(pinned, costs, variant="main").text
    main = (_domain(default_domain("main")), parse_problem(text, "problem-main-pinned"))
    return tuple(a for a in plan if a.name != DELIVER), chosen, main


USER_DEFAULT = "portfolio"  # what `default` means for a user's own domain/problem files


def plan_files(domain: Path, problem: Path, *, config: str | PlannerConfig = "default",
               time_limit_s: float = 10.0, log_dir: Path | None = None) -> PlanResult:
    """Plan and validate any domain/problem pair Fast Downward reads (ADL, derived
    predicates, action costs); files beyond that fragment raise PlanningError (file:line).
    `default` runs the `portfolio`: its members at once (one process per core), each
    plan validated against the user's files, the cheapest valid plan wins."""
    cfg = get_config(USER_DEFAULT if config == "default" else config)
    dom = load_domain(Path(domain))
    prob = load_problem(Path(problem), dom)
    if prob.domain_name != dom.name:
        raise PlanningError(f"{problem}: problem is for domain {prob.domain_name!r}, "
                            f"{domain} defines {dom.name!r}")
    members = [get_config(m) for m in cfg.members] or [cfg]
    work = planner_dir("user")
    try:
        tracks = [t for m in members
                  if (t := _track(m, Path(domain), Path(problem), dom, prob, work)) is not None]
        if not tracks:
            raise PlanningError(f"planner config {cfg.name} plans only 2016 atwork transport "
                                f"tasks; {problem} is none")
        runs = run_tracks(tracks, time_limit_s=time_limit_s, log_dir=log_dir)
        results = [_validated(run, t.domain, t.problem, t.label, t.expand, t.user)
                   for t, run in zip(tracks, runs, strict=True)]
    finally:
        shutil.rmtree(work, ignore_errors=True)
    best = results[0] if len(results) == 1 else _best(results, cfg.name)
    return replace(best, problem_path=Path(problem))


def _track(cfg: PlannerConfig, domain: Path, problem: Path, dom: Domain, prob: Problem,
           work: Path) -> Track | None:
    """A portfolio member; a compact-variant member plans the compact reformulation of an
    atwork problem (planning.reformulate), any other member the user's files (as its
    `generic` stand-in when it names one). A native
    member (planning.routing) that does not fit the task is None (left out)."""
    if cfg.variant == "compact":
        task = compact_task(dom, prob)
        if task is not None:
            path = work / f"{cfg.name}-compact.pddl"
            path.write_text(task.problem_text, encoding="utf-8")
            cdom = _domain(task.domain)
            cprob = parse_problem(task.problem_text, str(path), cdom)

            def expand(plan: tuple[GroundAction, ...]) -> tuple[GroundAction, ...]:
                return expand_compact_plan(plan, task.world)
            if cfg.native and requests_of(cprob) is None:
                return None
            return Track(cfg, task.domain, path, cdom, cprob, expand, (dom, prob),
                         f"{cfg.name} (compact reformulation)")
    if cfg.native:
        return None
    if cfg.generic:
        cfg = get_config(cfg.generic)
    return Track(cfg, domain, problem, dom, prob, label=cfg.name)


def _best(results: list[PlanResult], name: str) -> PlanResult:
    """The cheapest valid member result (earliest on ties); anytime = best cost so far."""
    good = [r for r in results if r.valid and r.cost is not None]
    why = "; ".join(f"{r.config}: {r.reason}" for r in results if r.reason)
    if not good:
        return replace(results[0], config=name, reason=why or results[0].reason)
    best = min(good, key=lambda r: (r.cost, r.anytime[-1][0] if r.anytime else 0.0))
    anytime: list[tuple[float, int]] = []
    for t, c in sorted(a for r in good for a in r.anytime):
        if not anytime or c < anytime[-1][1]:
            anytime.append((t, c))
    return replace(best, config=f"{name}: {best.config}", anytime=tuple(anytime), reason=why,
                   planning_time_s=max(r.planning_time_s for r in results))
