"""Shared scenarios for the knowledge-base tests: the 2016 task, scripted faults, summaries.

The skills are TEST DOUBLES (tests/agent/scripted_skills.py); CLIPS and Fast Downward
are real.
"""

from __future__ import annotations

from typing import Any

from scripted_skills import Script, ScriptedSkills, drive

from agent.kb.executive import Executive
from domains.skill_contract import Observation
from domains.taskspec import parse_task
from planning.reference import load_cost_table

# The 2016 reference problem: o1 on S1, o2 on S4, o3 on S2, all to S5 (optimal cost 31).
TASK_2016 = "BTT<initialsituation(<S1,o1><S4,o2><S2,o3>);goalsituation(<S5,line(o1,o2,o3)>)>"

HAPPY = ["PENDING", "WAITING", "RUNNING", "EXECUTION-SUCCEEDED", "EFFECTS-APPLIED", "FINAL"]


def scenario(name: str) -> ScriptedSkills:
    """all-success | pick-fails-once | pick-always-fails | lost-from-platform."""
    if name == "all-success":
        return ScriptedSkills()
    if name == "pick-fails-once":
        return ScriptedSkills([Script("pick", ["GRASP_FAILED"], arg="o1-1")])
    if name == "pick-always-fails":
        return ScriptedSkills([Script("pick", ["GRASP_FAILED"], arg="o1-1", repeat_last=True)])
    if name == "lost-from-platform":
        # After the 6th request (o1-1 was picked at S1 and staged, the robot drove to S2
        # and perceived it) the platform reads empty: o1-1 fell off.
        return ScriptedSkills(observations={6: [Observation.platform()]})
    raise ValueError(name)


def run(strategy: str, name: str, **kwargs: Any) -> tuple[Executive, ScriptedSkills]:
    """Run TASK_2016 with `strategy` against scenario `name` until the task is done."""
    ex = Executive(strategy, costs=load_cost_table(), **kwargs)
    ex.start(parse_task(TASK_2016))
    skills = scenario(name)
    drive(ex, skills)
    return ex, skills


def action_histories(ex: Executive) -> list[tuple[str, list[str]]]:
    """(action, [states in order]) per plan action, in plan-action id order."""
    out: dict[int, tuple[str, list[str]]] = {}
    for e in ex.events:
        if e["kind"] == "plan-action":
            out.setdefault(e["id"], (e["action"], []))[1].append(e["state"])
    return [out[k] for k in sorted(out)]


def unhappy(ex: Executive) -> list[tuple[str, list[str]]]:
    """The action histories that are not the plain success path (nor never started)."""
    return [(a, s) for a, s in action_histories(ex) if s not in (HAPPY, ["PENDING"])]


def goal_outcomes(ex: Executive) -> list[tuple[str, str]]:
    """(outcome, message) of every goal, in order."""
    return [(g.outcome, g.message) for g in ex.status().goals]


def replans(ex: Executive) -> int:
    """Goals formulated to replan a goal that FAILED."""
    outcome = {g.id: g.outcome for g in ex.status().goals}
    return sum(1 for g in ex.status().goals if g.replans is not None
               and outcome[g.replans] == "FAILED")


def task_goal_states(ex: Executive) -> list[str]:
    return [str(t["state"]) for t in ex.status().task_goals]
