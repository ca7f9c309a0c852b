"""Tests of `youbot-agent parse-task`: JSON output, task files, one-line errors, exit codes."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from agent.cli.main import main


def test_json_output_for_a_btt(capsys: pytest.CaptureFixture[str]) -> None:
    spec = "BTT<initialsituation(<S1,(M20,R20)>);goalsituation(<S5,line(M20,R20)>)>"
    assert main(["parse-task", spec, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["test"] == "BTT"
    assert data["goals"] == [{"place": "S5", "object_type": "M20", "config": "line"},
                             {"place": "S5", "object_type": "R20", "config": "line"}]


def test_json_output_for_a_bnt_and_world(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["parse-task", "BNT<(S5,S,3)(S6,N,2)>", "--json", "--world"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["waypoints"] == [{"place": "S5", "orientation": "S", "pause": 3},
                                 {"place": "S6", "orientation": "N", "pause": 2}]
    assert data["world"]["robot_at"] == "start"


def test_task_file_prints_one_json_object_per_line(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["parse-task", "@formats", "--json"]) == 0
    rows = [json.loads(line) for line in capsys.readouterr().out.splitlines()]
    assert {r["test"] for r in rows} == {"BTT", "BMT", "BNT", "PPT"}


def test_default_and_text_output(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["parse-task", "default", "--world"]) == 0
    out = capsys.readouterr().out
    assert "deliver to S5" in out and '"r20-1": "s1"' in out


def test_bad_line_in_a_task_file_names_file_line_and_column(tmp_path, capsys) -> None:
    tasks = tmp_path / "tasks.txt"
    tasks.write_text("# comment\nBNT<(S5,S,3)>\n\nBNT<(S5,S,3)(S9,N,1)>\n")
    assert main(["parse-task", f"@{tasks}"]) == 1
    captured = capsys.readouterr()
    assert captured.out == ""  # nothing printed before the error
    assert captured.err.strip() == (
        f"youbot-agent parse-task: error: {tasks}:4: unknown place 'S9' at column 14 "
        "(arena 2015 has: START, S1, S2, S3, S4, S5, S6, S7, EXIT, D1, D2, T1, T2, T3, T4, "
        "C1, PP1)")


def test_missing_task_file_is_a_one_line_error(tmp_path, capsys) -> None:
    assert main(["parse-task", f"@{tmp_path / 'none.txt'}"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot read task file" in err[0]


def test_subprocess_malformed_string_exits_1_with_one_line() -> None:
    spec = "BTT<initialsituation(<PP1,(R20.M20)>);goalsituation(<S5,(R20,M20)>)>"
    proc = subprocess.run([sys.executable, "-m", "agent", "parse-task", spec],
                          capture_output=True, text=True, timeout=60, check=False)
    assert proc.returncode == 1
    assert proc.stdout == ""
    assert proc.stderr.strip() == ("youbot-agent parse-task: error: expected ',' or ')' "
                                   "at column 31 (found '.')")


def test_subprocess_json() -> None:
    proc = subprocess.run([sys.executable, "-m", "agent", "parse-task",
                           "PPT<S3,(S40_40_B,F20_20_G),PP1>", "--json"],
                          capture_output=True, text=True, timeout=60, check=True)
    data = json.loads(proc.stdout)
    assert data["test"] == "PPT"
    assert [g["object_type"] for g in data["goals"]] == ["S40_40_B", "F20_20_G"]
