"""`youbot-agent check-rules` and `youbot-agent bench kb`."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agent.bench.kb import measure
from agent.cli.main import main


def test_check_rules_reports_file_line_and_exits_nonzero(
        tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    bad = tmp_path / "bad.clp"
    bad.write_text("(defrule broken\n  (wm-fact (predicate on)\n  =>\n  (printout t 1))\n",
                   encoding="utf-8")
    assert main(["check-rules", str(bad)]) == 1
    err = capsys.readouterr().err
    assert f"{bad}:1: unbalanced parentheses" in err  # where the construct starts


def test_check_rules_accepts_the_shipped_rules(capsys: pytest.CaptureFixture) -> None:
    assert main(["check-rules"]) == 0
    assert "every strategy loaded without errors" in capsys.readouterr().out


def test_check_rules_on_a_good_file(tmp_path: Path, capsys: pytest.CaptureFixture) -> None:
    good = tmp_path / "good.clp"
    good.write_text("(defrule note (wm-fact (predicate on) (args ?o ?l))\n  =>\n"
                    "  (log-info ?o \" on \" ?l))\n", encoding="utf-8")
    assert main(["check-rules", str(good)]) == 0


def test_bench_kb_keys_and_figures() -> None:
    result = measure(runs=1, facts=2000)
    for key in ("fact_changes_per_s", "rule_firings_per_s", "replan_latency_ms_median"):
        assert isinstance(result[key], float) and result[key] > 0, key
    assert result["replan_latency_ms_median"] < 5000
    json.dumps(result)


def test_bench_kb_cli_json(capsys: pytest.CaptureFixture) -> None:
    assert main(["bench", "kb", "--json", "--runs", "1", "--facts", "1000"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert {"fact_changes_per_s", "rule_firings_per_s", "replan_latency_ms_median"} <= set(data)
