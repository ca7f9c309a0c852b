"""Bad arena, catalogue, fault and strategy files and bad trace lines (fixtures under
tests/fixtures/hostile/): one `ConfigError` / `TraceError` naming the file (and line or
key) and the value, never a traceback; `youbot-agent replay` and `parse-task --arena`
exit 1 with one line."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from agent.cli.main import main
from agent.kb.strategies import load_strategies
from agent.trace import TraceError, read_trace
from domains.arena import load_arena
from domains.catalogue import load_catalogue
from domains.errors import ConfigError
from sim.faults import profile_names

HOSTILE = Path(__file__).resolve().parents[1] / "fixtures" / "hostile"


def _table(folder: str) -> list[list[str]]:
    text = (HOSTILE / folder / "EXPECTED.tsv").read_text(encoding="utf-8")
    return [line.split("\t") for line in text.splitlines() if line and line[0] != "#"]


ARENAS = _table("arena")
TRACES = _table("traces")
YAMLS = _table("yaml")
LOADERS = {"catalogue": lambda p: load_catalogue.__wrapped__(p),
           "faults": lambda p: profile_names(p), "strategies": lambda p: load_strategies(p)}


@pytest.mark.parametrize(("name", "message"), ARENAS, ids=[a[0] for a in ARENAS])
def test_bad_arena_is_one_config_error(name: str, message: str,
                                       capsys: pytest.CaptureFixture) -> None:
    path = HOSTILE / "arena" / name
    with pytest.raises(ConfigError) as info:
        load_arena(path)
    assert str(path) in str(info.value) and re.search(message, str(info.value)), info.value
    assert main(["parse-task", "default", "--arena", str(path)]) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and len(err) < 400, err


@pytest.mark.parametrize(("name", "kind", "message"), YAMLS, ids=[y[0] for y in YAMLS])
def test_bad_data_file_is_one_config_error(name: str, kind: str, message: str) -> None:
    path = HOSTILE / "yaml" / name
    with pytest.raises(ConfigError) as info:
        LOADERS[kind](path)
    assert str(path) in str(info.value) and re.search(message, str(info.value)), info.value


@pytest.mark.parametrize(("name", "line", "message"), TRACES, ids=[t[0] for t in TRACES])
def test_bad_trace_line_is_named_by_number(name: str, line: str, message: str,
                                           capsys: pytest.CaptureFixture) -> None:
    path = HOSTILE / "traces" / name
    with pytest.raises(TraceError, match=rf"^{re.escape(str(path))}:{line}: .*({message})"):
        list(read_trace(path))
    assert main(["replay", str(path)]) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err


def test_a_truncated_last_line_is_the_end_of_the_trace() -> None:
    events = list(read_trace(HOSTILE / "traces" / "truncated-tail.jsonl"))
    assert [e["seq"] for e in events] == [0, 1]


@pytest.mark.parametrize("argv", [
    ["replay", str(HOSTILE / "traces" / "truncated-tail.jsonl"), "--step", "-5"],
    ["run", "--seed", "-1"], ["run", "--budget", "-1"], ["run", "--budget", "nan"],
    ["run", "--wall-limit", "0"], ["run", "--wall-limit", "inf"],
    ["plan", "--time-limit", "nan"], ["plan", "--time-limit", "-3"],
    ["check-rules", "--time-limit", "0"],
    # too large for the timers (OverflowError before), and empty paths (they meant '.')
    ["run", "--budget", "1e308"], ["run", "--serve-wait", "1e308"],
    ["plan", "--time-limit", "1e308"], ["check-rules", "--time-limit", "2e6"],
    ["run", "--out", ""], ["plan", "--task", "default", "--pddl-out", ""],
    ["view", "x", "--port", "70000"], ["trace-diff", "a", "b", "--limit", "0"],
    ["bench", "strategies", "--budget", "nan"], ["bench", "strategies", "--first-seed", "-1"],
    ["bench", "kb", "--runs", "0"],
])
def test_bad_numbers_are_usage_errors(argv: list[str], capsys: pytest.CaptureFixture) -> None:
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    assert f"argument {argv[-2]}: " in capsys.readouterr().err


@pytest.mark.parametrize(("argv", "message"), [
    (["run", "--strategy", "no-such"], "--strategy 'no-such': unknown; known: "),
    (["run", "--faults", "hurricane"], "--faults 'hurricane': unknown fault profile"),
    (["run", "--planner-config", "magic"], "--planner-config: unknown planner config 'magic'"),
    (["plan", "--config", "magic"], "'magic'"),
])
def test_unknown_names_exit_1_before_any_work(argv: list[str], message: str,
                                              capsys: pytest.CaptureFixture) -> None:
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1, err


def test_out_that_is_a_file_or_under_a_file_is_refused(tmp_path: Path,
                                                       capsys: pytest.CaptureFixture) -> None:
    afile = tmp_path / "afile"
    afile.write_text("x")
    for out, what in ((afile, "is a file"), (afile / "sub", f"is under {afile}")):
        assert main(["run", "--mode", "kinematic", "--out", str(out)]) == 1
        err = capsys.readouterr().err
        assert what in err and len(err.strip().splitlines()) == 1, err


def test_gui_without_a_display_is_one_line(monkeypatch: pytest.MonkeyPatch,
                                           capsys: pytest.CaptureFixture) -> None:
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    assert main(["run", "--gui"]) == 1
    assert "--gui needs a display" in capsys.readouterr().err


def test_verbose_after_the_command(capsys: pytest.CaptureFixture) -> None:
    assert main(["parse-task", "default", "-v"]) == 0
    assert main(["-v", "parse-task", "default", "-v"]) == 0


@pytest.mark.parametrize("kind", ["fifo", "devzero", "folder", "huge"])
@pytest.mark.parametrize(("argv", "message"), [
    (["parse-task", "default", "--arena", "X"], "cannot read X"),
    (["parse-task", "@X"], "cannot read task file X"),
    (["replay", "X"], "X"),
    (["trace-diff", "X", "X"], "X"),
    (["run", "--experience", "X"], "X"),
])
def test_a_special_or_huge_file_is_one_line_not_a_hang(
        kind: str, argv: list[str], message: str, special_file,
        capsys: pytest.CaptureFixture) -> None:
    path = special_file(kind, 17 * 1024 * 1024)  # huge: over 16 MiB, no line break
    argv = [str(path) if a == "X" else a.replace("X", str(path)) for a in argv]
    assert main(argv) == 1
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1, err
    assert message.replace("X", str(path)) in err and "Traceback" not in err, err


def test_a_data_folder_entry_that_is_no_regular_file_is_named(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import os

    os.mkfifo(tmp_path / "faults.yaml")
    monkeypatch.setenv("YOUBOT_AGENT_DATA", str(tmp_path))
    with pytest.raises(ConfigError, match=r"faults\.yaml is not a regular file"):
        profile_names()


def test_a_sweep_too_large_is_refused_before_any_work(capsys: pytest.CaptureFixture) -> None:
    assert main(["bench", "strategies", "--seeds", "1000000000", "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "at most 100,000 in one sweep" in err and len(err.strip().splitlines()) == 1, err


def test_an_empty_planner_command_is_refused(capsys: pytest.CaptureFixture) -> None:
    assert main(["plan", "--task", "default", "--planner-cmd", ""]) == 1
    assert "an empty planner command" in capsys.readouterr().err
