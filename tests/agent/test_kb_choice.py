"""The planner chooses instances: the executive follows the chosen assignment, learned
manipulation costs steer the choice away from a table whose grasps fail, and a real
PyBullet episode of a task with extra instances completes.

Real CLIPS and real Fast Downward; the KB tests use the scripted test doubles
(tests/agent/scripted_skills.py), the episode real PyBullet (kinematic).
"""

from __future__ import annotations

from pathlib import Path

from kb_scenarios import TASK_2016
from scripted_skills import Script, ScriptedSkills, drive

from agent.episode import EpisodeConfig, run_episode
from agent.kb.executive import Executive
from domains.experience import Experience
from domains.task_files import read_task_file
from domains.taskspec import parse_task
from planning.reference import load_cost_table

# Two o1: one on S1, one on S2 (equally far from S5, where one is wanted); o2 on S3.
TASK = "BTT<initialsituation(<S1,o1><S2,o1><S3,o2>);goalsituation(<S5,(o1,o2)>)>"


def _picked(ex: Executive) -> set[str]:
    return {a.split()[1] for a in ex.executed_actions() if a.startswith("(pick")}


def _assigned(ex: Executive) -> dict[str, str]:
    return {str(f["object-type"]): str(f["assigned"]) for f in ex.gateway.facts("task-goal")}


def test_the_task_goal_follows_the_planners_choice_and_learned_costs_move_it() -> None:
    chosen = {}
    for where_bad in ("s1", "s2"):
        bad = Experience({("pick", where_bad, "o1"): (20, 12)})
        ex = Executive("learned-costs", costs=load_cost_table(), experience=bad)
        ex.start(parse_task(TASK))
        drive(ex, ScriptedSkills())
        assert ex.status().state == "COMPLETED"
        picked = _picked(ex)
        assert len(picked & {"o1-1", "o1-2"}) == 1  # one o1 moves, the extra one stays
        chosen[where_bad] = _assigned(ex)["o1"]
        assert chosen[where_bad] in picked
    # o1-1 stands on S1, o1-2 on S2: the plan takes the one from the table that does not fail
    assert chosen == {"s1": "o1-2", "s2": "o1-1"}


def test_an_episode_with_extra_instances_completes(tmp_path: Path) -> None:
    spec = read_task_file("bench-choice-5")[0].spec
    summary = run_episode(EpisodeConfig(task=spec, mode="kinematic", out=tmp_path,
                                        strategy="revalidate-suffix", pictures=False))
    assert summary.status == "COMPLETED"
    assert (summary.goals_achieved, summary.goals_total) == (5, 5)
    assert summary.failed_actions == 0


def test_a_pick_that_lost_its_object_perceives_the_table_again() -> None:
    # The object slipped during the lift: the sighting at s1 is stale. The replan perceives
    # s1 again before the next pick there (it used to pick from the stale sighting, fail
    # OBJECT_NOT_PERCEIVED at once and replan the same plan until max-goals).
    for reason in ("GRASP_LOST", "OBJECT_NOT_PERCEIVED"):
        ex = Executive("replan-on-failure", costs=load_cost_table())
        ex.start(parse_task(TASK_2016))
        drive(ex, ScriptedSkills([Script("pick", [reason], arg="o1-1")]))
        assert ex.status().state == "COMPLETED"
        done = ex.executed_actions()
        again = done.index("(pick o1-1 s1 youbot gripper)")
        assert done[again - 1] == "(perceive_location s1 youbot gripper)"
        assert done.count("(perceive_location s1 youbot gripper)") == 2
