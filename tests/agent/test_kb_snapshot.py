"""Fact base <-> WorldState and fact base <-> JSON (a dump reloaded gives the same beliefs)."""

from __future__ import annotations

import json

import pytest
from kb_scenarios import TASK_2016, scenario
from scripted_skills import ScriptedSkills

from agent.kb.executive import Executive
from agent.kb.snapshot import beliefs, planning_world, read_rows, read_rows_plain, world_of
from domains.errors import RulesError
from domains.skill_contract import SkillResult
from domains.task_world import task_world
from domains.taskspec import parse_task
from domains.world import GoalSpec, WorldState
from planning.reference import load_cost_table


def test_world_round_trip_through_the_fact_base() -> None:
    world = WorldState(robot_at="s2", objects={"r20-1": "R20", "m20-1": "M20", "box-1": "BOX",
                                               "m30-1": "M30"},
                       on={"r20-1": "s1", "box-1": "s3"}, stored={"m20-1": "platform-middle"},
                       holding="m30-1", containers=frozenset({"box-1"}),
                       perceived=frozenset({"s2"}),
                       goals=(GoalSpec("R20", "s5"), GoalSpec("M20", "s3", into="box-1")))
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(world)
    back, ids = planning_world(ex.gateway)
    assert back == world
    assert ids == [1, 2]
    assert ("occupied", ("platform-middle",)) in beliefs(ex.gateway)
    assert ("gripper-is-free", ("gripper",)) not in beliefs(ex.gateway)


def test_a_given_up_object_on_the_platform_takes_its_slot_out_of_planning() -> None:
    world = WorldState(robot_at="s2", objects={"r20-1": "R20", "m20-1": "M20"},
                       on={"r20-1": "s1"}, stored={"m20-1": "platform-left"},
                       goals=(GoalSpec("R20", "s5"), GoalSpec("M20", "s5")))
    ex = Executive("give-up-after-k", costs=load_cost_table())
    ex.start(world)
    ex.gateway.assert_fact("object-status", name="m20-1", status="LOST")
    lost, _ = planning_world(ex.gateway)  # LOST on the platform: still planned with
    assert lost.stored == {"m20-1": "platform-left"} and "platform-left" in lost.slots
    for fact in ex.gateway.find("object-status", name="m20-1"):
        ex.gateway.modify(fact, status="GIVEN-UP")
    back, _ = planning_world(ex.gateway)
    assert "m20-1" not in back.objects and back.stored == {}
    assert back.slots == ("platform-middle", "platform-right")


def test_task_world_round_trip() -> None:
    world = task_world(parse_task(TASK_2016))
    ex = Executive("rules-only", costs=load_cost_table())
    ex.start(world)
    assert planning_world(ex.gateway)[0] == world


def test_dump_reloads_to_the_same_beliefs_mid_episode() -> None:
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    skills = ScriptedSkills()
    for _ in range(5):  # five actions in: o1-1 staged, driving on
        (request,) = ex.step()
        ex.report(skills.answer(request))
    ex.step()
    data = json.loads(json.dumps(ex.dump()))
    copy = Executive("replan-on-failure", costs=load_cost_table())
    copy.restore(data)
    assert copy.dump() == data
    assert beliefs(copy.gateway) == beliefs(ex.gateway)
    assert planning_world(copy.gateway) == planning_world(ex.gateway)
    assert ("stored", ("o1-1", "platform-left")) in beliefs(copy.gateway)
    # the restored executive carries on: the outstanding request, then the rest of the plan
    (pending,) = copy.status().pending
    copy.report(SkillResult.success(pending))
    while not copy.status().done:
        for request in copy.step():
            copy.report(skills.answer(request))
    assert copy.status().state == "COMPLETED"
    finals = {e["id"] for e in copy.events if e.get("state") == "FINAL"}
    assert len(finals) == 19
    assert len(skills.requests) == 5 + 13  # the 6th was answered directly above


# ---- the one-query reading (read_rows) against the slot-by-slot reference ----
def _rows_agree(gw) -> None:
    fast, plain = read_rows(gw), read_rows_plain(gw)
    assert fast == plain
    world, ids = world_of(plain)
    assert planning_world(gw) == (world, ids)
    assert list(planning_world(gw)[0].on) == list(world.on)  # same order too


@pytest.mark.parametrize(("strategy", "name"), [
    ("replan-on-failure", "pick-fails-once"), ("rules-only", "lost-from-platform"),
    ("give-up-after-k", "pick-always-fails"), ("revalidate-suffix", "lost-from-platform")])
def test_one_query_reads_what_the_slot_by_slot_reading_reads(strategy: str, name: str) -> None:
    ex = Executive(strategy, costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    skills = scenario(name)
    checked = 0
    for _ in range(200):
        _rows_agree(ex.gateway)
        checked += 1
        requests = ex.step()
        if not requests and (ex.status().done or not ex.status().pending):
            break
        for request in requests:
            ex.report(skills.answer(request))
            for obs in skills.observations.get(len(skills.requests), []):
                ex.observe(obs)
    assert checked > 10 and ex.status().done


@pytest.mark.parametrize("odd", ['(sym-cat "a b")', '(sym-cat "")', '(sym-cat "2.5")',
                                 '(sym-cat "\\"q")', '(sym-cat "x" (str-cat (format nil "%n")))',
                                 '(sym-cat "[i]")', '(sym-cat "<Fact-1>")'])
def test_odd_symbols_fall_back_to_the_slot_by_slot_reading(odd: str) -> None:
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(parse_task(TASK_2016))
    gw = ex.gateway
    gw.env.eval(f'(assert (wm-fact (predicate perceived) (args {odd})))')
    gw.env.eval(f'(assert (domain-object (name {odd}) (type location)))')
    gw.env.eval(f'(assert (object-status (name {odd}) (status LOST)))')
    _rows_agree(gw)
    assert any(args == (str(gw.env.eval(odd)),) for _p, args in read_rows(gw).atoms)


def test_the_query_name_is_reserved(tmp_path) -> None:
    clash = tmp_path / "clash.clp"
    clash.write_text('(deffunction kb-belief-rows () "mine" 1)\n', encoding="utf-8")
    ex = Executive("replan-on-failure", costs=load_cost_table())
    with pytest.raises(RulesError, match=r"kb-belief-rows is already defined at "
                                         r"agent/kb/gateway\.py"):
        ex.gateway.load([clash])
