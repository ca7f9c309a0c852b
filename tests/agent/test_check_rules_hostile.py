"""`check-rules` on hostile files (tests/fixtures/hostile/rules): refused before anything
runs, an endless load stopped by the child's time limit, duplicates named with both
places, unbalanced constructs at the line they start; the gateway refuses the same."""

from __future__ import annotations

import re
import time
from pathlib import Path

import pytest

from agent.cli.main import main
from agent.kb.gateway import Gateway
from domains.errors import RulesError

RULES = Path(__file__).resolve().parents[1] / "fixtures" / "hostile" / "rules"
REFUSED = {  # fixture -> (line, what the message says)
    "system-in-defglobal.clp": (2, r"\(system \.\.\.\) is not allowed"),
    "eval-system.clp": (1, r"\(eval \.\.\.\) is not allowed"),
    "funcall-system.clp": (1, r"\(funcall \.\.\.\) is not allowed"),
    "open-write.clp": (1, r"\(open \.\.\.\) is not allowed"),
    "save.clp": (1, r"\(save \.\.\.\) is not allowed"),
    "batch.clp": (1, r"\(batch\* \.\.\.\) is not allowed"),
    "load-in-file.clp": (1, r"\(load \.\.\.\) is not allowed"),
    "fprintout-file.clp": (1, r"\(fprintout \.\.\.\) is not allowed"),
    "unbalanced.clp": (3, r"unbalanced parentheses: the construct '\(defrule never-closed'"),
    "extra-paren.clp": (1, r"'\)' closes nothing"),
    "unterminated-string.clp": (1, r"a string starts here and never ends"),
    "not-utf8.clp": (1, r"not UTF-8 text"),
    "duplicate-within.clp": (2, r"deftemplate twice is already defined at .*"
                                r"duplicate-within\.clp:1"),
    "duplicate-core-rule.clp": (2, r"deffunction ground-args is already defined at .*"
                                   r"rules/core/functions\.clp:\d+"),
    "core-rule-name.clp": (2, r"defrule nav-expand-waypoints is already defined at .*"
                              r"rules/core/navigation\.clp:\d+"),
    # the name of the function on another line than its '(' (CLIPS still calls it)
    "newline-system.clp": (3, r"\(system \.\.\.\) is not allowed"),
    "comment-system.clp": (2, r"\(system \.\.\.\) is not allowed"),
    "newline-remove.clp": (3, r"\(remove \.\.\.\) is not allowed"),
}
NEEDS_CORE = {"duplicate-core-rule.clp", "core-rule-name.clp"}


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_hostile_rule_file_is_refused_with_file_and_line(
        name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
        capsys: pytest.CaptureFixture) -> None:
    monkeypatch.chdir(tmp_path)
    line, what = REFUSED[name]
    assert main(["check-rules", str(RULES / name)]) == 1
    err = capsys.readouterr().err
    assert re.search(rf"{re.escape(str(RULES / name))}:{line}: {what}", err), err
    assert "Traceback" not in err
    assert not list(tmp_path.iterdir()), "the checked file wrote something"


@pytest.mark.parametrize("name", sorted(set(REFUSED) - NEEDS_CORE))
def test_the_gateway_refuses_the_same_files(name: str, tmp_path: Path,
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    with pytest.raises(RulesError, match=rf":{REFUSED[name][0]}: {REFUSED[name][1]}"):
        Gateway().load([RULES / name])
    assert not list(tmp_path.iterdir())


def test_an_endless_defglobal_is_stopped_by_the_time_limit(
        capsys: pytest.CaptureFixture) -> None:
    start = time.monotonic()
    path = RULES / "defglobal-loop.clp"
    assert main(["check-rules", str(path), "--time-limit", "2"]) == 1
    assert time.monotonic() - start < 15
    err = capsys.readouterr().err
    assert f"{path}: loading did not finish within 2 s" in err


def test_files_after_an_endless_one_are_still_checked(capsys: pytest.CaptureFixture) -> None:
    assert main(["check-rules", str(RULES / "defglobal-loop.clp"),
                 str(RULES / "duplicate-within.clp"), "--time-limit", "2"]) == 1
    err = capsys.readouterr().err
    assert "did not finish" in err and "deftemplate twice is already defined" in err


def test_a_strategy_rule_named_like_a_core_rule_is_refused(tmp_path: Path) -> None:
    core = Path(__file__).resolve().parents[2] / "rules" / "core"
    clash = tmp_path / "clash.clp"
    text = (core / "goals.clp").read_text(encoding="utf-8")
    first_rule = re.search(r"^\(defrule (\S+)", text, re.M)
    assert first_rule is not None
    clash.write_text(f"(defrule {first_rule[1]} (task) => (printout t 1 crlf))\n",
                     encoding="utf-8")
    gw = Gateway()
    gw.load([core / "saliences.clp", core / "templates.clp", core / "functions.clp",
             core / "goals.clp"])
    with pytest.raises(RulesError, match=rf"clash\.clp:1: defrule {first_rule[1]} is already "
                                         rf"defined at .*goals\.clp:\d+"):
        gw.load([clash])


def test_a_tiny_time_limit_is_a_problem_not_a_traceback(capsys: pytest.CaptureFixture) -> None:
    assert main(["check-rules", "--time-limit", "1e-9"]) == 1
    err = capsys.readouterr().err
    assert "loading did not finish within 1e-09 s" in err and "Traceback" not in err, err
    assert not err.startswith(":"), err  # names where it stopped
