"""The CLIPS gateway: load errors with file:line, callbacks, error state, bounded runs, speed."""

from __future__ import annotations

from pathlib import Path

import pytest

from agent.kb.gateway import PYTHON_FUNCTIONS, Gateway
from agent.kb.strategies import get_strategy
from domains.errors import RulesError


def _write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def test_syntax_error_names_file_and_line(tmp_path: Path) -> None:
    bad = _write(tmp_path, "bad.clp", "(deftemplate a (slot x))\n\n(defrule r\n  (a (x ?x)\n"
                                      "  =>\n  (printout t ?x crlf))\n")
    with pytest.raises(RulesError, match=rf"^{bad}:3: unbalanced parentheses: the construct "
                                         r"'\(defrule r' that starts here is never closed"):
        Gateway().load([bad])


def test_unknown_function_is_a_load_error(tmp_path: Path) -> None:
    bad = _write(tmp_path, "unknown.clp",
                 "(deftemplate a (slot x))\n(defrule r\n  (a (x ?x))\n  =>\n  (no-such-fn ?x))\n")
    with pytest.raises(RulesError, match=rf"{bad}:5: Missing function declaration for "
                                         r"'no-such-fn'"):
        Gateway().load([bad])


def test_every_declared_function_is_callable_from_rules(tmp_path: Path) -> None:
    calls = []
    gw = Gateway({"log-info": lambda *a: calls.append(a)})
    body = " ".join(f"({name} 1)" if name in ("plan-goal", "log-info") else
                    f"({name})" if name in ("next-id", "now") else f"({name} x 1)"
                    for name in PYTHON_FUNCTIONS)
    gw.load([_write(tmp_path, "all.clp", f"(defrule r => (log-info (next-id)))\n"
                                         f"(defrule s (declare (salience -1)) => {body})\n")])
    gw.reset()
    with pytest.raises(RulesError, match=r"no Python handler installed for \(plan-goal\)"):
        gw.run()
    assert calls[0] == (1,)


def test_callback_exception_surfaces_with_its_message_and_state_is_cleared(
        tmp_path: Path) -> None:
    def boom(*_args: object) -> None:
        raise ValueError("the gripper is on fire")

    gw = Gateway({"log-info": boom})
    gw.load([_write(tmp_path, "r.clp", "(deftemplate go (slot n))\n"
                                       "(defrule r (go (n ?n)) => (log-info ?n))\n")])
    gw.reset()
    gw.assert_fact("go", n=1)
    gw.assert_fact("go", n=2)
    with pytest.raises(RulesError, match=r"\(log-info\) raised ValueError: the gripper is on fire"):
        gw.run()
    gw.set_handler("log-info", lambda *a: None)
    assert gw.run() == 1  # halted after the failing rule; the error state was cleared


def test_undeclared_handler_is_refused() -> None:
    with pytest.raises(RulesError, match="undeclared functions"):
        Gateway({"launch-missiles": print})


def test_run_limit_bounds_firings(tmp_path: Path) -> None:
    gw = Gateway()
    gw.load([_write(tmp_path, "n.clp", "(deftemplate item (slot n))\n"
                                       "(defrule eat ?f <- (item) => (retract ?f))\n")])
    gw.reset()
    for k in range(10):
        gw.assert_fact("item", n=k)
    assert gw.run(4) == 4
    assert gw.run() == 6
    assert gw.run() == 0


def test_missing_file_and_unknown_template(tmp_path: Path) -> None:
    with pytest.raises(RulesError, match="rule file not found"):
        Gateway().load([tmp_path / "nope.clp"])
    with pytest.raises(RulesError, match="unknown template 'nope'"):
        Gateway().assert_fact("nope", x=1)


def test_many_fact_changes_through_the_gateway() -> None:
    """5,000 asserts and retracts leave the fact base as it was. How fast they are is
    `youbot-agent bench kb`'s job (a benchmark anyone reruns), not a timed unit test's:
    on a loaded machine a wall-clock floor here only made the suite flaky."""
    gw = Gateway()
    gw.load(get_strategy("replan-on-failure").rule_files())
    gw.reset()
    before = len(list(gw.facts("wm-fact")))
    n = 5000
    facts = [gw.assert_fact("wm-fact", predicate="on", args=[f"o{k}", "s1"]) for k in range(n)]
    assert len(list(gw.facts("wm-fact"))) == before + n
    for fact in facts:
        gw.retract(fact)
    assert len(list(gw.facts("wm-fact"))) == before
