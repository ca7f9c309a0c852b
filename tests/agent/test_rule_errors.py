"""A rule whose actions fail is an outcome: RuleRuntimeError naming the rule and its
file:line; an episode ends with status ERROR, the rule in summary.json and a
`rule-error` trace event. Ctrl-C inside a Python function that rules call is not
swallowed (the gateway re-raises any BaseException)."""

from __future__ import annotations

import json
import shutil
import signal
from pathlib import Path

import pytest

from agent.kb.gateway import Gateway, RuleRuntimeError
from agent.trace import read_trace
from domains import interrupts
from domains.paths import rules_dir

FIXTURE = Path(__file__).resolve().parents[1] / "fixtures" / "hostile" / "rules" / \
    "divide-by-zero.clp"


def _gateway() -> Gateway:
    gw = Gateway()
    gw.load([rules_dir() / "core" / "templates.clp", FIXTURE])
    gw.reset()
    return gw


def test_a_failing_rule_raises_with_its_name_and_place() -> None:
    gw = _gateway()
    gw.assert_fact("task", kind="BTT")
    with pytest.raises(RuleRuntimeError) as info:
        gw.run(100)
    assert info.value.rule == "divide-by-zero"
    assert info.value.where == f"{FIXTURE}:2"
    assert "divide by zero" in info.value.detail.lower()


@pytest.mark.parametrize("raised", [KeyboardInterrupt(), interrupts.Interrupted(
    signal.SIGTERM), SystemExit(3)])
def test_a_base_exception_in_a_callback_is_re_raised(tmp_path: Path,
                                                     raised: BaseException) -> None:
    rule = tmp_path / "call.clp"
    rule.write_text("(defrule call (declare (salience 10)) (task) => (log-info \"x\"))\n"
                    "(defrule after (task) => (log-info \"after\"))\n", encoding="utf-8")
    calls = []

    def handler(*args: object) -> None:
        calls.append(args)
        raise raised

    gw = Gateway({"log-info": handler})
    gw.load([rules_dir() / "core" / "templates.clp", rule])
    gw.reset()
    gw.assert_fact("task", kind="BTT")
    with pytest.raises(type(raised)):
        gw.run(100)
    assert calls == [("x",)]  # the engine halted after the rule: `after` never fired


@pytest.mark.slow
def test_an_episode_with_a_failing_rule_ends_in_error(tmp_path: Path,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    from agent.episode import EpisodeConfig, run_episode

    data = tmp_path / "data"
    (data / "strategies").mkdir(parents=True)
    shutil.copy(FIXTURE, data / "strategies" / FIXTURE.name)
    (data / "strategies.yaml").write_text(
        "broken:\n  description: replan-on-failure plus a rule that divides by zero\n"
        "  expansion: planner\n"
        f"  files: [{rules_dir() / 'strategies' / 'replan-on-failure.clp'}, "
        f"strategies/{FIXTURE.name}]\n  params: {{max-goals: 10}}\n", encoding="utf-8")
    monkeypatch.setenv("YOUBOT_AGENT_DATA", str(data))
    out = tmp_path / "out"
    summary = run_episode(EpisodeConfig(strategy="broken", mode="kinematic", out=out,
                                        pictures=False))
    assert summary.status == "ERROR"
    assert "divide-by-zero" in summary.message and f"{FIXTURE.name}:2" in summary.message
    on_disk = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert on_disk["status"] == "ERROR" and on_disk["message"] == summary.message
    errors = [e for e in read_trace(out / "trace.jsonl") if e["kind"] == "rule-error"]
    assert len(errors) == 1 and errors[0]["rule"] == "divide-by-zero"
    assert errors[0]["where"].endswith(f"{FIXTURE.name}:2")


def test_a_refused_strategy_file_leaves_an_error_summary(tmp_path: Path,
                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    from agent.episode import EpisodeConfig, run_episode
    from domains.errors import RulesError

    data = tmp_path / "data"
    (data / "strategies").mkdir(parents=True)
    evil = FIXTURE.parent / "system-in-defglobal.clp"
    shutil.copy(evil, data / "strategies" / evil.name)
    (data / "strategies.yaml").write_text(
        f"evil:\n  expansion: planner\n  files: [strategies/{evil.name}]\n", encoding="utf-8")
    monkeypatch.setenv("YOUBOT_AGENT_DATA", str(data))
    monkeypatch.chdir(tmp_path)
    out = tmp_path / "out"
    with pytest.raises(RulesError, match=r"system-in-defglobal\.clp:2: \(system \.\.\.\)"):
        run_episode(EpisodeConfig(strategy="evil", mode="kinematic", out=out, pictures=False))
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    assert summary["status"] == "ERROR" and "not allowed" in summary["message"]
    assert not (tmp_path / "youbot-agent-PWNED").exists()
