"""`youbot-agent bench strategies`: statistics, report, ERROR rows, interrupts, backends.

The end-to-end tests run real episodes (PyBullet kinematic, CLIPS, Fast Downward)
on one-object tasks; the dask test runs the same sweep on a LocalCluster of two
worker processes and asserts its results.csv equals the local backend's byte for byte.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from agent.bench import backends as bench_backends
from agent.bench import report as bench_report
from agent.bench.stats import mean_ci, wilson
from agent.bench.strategies import EpisodeJob, run_job
from agent.cli.main import main
from domains.task_files import read_task_file

ORDER = ["none", "light", "moderate", "harsh"]
TINY_TASKS = ("BTT<initialsituation(<S1,R20>);goalsituation(<S2,R20>)>\n"
              "BTT<initialsituation(<S2,M20>);goalsituation(<S1,M20>)>\n")
OVERFULL = "BTT<initialsituation(<S1,(" + ",".join(["R20"] * 14) + \
    ")>);goalsituation(<S2,(" + ",".join(["R20"] * 14) + ")>)>"


# ---- statistics ----
def test_wilson_matches_the_textbook_values() -> None:
    half = wilson(5, 10)
    assert half.value == 0.5
    assert half.low == pytest.approx(0.2366, abs=1e-4)
    assert half.high == pytest.approx(0.7634, abs=1e-4)
    none = wilson(0, 4)
    assert none.low == 0.0 and none.high == pytest.approx(0.4899, abs=1e-4)
    assert wilson(4, 4).high == 1.0 and wilson(4, 4).low == pytest.approx(0.5101, abs=1e-4)
    for n in range(1, 60):  # the interval always contains the share (no rounding escape)
        for k in (0, n // 3, n - 1, n):
            est = wilson(k, n)
            assert est.low <= est.value <= est.high
    assert not wilson(0, 0).known
    with pytest.raises(ValueError):
        wilson(5, 4)


def test_mean_ci_is_student_t() -> None:
    est = mean_ci([1.0, 2.0, 3.0])
    half = 4.302652729911275 / math.sqrt(3)  # t(0.975, 2) * s / sqrt(n), s = 1
    assert est.value == 2.0
    assert est.low == pytest.approx(2.0 - half) and est.high == pytest.approx(2.0 + half)
    single = mean_ci([7.0])
    assert single.value == 7.0 and not single.has_interval
    assert mean_ci([0.0, 0.01, 0.0], bounds=(0.0, 1.0)).low == 0.0


# ---- report on synthetic rows ----
def _row(strategy: str, faults: str, seed: int, status: str, task_index: int = 1,
         sim: float = 100.0, wall: float = 10.0) -> dict[str, Any]:
    achieved = 5 if status == "COMPLETED" else 2
    return {"task_index": task_index, "task": f"T{task_index}", "strategy": strategy,
            "faults": faults, "seed": seed, "mode": "kinematic", "status": status,
            "goals_total": 5, "goals_achieved": achieved, "sim_time_s": sim + seed,
            "distance_m": 12.5, "actions": 30, "failed_actions": seed % 2, "replans": 0,
            "plans": 1, "repairs": 0, "plan_changed": 0, "fault_events": 0, "goals_ceiling": 5,
            "score": 1900 if status == "COMPLETED" else 600, "score_2016": 1200,
            "faults_lost": 0, "faults_recovered": 0, "faults_unrecovered": 0,
            "recovery_rate": math.nan, "time_to_recover_s": math.nan, "fault_log": "",
            "message": "", "wall_time_s": wall,
            "setup_s": 0.5, "planning_time_s": 1.0, "rules_time_s": 0.5, "cpu_time_s": 9.0}


def test_csv_rows_are_sorted_by_task_strategy_fault_level_seed(tmp_path: Path) -> None:
    rows = [_row("b", "moderate", 1, "COMPLETED"), _row("b", "none", 0, "FAILED", 2),
            _row("a", "moderate", 0, "COMPLETED"), _row("b", "none", 1, "COMPLETED"),
            _row("a", "none", 0, "COMPLETED")]
    bench_report.write_results(tmp_path, rows, ORDER)
    with (tmp_path / "results.csv").open() as handle:
        got = [(r["task_index"], r["strategy"], r["faults"], r["seed"])
               for r in csv.DictReader(handle)]
    assert got == [("1", "a", "none", "0"), ("1", "a", "moderate", "0"),
                   ("1", "b", "none", "1"), ("1", "b", "moderate", "1"),
                   ("2", "b", "none", "0")]
    header = (tmp_path / "results.csv").read_text().splitlines()[0].split(",")
    assert "wall_time_s" not in header and "planning_time_s" not in header
    timing_header = (tmp_path / "timings.csv").read_text().splitlines()[0].split(",")
    assert timing_header[-5:] == ["wall_time_s", "setup_s", "planning_time_s", "rules_time_s",
                                  "cpu_time_s"]
    back = bench_report.read_results(tmp_path)
    assert back[0]["wall_time_s"] == 10.0 and back[0]["seed"] == 0


def test_summary_says_which_differences_are_within_the_cis() -> None:
    close = [_row("alpha", "none", s, "COMPLETED") for s in range(10)] + \
        [_row("beta", "none", s, "COMPLETED" if s else "FAILED") for s in range(10)]
    apart = [_row("alpha", "harsh", s, "COMPLETED") for s in range(20)] + \
        [_row("beta", "harsh", s, "FAILED") for s in range(20)]
    text = bench_report.render_summary(close + apart, ORDER)
    none_part = text.split("Fault profile `none`:")[1].split("Fault profile")[0]
    harsh_part = text.split("Fault profile `harsh`:")[1]
    assert "success rate: best alpha" in none_part
    assert "within its 95 % CI (not distinguishable): beta" in none_part.splitlines()[1]
    assert "separated (CIs disjoint): beta" in harsh_part.splitlines()[1]
    cells = {(c.strategy, c.faults): c for c in bench_report.summarize(close + apart, ORDER)}
    assert cells[("beta", "none")].success.value == pytest.approx(0.9)
    assert cells[("beta", "harsh")].goal_share.value == pytest.approx(0.4)
    assert cells[("alpha", "none")].decision_share.value == pytest.approx(0.15)
    assert cells[("beta", "harsh")].time_to_complete.n == 0
    assert "9.0 [9.0, 9.0] s CPU per episode" in bench_report.cost_text(close, 2)
    assert "540 CPU seconds in all, i.e. about 270 s on 2 idle cores" in \
        bench_report.cost_text(close + apart, 2)
    # table lines come in fault-level order: none before harsh
    assert text.index("| none | alpha |") < text.index("| harsh | alpha |")


def test_plots_and_summary_files(tmp_path: Path) -> None:
    rows = [_row(s, f, k, "COMPLETED" if (k + len(s)) % 3 else "PARTIAL")
            for s in ("rules-only", "replan-on-failure") for f in ("none", "moderate")
            for k in range(4)]
    paths = bench_report.write_report(tmp_path, rows, ORDER, header="- test")
    names = {p.name for p in paths}
    assert set(bench_report.PLOTS) <= names
    for name in bench_report.PLOTS:
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "| moderate | rules-only | 4 |" in (tmp_path / "summary.md").read_text()


def test_compare_finds_a_changed_row(tmp_path: Path) -> None:
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    rows = [_row("x", "none", s, "COMPLETED") for s in range(3)]
    bench_report.write_results(a, rows, ORDER)
    bench_report.write_results(b, rows, ORDER)
    assert bench_report.compare_results(a, b) == []
    assert main(["bench", "strategies", "--compare", str(a), str(b)]) == 0
    rows[1]["status"] = "FAILED"
    bench_report.write_results(b, rows, ORDER)
    diffs = bench_report.compare_results(a / "results.csv", b)
    assert len(diffs) == 1 and diffs[0].startswith("line 3:")
    assert main(["bench", "strategies", "--compare", str(a), str(b)]) == 3


def test_planner_report_renders_per_cell_and_per_run_rows(tmp_path: Path) -> None:
    (tmp_path / "scalability.csv").write_text(
        "objects,config,runs,solved,first_plan_s,best_plan_s,cost,length,time_limit_s\n"
        "1,fast,3,3,0.1,0.1,20,6,60\n3,fast,3,2,0.5,0.6,50,15,60\n"
        "1,default,1,1,0.2,0.3,18,6,60\n1,default,1,1,0.4,0.5,18,6,60\n")
    text = bench_report.write_planner_report(tmp_path).read_text()
    assert "| fast | 1 | 1 | 100 % [44, 100] | 0.100 |" in text
    assert "| fast | 3 | 1 | 67 % [21, 94] |" in text
    # two rows in one group: a mean with a t interval
    assert "| default | 1 | 2 | 100 % [34, 100] | 0.300 [-" in text
    with pytest.raises(Exception, match="none of"):
        bench_report.render_planner_report(tmp_path / "missing")


# ---- jobs and the CLI ----
def test_a_crashed_episode_is_an_error_row() -> None:
    row = run_job(EpisodeJob(3, OVERFULL, "rules-only", "none", 0))
    assert row["status"] == "ERROR" and row["task_index"] == 3
    assert row["message"].startswith("SimError: cannot place 14 objects")
    assert set(bench_report.RESULT_COLUMNS) | set(bench_report.TIMING_COLUMNS) <= set(row)


def test_the_shipped_task_set_holds_five_5_object_btt_tasks() -> None:
    from domains.catalogue import load_catalogue
    from domains.taskspec import parse_task

    lines = read_task_file("bench-5")
    assert len(lines) == 5
    catalogue = load_catalogue()
    places = set()
    for line in lines:
        task = parse_task(line.spec)
        assert task.test == "BTT"
        objects = [t for p in task.initial for t in p.object_types]
        assert len(objects) == 5, line
        # the stock 23 mm jaw grasps every object of the set
        assert all(catalogue[t].grasp_width <= catalogue.stock_jaw_m for t in objects), line
        places |= {p.place for p in (*task.initial, *task.goal)}
    assert places == {f"S{k}" for k in range(1, 8)}


def test_list_faults_prints_one_line_per_profile(capsys: pytest.CaptureFixture) -> None:
    from sim.faults import profile_names

    assert main(["bench", "strategies", "--list-faults"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == profile_names()
    assert any(line.startswith("transport-moderate") and "fuller" in line for line in lines)


def test_bad_arguments_name_the_value(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    out = str(tmp_path / "o")
    assert main(["bench", "strategies", "--strategies", "rules-only,nope", "--out", out]) == 1
    assert "unknown strategy 'nope'" in capsys.readouterr().err
    assert main(["bench", "strategies", "--faults", "none,awful", "--out", out]) == 1
    assert "unknown fault profile 'awful'" in capsys.readouterr().err
    bad = tmp_path / "tasks.txt"
    bad.write_text("# header\nBTT<initialsituation(<S1,R20>);goalsituation(<S9,R20>)>\n")
    assert main(["bench", "strategies", "--tasks", str(bad), "--out", out]) == 1
    assert f"{bad}:2:" in capsys.readouterr().err
    assert main(["bench", "strategies", "--backend", "ray", "--task", OVERFULL,
                 "--strategies", "rules-only", "--seeds", "1", "--out", out]) == 1
    assert "unknown backend 'ray'" in capsys.readouterr().err


def test_local_backend_survives_a_worker_that_dies() -> None:
    import functools
    import operator
    import os
    from concurrent.futures.process import BrokenProcessPool

    jobs = [functools.partial(abs, -1), functools.partial(os._exit, 3),
            functools.partial(abs, -2), functools.partial(abs, -3)]
    with bench_backends.LocalBackend(2) as backend:
        backend.submit(operator.call, jobs)
        got = dict(backend.results())
    assert set(got) == {0, 1, 2, 3}
    assert (got[0], got[2], got[3]) == (1, 2, 3)  # the neighbours ran again and finished
    assert isinstance(got[1], BrokenProcessPool)


def test_local_backend_cancel_leaves_only_running_jobs() -> None:
    import functools
    import operator
    import time

    with bench_backends.LocalBackend(1) as backend:
        backend.submit(operator.call, [functools.partial(time.sleep, 0.4)] * 5)
        stream = backend.results()
        first = next(stream)
        assert first == (0, None)
        time.sleep(0.1)  # the free worker has taken job 1 by now
        assert backend.cancel() == 3  # job 1 is running, 2..4 never started
        rest = list(backend.results())
    assert [index for index, _ in rest] == [1]


class _InterruptedBackend:
    """Runs the first job in-process, then acts as if Ctrl-C came while job 1 ran."""

    name = "interrupted"

    def __init__(self, workers: int, scheduler: str | None = None) -> None:
        self.stage = 0
        self.jobs: list[Any] = []

    def submit(self, fn: Any, jobs: Any) -> None:
        self.fn, self.jobs = fn, list(jobs)

    def results(self) -> Iterator[tuple[int, Any]]:
        if self.stage == 0:
            self.stage = 1
            yield 0, self.fn(self.jobs[0])
            raise KeyboardInterrupt
        yield 1, RuntimeError("worker died")  # the running job's worker failed

    def cancel(self) -> int:
        return len(self.jobs) - 2

    def abort(self) -> None:
        raise AssertionError("a single Ctrl-C must not abort")

    def __enter__(self) -> _InterruptedBackend:
        return self

    def __exit__(self, *exc: object) -> None:
        return None


def test_ctrl_c_keeps_the_finished_rows(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                        capsys: pytest.CaptureFixture) -> None:
    monkeypatch.setitem(bench_backends.BACKENDS, "interrupted", _InterruptedBackend)
    out = tmp_path / "out"
    code = main(["bench", "strategies", "--backend", "interrupted", "--task", OVERFULL,
                 "--strategies", "rules-only,replan-on-failure", "--seeds", "2",
                 "--out", str(out), "--quiet", "--no-plots"])
    assert code == 130
    rows = bench_report.read_results(out)
    assert [(r["strategy"], r["seed"]) for r in rows] == [("rules-only", 0),
                                                          ("rules-only", 1)]
    assert rows[1]["message"] == "RuntimeError: worker died"
    assert "INCOMPLETE: interrupted after 2 of 4 episodes" in (out / "summary.md").read_text()
    assert len((out / "episodes.jsonl").read_text().splitlines()) == 2
    assert "2 episodes dropped" in capsys.readouterr().err


# ---- real sweeps ----
def _sweep(tmp_path: Path, name: str, backend: str) -> Path:
    tasks = tmp_path / "tiny.txt"
    tasks.write_text(TINY_TASKS)
    out = tmp_path / name
    code = main(["bench", "strategies", "--tasks", str(tasks), "--strategies",
                 "rules-only,replan-on-failure", "--faults", "moderate", "--seeds", "2",
                 "--workers", "2", "--backend", backend, "--out", str(out), "--quiet",
                 "--budget", "150"])
    assert code == 0
    return out


@pytest.mark.slow
def test_local_and_dask_sweeps_write_the_same_results_csv(tmp_path: Path) -> None:
    local = _sweep(tmp_path, "local", "local")
    rows = bench_report.read_results(local)
    assert len(rows) == 2 * 2 * 2
    assert [(r["task_index"], r["strategy"], r["seed"]) for r in rows] == [
        (t, s, k) for t in (1, 2) for s in ("replan-on-failure", "rules-only") for k in (0, 1)]
    planner = [r for r in rows if r["strategy"] == "replan-on-failure"]
    assert all(r["status"] != "ERROR" and r["actions"] > 0 for r in rows)
    assert sum(r["status"] == "COMPLETED" for r in planner) >= 3
    assert all(r["wall_time_s"] > 0 and r["plans"] >= 1 for r in planner)
    assert all(r["cpu_time_s"] > 0 for r in rows)
    for name in (*bench_report.PLOTS, "summary.md", "timings.csv", "sweep.json"):
        assert (local / name).is_file(), name

    dask = _sweep(tmp_path, "dask", "dask")
    assert bench_report.compare_results(local, dask) == []
    assert (local / "results.csv").read_bytes() == (dask / "results.csv").read_bytes()
