"""PDDL domain -> action model facts (from the one reader, planning.pddl_model)."""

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
    with pytest.raises(PlanningError, match=rf"{bad}:2: '\(' opened here is never closed"):
        load_domain(bad)


def test_unsupported_construct_names_file_line_and_action(tmp_path: Path) -> None:
    bad = tmp_path / "or.pddl"
    bad.write_text("(define (domain d)\n  (:requirements :strips :disjunctive-preconditions)\n"
                   "  (:predicates (p) (q))\n\n  (:action a\n    :parameters ()\n"
                   "    :precondition (or (p) (q))\n    :effect (p)))\n", encoding="utf-8")
    with pytest.raises(PlanningError,
                       match=rf"{bad}:5: action a: precondition \(or \(p\) \(q\)\) is not a"):
        load_domain(bad)


def test_missing_domain_file(tmp_path: Path) -> None:
    with pytest.raises(PlanningError, match=r"cannot read PDDL file .*none\.pddl"):
        load_domain(tmp_path / "none.pddl")


def test_executive_refuses_to_start_on_a_bad_domain(tmp_path: Path) -> None:
    from agent.kb.executive import Executive

    bad = tmp_path / "cond.pddl"
    bad.write_text("(define (domain d)\n  (:requirements :strips :conditional-effects)\n"
                   "  (:predicates (p) (q))\n  (:action a\n    :parameters ()\n"
                   "    :precondition (p)\n    :effect (when (p) (q))))\n", encoding="utf-8")
    with pytest.raises(PlanningError, match=rf"{bad}:4: action a: conditional"):
        Executive("replan-on-failure", domain=bad)


def test_derived_predicates_are_refused_with_file_and_line(tmp_path: Path) -> None:
    bad = tmp_path / "derived.pddl"
    bad.write_text("(define (domain d)\n  (:predicates (p) (q))\n  (:derived (q) (p))\n"
                   "  (:action a :parameters () :precondition (q) :effect (p)))\n",
                   encoding="utf-8")
    with pytest.raises(PlanningError, match=rf"{bad}:3: derived predicates"):
        load_domain(bad)


def test_the_model_is_made_once_per_content_and_anew_after_an_edit(tmp_path: Path) -> None:
    from agent.kb.pddl_facts import _model
    from planning.pddl_model import load_domain as parse_file

    path = tmp_path / "domain.pddl"
    text = (domain_dir() / "domain.pddl").read_text(encoding="utf-8")
    path.write_text(text, encoding="utf-8")
    first = load_domain(path)
    assert load_domain(path) is first
    assert first == _model(path, parse_file(path))  # the plain reading, uncached
    path.write_text(text.replace("(:action pick", "(:action grab"), encoding="utf-8")
    edited = load_domain(path)
    assert "grab" in edited.operators and "pick" not in edited.operators
    assert edited == _model(path, parse_file(path))
