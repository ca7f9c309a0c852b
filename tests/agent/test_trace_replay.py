"""Trace writing and reading (including a truncated tail) and belief replay."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agent.cli.main import main
from agent.replay import replay
from agent.trace import TraceError, TraceWriter, read_trace, strip_wall


def _write_sample(path: Path) -> None:
    with TraceWriter(path) as tw:
        tw.emit("tick", tick=0)
        tw.emit("assert", fact="f-1", text="(at youbot START)")
        tw.emit("assert", fact="f-2", text="(on r20-1 S1)")
        tw.sim_time_s = 1.5
        tw.emit("tick", tick=1)
        tw.emit("retract", fact="f-1", text="(at youbot START)")
        tw.emit("assert", fact="f-3", text="(at youbot S1)")


def test_replay_reconstructs_beliefs_at_each_step(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    _write_sample(path)
    at2 = replay(read_trace(path), step=2)
    assert at2.facts == {"f-1": "(at youbot START)", "f-2": "(on r20-1 S1)"}
    end = replay(read_trace(path))
    assert end.facts == {"f-2": "(on r20-1 S1)", "f-3": "(at youbot S1)"}
    assert end.changes == [("-", "f-1", "(at youbot START)"), ("+", "f-3", "(at youbot S1)")]
    assert end.sim_time_s == 1.5 and end.last_seq == 5


def test_truncated_last_line_is_ignored(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    _write_sample(path)
    with path.open("a") as fh:
        fh.write('{"seq": 6, "kind": "assert", "fa')  # a writer killed mid-line
    events = list(read_trace(path))
    assert [e["seq"] for e in events] == [0, 1, 2, 3, 4, 5]


def test_malformed_middle_line_names_file_and_line(tmp_path: Path) -> None:
    path = tmp_path / "trace.jsonl"
    path.write_text('{"seq": 0, "kind": "tick"}\nnot json\n{"seq": 2, "kind": "tick"}\n')
    with pytest.raises(TraceError, match=r"trace.jsonl:2:"):
        list(read_trace(path))


def test_strip_wall_drops_wall_clock_keys() -> None:
    assert strip_wall({"seq": 1, "wall_time": 3.0, "wall_s": 2, "kind": "x"}) == {
        "seq": 1, "kind": "x"}


def test_replay_cli(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "trace.jsonl"
    _write_sample(path)
    assert main(["replay", str(path), "--step", "2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["facts"] == {"f-1": "(at youbot START)", "f-2": "(on r20-1 S1)"}
    assert main(["replay", str(path), "--step", "99"]) == 1
    assert "past the end" in capsys.readouterr().err


def test_a_modified_fact_reads_in_full() -> None:
    """CLIPS prints a modify with the changed slots only; replay writes them into the text."""
    full = ('(pa-precondition (action-id 21) (predicate at) (args youbot s5) (negated FALSE) '
            '(holds FALSE))')
    events = [
        {"kind": "assert", "fact": "f-3", "text": full},
        {"kind": "assert", "fact": "f-4", "text": '(goal (id 1) (mode SELECTED) (message ""))'},
        {"kind": "retract", "fact": "f-3", "text": "(pa-precondition ... (holds FALSE) ...)"},
        {"kind": "assert", "fact": "f-3", "text": "(pa-precondition ... (holds TRUE) ...)"},
        {"kind": "retract", "fact": "f-4", "text": "(goal ... (mode SELECTED) ...)"},
        {"kind": "assert", "fact": "f-4",
         "text": '(goal ... (mode FINISHED) (message "pick (o1 s1) failed") ...)'},
    ]
    facts = replay(events).facts
    assert facts["f-3"] == full.replace("(holds FALSE)", "(holds TRUE)")
    assert facts["f-4"] == '(goal (id 1) (mode FINISHED) (message "pick (o1 s1) failed"))'
