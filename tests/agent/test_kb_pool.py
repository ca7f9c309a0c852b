"""A released gateway serves the next executive of the same rule files: exactly as a new one.

`Gateway.with_files` hands out a released gateway (`Executive.close`) whose files had the
same paths and bytes; the reference is the plain construction (a new environment, the
files loaded, reset), which an empty pool gives. Real CLIPS and Fast Downward; the skills
are the scripted test doubles of kb_scenarios."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from kb_scenarios import TASK_2016, scenario
from scripted_skills import drive

import agent.kb.gateway as gateway_module
from agent.kb.executive import Executive
from agent.kb.gateway import Gateway
from agent.kb.strategies import Strategy
from domains.errors import RulesError
from domains.taskspec import parse_task
from planning.reference import load_cost_table


@pytest.fixture(autouse=True)
def empty_pool(monkeypatch):
    monkeypatch.setattr(gateway_module, "_POOL", [])


def _play(strategy: str | Strategy, name: str) -> tuple[Executive, list, dict, object]:
    ex = Executive(strategy, costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    drive(ex, scenario(name))
    return ex, ex.events, ex.dump(), ex.status()


@pytest.mark.parametrize(("strategy", "name"), [("replan-on-failure", "pick-fails-once"),
                                                ("rules-only", "lost-from-platform"),
                                                ("revalidate-suffix", "lost-from-platform")])
def test_a_reused_gateway_plays_exactly_as_a_new_one(strategy: str, name: str) -> None:
    first, events, dump, status = _play(strategy, name)  # a new gateway: the reference
    used = first.gateway
    first.close()
    again, events2, dump2, status2 = _play(strategy, name)
    assert again.gateway is used  # reused, not rebuilt
    assert (events2, dump2, status2) == (events, dump, status)
    assert again.gateway.id_counter == used.id_counter


def test_a_closed_executive_says_so_and_keeps_its_results() -> None:
    ex, events, _dump, _status = _play("replan-on-failure", "all-success")
    ex.close()
    assert ex.events == events and ex.executed_actions()
    with pytest.raises(RulesError, match="this executive was closed"):
        ex.status()


def test_an_edited_rule_file_gets_a_new_gateway(tmp_path: Path) -> None:
    first = Executive("replan-on-failure", costs=load_cost_table())
    files = first.strategy.rule_files()
    used = first.gateway
    first.close()
    mine = tmp_path / files[-1].name
    shutil.copyfile(files[-1], mine)
    same = Gateway.with_files([*files[:-1], mine])
    assert same is not used  # another path: another key
    same.release()
    assert Gateway.with_files([*files[:-1], mine]) is same
    same.release()
    mine.write_text(mine.read_text(encoding="utf-8") + "\n(defrule extra-rule \"new\" "
                    "(task (state COMPLETED)) => (log-info done))\n", encoding="utf-8")
    edited = Gateway.with_files([*files[:-1], mine])
    assert edited is not same
    assert edited.constructs.rule("extra-rule") is not None
    assert same.constructs.rule("extra-rule") is None


def test_a_file_calling_a_setting_is_never_reused(tmp_path: Path) -> None:
    rules = tmp_path / "r.clp"
    rules.write_text("(deftemplate item (slot n))\n(defrule r (item (n ?n)) => "
                     "(set-strategy breadth))\n", encoding="utf-8")
    gw = Gateway.with_files([rules])
    gw.release()
    assert Gateway.with_files([rules]) is not gw


def test_a_watched_or_failed_gateway_is_never_reused(tmp_path: Path) -> None:
    rules = tmp_path / "r.clp"
    rules.write_text("(deftemplate item (slot n))\n(defrule r (item (n ?n)) => "
                     "(bind ?x (/ ?n 0)))\n", encoding="utf-8")
    watched = Gateway.with_files([rules])
    watched.watch(lambda _line: None)
    watched.release()
    assert Gateway.with_files([rules]) is not watched
    failed = Gateway.with_files([rules])
    failed.assert_fact("item", n=1)
    with pytest.raises(RulesError):
        failed.run()
    failed.release()
    assert Gateway.with_files([rules]) is not failed
    clean = Gateway.with_files([rules])
    clean.release()
    assert Gateway.with_files([rules]) is clean
