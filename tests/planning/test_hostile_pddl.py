"""Bad PDDL through the public entry point `youbot-agent plan --domain --problem`
(fixtures in tests/fixtures/hostile/pddl): exit 1 with one line naming file:line,
before any planner runs; no traceback."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from agent.cli.main import main

PDDL = Path(__file__).resolve().parents[1] / "fixtures" / "hostile" / "pddl"
IPC = Path(__file__).resolve().parent / "data" / "ipc"
CASES = [
    ("empty-functions-domain.pddl", "ferry-problem.pddl", r"empty-functions-domain\.pddl:\d+: "),
    ("not-utf8-domain.pddl", "ferry-problem.pddl", r"not-utf8-domain\.pddl:1: not UTF-8"),
    ("unbalanced-domain.pddl", "ferry-problem.pddl", r"unbalanced-domain\.pddl:\d+: .*never "
                                                     r"closed"),
    (str(IPC / "ferry-domain.pddl"), "not-utf8-problem.pddl",
     r"not-utf8-problem\.pddl:1: not UTF-8"),
    ("unknown-requirement-domain.pddl", "ferry-problem.pddl",
     r"unknown-requirement-domain\.pddl:\d+: unknown requirement ':quantum-teleport'"),
    ("deep-domain.pddl", "ferry-problem.pddl",
     r"deep-domain\.pddl:2: nested more than 100 levels deep"),
]


@pytest.mark.parametrize("kind", ["fifo", "devzero", "folder", "huge"])
def test_a_pddl_path_that_is_no_regular_file_or_too_large_is_one_line(
        kind: str, special_file, capsys: pytest.CaptureFixture) -> None:
    path = special_file(kind, 65 * 1024 * 1024)  # huge: over the 64 MiB of a PDDL file
    assert main(["plan", "--domain", str(path), "--problem", str(PDDL / "ferry-problem.pddl")]) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and f"cannot read PDDL file {path}" in err, err


@pytest.mark.parametrize(("domain", "problem", "message"), CASES, ids=[c[0] for c in CASES])
def test_bad_pddl_is_one_line_with_file_and_line(domain: str, problem: str, message: str,
                                                 capsys: pytest.CaptureFixture) -> None:
    assert main(["plan", "--domain", str(PDDL / domain), "--problem", str(PDDL / problem),
                 "--time-limit", "5"]) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and re.search(message, err), err


def test_a_variable_needs_no_space_before_its_question_mark() -> None:
    """IPC's zenotravel writes `(aircraft?a)`; Fast Downward reads `(aircraft ?a)`."""
    from planning.pddl_model import parse_domain
    from planning.pddl_sexpr import read_sexpr

    node = read_sexpr("(define (p?x?y) (q ?z))", "t.pddl")
    assert node.items()[1].text() == "(p ?x ?y)"
    domain = parse_domain("""(define (domain z) (:requirements :strips)
      (:predicates (aircraft ?a) (done ?a))
      (:action fly :parameters (?a) :precondition (aircraft?a) :effect (done?a)))""", "z.pddl")
    assert list(domain.actions) == ["fly"]
