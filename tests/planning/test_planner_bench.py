"""`youbot-agent bench planner` on a tiny subset writes both CSVs and both plots."""

from __future__ import annotations

import csv

from agent.cli.main import main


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
    code = main(["bench", "planner", "--user-pddl", "--configs", "default", "lama",
                 "--sizes", "3", "--runs", "1", "--checkpoints", "1", "3", "--out", str(tmp_path)])
    assert code == 0
    rows = list(csv.DictReader((tmp_path / "user_pddl.csv").read_text().splitlines()))
    assert [(r["objects"], r["config"], r["status"]) for r in rows] == [
        ("3", "default", "SOLVED"), ("3", "lama", "SOLVED")]
    best = int(rows[0]["best_known"])
    assert best == min(int(r["cost_3s"]) for r in rows)
    assert all(float(r["ratio_3s"]) >= 1.0 for r in rows)
    assert len(list((tmp_path / "problems").glob("*.pddl"))) == 1
    summary = (tmp_path / "user_pddl_summary.csv").read_text()
    assert "first_plan_s" in summary and "ratio_3s" in summary
