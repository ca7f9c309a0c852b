"""The skill benchmark runs the scenario and tabulates medians (one kinematic run)."""

from __future__ import annotations

import argparse

from agent.bench import skills as bench


def test_bench_kinematic_single_run(capsys):
    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    assert bench.run(parser.parse_args(["--runs", "1", "--modes", "kinematic"])) == 0
    text = capsys.readouterr().out
    rows = [line for line in text.splitlines() if line.startswith("| ") and "kinematic" in line]
    assert [r.split("|")[1].strip() for r in rows] == [
        "move_base_safe", "perceive_location", "pick", "stage", "unstage", "place", "insert"]
    for row in rows:
        cells = [c.strip() for c in row.split("|")[1:-1]]
        assert float(cells[2]) > 0 and float(cells[3]) > 0 and cells[5] == "0", row
