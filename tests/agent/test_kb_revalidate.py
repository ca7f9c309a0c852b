"""revalidate-suffix: the forward simulation over the fact base's action model, each repair
path, plan-repair records and plan stability; the experience counts and learned costs.

Real CLIPS and real Fast Downward; the skills are scripted test doubles
(tests/agent/scripted_skills.py).
"""

from __future__ import annotations

from kb_scenarios import TASK_2016, action_histories, goal_outcomes, replans, run, task_goal_states
from scripted_skills import Script, ScriptedSkills, drive

from agent.kb.executive import Executive
from agent.kb.suffix import plan_difference, remaining_actions, suffix_check
from domains.experience import Experience
from domains.skill_contract import Observation
from domains.taskspec import parse_task
from planning.reference import load_cost_table

PICK = "(pick o1-1 s1 youbot gripper)"


def repairs(ex: Executive) -> list[tuple[str, str, int]]:
    """(path, trigger, changed) of every plan-repair fact, in order."""
    facts = sorted(ex.gateway.facts("plan-repair"), key=lambda f: int(f["id"]))
    return [(str(f["path"]), str(f["trigger"]), int(f["changed"])) for f in facts]


def started(strategy: str = "revalidate-suffix") -> Executive:
    """An executive with the 2016 task, expanded and dispatched, nothing run yet."""
    ex = Executive(strategy, costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    ex.step()
    return ex


def plan_id(ex: Executive) -> int:
    return int(next(iter(ex.gateway.facts("plan")))["id"])


# ---- the simulation ----
def test_the_first_plan_is_valid_from_the_start() -> None:
    ex = started()
    pid = plan_id(ex)
    # the first action was already dispatched (RUNNING): simulate from after it
    gw = ex.gateway
    assert len(remaining_actions(gw, pid)) == 18
    assert suffix_check(gw, pid, ["move_base_safe start s1 youbot gripper"]) == ""


def test_a_missing_belief_breaks_the_suffix_and_names_the_step() -> None:
    ex = started()
    gw, pid = ex.gateway, plan_id(ex)
    first = ["move_base_safe start s1 youbot gripper"]
    for f in list(gw.facts("wm-fact")):
        if str(f["predicate"]) == "on" and str(f["args"][0]) == "o1-1":
            gw.retract(f)
    msg = suffix_check(gw, pid, first)
    assert msg.startswith("step 3 (pick o1-1 s1 youbot gripper): precondition (on o1-1 s1)")
    # an assumed atom (a hypothesis) makes it valid again; a rename to a missing object not
    assert suffix_check(gw, pid, [*first, "+on o1-1 s1"]) == ""
    assert "precondition (on o9 s1)" in suffix_check(gw, pid, [*first, "+on o1-1 s1",
                                                               "=o1-1 o9"])


def test_leaving_out_actions_fails_the_goal_check() -> None:
    ex = started()
    gw, pid = ex.gateway, plan_id(ex)
    ids = [i for i, a in remaining_actions(gw, pid) if a[0] in ("unstage", "place")
           and a[1] == "o1-1"]
    assert len(ids) == 2
    msg = suffix_check(gw, pid, ["move_base_safe start s1 youbot gripper",
                                 *(f"-{i}" for i in ids)])
    assert msg == "end: goal (on o1-1 s5) does not hold"


def test_insertions_go_before_their_anchor() -> None:
    ex = started()
    gw, pid = ex.gateway, plan_id(ex)
    (pick_id, _), = [(i, a) for i, a in remaining_actions(gw, pid) if a[0] == "pick"
                     and a[1] == "o1-1"]
    first = "move_base_safe start s1 youbot gripper"
    # perceiving twice is invalid (not perceived is a precondition) ...
    bad = suffix_check(gw, pid, [first, f"<{pick_id} perceive_location s1 youbot gripper"])
    assert "(not (perceived s1))" in bad
    # ... unless the first perception is forgotten
    assert suffix_check(gw, pid, [first, "!perceived s1",
                                  f"<{pick_id} perceive_location s1 youbot gripper"]) != ""
    assert suffix_check(gw, pid, ["bogus a b"]).endswith("no operator bogus")


def test_plan_difference_counts_a_multiset_symmetric_difference() -> None:
    a = [("m", "x"), ("p", "o"), ("m", "y")]
    assert plan_difference(a, a) == 0
    assert plan_difference(a, a[::-1]) == 0
    assert plan_difference(a, [("m", "x"), ("p", "o2"), ("m", "y")]) == 2
    assert plan_difference(a, []) == 3


# ---- the repair paths, end to end ----
def test_pick_fails_once_perceives_again_without_replanning() -> None:
    ex, skills = run("revalidate-suffix", "pick-fails-once")
    assert ex.status().state == "COMPLETED"
    assert goal_outcomes(ex) == [("COMPLETED", "")]
    assert replans(ex) == 0
    assert repairs(ex) == [("PERCEIVE", "FAILURE", 1)]
    histories = action_histories(ex)
    perceives = [a for a, _ in histories if a == "(perceive_location s1 youbot gripper)"]
    assert len(perceives) == 2  # the planned one and the spliced one
    pick = next(s for a, s in histories if a == PICK)
    assert pick.count("RUNNING") == 2 and pick[-1] == "FINAL"
    assert len(skills.requests) == 21  # 19 + the failed pick's retry + one perceive
    assert ex.status().repairs == 1 and ex.status().repair_changed == 1


def test_pick_always_fails_repairs_twice_then_gives_the_object_up() -> None:
    # two repairs, then the third failure gives o1-1 up (give-up-after 3,
    # give-up-after-k.clp): its actions are left out, the rest of the plan goes on
    ex, _ = run("revalidate-suffix", "pick-always-fails")
    paths = [p for p, _t, _c in repairs(ex)]
    assert paths == ["PERCEIVE", "PERCEIVE", "SKIP-LOST"]
    assert replans(ex) == 0
    assert ex.status().state == "PARTIAL"
    assert task_goal_states(ex) == ["UNACHIEVABLE", "ACHIEVED", "ACHIEVED"]
    statuses = {str(f["name"]): str(f["status"]) for f in ex.gateway.facts("object-status")}
    assert statuses == {"o1-1": "GIVEN-UP"}


def test_an_object_lost_from_the_platform_is_left_out_not_replanned() -> None:
    ex, _ = run("revalidate-suffix", "lost-from-platform")
    assert repairs(ex) == [("SKIP-LOST", "MISMATCH", 2)]
    assert replans(ex) == 0
    assert task_goal_states(ex) == ["UNACHIEVABLE", "ACHIEVED", "ACHIEVED"]
    assert ex.status().state == "PARTIAL"
    # replan-on-failure meets the same fault with a replan and the same outcome
    base, _ = run("replan-on-failure", "lost-from-platform")
    assert replans(base) == 1
    assert task_goal_states(base) == task_goal_states(ex)


def test_a_blocked_move_is_retried_with_the_same_arguments() -> None:
    ex = Executive("revalidate-suffix", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    skills = ScriptedSkills([Script("move_base_safe", ["NAV_BLOCKED"], arg="s4")])
    drive(ex, skills)
    assert ex.status().state == "COMPLETED"
    assert repairs(ex) == [("RETRY", "FAILURE", 0)]
    assert replans(ex) == 0


def test_a_missed_object_is_perceived_again_on_the_hypothesis_it_is_still_there() -> None:
    ex = Executive("revalidate-suffix", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    # the first perception of s1 reports nothing: o1-1 becomes LOST; the next one sees it
    skills = ScriptedSkills(observations={2: [Observation.seen_at("s1")],
                                          3: [Observation.seen_at("s1", "o1-1")]})
    drive(ex, skills)
    assert repairs(ex)[0] == ("PERCEIVE", "MISMATCH", 1)
    assert ex.status().state == "COMPLETED"
    assert replans(ex) == 0


def test_a_missed_second_object_is_perceived_again_before_the_first_pick() -> None:
    # two objects on s1: perception misses the one the plan picks second. The new
    # perception goes in before the plan's next action (the first pick at s1), not before
    # the broken pick: forgetting `perceived s1` there would invalidate the first pick.
    ex = Executive("revalidate-suffix", costs=load_cost_table())
    ex.start(parse_task("BTT<initialsituation(<S1,(o1,o2)><S2,o3>);"
                        "goalsituation(<S5,line(o1,o2,o3)>)>"))
    requests = ex.step()
    picks = [a for _i, a in remaining_actions(ex.gateway, plan_id(ex)) if a[0] == "pick"]
    first, second = picks[0][1], picks[1][1]
    assert picks[0][2] == picks[1][2] == "s1"
    skills = ScriptedSkills(observations={2: [Observation.seen_at("s1", first)],
                                          3: [Observation.seen_at("s1", first, second)]})
    for request in requests:  # the first move, dispatched with the plan
        ex.report(skills.answer(request))
    drive(ex, skills)
    assert repairs(ex)[0] == ("PERCEIVE", "MISMATCH", 1)
    assert replans(ex) == 0
    assert ex.status().state == "COMPLETED"
    names = [r.action for r in skills.requests[:4]]
    assert names == ["move_base_safe", "perceive_location", "perceive_location", "pick"]


def test_replan_records_plan_stability_for_replan_on_failure() -> None:
    ex, _ = run("replan-on-failure", "pick-fails-once")
    (first, second) = ex.expansion.calls
    assert first.changed is None  # a first plan changes nothing
    # old remaining plan: the failed pick + 16 pending; the pick closed on nothing, so s1
    # is no longer believed perceived (monitor-pick-failed-perception-stale): the replan
    # is the same 17 actions with a perceive_location before the pick
    assert second.length == 18
    assert second.changed == 1


# ---- experience ----
def test_experience_counts_attempts_and_failures_per_action_place_kind() -> None:
    start = Experience({("pick", "s1", "o1"): (3, 1)})
    ex = Executive("replan-on-failure", costs=load_cost_table(), experience=start)
    ex.start(parse_task(TASK_2016))
    drive(ex, ScriptedSkills([Script("pick", ["GRASP_FAILED"], arg="o1-1")]))
    counts = ex.experience_now().counts
    assert counts[("pick", "s1", "o1")] == (3 + 2, 1 + 1)
    assert counts[("move_base_safe", "s1", "-")] == (1, 0)
    assert counts[("stage", "s1", "o1")] == (1, 0)
    assert counts[("place", "s5", "o2")] == (1, 0)
    assert ex.experience_now().minus(start)[("pick", "s1", "o1")] == (2, 1)


def test_learned_costs_plan_around_a_place_that_fails() -> None:
    # o1 on S1, o2 on S4, o3 on S2 to S5 (2016 task). With moves into S4 failing 9 in 10,
    # the expected move cost into s4 is far higher: the plan still visits it (o2 is
    # there) but only once, and its cost under the plain costs is no lower than optimal.
    bad = Experience({("move_base_safe", "s4", "-"): (10, 9)})
    plain = Executive("replan-on-failure", costs=load_cost_table())
    plain.start(parse_task(TASK_2016))
    learned = Executive("learned-costs", costs=load_cost_table(), experience=bad)
    learned.start(parse_task(TASK_2016))
    drive(plain, ScriptedSkills())
    drive(learned, ScriptedSkills())
    moves = [a for a in learned.executed_actions() if a.startswith("(move_base_safe")]
    assert sum(1 for m in moves if m.split()[2] == "s4") == 1
    assert learned.executed_cost() >= plain.executed_cost() == 31
    into = {(a, b): c for (a, b), c in learned.expansion._costs().items()}
    assert into[("s1", "s4")] > 2 * load_cost_table()[("S1", "S4")]


def test_a_sighting_that_moves_an_object_elsewhere_keeps_the_plan() -> None:
    # perceiving s1 reports o3-1 (believed on s2) beside o1-1: a MOVED mismatch, as a
    # misclassification produces; the plan still picks o3-1 on s2 and is kept
    ex = Executive("revalidate-suffix", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    skills = ScriptedSkills(observations={2: [Observation.seen_at("s1", "o1-1", "o3-1")]})
    drive(ex, skills)
    facts = sorted(ex.gateway.facts("plan-repair"), key=lambda f: int(f["id"]))
    assert (str(facts[0]["path"]), str(facts[0]["trigger"])) == ("CONTINUE", "MISMATCH")
    assert str(facts[0]["detail"]).startswith("kept the plan: o3-1 expected on s2")
    assert ex.status().state == "COMPLETED"


def test_a_slot_found_occupied_is_left_out_of_the_replan() -> None:
    # the platform monitor sees platform-left taken (an object the beliefs lost slid back
    # into it): staging there fails with SLOT_OCCUPIED every time. The core believes the
    # slot occupied; the planner plans with the other two slots and never stages there again.
    for strategy in ("replan-on-failure", "revalidate-suffix"):
        ex = Executive(strategy, costs=load_cost_table())
        ex.start(parse_task(TASK_2016))
        skills = ScriptedSkills([Script("stage", ["SLOT_OCCUPIED"], arg="platform-left",
                                        repeat_last=True)])
        drive(ex, skills)
        assert ex.status().state == "COMPLETED", strategy
        stages = [r.args for r in skills.requests if r.action == "stage"]
        assert sum(1 for a in stages if "platform-left" in a) == 1, (strategy, stages)
        assert replans(ex) == 1, strategy
