"""Grounded preconditions are facts that rules keep in step with the beliefs (Fawkes CX
style): `pa-precondition (holds ...)`, read by dispatch; and plan-append orders actions.

Real CLIPS and real Fast Downward; the skills are scripted test doubles.
"""

from __future__ import annotations

from kb_scenarios import TASK_2016, run

from agent.kb.executive import Executive
from domains.taskspec import parse_task
from planning.reference import load_cost_table


def _holds(ex: Executive, action_id: int) -> dict[str, str]:
    """'(predicate args)' / '(not ...)' -> holds, for one plan action."""
    out = {}
    for f in ex.gateway.facts("pa-precondition"):
        if int(f["action-id"]) == action_id:
            text = f"({f['predicate']} {' '.join(map(str, f['args']))})"
            out[f"(not {text})" if str(f["negated"]) == "TRUE" else text] = str(f["holds"])
    return out


def _action(ex: Executive, text: str) -> int:
    for f in ex.gateway.facts("plan-action"):
        if f"({f['action-name']} {' '.join(map(str, f['param-values']))})" == text:
            return int(f["id"])
    raise AssertionError(f"no plan action {text}")


def test_holds_follows_the_beliefs_of_a_pending_action() -> None:
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    (first,) = ex.step()  # the robot drives to s1; perceiving s1 waits for that
    assert first.action == "move_base_safe"
    perceive = _action(ex, "(perceive_location s1 youbot gripper)")
    assert _holds(ex, perceive) == {"(at youbot s1)": "FALSE", "(gripper-is-free gripper)": "TRUE",
                                    "(not (perceived s1))": "TRUE"}
    gw = ex.gateway
    gw.assert_fact("wm-fact", predicate="at", args=["youbot", "s1"])
    gw.assert_fact("wm-fact", predicate="perceived", args=["s1"])
    gw.run()
    assert _holds(ex, perceive) == {"(at youbot s1)": "TRUE", "(gripper-is-free gripper)": "TRUE",
                                    "(not (perceived s1))": "FALSE"}
    for fact in gw.find("wm-fact", predicate="perceived", args=["s1"]):
        gw.retract(fact)
    gw.run()
    assert _holds(ex, perceive)["(not (perceived s1))"] == "TRUE"


def test_a_violated_precondition_is_a_fact_and_the_message_names_it() -> None:
    ex, _ = run("replan-on-failure", "lost-from-platform")
    unstage = next(e for e in ex.events if e["kind"] == "plan-action"
                   and e["reason"] == "PRECONDITION_VIOLATED")
    assert unstage["message"] == "precondition (stored o1-1 platform-left) does not hold"
    holds = _holds(ex, unstage["id"])
    assert holds["(stored o1-1 platform-left)"] == "FALSE"
    assert [h for lit, h in holds.items() if lit != "(stored o1-1 platform-left)"] == \
        ["TRUE"] * (len(holds) - 1)


def test_finished_actions_are_no_longer_tracked() -> None:
    """holds is kept only while an action is PENDING or WAITING: a FINAL move keeps the
    values it had when it was dispatched, although the robot has left its start."""
    ex, _ = run("replan-on-failure", "all-success")
    move = _action(ex, "(move_base_safe start s1 youbot gripper)")
    assert _holds(ex, move) == {"(at youbot start)": "TRUE", "(gripper-is-free gripper)": "TRUE"}


def test_rules_only_appends_actions_in_order() -> None:
    ex, skills = run("rules-only", "all-success")
    plan = [f for f in ex.gateway.facts("plan-action")]
    orders = sorted(int(f["order"]) for f in plan)
    assert orders == list(range(1, len(plan) + 1))
    by_order = sorted(plan, key=lambda f: int(f["order"]))
    assert [int(f["id"]) for f in by_order] == sorted(int(f["id"]) for f in plan)
    assert len(skills.requests) == len(plan)
