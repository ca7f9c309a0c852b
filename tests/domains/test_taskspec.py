"""Tests of the task-string parser: every format, every example string, exact error columns."""

from __future__ import annotations

import pytest

from domains.errors import TaskSpecError
from domains.task import Placement, Waypoint
from domains.task_files import default_task_spec, read_task_file
from domains.taskspec import parse_task, task_world

REFERENCE_EXAMPLES = [  # verbatim from shared/reference/task-specs.md
    "BTT<initialsituation(<S1,o1>);goalsituation(<S5,o1>)>",
    "BTT<initialsituation(<S1,(M20_100,S40_40_G)><S2,(F20_20_G,S40_40_B,F20_20_B)>);"
    "goalsituation(<S3,line(S40_40_G,F20_20_G)><D1,zigzag(F20_20_B,S40_40_B,M20_100)>)>",
    "BNT<(S5,S,3)(S6,N,3)(S7,N,3)(S3,S,3)>",
    "BMT<S5,S5,S4,line(S40_40_B,F20_20_B),S4>",
]


def test_reference_examples_are_in_the_shipped_task_file() -> None:
    shipped = [line.spec for line in read_task_file("reference")]
    for spec in REFERENCE_EXAMPLES:
        assert spec in shipped


@pytest.mark.parametrize("name", ["reference", "formats", "default"])
def test_every_shipped_task_line_parses_and_builds_a_world(name: str) -> None:
    lines = read_task_file(name)
    assert lines
    for line in lines:
        task = parse_task(line.spec)
        world = task_world(task)
        assert world.robot_at == task.start.lower()
        assert len(world.goals) == len(task.goals())


def test_btt_single_object_without_parentheses() -> None:
    task = parse_task(REFERENCE_EXAMPLES[0])
    assert task.test == "BTT"
    assert task.initial == (Placement("S1", None, ("o1",)),)
    assert task.goal == (Placement("S5", None, ("o1",)),)
    assert task.to_json()["goals"] == [{"place": "S5", "object_type": "o1", "config": None}]
    assert (task.start, task.final) == ("START", "EXIT")


def test_btt_bare_lists_and_configs() -> None:
    task = parse_task(REFERENCE_EXAMPLES[1])
    assert task.initial == (
        Placement("S1", None, ("M20_100", "S40_40_G")),
        Placement("S2", None, ("F20_20_G", "S40_40_B", "F20_20_B")),
    )
    assert task.goal == (
        Placement("S3", "line", ("S40_40_G", "F20_20_G")),
        Placement("D1", "zigzag", ("F20_20_B", "S40_40_B", "M20_100")),
    )
    assert [(g["place"], g["object_type"]) for g in task.goals()] == [
        ("S3", "S40_40_G"), ("S3", "F20_20_G"),
        ("D1", "F20_20_B"), ("D1", "S40_40_B"), ("D1", "M20_100")]


def test_btt_line_initial_list_and_comma_between_entries() -> None:
    task = parse_task("BTT<initialsituation(<S1,line(R20,M30)>,<T2,S40_40_B>);"
                      "goalsituation(<S6,zigzag(M30,R20)><T3,S40_40_B>)>")
    assert task.initial[0] == Placement("S1", "line", ("R20", "M30"))
    assert task.initial[1] == Placement("T2", None, ("S40_40_B",))
    assert len(task.goals()) == 3


def test_v20_is_an_alias_of_r20_and_counts_balance() -> None:
    task = parse_task("BTT<initialsituation(<S2,V20><S7,R20>);goalsituation(<S4,(R20,R20)>)>")
    assert [p.object_types for p in task.initial] == [("R20",), ("R20",)]
    world = task_world(task)
    assert world.objects == {"r20-1": "R20", "r20-2": "R20"}
    assert world.on == {"r20-1": "s2", "r20-2": "s7"}


def test_type_tokens_are_case_insensitive_and_canonicalised() -> None:
    task = parse_task("BMT<S1,S1,S2,line(f20_20_b,v20),S2>")
    assert task.goal[0].object_types == ("F20_20_B", "R20")


