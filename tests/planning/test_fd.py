"""The Fast Downward runner: solved, anytime, unsolvable, timeout, input error, both modes."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from domains.paths import domain_dir
from domains.world import GoalSpec, WorldState
from planning.configs import CONFIGS
from planning.fd import PlanStatus, locate_planner, run_planner
from planning.problem import write_problem
from planning.randomtask import random_world
from planning.validate import validate_files


def test_planner_is_found_in_the_wheel():
    planner = locate_planner()
    assert planner.driver.name == "fast-downward.py" and planner.downward.name == "downward"


@pytest.mark.parametrize("mode", ["fast", "driver"])
def test_solves_reference_in_both_modes(ref_files, mode):
    result = run_planner(*ref_files, CONFIGS["seq-opt-lmcut"], time_limit_s=20, mode=mode)
    assert result.status is PlanStatus.SOLVED and result.exit_code == 0
    best = result.best
    assert best is not None and best.reported_cost == 31
    assert validate_files(*ref_files, best.actions, best.reported_cost).valid
    assert result.log_path is None  # solved without a log dir: nothing kept


def test_anytime_plans_get_cheaper_and_are_timed(ref_files, tmp_path):
    result = run_planner(*ref_files, CONFIGS["anytime"], time_limit_s=10, log_dir=tmp_path)
    costs = [p.reported_cost for p in result.plans]
    assert result.status is PlanStatus.SOLVED and len(costs) >= 2
    assert costs == sorted(costs, reverse=True) and costs[-1] == 31
    times = [p.time_s for p in result.plans]
    assert times == sorted(times) and times[-1] <= result.planning_time_s
    for plan in result.plans:
        assert validate_files(*ref_files, plan.actions, plan.reported_cost).valid
    assert result.log_path is not None and result.log_path.parent == tmp_path
    assert "Solution found" in result.log_path.read_text()


def _left_behind() -> set[str]:
    import tempfile
    return {p.name for p in Path(tempfile.gettempdir()).glob(f"youbot-fd-*-{os.getpid()}-*")}


def test_unsolvable_is_a_value_and_leaves_no_folder(tmp_path, ref_costs):
    # an inserted (heavy) object can never be picked again, but the goal wants it moved
    world = WorldState("start", {"r20-1": "r20", "c-1": "container_b"},
                       on={"r20-1": "s1", "c-1": "s1"}, inserted={"r20-1": "c-1"},
                       containers=frozenset({"c-1"}), goals=(GoalSpec("r20", "s5", obj="r20-1"),))
    problem = tmp_path / "p.pddl"
    problem.write_text(write_problem(world, ref_costs).text)
    result = run_planner(domain_dir() / "domain.pddl", problem, CONFIGS["lama-first"],
                         time_limit_s=10)
    assert result.status is PlanStatus.UNSOLVABLE and result.exit_code in (10, 11, 12)
    assert result.plans == () and result.log_path is None
    assert "planner log ends:" in result.reason
    assert _left_behind() == set()


def test_timeout_kills_the_search(tmp_path, ref_costs):
    problem = tmp_path / "p.pddl"
    problem.write_text(write_problem(random_world(14, seed=1), ref_costs).text)
    result = run_planner(domain_dir() / "domain.pddl", problem, CONFIGS["seq-opt-lmcut"],
                         time_limit_s=1.0)
    assert result.status is PlanStatus.TIMEOUT, result.reason
    assert result.planning_time_s < 3.0 and result.log_path is None
    assert _left_behind() == set()


def test_translator_input_error_is_reported(tmp_path, ref_files):
    problem = tmp_path / "bad.pddl"
    problem.write_text(Path(ref_files[1]).read_text().replace("(:domain atwork)",
                                                              "(:domain other)"))
    result = run_planner(ref_files[0], problem, CONFIGS["lama-first"], time_limit_s=5)
    assert result.status is PlanStatus.ERROR and result.exit_code == 31
    assert "does not match" in result.reason


def test_isolated_translator_runs_in_the_limited_child(tmp_path, ref_files):
    result = run_planner(*ref_files, CONFIGS["lama-first"], time_limit_s=10, isolate=True)
    assert result.status is PlanStatus.SOLVED and result.mode == "isolated"
    assert result.translate_time_s == 0.0  # nothing translated in this process
    bad = tmp_path / "bad.pddl"
    bad.write_text(Path(ref_files[1]).read_text().replace("(:domain atwork)", "(:domain other)"))
    result = run_planner(ref_files[0], bad, CONFIGS["lama-first"], time_limit_s=5, isolate=True)
    assert result.status is PlanStatus.ERROR and result.exit_code == 31
    assert _left_behind() == set()


BLOWUP_DOMAIN = """(define (domain blowup) (:predicates (p ?a ?b ?c ?d ?e) (g))
  (:action a :parameters (?a ?b ?c ?d ?e) :precondition (and)
   :effect (and (p ?a ?b ?c ?d ?e) (g))))"""


def test_translator_limits_apply_in_the_child(tmp_path):
    # 40^5 groundings: the translator alone exhausts 300 MB; this process must not
    domain, problem = tmp_path / "d.pddl", tmp_path / "p.pddl"
    domain.write_text(BLOWUP_DOMAIN)
    objs = " ".join(f"o{i}" for i in range(40))
    problem.write_text(f"(define (problem b) (:domain blowup) (:objects {objs}) (:init) "
                       "(:goal (and (g) (p o1 o2 o3 o4 o5))))")
    result = run_planner(domain, problem, CONFIGS["lama-first"], time_limit_s=8,
                         memory_limit_mb=300, isolate=True)
    assert result.status in (PlanStatus.MEMOUT, PlanStatus.TIMEOUT), result.reason
    assert result.planning_time_s < 12


def test_sweep_removes_folders_of_dead_runs(tmp_path):
    from planning.tempdirs import sweep_stale
    dead = tmp_path / "youbot-fd-run-999999999-abc"
    dead.mkdir()
    mine = tmp_path / f"youbot-fd-run-{os.getpid()}-abc"
    mine.mkdir()
    old = tmp_path / "youbot-fd-log-xyz"
    old.mkdir()
    os.utime(old, (0, 0))
    removed = sweep_stale(tmp_path, force=True)
    assert set(removed) == {dead, old} and mine.exists() and not dead.exists()


def test_the_child_runs_under_the_cpu_and_memory_limits(tmp_path):
    # The limits are set on the child right after it is spawned (prlimit), so the child
    # waits until it sees them; without them it would wait until the wall-clock kill.
    import subprocess
    import time

    from planning.fd import _watch

    check = ("while ! grep -Eq 'Max cpu time +7 +8 ' /proc/$$/limits || "
             "! grep -Eq 'Max address space +314572800 +314572800 ' /proc/$$/limits; "
             "do sleep 0.01; done; echo limited")
    with open(tmp_path / "log", "w") as log:
        code, killed, _seen = _watch(["sh", "-c", check], tmp_path, log, subprocess.DEVNULL,
                                     20.0, 7, 300, time.perf_counter())
    assert (code, killed) == (0, False)
    assert (tmp_path / "log").read_text().strip() == "limited"


def test_a_child_that_ignores_its_end_is_killed_at_the_wall_clock_limit(tmp_path):
    import subprocess
    import time

    from planning.fd import _watch

    with open(tmp_path / "log", "w") as log:
        code, killed, _seen = _watch(["sh", "-c", "sleep 30"], tmp_path, log,
                                     subprocess.DEVNULL, 0.3, 5, 300, time.perf_counter())
    assert killed and code == -9


def test_translator_options_are_what_its_own_parser_gives(capsys):
    from fast_downward.translate import options

    from planning.fd_child import _set_options

    for domain, problem, sas in (("/d/domain.pddl", "/p/problem.pddl", "/s/output.sas"),
                                 ("d.pddl", "p.pddl", "out.sas")):
        _set_options(domain, problem, sas)
        ours = vars(options.options)
        options.set_options([domain, problem, "--sas-file", sas])
        assert ours == vars(options.options) and ours["problem"] == problem
    with pytest.raises(SystemExit):  # a path the parser reads as an option: refused as before
        _set_options("-d.pddl", "p.pddl", "out.sas")
