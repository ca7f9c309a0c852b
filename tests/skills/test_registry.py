"""The skill registry covers every action of every domain file; misuse raises SkillError."""

from __future__ import annotations

import re

import pytest
from skillkit import make_world

from domains.errors import SkillError
from domains.paths import domain_dir
from domains.skill_contract import REASONS as KB_REASONS
from skills.base import REASONS, Skill
from skills.registry import SKILLS, actions, create


def _domain_actions() -> dict[str, dict[str, int]]:
    """domain file -> action name -> number of parameters, parsed from every *.pddl domain."""
    out = {}
    for path in sorted(domain_dir().rglob("*.pddl")):
        text = path.read_text(encoding="utf-8")
        if "(define (domain" not in text:
            continue
        found = {}
        for m in re.finditer(r"\(:action\s+(\S+)\s+:parameters\s*\(([^)]*)\)", text):
            found[m.group(1)] = len(re.findall(r"\?[\w-]+", m.group(2)))
        out[path.name] = found
    return out


def test_domain_files_are_found_and_parsed():
    domains = _domain_actions()
    assert {"domain.pddl", "domain-compact.pddl"} <= set(domains)
    assert len(domains["domain.pddl"]) == 8  # the seven of the 2016 model + align_base (BNT)
    assert "pick_stage" in domains["domain-compact.pddl"]


@pytest.mark.parametrize("domain", sorted(_domain_actions()))
def test_every_action_of_every_domain_has_a_skill_of_its_arity(domain):
    for action, arity in _domain_actions()[domain].items():
        assert action in SKILLS, f"{domain}: action {action} has no skill"
        assert arity in SKILLS[action].arities, (
            f"{domain}: {action} takes {arity} arguments, the skill {SKILLS[action].arities}")


def test_registry_classes_are_skills_with_state_tables():
    for name, cls in SKILLS.items():
        assert issubclass(cls, Skill) and cls.action == name
        assert cls.START in cls.STATES
        for method in cls.STATES.values():
            assert callable(getattr(cls, method)), f"{name}: no handler {method}"
    assert set(actions()) == set(SKILLS)


def test_reasons_extend_the_fact_base_codes():
    assert REASONS[:len(KB_REASONS)] == KB_REASONS
    for code in ("OBJECT_NOT_PERCEIVED", "IK_UNREACHABLE", "GRASP_FAILED", "GRASP_LOST",
                 "NAV_BLOCKED", "NO_PATH", "PLACE_FAILED", "INSERT_FAILED", "SLOT_OCCUPIED",
                 "TIMEOUT"):
        assert code in REASONS
    assert len(set(REASONS)) == len(REASONS)


def test_misuse_raises_skill_error(worlds):
    w = make_world("S1", ["R20"])
    worlds.append(w)
    with pytest.raises(SkillError, match="no skill for action 'fly'"):
        create("fly", w)
    pick = create("pick", w)
    with pytest.raises(SkillError, match="expected 4 arguments"):
        pick.initialise(("r20-1", "s1"))
    with pytest.raises(SkillError, match="unknown location 'nowhere'"):
        pick.initialise(("r20-1", "nowhere", "youbot", "gripper"))
    with pytest.raises(SkillError, match="names no catalogue type"):
        pick.initialise(("wrench-1", "s1", "youbot", "gripper"))
    with pytest.raises(SkillError, match="no table"):
        create("place", w).initialise(("r20-1", "start", "youbot", "gripper"))
    with pytest.raises(SkillError, match="unknown platform slot"):
        create("stage", w).initialise(("r20-1", "platform-top", "gripper"))
    with pytest.raises(SkillError, match="not initialised"):
        create("stage", w).update()
    with pytest.raises(SkillError, match="budget must be > 0"):
        create("stage", w, budget_s=0)
