"""rules/strategies.yaml: names, files, params; unknown names; adding a strategy."""

from __future__ import annotations

from pathlib import Path

import pytest
from kb_scenarios import TASK_2016
from scripted_skills import ScriptedSkills, drive

from agent.kb.executive import Executive
from agent.kb.snapshot import assert_world
from agent.kb.strategies import get_strategy, load_strategies
from domains.errors import AgentError, ConfigError, RulesError
from domains.taskspec import parse_task
from domains.world import WorldState
from planning.randomtask import random_world
from planning.reference import load_cost_table


def test_registry_lists_the_strategies() -> None:
    known = load_strategies()
    assert set(known) == {"replan-on-failure", "retry-then-replan", "replan-on-mismatch",
                          "give-up-after-k", "rules-only", "revalidate-suffix", "learned-costs",
                          "revalidate-learned"}
    assert known["learned-costs"].params["cost-model"] == "expected"
    assert known["rules-only"].expansion == "rules"
    assert known["retry-then-replan"].params["max-retries"] == 2
    files = [p.name for p in known["replan-on-mismatch"].rule_files()]
    assert files[:2] == ["saliences.clp", "templates.clp"] and files[-1] == "replan-on-mismatch.clp"
    assert "expand-planner.clp" in files
    assert "expand-planner.clp" not in [p.name for p in known["rules-only"].rule_files()]


def test_unknown_strategy_lists_the_known_ones() -> None:
    with pytest.raises(ConfigError, match=r"unknown strategy 'yolo'; known strategies: "
                                          r"give-up-after-k, learned-costs, replan-on-failure"):
        get_strategy("yolo")
    with pytest.raises(ConfigError, match="unknown strategy"):
        Executive("yolo")


def test_malformed_entries(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("x:\n  expansion: magic\n  files: []\n", encoding="utf-8")
    with pytest.raises(ConfigError, match=r"strategy 'x': expansion 'magic' is not one of"):
        load_strategies(path)
    path.write_text("x:\n  expansion: planner\n  files: [strategies/none.clp]\n",
                    encoding="utf-8")
    with pytest.raises(ConfigError, match=r"rule file\(s\) not found: strategies/none.clp"):
        load_strategies(path)
    path.write_text("x: [1\n", encoding="utf-8")
    with pytest.raises(ConfigError, match=rf"{path}:\d+:\d+: not valid YAML"):
        load_strategies(path)


def test_broken_strategy_file_refuses_to_start(tmp_path: Path) -> None:
    (tmp_path / "strategies").mkdir()
    (tmp_path / "strategies" / "broken.clp").write_text("(defrule oops\n  =>\n  (bogus))\n",
                                                        encoding="utf-8")
    (tmp_path / "s.yaml").write_text("broken:\n  expansion: planner\n"
                                     "  files: [strategies/broken.clp]\n", encoding="utf-8")
    with pytest.raises(Exception, match=r"broken.clp:3: Missing function declaration"):
        Executive("broken", strategies_path=tmp_path / "s.yaml")


def test_adding_a_strategy_is_a_clp_file_and_a_yaml_entry(tmp_path: Path) -> None:
    """A new strategy: 'stop-on-failure' ends the task at the first failure (no replan)."""
    (tmp_path / "strategies").mkdir()
    (tmp_path / "strategies" / "log-failures.clp").write_text(
        "(defrule note-failed-goal\n"
        "  (goal (id ?id) (mode EVALUATED) (outcome FAILED))\n"
        "  =>\n"
        "  (log-info \"goal \" ?id \" failed; not replanning\"))\n", encoding="utf-8")
    (tmp_path / "s.yaml").write_text(
        "stop-on-failure:\n  expansion: planner\n  files: [strategies/log-failures.clp]\n"
        "  params: {max-goals: 3}\n", encoding="utf-8")
    from scripted_skills import Script

    ex = Executive("stop-on-failure", strategies_path=tmp_path / "s.yaml",
                   costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    drive(ex, ScriptedSkills([Script("pick", ["GRASP_FAILED"], arg="o1-1")]))
    assert [g.outcome for g in ex.status().goals] == ["FAILED"]
    assert ex.status().state == "FAILED"


def test_a_strategy_may_name_its_own_planner_configurations(tmp_path: Path) -> None:
    (tmp_path / "strategies").mkdir()
    (tmp_path / "strategies" / "none.clp").write_text(";; nothing\n", encoding="utf-8")
    entry = "x:\n  expansion: planner\n  files: [strategies/none.clp]\n  params: {{{}}}\n"
    path = tmp_path / "s.yaml"
    path.write_text(entry.format("planner-config: lama-first, replan-config: bounded"),
                    encoding="utf-8")
    ex = Executive("x", strategies_path=path, planner_config="fast", replan_config="fast")
    assert (ex.expansion.config, ex.expansion.replan_config) == ("lama-first", "bounded")
    path.write_text(entry.format("replan-config: nope"), encoding="utf-8")
    with pytest.raises(RulesError, match=r"strategy x: param replan-config: .*'nope'"):
        Executive("x", strategies_path=path)
    path.write_text(entry.format("planner-config: anytime"), encoding="utf-8")
    with pytest.raises(RulesError, match=r"strategy x: param planner-config: 'anytime' runs "
                                         r"until its time limit"):
        Executive("x", strategies_path=path)


def test_learned_costs_plans_large_tasks_with_its_large_config(monkeypatch) -> None:
    # cost-aware's exhaustive w = 1 phase took 13-45 s at 25 objects: above `large-objects`
    # (10) learned-costs plans with `bounded`, decided by the task's size alone.
    import planning.pipeline

    ex = Executive("learned-costs", costs=load_cost_table())
    assert (ex.expansion.large_config, ex.expansion.large_objects) == ("bounded", 10)
    calls: list[tuple[int, str]] = []

    def record(world: WorldState, **kw: object) -> None:
        calls.append((len(world.objects), str(kw["config"])))
        raise AgentError("recorded")

    monkeypatch.setattr(planning.pipeline, "plan_world", record)
    for n in (10, 11):
        ex.gateway.reset()
        assert_world(ex.gateway, random_world(n, seed=1, places=("s1", "s2", "s3")),
                     load_cost_table())
        ex.gateway.assert_fact("goal", id=1)
        ex.expansion(1)
    assert calls == [(10, "cost-aware"), (11, "bounded")]
