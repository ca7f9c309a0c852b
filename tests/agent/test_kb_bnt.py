"""Basic navigation (BNT) in the knowledge base: waypoints in order, for every strategy.

Real CLIPS with the shipped rules; the skills are scripted test doubles.
"""

from __future__ import annotations

import pytest
from scripted_skills import Script, ScriptedSkills, drive

from agent.kb.executive import Executive
from agent.kb.strategies import load_strategies
from domains.taskspec import parse_task

BNT = "BNT<(S5,S,3)(S6,N,3)(S7,N,3)(S3,S,3)>"
EXPECTED = [
    "move_base_safe start s5 youbot gripper", "align_base s5 heading-s pause-3 youbot gripper",
    "move_base_safe s5 s6 youbot gripper", "align_base s6 heading-n pause-3 youbot gripper",
    "move_base_safe s6 s7 youbot gripper", "align_base s7 heading-n pause-3 youbot gripper",
    "move_base_safe s7 s3 youbot gripper", "align_base s3 heading-s pause-3 youbot gripper",
]


def _run(strategy: str, scripts: list[Script]) -> tuple[Executive, list[str]]:
    ex = Executive(strategy)
    ex.start(parse_task(BNT))
    skills = ScriptedSkills(scripts)
    drive(ex, skills)
    return ex, [" ".join((r.action, *r.args)) for r in skills.requests]


@pytest.mark.parametrize("strategy", sorted(load_strategies()))
def test_bnt_visits_waypoints_in_order(strategy: str) -> None:
    ex, requests = _run(strategy, [])
    assert requests == EXPECTED
    waypoints = sorted(ex.gateway.facts("task-waypoint"), key=lambda f: f["index"])
    assert [str(w["state"]) for w in waypoints] == ["VISITED"] * 4
    assert ex.status().state == "COMPLETED"


def test_failed_drive_replans_from_the_first_open_waypoint() -> None:
    ex, requests = _run("replan-on-failure", [Script("move_base_safe", ["NAV_BLOCKED"],
                                                     arg="s6")])
    # s5 was visited; the drive to s6 failed once; the new plan starts at s5 towards s6
    assert requests[:3] == EXPECTED[:3]
    assert requests[3:] == EXPECTED[2:]
    assert ex.status().state == "COMPLETED"
    assert [g.replans for g in ex.status().goals][-1] is not None


def test_a_waypoint_that_cannot_be_reached_leaves_the_task_partial() -> None:
    ex, requests = _run("replan-on-failure", [Script("move_base_safe", ["NAV_BLOCKED"],
                                                     arg="s7", repeat_last=True)])
    visited = [str(w["state"]) for w in sorted(ex.gateway.facts("task-waypoint"),
                                                key=lambda f: f["index"])]
    assert visited == ["VISITED", "VISITED", "OPEN", "OPEN"]
    assert ex.status().state == "PARTIAL"
    assert requests.count("move_base_safe s6 s7 youbot gripper") == 10  # max-goals bound


def _long_bnt(n: int) -> str:
    places, headings = ("S1", "S2", "S3", "S4", "S5", "S6", "S7"), "NESW"
    return "BNT<" + "".join(f"({places[k % 7]},{headings[(k // 7) % 4]},1)"
                            for k in range(n)) + ">"


def _bnt_work(n: int) -> tuple[int, int]:
    """(rule firings, most plan actions open at once) of an n-waypoint BNT, all skills
    succeeding."""
    ex = Executive("replan-on-failure")
    ex.start(parse_task(_long_bnt(n)))
    gw = ex.gateway
    fired, most_open = 0, 0
    run = gw.run

    def counting_run(limit: int | None = None) -> int:
        nonlocal fired, most_open
        done = run(limit)
        fired += done
        most_open = max(most_open, sum(1 for pa in gw.facts("plan-action")
                                       if str(pa["state"]) not in ("FINAL", "FAILED")))
        return done

    gw.run = counting_run  # type: ignore[method-assign]
    drive(ex, ScriptedSkills([]), max_rounds=10 * n + 100)
    assert ex.status().state == "COMPLETED"
    waypoints = list(ex.gateway.facts("task-waypoint"))
    assert len(waypoints) == n and all(str(w["state"]) == "VISITED" for w in waypoints)
    return fired, most_open


def test_bnt_work_grows_linearly_with_the_waypoints() -> None:
    # Work counted, not timed: rule firings per waypoint stay constant (before the
    # planning window, every belief change re-checked the preconditions of every open
    # drive: 113 firings per waypoint at 800 waypoints, and growing).
    small, small_open = _bnt_work(40)
    large, large_open = _bnt_work(320)
    assert large <= 8 * small * 1.05, (small, large)
    # ... because a plan holds at most NAV-WINDOW waypoints (2 actions each) not yet done
    assert small_open == large_open <= 2 * 8
