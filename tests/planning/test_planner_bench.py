"""`youbot-agent bench planner` on a tiny subset writes both CSVs and both plots."""

from __future__ import annotations

import csv

import pytest

from agent.bench import planner_user as user
from agent.cli.main import main
from domains.errors import ConfigError


def test_tiny_bench_writes_csv_and_png(tmp_path, capsys):
    code = main(["bench", "planner", "--configs", "fast", "2016-c2-w5", "--sizes", "2",
                 "--runs", "1", "--time-limit", "5", "--costs", "1", "3",
                 "--cost-range-configs", "fast", "--out", str(tmp_path)])
    assert code == 0
    rows = list(csv.DictReader((tmp_path / "scalability.csv").read_text().splitlines()))
    assert [(r["objects"], r["config"], r["solved"]) for r in rows] == [
        ("2", "fast", "1"), ("2", "2016-c2-w5", "1")]
    assert all(int(float(r["cost"])) > 0 for r in rows)
    ranges = list(csv.DictReader((tmp_path / "cost_range.csv").read_text().splitlines()))
    assert [r["status"] for r in ranges] == ["SOLVED", "SOLVED"]
    assert int(ranges[0]["length"]) >= 9 * 4  # 9 objects: pick, stage, unstage, place/insert
    assert (tmp_path / "scalability.png").stat().st_size > 0
    assert (tmp_path / "cost_range.png").stat().st_size > 0


def test_user_pddl_mode_compares_configs_on_plain_files(tmp_path, capsys):
    refs = tmp_path / "refs.csv"
    code = main(["bench", "planner", "--user-pddl", "--configs", "default", "lama",
                 "--sizes", "3", "--runs", "1", "--first-run", "2", "--checkpoints", "1", "3",
                 "--references", str(refs), "--write-references", "--out", str(tmp_path)])
    assert code == 0
    rows = list(csv.DictReader((tmp_path / "user_pddl.csv").read_text().splitlines()))
    assert [(r["objects"], r["seed"], r["config"], r["status"]) for r in rows] == [
        ("3", "2003", "default", "SOLVED"), ("3", "2003", "lama", "SOLVED")]
    best = int(rows[0]["best_known"])
    assert best == min(int(r["cost_3s"]) for r in rows)
    assert all(float(r["ratio_3s"]) >= 1.0 for r in rows)
    assert [p.name for p in (tmp_path / "problems").glob("*.pddl")] == ["atwork-03-2003.pddl"]
    summary = (tmp_path / "user_pddl_summary.csv").read_text()
    assert "first_plan_s" in summary and "ratio_3s" in summary
    known = user.load_references(refs)
    assert [(r["seed"], int(r["cost"])) for r in known.values()] == [("2003", best)]
    assert user.problem_key(tmp_path / "problems" / "atwork-03-2003.pddl") in known
    # a lower reference found later: --rescore rates the same rows against it, no planning
    refs.write_text(refs.read_text().replace(f",{best},", f",{best - 2},"))
    again = tmp_path / "again"
    assert main(["bench", "planner", "--user-pddl", "--rescore", str(tmp_path / "user_pddl.csv"),
                 "--references", str(refs), "--out", str(again)]) == 0
    rescored = list(csv.DictReader((again / "user_pddl.csv").read_text().splitlines()))
    assert [r["best_known"] for r in rescored] == [str(best - 2)] * 2
    assert [r["cost_3s"] for r in rescored] == [r["cost_3s"] for r in rows]
    assert float(rescored[0]["ratio_3s"]) == round(int(rows[0]["cost_3s"]) / (best - 2), 4)


def test_references_keep_the_lower_cost_and_the_comments(tmp_path):
    refs = tmp_path / "refs.csv"
    refs.write_text("# made by hand\nproblem,sha256,objects,seed,cost,source\n"
                    "p1,aaaa,25,25,140,old\np2,bbbb,25,1025,126,old\n")
    rows = [{"problem": "p1", "sha256": "aaaa", "objects": 25, "seed": 25, "best_known": 150},
            {"problem": "p2", "sha256": "bbbb", "objects": 25, "seed": 1025, "best_known": 120},
            {"problem": "p3", "sha256": "cccc", "objects": 5, "seed": 5, "best_known": 44}]
    assert user.merge_references(refs, rows, "new") == 2
    known = user.load_references(refs)
    assert {k: (r["cost"], r["source"]) for k, r in known.items()} == {
        "aaaa": ("140", "old"), "bbbb": ("120", "new"), "cccc": ("44", "new")}
    assert refs.read_text().startswith("# made by hand\n")
    refs.write_text("problem,sha256,objects,seed,cost,source\np1,aaaa,25,25,lots,old\n")
    with pytest.raises(ConfigError, match=r"row 2: needs sha256 and an integer cost"):
        user.load_references(refs)
