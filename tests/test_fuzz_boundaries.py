"""Fuzzing every boundary the user feeds: task strings, arena YAML, traces and PDDL.

Hypothesis generates hostile inputs (grammar fragments glued at random, mutated copies
of the shipped files, raw bytes) and feeds them through the public entry points
(`parse_task`, `load_arena`, `read_trace` + `replay`, the PDDL reader). The property
is the project's contract: a result or one of its own error types (`AgentError`),
whose message is one line; nothing else escapes. At least 10,000 task strings; the
whole module runs in well under a minute.
"""

from __future__ import annotations

import json
import math
import tempfile
from pathlib import Path
from typing import Any

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from agent.replay import replay
from agent.trace import read_trace
from domains.arena import load_arena
from domains.errors import AgentError
from domains.paths import domain_dir
from domains.taskspec import parse_task
from planning import pddl_model

ARENA = load_arena()
TOKENS = [
    "BTT", "BMT", "BNT", "PPT", "<", ">", "(", ")", ",", ";", "initialsituation",
    "goalsituation", "line", "zigzag", *ARENA.places, "S", "N", "E", "W", "1", "2", "3",
    "0", "R20", "M20", "V20", "F20_20_B", "S40_40_G", "M30", "CONTAINER_B", "CAVITY_PLATE",
    "o1", "o2", "X20", " ", "\t", "\u00e9", "\x00", "((", ">>", "<<", "9" * 50,
]
TASK_EXAMPLES = 10_000
FAST = settings(deadline=None, database=None, suppress_health_check=list(HealthCheck))


def _one_line(exc: BaseException) -> None:
    text = str(exc)
    assert text and "\n" not in text and "Traceback" not in text, text


def _grammar_soup() -> st.SearchStrategy[str]:
    glued = st.lists(st.sampled_from(TOKENS), max_size=40).map("".join)
    shaped = st.tuples(st.sampled_from(["BTT<", "BMT<", "BNT<", "PPT<"]), glued,
                       st.sampled_from([">", "", ">>", ",>"])).map("".join)
    return st.one_of(glued, shaped, st.text(max_size=60))


@settings(FAST, max_examples=TASK_EXAMPLES)
@given(_grammar_soup())
def test_task_strings_give_a_task_or_a_task_error(spec: str) -> None:
    try:
        task = parse_task(spec, ARENA)
    except AgentError as exc:
        _one_line(exc)
        return
    for placement in (*task.initial, *task.goal):  # what parsed is possible in the arena
        assert ARENA.places[placement.place].table is not None
    assert len(task.waypoints) <= 100


# ---- arena YAML ----
ARENA_DATA = yaml.safe_load((domain_dir() / "arena-2015.yaml").read_text(encoding="utf-8"))
NASTY = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True), st.integers(-(10**30), 10**30),
    st.text(max_size=20), st.none(), st.booleans(), st.lists(st.integers(), max_size=3),
    st.dictionaries(st.text(max_size=5), st.integers(), max_size=2),
    st.sampled_from([0, 0.0001, -1, 1e-9, 1e9]))


