"""A task goal an object achieved is open again once that object is believed elsewhere
(core task.clp: task-goal-undone). Real CLIPS and Fast Downward; scripted skills."""

from __future__ import annotations

from scripted_skills import ScriptedSkills, drive

from agent.kb.executive import Executive
from domains.skill_contract import Observation
from domains.taskspec import parse_task
from planning.reference import load_cost_table


def test_a_goal_whose_object_was_seen_elsewhere_is_achieved_again() -> None:
    # o1-1 starts on its goal place S1 (goal achieved at once); perception at S4 then sees
    # it there. Before, the goal stayed ACHIEVED by an object believed on S4 and the task
    # "completed" without it.
    ex = Executive("replan-on-failure", costs=load_cost_table())
    ex.start(parse_task("BTT<initialsituation(<S1,o1><S4,o2>);goalsituation(<S1,o1><S5,o2>)>"))
    skills = ScriptedSkills(observations={2: [Observation.seen_at("s4", "o1-1", "o2-1")]})
    drive(ex, skills)
    requests = [str(r).split(" ", 1)[1] for r in skills.requests]
    assert "(place o1-1 s1 youbot gripper)" in requests
    assert requests.index("(pick o1-1 s4 youbot gripper)") < requests.index(
        "(place o1-1 s1 youbot gripper)")
    assert ex.status().state == "COMPLETED"
    assert [(g["achieved-by"], g["state"]) for g in ex.status().task_goals] == [
        ("o1-1", "ACHIEVED"), ("o2-1", "ACHIEVED")]
