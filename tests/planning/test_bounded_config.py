"""`bounded` (the episodes' first-plan config) stops by itself, well inside the episode's
planner time limit, up to 25 objects: its plans cannot depend on the machine's speed."""

from __future__ import annotations

import pytest

from planning.fd import PlanStatus
from planning.pipeline import plan_world, world_costs
from planning.randomtask import random_world

EPISODE_TIME_LIMIT_S = 20.0  # agent.episode.EpisodeConfig.planner_time_limit_s


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_bounded_first_plan_at_25_objects_ends_by_itself(seed, monkeypatch):
    monkeypatch.setenv("YOUBOT_AGENT_NO_CACHE", "1")  # time the planner, not the cache
    world = random_world(25, seed=1000 * seed + 25)
    result = plan_world(world, costs=world_costs(), config="bounded",
                        time_limit_s=EPISODE_TIME_LIMIT_S)
    assert result.status is PlanStatus.SOLVED and result.valid, result.reason
    assert result.exit_code == 0  # every phase ran to its end: no limit stopped it
    assert result.planning_time_s < EPISODE_TIME_LIMIT_S / 2
    costs = [c for _, c in result.anytime]
    assert costs == sorted(costs, reverse=True) and result.cost == costs[-1]


def test_episode_default_planner_limit_matches():
    from agent.episode import EpisodeConfig

    assert EpisodeConfig().planner_time_limit_s == EPISODE_TIME_LIMIT_S
    assert EpisodeConfig().planner_config == "bounded"
