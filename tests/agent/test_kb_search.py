"""Searching for an object missed on its table: real CLIPS and Fast Downward, scripted skills.

In the 2016 task someone moved o2 from S4 to S6 before the robot got there: the
perception at S4 does not show it, the replan delivers the other two, a SEARCH goal
tours the tables, the perception at S6 shows o2, and a last transport goal delivers it.
"""

from __future__ import annotations

from collections.abc import Mapping

from kb_scenarios import TASK_2016

from agent.kb.executive import Executive
from domains.skill_contract import Observation, SkillResult
from domains.taskspec import parse_task
from planning.reference import load_cost_table


def _drive_with_perception(ex: Executive, truth: Mapping[str, list[str]]) -> list[str]:
    """Answer every request with success; a perceive at L sees exactly truth[L]."""
    requests: list[str] = []
    for _ in range(300):
        new = ex.step()
        if not new and ex.status().done:
            return requests
        for req in new:
            requests.append(" ".join((req.action, *req.args)))

            def sense(req=req) -> list[Observation]:
                if req.action != "perceive_location":
                    return []
                return [Observation.seen_at(req.args[0], *truth.get(req.args[0], []))]

            if req.action == "pick":  # the object leaves the table in the world too
                for objs in truth.values():
                    if req.args[0] in objs:
                        objs.remove(req.args[0])
            if req.action == "place":
                truth.setdefault(req.args[1], []).append(req.args[0])
            ex.report(SkillResult.success(req), sense=sense)
    raise AssertionError(f"not done: {ex.status()}")


def test_moved_object_is_searched_for_and_delivered() -> None:
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    truth = {"s1": ["o1-1"], "s2": ["o3-1"], "s4": [], "s6": ["o2-1"]}
    requests = _drive_with_perception(ex, truth)
    assert ex.status().state == "COMPLETED"
    classes = [str(g["class"]) for g in sorted(ex.gateway.facts("goal"), key=lambda g: g["id"])]
    assert "SEARCH" in classes and classes[-1] == "TRANSPORT"
    assert "perceive_location s6 youbot gripper" in requests
    assert requests.index("pick o2-1 s6 youbot gripper") > requests.index(
        "perceive_location s6 youbot gripper")
    assert sorted(truth["s5"]) == ["o1-1", "o2-1", "o3-1"]


def test_a_search_that_finds_nothing_ends_partial_after_two_rounds() -> None:
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    truth = {"s1": ["o1-1"], "s2": ["o3-1"], "s4": []}  # o2 is gone for good
    requests = _drive_with_perception(ex, truth)
    assert ex.status().state == "PARTIAL"
    classes = [str(g["class"]) for g in ex.gateway.facts("goal")]
    assert classes.count("SEARCH") == 2  # max-search-rounds
    assert requests.count("perceive_location s6 youbot gripper") == 2


def test_an_empty_gripper_reading_drops_the_held_belief_and_replans() -> None:
    """A place fails and the grasp monitor reads an empty gripper (the object fell):
    the belief `holding` goes, the object is LOST (no table search: it was not on a
    table), the replan delivers the rest and the task ends PARTIAL, without a loop of
    place attempts the gripper cannot do."""
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    requests: list[str] = []
    for _ in range(100):
        new = ex.step()
        if not new and ex.status().done:
            break
        for req in new:
            requests.append(" ".join((req.action, *req.args)))
            if req.action == "place" and req.args[0] == "o2-1":
                ex.report(SkillResult.failure(req, "PLACE_FAILED", "fell off the table"),
                          sense=lambda: [Observation.gripper()])
            else:
                ex.report(SkillResult.success(req))
    assert ex.status().state == "PARTIAL"
    assert requests.count("place o2-1 s5 youbot gripper") == 1
    assert sum(r.startswith("place o1-1") or r.startswith("place o3-1") for r in requests) == 2
    status = {str(f["name"]): str(f["status"]) for f in ex.gateway.facts("object-status")}
    assert status == {"o2-1": "LOST"}
    assert "SEARCH" not in [str(g["class"]) for g in ex.gateway.facts("goal")]
