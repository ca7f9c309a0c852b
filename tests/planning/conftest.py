"""Shared fixtures for the planning tests: the 2016 reference problem and its files."""

from __future__ import annotations

from pathlib import Path

import pytest

from domains.paths import domain_dir
from planning.problem import write_problem
from planning.reference import load_cost_table, reference_world


@pytest.fixture
def ref_costs() -> dict[tuple[str, str], int]:
    return load_cost_table()


@pytest.fixture
def ref_files(tmp_path: Path, ref_costs) -> tuple[Path, Path]:
    """(domain.pddl, problem.pddl) of the 2016 reference problem, main domain."""
    problem = tmp_path / "reference.pddl"
    problem.write_text(write_problem(reference_world(), ref_costs, prune_locations=False).text)
    return domain_dir() / "domain.pddl", problem
