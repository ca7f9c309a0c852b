"""PDDL domain -> action model facts (via the Fast Downward translator's parser)."""

from __future__ import annotations

from pathlib import Path

import pytest

from agent.kb.pddl_facts import Literal, load_domain
from domains.errors import PlanningError
from domains.paths import domain_dir


def test_atwork_domain_operators() -> None:
    model = load_domain(domain_dir() / "domain.pddl")
    assert set(model.operators) == {"move_base_safe", "perceive_location", "pick", "place",
                                    "stage", "unstage", "insert", "align_base"}
    pick = model.operators["pick"]
    assert pick.params == (("o", "object"), ("l", "location"), ("r", "robot"),
                           ("g", "gripper"))
    assert Literal("on", (1, 2)) in pick.preconditions
    assert Literal("heavy", (1,), negated=True) in pick.preconditions
    # deletes before adds
    assert [lit.negated for lit in pick.effects] == [True, True, False]
    move = model.operators["move_base_safe"]
    assert (move.cost.function, move.cost.args) == ("path-length", (1, 2))
    assert pick.cost.value == 1 and pick.cost.function is None
    assert pick.line is not None and "(:action pick" in (
        (domain_dir() / "domain.pddl").read_text().splitlines()[pick.line - 1])
    assert pick.ground(("o1", "s1", "youbot", "gripper"), pick.preconditions)[0] == (
        "on", ("o1", "s1"), False)


def test_unparsable_domain_names_the_file(tmp_path: Path) -> None:
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (domain d)\n  (:predicates (p ?x)\n", encoding="utf-8")
    with pytest.raises(PlanningError, match=rf"{bad}.*cannot parse PDDL domain"):
        load_domain(bad)


def test_unsupported_construct_names_file_line_and_action(tmp_path: Path) -> None:
    bad = tmp_path / "or.pddl"
    bad.write_text("(define (domain d)\n  (:requirements :strips :disjunctive-preconditions)\n"
                   "  (:predicates (p) (q))\n\n  (:action a\n    :parameters ()\n"
                   "    :precondition (or (p) (q))\n    :effect (p)))\n", encoding="utf-8")
    with pytest.raises(PlanningError, match=rf"{bad}:5: precondition of a: unsupported"):
        load_domain(bad)


def test_missing_domain_file(tmp_path: Path) -> None:
    with pytest.raises(PlanningError, match="cannot read PDDL domain"):
        load_domain(tmp_path / "none.pddl")


def test_executive_refuses_to_start_on_a_bad_domain(tmp_path: Path) -> None:
    from agent.kb.executive import Executive

    bad = tmp_path / "cond.pddl"
    bad.write_text("(define (domain d)\n  (:requirements :strips :conditional-effects)\n"
                   "  (:predicates (p) (q))\n  (:action a\n    :parameters ()\n"
                   "    :precondition (p)\n    :effect (when (p) (q))))\n", encoding="utf-8")
    with pytest.raises(PlanningError, match=rf"{bad}:4: effect of a: conditional"):
        Executive("replan-on-failure", domain=bad)
