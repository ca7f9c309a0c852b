"""Task strings the arena makes impossible are rejected at the right column
(tests/fixtures/hostile/tasks/impossible.tsv): pick at START, place at EXIT, a
container as cargo, a trailing ',' in a BNT, the documented size limits; a quoted
token is cut to 80 characters."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from domains.arena import load_arena
from domains.errors import TaskSpecError
from domains.taskspec import parse_task

FIXTURE = Path(__file__).resolve().parents[1] / "fixtures" / "hostile" / "tasks" / \
    "impossible.tsv"
CASES = [line.split("\t") for line in FIXTURE.read_text(encoding="utf-8").splitlines()
         if line and not line.startswith("#")]


@pytest.mark.parametrize(("spec", "column", "message"), CASES,
                         ids=[c[0][:40] for c in CASES])
def test_impossible_task_rejected_at_its_column(spec: str, column: str, message: str) -> None:
    with pytest.raises(TaskSpecError) as info:
        parse_task(spec, load_arena())
    assert info.value.column == int(column), str(info.value)
    assert re.search(message, str(info.value)), str(info.value)
    assert len(str(info.value)) < 400  # long tokens are quoted short


def test_navigation_places_still_allowed_where_no_table_is_needed() -> None:
    task = parse_task("BMT<START,C1,S3,line(R20),EXIT>", load_arena())
    assert (task.start, task.final) == ("START", "EXIT")
    assert parse_task("BNT<(START,E,1)(EXIT,S,1)>", load_arena()).waypoints[1].place == "EXIT"