@pytest.mark.parametrize("spec", [
    "BNT<(S5,S,3)(S6,N,3)(S7,N,3)(S3,S,3)>",
    "BNT<(S5,S,3),(S6,N,3),(S7,N,3),(S3,S,3)>",
    "BNT<(S5,S,3)(S6,N,3),(S7,N,3)(S3,S,3)>",
])
def test_bnt_commas_between_tuples_are_optional(spec: str) -> None:
    task = parse_task(spec)
    assert task.waypoints == (Waypoint("S5", "S", 3), Waypoint("S6", "N", 3),
                              Waypoint("S7", "N", 3), Waypoint("S3", "S", 3))
    data = task.to_json()
    assert data["test"] == "BNT"
    assert data["waypoints"][0] == {"place": "S5", "orientation": "S", "pause": 3}
    assert "goals" not in data
    assert task_world(task).goals == ()


def test_bmt_moves_objects_from_source_to_dest() -> None:
    task = parse_task(REFERENCE_EXAMPLES[3])
    assert (task.start, task.final) == ("S5", "S4")
    assert task.initial == (Placement("S5", None, ("S40_40_B", "F20_20_B")),)
    assert task.goal == (Placement("S4", "line", ("S40_40_B", "F20_20_B")),)
    world = task_world(task)
    assert world.robot_at == "s5"
    assert {g.place for g in world.goals} == {"s4"}


def test_ppt_with_objects_adds_a_cavity_plate_at_dest() -> None:
    task = parse_task("PPT<S3,(S40_40_B,F20_20_G),PP1>")
    assert task.goal == (Placement("PP1", None, ("S40_40_B", "F20_20_G")),)
    world = task_world(task)
    assert world.objects["cavity_plate-1"] == "CAVITY_PLATE"
    assert world.on["cavity_plate-1"] == "pp1"
    assert world.containers == frozenset({"cavity_plate-1"})
    assert [(g.object_type, g.place, g.into) for g in world.goals] == [
        ("S40_40_B", "pp1", "cavity_plate-1"), ("F20_20_G", "pp1", "cavity_plate-1")]
    assert all(g["into"] == "cavity_plate" for g in task.to_json()["goals"])


def test_ppt_single_object_and_without_objects() -> None:
    single = parse_task("PPT<T4,R20,PP1>")
    assert single.initial == (Placement("T4", None, ("R20",)),)
    bare = parse_task("PPT<C1,PP1>")
    assert bare.initial == (Placement("C1", None, ()),)
    assert bare.goal == (Placement("PP1", None, ()),)
    assert bare.goals() == []


def test_default_task_mirrors_the_2016_reference_problem() -> None:
    world = task_world(parse_task(default_task_spec()))
    assert world.robot_at == "start"
    assert sorted(world.on.values()) == ["s1", "s2", "s4"]
    assert [g.place for g in world.goals] == ["s5", "s5", "s5"]
    symbolic = task_world(parse_task(read_task_file("default")[1].spec))
    assert symbolic.on == {"o1-1": "s1", "o2-1": "s4", "o3-1": "s2"}


def test_surrounding_whitespace_is_stripped() -> None:
    assert parse_task("  BNT<(S1,N,1)>\n").waypoints == (Waypoint("S1", "N", 1),)