def _paths(node: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [prefix]
    if isinstance(node, dict):
        for key, value in node.items():
            out += _paths(value, (*prefix, key))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            out += _paths(value, (*prefix, i))
    return out


ARENA_PATHS = _paths(ARENA_DATA)[1:]


def _replaced(data: Any, path: tuple[Any, ...], value: Any) -> Any:
    if not path:
        return value
    copy = dict(data) if isinstance(data, dict) else list(data)
    copy[path[0]] = _replaced(copy[path[0]], path[1:], value)  # type: ignore[index]
    return copy


def _dump(data: Any) -> str:
    text = yaml.safe_dump(data, allow_unicode=True)
    return text.replace("nan", ".nan") if isinstance(data, float) and math.isnan(data) else text


@settings(FAST, max_examples=120)
@given(st.lists(st.tuples(st.sampled_from(ARENA_PATHS), NASTY), min_size=1, max_size=3),
       st.booleans())
def test_mutated_arena_loads_or_raises_config_error(edits: list[tuple[tuple[Any, ...], Any]],
                                                   duplicate: bool) -> None:
    data: Any = ARENA_DATA
    for path, value in edits:
        try:
            data = _replaced(data, path, value)
        except (KeyError, IndexError, TypeError):
            continue  # an earlier edit replaced the branch this path goes into
    text = _dump(data) + ("resolution: 0.05\n" if duplicate else "")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "arena.yaml"
        path.write_text(text, encoding="utf-8")
        try:
            arena = load_arena(path)
        except AgentError as exc:
            _one_line(exc)
            return
        assert not duplicate
        grid = arena.occupancy(arena.robot.inflate)
        assert grid.occupied.size <= 4_000_000


@settings(FAST, max_examples=150)
@given(st.binary(max_size=300) | st.text(max_size=300).map(str.encode))
def test_arena_bytes_load_or_raise_config_error(raw: bytes) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "arena.yaml"
        path.write_bytes(raw)
        try:
            load_arena(path)
        except AgentError as exc:
            _one_line(exc)


# ---- traces ----
JSONISH = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats() | st.text(max_size=8),
    lambda children: st.lists(children, max_size=3)
    | st.dictionaries(st.sampled_from(["seq", "kind", "sim_time_s", "fact", "text", "x"]),
                      children, max_size=5), max_leaves=12)
EVENT = st.fixed_dictionaries(
    {"seq": st.integers(-2, 50) | st.text(max_size=2), "kind": st.sampled_from(
        ["tick", "assert", "retract", "fire", 3, None])},
    optional={"fact": st.sampled_from(["f-1", "f-2", 7, None]), "text": st.text(max_size=5),
              "sim_time_s": st.floats() | st.text(max_size=3)})
LINE = st.one_of(
    EVENT.map(lambda e: json.dumps(e).encode()),
    JSONISH.map(lambda v: json.dumps(v).encode()),
    st.binary(max_size=40).filter(lambda b: b"\n" not in b),
    st.sampled_from([b"NaN", b"[1,2]", b"42", b'{"kind":"tick","seq":NaN}', b"\xff\xfe",
                     b'{"seq":' + b"9" * 5000 + b"}"]))


@settings(FAST, max_examples=400)
@given(st.lists(LINE, max_size=8), st.booleans())
def test_traces_replay_or_raise_trace_error(lines: list[bytes], final_newline: bool) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "trace.jsonl"
        path.write_bytes(b"\n".join(lines) + (b"\n" if final_newline else b""))
        try:
            state = replay(read_trace(path))
        except AgentError as exc:
            _one_line(exc)
            assert str(exc).startswith(f"{path}:"), exc
            return
        assert state.last_seq >= -1


# ---- PDDL ----
DOMAIN_TEXT = (domain_dir() / "domain.pddl").read_text(encoding="utf-8")
PDDL_TOKENS = ["(", ")", "(:functions ())", "(:types)", "?x", "-", "either", "and", "not",
               "(increase (total-cost) -1)", "forall", ":parameters", ":action", "\xff",
               "(= (path-length ?a ?b) 1.5)", ";", "\n", "define", "(:requirements :adl)"]


@settings(FAST, max_examples=250)
@given(st.lists(st.tuples(st.integers(0, len(DOMAIN_TEXT)), st.integers(0, 40),
                          st.sampled_from(PDDL_TOKENS)), min_size=1, max_size=4),
       st.booleans())
def test_mutated_domain_parses_or_raises_planning_error(
        edits: list[tuple[int, int, str]], as_bytes: bool) -> None:
    text = DOMAIN_TEXT
    for at, cut, token in edits:
        at = min(at, len(text))
        text = text[:at] + token + text[at + cut:]
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "domain.pddl"
        if as_bytes:
            path.write_bytes(text.encode("utf-8", "surrogatepass").replace(b"\xc3\xbf", b"\xff"))
        else:
            path.write_text(text, encoding="utf-8")
        try:
            pddl_model.load_domain(path)
        except AgentError as exc:
            _one_line(exc)
