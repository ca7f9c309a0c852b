"""Writing a trace does not change the episode: traced and untraced runs of one seed agree."""

from __future__ import annotations

from dataclasses import asdict

import pytest

from agent.episode import EpisodeConfig, run_episode
from domains.task_files import read_task_file

WALL = {"wall_time_s", "planning_time_s", "rules_time_s", "files", "trace_events"}


def _outcome(tmp_path, traced: bool, **kw) -> dict:
    cfg = EpisodeConfig(mode="kinematic", pictures=False,
                        out=tmp_path / "traced" if traced else None, **kw)
    summary = asdict(run_episode(cfg))
    return {k: v for k, v in summary.items() if k not in WALL}


@pytest.mark.parametrize(("task", "strategy", "faults", "seed"), [
    (5, "rules-only", "moderate", 1),  # a blocked wait while the law is stepped
    (2, "replan-on-failure", "navigation-moderate", 0),
])
def test_a_traced_episode_is_the_untraced_one(tmp_path, task, strategy, faults, seed):
    spec = read_task_file("bench-5")[task - 1].spec
    kw = {"task": spec, "strategy": strategy, "faults": faults, "seed": seed}
    assert _outcome(tmp_path, True, **kw) == _outcome(tmp_path, False, **kw)
