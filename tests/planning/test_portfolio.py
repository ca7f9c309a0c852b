"""User PDDL: the two-core portfolio and the compact reformulation of the 2016 atwork domain."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from domains.errors import PlanningError
from domains.paths import domain_dir
from planning.configs import get_config, with_bound
from planning.fd import PlanStatus
from planning.pddl_model import load_domain, load_problem, parse_domain
from planning.pipeline import plan_files, world_costs
from planning.problem import write_problem
from planning.randomtask import random_world
from planning.reformulate import compact_task, is_atwork_domain
from planning.validate import replay

DATA = Path(__file__).parent / "data" / "ipc"


def _user_files(tmp_path: Path, n: int = 6, seed: int = 4) -> tuple[Path, Path]:
    """The atwork domain as a user would copy it (no comments, other layout) and a problem."""
    text = (domain_dir() / "domain.pddl").read_text()
    text = "\n".join(line.split(";")[0].strip() for line in text.splitlines())
    domain = tmp_path / "d.pddl"
    domain.write_text(re.sub(r"\s+", " ", text).replace("(:action", "\n(:action"))
    problem = tmp_path / "p.pddl"
    problem.write_text(write_problem(random_world(n, seed=seed), world_costs()).text)
    return domain, problem


def test_atwork_domain_is_recognised_from_its_structure(tmp_path):
    domain, _ = _user_files(tmp_path)
    assert is_atwork_domain(load_domain(domain))
    changed = domain.read_text().replace("(increase (total-cost) 1)", "(increase (total-cost) 2)",
                                         1)
    assert not is_atwork_domain(parse_domain(changed, "changed.pddl"))
    assert not is_atwork_domain(load_domain(DATA / "ferry-domain.pddl"))


def test_compact_rewrite_keeps_the_stored_objects(tmp_path):
    domain, problem = _user_files(tmp_path)
    text = problem.read_text().replace("(gripper-is-free gripper)",
                                       "(gripper-is-free gripper) (stored "
                                       + re.search(r"\(on (\S+) ", problem.read_text()).group(1)
                                       + " platform-middle) (occupied platform-middle)")
    text = re.sub(r"\(on (\S+) (\S+)\)", lambda m: "", text, count=1)
    problem.write_text(text)
    dom = load_domain(domain)
    task = compact_task(dom, load_problem(problem, dom))
    assert task is not None and "(free-slots n2)" in task.problem_text
    assert list(task.world.stored.values()) == ["platform-middle"]


def test_default_on_user_atwork_files_plans_the_reformulation_and_validates_on_theirs(tmp_path):
    domain, problem = _user_files(tmp_path)
    result = plan_files(domain, problem, time_limit_s=4)
    assert result.status is PlanStatus.SOLVED and result.valid, result.reason
    assert result.config.startswith("portfolio: ") and "compact reformulation" in result.config
    dom = load_domain(domain)
    verdict = replay(dom, load_problem(problem, dom), result.plan)
    assert verdict.valid and verdict.cost == result.cost
    assert {a.name for a in result.plan} <= set(dom.actions)  # the user's actions
    times = [t for t, _ in result.anytime]
    costs = [c for _, c in result.anytime]
    assert times == sorted(times) and costs == sorted(costs, reverse=True)


def test_default_on_other_domains_runs_both_members_on_the_users_files():
    result = plan_files(DATA / "briefcase-domain.pddl", DATA / "briefcase-problem.pddl",
                        time_limit_s=4)
    assert result.status is PlanStatus.SOLVED and result.valid and result.cost == 7
    assert result.config in ("portfolio: chain-explore", "portfolio: wastar3-compact")


def test_a_member_that_stops_early_goes_on_bounded_by_its_best_cost(tmp_path):
    domain, problem = _user_files(tmp_path, n=2, seed=1)
    logs = tmp_path / "logs"
    result = plan_files(domain, problem, config="chain-compact", time_limit_s=20, log_dir=logs)
    assert result.status is PlanStatus.SOLVED and result.valid, result.reason
    texts = sorted((p.read_text() for p in logs.glob("planner-*.log")), key=len)
    assert len(texts) == 2  # the chain, then tail-compact in a second process
    assert len(list(logs.glob("translate-*.log"))) == 1  # one translation for both
    chain = next(t for t in texts if "pass_bound=false" in t or "bound = 2147483647" in t)
    tail = next(t for t in texts if t is not chain)
    first = min(int(c) for c in re.findall(r"Plan cost: (\d+)", chain))
    assert f"bound = {first}" in tail
    assert result.cost is not None and result.cost <= first


def test_with_bound_fills_the_slot_and_refuses_configs_without_one():
    tail = with_bound(get_config("tail-compact"), 57)
    assert "bound=57" in tail.search[-1] and "bound=infinity" not in tail.search[-1]
    with pytest.raises(PlanningError, match="takes no bound"):
        with_bound(get_config("lama-first"), 57)


def test_members_on_the_same_files_share_one_translation(tmp_path):
    logs = tmp_path / "logs"
    result = plan_files(DATA / "briefcase-domain.pddl", DATA / "briefcase-problem.pddl",
                        time_limit_s=4, log_dir=logs)
    assert result.status is PlanStatus.SOLVED and result.valid, result.reason
    translated = list(logs.glob("translate-*.log"))
    assert len(translated) == 1 and "Translating task" in translated[0].read_text()
    searches = [p.read_text() for p in logs.glob("planner-*.log")]
    assert len(searches) >= 2 and not any("Translating task" in t for t in searches)


def test_a_translation_that_fails_fails_every_member_that_shares_it(tmp_path):
    from planning.portfolio import Track, run_tracks

    domain, problem = tmp_path / "d.pddl", tmp_path / "p.pddl"
    domain.write_text("(define (domain blowup) (:predicates (p ?a ?b ?c ?d ?e) (g))"
                      " (:action a :parameters (?a ?b ?c ?d ?e) :precondition (and)"
                      " :effect (and (p ?a ?b ?c ?d ?e) (g))))")
    objs = " ".join(f"o{i}" for i in range(40))
    problem.write_text(f"(define (problem b) (:domain blowup) (:objects {objs}) (:init) "
                       "(:goal (and (g) (p o1 o2 o3 o4 o5))))")
    dom = load_domain(domain)
    prob = load_problem(problem, dom)
    tracks = [Track(get_config(name), domain, problem, dom, prob, label=name)
              for name in ("lama-first", "2016-c2-w3")]
    runs = run_tracks(tracks, time_limit_s=8, memory_limit_mb=300)
    assert runs[0].status in (PlanStatus.MEMOUT, PlanStatus.TIMEOUT)
    assert runs[0].status is runs[1].status and runs[0].reason == runs[1].reason
    assert "translat" in runs[0].reason
