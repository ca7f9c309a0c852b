"""Experience files: round trip, atomic write, clear errors for bad files; expected costs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from domains.errors import ConfigError
from domains.experience import Experience, load_experience, save_experience
from planning.problem import expected_costs, failure_rate


def test_round_trip_and_sorted_human_readable(tmp_path: Path) -> None:
    exp = Experience({("pick", "s3", "R20"): (5, 2), ("move_base_safe", "s2", "-"): (4, 1)})
    exp.add({("pick", "s3", "R20"): (1, 1)}, {"task": "T", "faults": "f", "seed": 7,
                                              "strategy": "s"})
    path = save_experience(tmp_path / "sub" / "exp.json", exp)
    data = json.loads(path.read_text())
    assert data["format"] == "youbot-agent-experience" and data["version"] == 1
    assert [c["action"] for c in data["counts"]] == ["move_base_safe", "pick"]
    back = load_experience(path)
    assert back.counts == {("pick", "s3", "R20"): (6, 3), ("move_base_safe", "s2", "-"): (4, 1)}
    assert back.seeds("f") == {7} and back.seeds("other") == set()
    assert [p.name for p in path.parent.iterdir()] == ["exp.json"]  # no temporary left


def test_missing_file_is_empty_unless_required(tmp_path: Path) -> None:
    assert load_experience(tmp_path / "none.json").counts == {}
    with pytest.raises(ConfigError, match="not found"):
        load_experience(tmp_path / "none.json", missing_ok=False)


@pytest.mark.parametrize("text, message", [
    ("{", r"bad\.json:1:2: not valid JSON"),
    ("[]", "expected a JSON object"),
    ('{"format": "x", "version": 1}', "format is 'x'"),
    ('{"format": "youbot-agent-experience", "version": 2}', "version 2 is not supported"),
    ('{"format": "youbot-agent-experience", "version": 1, "counts": [{"action": "pick", '
     '"place": "s1", "kind": "R20", "attempts": 1, "failures": 2}]}',
     r"counts\[0\]: failures \(2\) exceed attempts \(1\)"),
    ('{"format": "youbot-agent-experience", "version": 1, "counts": [{"action": "pick", '
     '"place": "s1", "kind": "R20", "attempts": -1, "failures": 0}]}',
     r"counts\[0\]: attempts must be an integer >= 0"),
    ('{"format": "youbot-agent-experience", "version": 1, "counts": [{"action": "", '
     '"place": "s1", "kind": "R20", "attempts": 1, "failures": 0}]}',
     r"counts\[0\]: action must be a word"),
])
def test_bad_files_name_file_and_entry(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(ConfigError, match=message):
        load_experience(path)


def test_expected_costs_follow_the_posterior_failure_rate() -> None:
    costs = {("s1", "s2"): 4, ("s2", "s1"): 4, ("s1", "s1"): 100, ("s2", "s2"): 100}
    assert expected_costs(costs, {}) == costs  # no counts: the plain costs exactly
    risky = {("move_base_safe", "s2", "-"): (50, 20), ("pick", "s1", "R20"): (9, 9)}
    out = expected_costs(costs, risky, failure_cost=10)
    p = failure_rate(50, 20)
    assert p == pytest.approx(20.25 / 55)
    assert out[("s1", "s2")] == int(4 * 0.95 / (1 - p) + 10 * (p / (1 - p) - 0.05 / 0.95) + 0.5)
    assert out[("s2", "s1")] == 4  # moves into s1 never failed; picks are not moves
    assert out[("s1", "s1")] == 100
    # many successes lower a cost (never below 0)
    assert expected_costs(costs, {("move_base_safe", "s2", "-"): (500, 0)})[("s1", "s2")] == 3
