"""The extra-instances rule and the shipped bench-choice-5 task set it makes."""

from __future__ import annotations

from collections import Counter

import pytest

from domains.errors import TaskSpecError
from domains.extra_instances import with_extra_instances
from domains.task_files import read_task_file
from domains.taskspec import parse_task


def test_bench_choice_5_is_bench_5_under_the_rule() -> None:
    shipped = [line.spec for line in read_task_file("bench-choice-5")]
    assert shipped == [with_extra_instances(line.spec) for line in read_task_file("bench-5")]


def test_every_type_gets_a_twin_elsewhere_and_never_on_its_goal_place() -> None:
    spec = "BTT<initialsituation(<S1,(R20,M20)>);goalsituation(<S2,R20><S3,M20>)>"
    task = parse_task(with_extra_instances(spec))
    where = {(p.place, t) for p in task.initial for t in p.object_types}
    assert Counter(t for p in task.initial for t in p.object_types) == {"R20": 2, "M20": 2}
    assert ("S3", "R20") in where  # S2 is R20's goal place: skipped
    assert ("S2", "M20") in where
    assert task.goal == parse_task(spec).goal


def test_only_a_btt_has_an_initial_situation() -> None:
    with pytest.raises(TaskSpecError, match="only a BTT"):
        with_extra_instances("PPT<S1,(R20),S2>")
