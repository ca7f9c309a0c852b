"""Fixtures of the skill tests."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from sim.world import World


@pytest.fixture
def worlds() -> Iterator[list[World]]:
    """Collects worlds made in a test and closes them afterwards."""
    made: list[World] = []
    yield made
    for w in made:
        w.close()
