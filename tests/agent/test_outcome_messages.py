"""A reason for every outcome: a non-COMPLETED episode has a non-empty message naming
the goals not achieved and why, in summary.json, in `run --json` and in the bench row."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agent.cli.main import main
from agent.outcome import explain


def test_explain_is_never_empty_and_names_what_is_missing() -> None:
    assert explain("FAILED", "", "", [], "", "", None)
    text = explain("PARTIAL", "", "", ["1 x M20 at S5"], "pick m20-1 s1 failed: SLIPPED", "",
                   None)
    assert "not achieved: 1 x M20 at S5" in text and "SLIPPED" in text
    assert explain("TIMEOUT", "", "", ["1 x R20 at S5"], "", "", 5.0).startswith(
        "sim-time budget of 5 s spent")
    kb = "no usable M20 left (m20-1 lost)"
    assert explain("FAILED", "", kb, ["1 x M20 at S5"], "x", "y", None).startswith(kb)


@pytest.mark.slow
def test_a_timed_out_episode_says_why_everywhere(tmp_path: Path,
                                                 capsys: pytest.CaptureFixture) -> None:
    from agent.bench.strategies import EpisodeJob, run_job

    out = tmp_path / "out"
    code = main(["run", "--mode", "kinematic", "--budget", "5", "--quiet", "--json",
                 "--out", str(out)])
    assert code == 3
    printed = json.loads(capsys.readouterr().out)
    on_disk = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert printed["status"] == on_disk["status"] == "TIMEOUT"
    assert printed["message"] == on_disk["message"]
    assert on_disk["message"].startswith("sim-time budget of 5 s spent; not achieved: ")
    row = run_job(EpisodeJob(1, "default", "rules-only", "none", 0, "kinematic", 5.0))
    assert row["status"] == "TIMEOUT" and "not achieved" in row["message"]


@pytest.mark.slow
def test_the_wall_clock_limit_ends_the_episode(tmp_path: Path,
                                               capsys: pytest.CaptureFixture) -> None:
    # dynamic physics: the default episode takes tens of wall seconds, far beyond 3 s
    code = main(["run", "--mode", "dynamic", "--wall-limit", "3", "--quiet", "--json",
                 "--out", str(tmp_path / "out")])
    assert code == 3
    summary = json.loads(capsys.readouterr().out)
    assert summary["status"] == "TIMEOUT"
    assert summary["message"].startswith("wall-clock limit of 3 s reached")
    assert summary["wall_time_s"] < 60
