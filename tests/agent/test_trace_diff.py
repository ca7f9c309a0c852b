"""trace-diff: traces equal up to wall clock, named renames, added rules and added slots."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agent.cli.main import main
from agent.trace_diff import TraceRules, diff_traces

OLD = [
    {"seq": 0, "kind": "assert", "fact": "f-1",
     "text": "(goal (id 1) (parent nil) (message \"\"))", "wall_time": 1.0},
    {"seq": 1, "kind": "fire", "rule": "pa-dispatch", "facts": "f-2", "wall_time": 2.0},
    {"seq": 2, "kind": "assert", "fact": "f-3", "text": "(pa-precondition (action-id 2))"},
    {"seq": 3, "kind": "kb-goal", "id": 1, "parent": None, "message": "my parent-goal"},
]
NEW = [
    {"seq": 0, "kind": "assert", "fact": "f-1",
     "text": "(goal (id 1) (replans nil) (message \"\"))", "wall_time": 9.0},
    {"seq": 1, "kind": "fire", "rule": "pa-dispatch", "facts": "f-2,*", "wall_time": 9.5},
    {"seq": 2, "kind": "assert", "fact": "f-3",
     "text": "(pa-precondition (action-id 2) (holds FALSE))"},
    {"seq": 3, "kind": "fire", "rule": "pa-precondition-satisfied", "facts": "f-3,f-2"},
    {"seq": 4, "kind": "retract", "fact": "f-3", "text": "(pa-precondition ... (holds FALSE) ...)"},
    {"seq": 5, "kind": "assert", "fact": "f-3", "text": "(pa-precondition ... (holds TRUE) ...)"},
    {"seq": 6, "kind": "kb-goal", "id": 1, "replans": None, "message": "my parent-goal"},
]
FORGIVING = TraceRules({"parent": "replans"}, frozenset({"pa-precondition-satisfied"}),
                       frozenset({"pa-dispatch"}), (("pa-precondition", "holds"),))


def _write(path: Path, events: list[dict]) -> Path:
    path.write_text("".join(json.dumps(e) + "\n" for e in events), encoding="utf-8")
    return path


def test_named_changes_are_forgiven(tmp_path: Path) -> None:
    result = diff_traces(_write(tmp_path / "a", OLD), _write(tmp_path / "b", NEW), FORGIVING)
    assert result.identical, result.differences
    assert result.compared == (4, 4) and result.dropped == (0, 3)


@pytest.mark.parametrize("drop", ["renames", "ignore_rules", "rules_by_name", "ignore_slots"])
def test_each_forgiveness_is_needed(tmp_path: Path, drop: str) -> None:
    rules = TraceRules(**{**FORGIVING.__dict__, drop: type(getattr(FORGIVING, drop))()})
    result = diff_traces(_write(tmp_path / "a", OLD), _write(tmp_path / "b", NEW), rules)
    assert not result.identical


def test_a_real_change_is_reported(tmp_path: Path) -> None:
    changed = [dict(e) for e in NEW]
    changed[-1]["message"] = "something else"
    result = diff_traces(_write(tmp_path / "a", OLD), _write(tmp_path / "b", changed), FORGIVING)
    assert [i for i, _, _ in result.differences] == [3]
    assert result.differences[0][2]["message"] == "something else"


def test_renames_are_whole_words(tmp_path: Path) -> None:
    """`parent-goal` is a different CLIPS word from `parent`: it is not renamed."""
    old = [{"kind": "note", "text": "parent parent-goal (parent x)"}]
    new = [{"kind": "note", "text": "replans parent-goal (replans x)"}]
    assert diff_traces(_write(tmp_path / "a", old), _write(tmp_path / "b", new),
                       FORGIVING).identical


def test_command_exit_status_and_bad_options(tmp_path: Path, capsys) -> None:
    a, b = _write(tmp_path / "a", OLD), _write(tmp_path / "b", NEW)
    assert main(["trace-diff", str(a), str(b)]) == 1
    assert "difference" in capsys.readouterr().out
    assert main(["trace-diff", str(a), str(b), "--rename", "parent=replans",
                 "--ignore-rule", "pa-precondition-satisfied", "--rule-by-name", "pa-dispatch",
                 "--ignore-slot", "pa-precondition.holds"]) == 0
    assert "identical" in capsys.readouterr().out
    assert main(["trace-diff", str(a), str(b), "--ignore-slot", "holds"]) == 1
    assert "template.slot" in capsys.readouterr().err


def test_unordered_runs_of_a_template_compare_sorted(tmp_path: Path) -> None:
    old = [{"kind": "assert", "fact": "f-1", "text": "(path-length (from a) (to b) (cost 1))"},
           {"kind": "assert", "fact": "f-2", "text": "(path-length (from b) (to a) (cost 1))"},
           {"kind": "tick"}]
    new = [dict(old[0], text=old[1]["text"]), dict(old[1], text=old[0]["text"]), old[2]]
    a, b = _write(tmp_path / "a", old), _write(tmp_path / "b", new)
    assert not diff_traces(a, b, TraceRules()).identical
    assert diff_traces(a, b, TraceRules(unordered=frozenset({"path-length"}))).identical
