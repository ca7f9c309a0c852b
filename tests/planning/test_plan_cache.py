"""The on-disk plan cache: a second identical call reuses the plan, validated again; only
results that stop by themselves are stored; a corrupted entry is caught by validation."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from planning import pipeline, plan_cache
from planning.configs import get_config
from planning.fd import PlanStatus
from planning.pipeline import plan_world


@pytest.fixture
def cache(tmp_path: Path, monkeypatch) -> Path:
    root = tmp_path / "cache"
    monkeypatch.setenv("YOUBOT_AGENT_CACHE_DIR", str(root))
    monkeypatch.delenv("YOUBOT_AGENT_NO_CACHE", raising=False)
    return root


def _entries(root: Path) -> list[Path]:
    return sorted((root / "plans").rglob("*.json")) if (root / "plans").exists() else []


def _no_planner(*_args, **_kwargs):
    raise AssertionError("the planner ran although the cache holds this problem")


def test_second_call_reuses_the_plan_without_running_the_planner(cache, ref_costs,
                                                                  monkeypatch):
    from planning.reference import reference_world

    first = plan_world(reference_world(), costs=ref_costs, config="bounded", time_limit_s=20)
    assert first.status is PlanStatus.SOLVED and first.valid
    assert len(_entries(cache)) == 1
    monkeypatch.setattr(pipeline, "run_planner", _no_planner)
    again = plan_world(reference_world(), costs=ref_costs, config="bounded", time_limit_s=20)
    assert again.valid and again.plan == first.plan and again.cost == first.cost
    assert again.anytime and [c for _, c in again.anytime] == [c for _, c in first.anytime]


def test_key_changes_with_problem_config_and_domain(ref_costs):
    from planning.problem import write_problem
    from planning.reference import reference_world

    text = write_problem(reference_world(), ref_costs, variant="compact").text
    bounded, fast = get_config("bounded"), get_config("fast")
    key = plan_cache.plan_key("(define (domain d))", text, bounded)
    assert key == plan_cache.plan_key("(define (domain d))", text, bounded)
    assert key != plan_cache.plan_key("(define (domain d))", text, fast)
    assert key != plan_cache.plan_key("(define (domain e))", text, bounded)
    assert key != plan_cache.plan_key("(define (domain d))", text + " ", bounded)


def test_anytime_configs_are_not_cached(cache, ref_costs):
    from planning.reference import reference_world

    result = plan_world(reference_world(), costs=ref_costs, config="default", time_limit_s=1)
    assert result.valid
    assert not plan_cache.cacheable(get_config("default"))
    assert _entries(cache) == []


def test_no_cache_env_turns_it_off(cache, ref_costs, monkeypatch):
    from planning.reference import reference_world

    monkeypatch.setenv("YOUBOT_AGENT_NO_CACHE", "1")
    assert plan_world(reference_world(), costs=ref_costs, config="fast").valid
    assert _entries(cache) == []


def test_a_corrupted_cached_plan_is_rejected_by_validation(cache, ref_costs, monkeypatch):
    from planning.reference import reference_world

    plan_world(reference_world(), costs=ref_costs, config="fast", time_limit_s=20)
    (entry,) = _entries(cache)
    data = json.loads(entry.read_text())
    data["plans"][-1]["actions"] = data["plans"][-1]["actions"][1:]  # drop the first step
    entry.write_text(json.dumps(data))
    monkeypatch.setattr(pipeline, "run_planner", _no_planner)
    result = plan_world(reference_world(), costs=ref_costs, config="fast", time_limit_s=20)
    assert result.status is PlanStatus.ERROR and not result.valid
    assert "invalid" in result.reason


def test_an_unreadable_entry_is_ignored(cache, ref_costs):
    from planning.reference import reference_world

    plan_world(reference_world(), costs=ref_costs, config="fast", time_limit_s=20)
    (entry,) = _entries(cache)
    entry.write_text("{not json")
    result = plan_world(reference_world(), costs=ref_costs, config="fast", time_limit_s=20)
    assert result.valid
    assert json.loads(entry.read_text())["format"] == plan_cache.FORMAT  # rewritten
