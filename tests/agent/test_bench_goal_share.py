"""The report's goal share: a task without goals is not 0 % achieved when it completed."""

from __future__ import annotations

from agent.bench.report import goal_share, summarize


def _row(status: str, total: int, achieved: int, seed: int) -> dict:
    return {"task_index": 1, "task": "t", "strategy": "rules-only", "faults": "none",
            "seed": seed, "mode": "kinematic", "status": status, "goals_total": total,
            "goals_achieved": achieved, "sim_time_s": 10.0, "wall_time_s": 0.1,
            "goals_ceiling": total, "score": 100, "score_2016": 100, "failed_actions": 0,
            "replans": 0}


def test_goal_share_of_tasks_with_and_without_goals():
    assert goal_share(_row("PARTIAL", 4, 3, 0)) == 0.75
    assert goal_share(_row("COMPLETED", 0, 0, 0)) == 1.0  # BNT: nothing to place
    assert goal_share(_row("FAILED", 0, 0, 0)) == 0.0
    assert goal_share(_row("ERROR", 0, 0, 0)) == 0.0  # an error row has goals_total 0


def test_summary_counts_a_completed_navigation_task_as_all_goals():
    rows = [_row("COMPLETED", 0, 0, 0), _row("COMPLETED", 2, 2, 1)]
    (cell,) = summarize(rows, ["none"])
    assert cell.goal_share.value == 1.0