# (spec, exact message prefix, column): columns counted by hand, 1-based.
MALFORMED = [
    ("BTT<initialsituation(<S1,o1>;goalsituation(<S5,o1>)>",
     "expected '<', ',' or ')' at column 29 (found ';')", 29),
    ("BTT<initialsituation(<PP1,(R20.M20)>);goalsituation(<S5,(R20,M20)>)>",
     "expected ',' or ')' at column 31 (found '.')", 31),
    ("BTT<initialsituation(<S9,o1>);goalsituation(<S5,o1>)>",
     "unknown place 'S9' at column 23 (arena 2015 has: START, S1,", 23),
    ("BMT<S5,S5,S4,line(X20,F20_20_B),S4>", "unknown object type 'X20' at column 19", 19),
    ("XTT<(S1,N,1)>", "expected 'BTT', 'BMT', 'BNT' or 'PPT' at column 1 (found 'XTT')", 1),
    ("BNT(S5,S,3)>", "expected '<' at column 4 (found '(')", 4),
    ("BNT<(S5,X,3)>", "expected an orientation 'N', 'E', 'S' or 'W' at column 9 (found 'X')", 9),
    ("BNT<(S5,S,0)>", "expected a pause '1', '2' or '3' at column 11 (found '0')", 11),
    ("BNT<(S5, S,3)>", "expected an orientation 'N', 'E', 'S' or 'W' at column 9 (found ' ')", 9),
    ("BNT<(S5,S,3)>>", "expected end of string at column 14 (found '>')", 14),
    ("BTT<initialsituation(<S1,o1>);goalsituation(<S5,o1>)",
     "expected '>' at column 53 (found end of string)", 53),
    ("BTT<initialsituation(<S1,foo(o1)>);goalsituation(<S5,o1>)>",
     "expected 'line' or 'zigzag' before '(' at column 26 (found 'foo')", 26),
    ("BTT<initialsituatio(<S1,o1>);goalsituation(<S5,o1>)>",
     "expected 'initialsituation' at column 5 (found 'initialsituatio')", 5),
    ("BMT<S5,S5,S4,line(R20),>", "expected a place name at column 24 (found '>')", 24),
    ("PPT<S1,(),PP1>", "expected an object type at column 9 (found ')')", 9),
    ("  BNT<(S9,N,1)>", "unknown place 'S9' at column 8", 8),
    ("", "expected 'BTT', 'BMT', 'BNT' or 'PPT' at column 1 (found end of string)", 1),
    ("BNT<>", "expected '(' at column 5 (found '>')", 5),
    ("BNT<(s5,N,1)>", "unknown place 's5' at column 6", 6),
    ("BTT<initialsituation(<S1,o1>);goalsituation(<S5,o1>)>\u00e9",
     "expected end of string at column 54", 54),
]


@pytest.mark.parametrize(("spec", "message", "column"), MALFORMED)
def test_malformed_strings_name_the_column(spec: str, message: str, column: int) -> None:
    with pytest.raises(TaskSpecError) as info:
        parse_task(spec)
    assert str(info.value).startswith(message)
    assert info.value.column == column
    assert "\n" not in str(info.value)


@pytest.mark.parametrize(("spec", "message"), [
    ("BTT<initialsituation(<S1,R20>);goalsituation(<S5,(R20,V20)>)>",
     "goal wants 2 R20 but the initial situation has 1"),
    ("BTT<initialsituation(<S1,o1>);goalsituation(<S5,o2>)>",
     "goal wants 1 o2 but the initial situation has 0"),
])
def test_inconsistent_counts_are_rejected(spec: str, message: str) -> None:
    with pytest.raises(TaskSpecError, match=f"^{message}$"):
        parse_task(spec)


def test_extra_instances_in_the_initial_situation_are_accepted() -> None:
    # Referee strings list extra objects; any instance of a type serves its goal.
    task = parse_task("BTT<initialsituation(<S1,(R20,M20)><S3,R20>);goalsituation(<S5,R20>)>")
    world = task_world(task)
    assert sorted(world.objects) == ["m20-1", "r20-1", "r20-2"]
    assert [(g.object_type, g.place) for g in world.goals] == [("R20", "s5")]


def test_unknown_place_on_a_smaller_arena(tmp_path) -> None:
    from domains.arena import load_arena
    arena_file = tmp_path / "arena-tiny.yaml"
    arena_file.write_text(
        "name: tiny\nresolution: 0.05\nbounds: {x_min: 0, y_min: 0, x_max: 4, y_max: 4}\n"
        "places:\n  START: {x: 1, y: 1, theta: 0}\n  EXIT: {x: 3, y: 3, theta: 0}\n"
        "  S1: {x: 2, y: 1, theta: 0, table: {height: 0.1}}\n")
    arena = load_arena(arena_file)
    assert parse_task("BNT<(S1,N,1)>", arena).waypoints[0].place == "S1"
    with pytest.raises(TaskSpecError, match=r"unknown place 'D1' at column 46 \(arena tiny has: "
                                             r"START, EXIT, S1\)"):
        parse_task("BTT<initialsituation(<S1,o1>);goalsituation(<D1,o1>)>", arena)
