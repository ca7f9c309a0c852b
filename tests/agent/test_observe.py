"""Sightings by type become observations by instance; an "unknown" sighting stands for none."""

from __future__ import annotations

from agent.kb.observe import location_observation
from domains.catalogue import UNKNOWN
from domains.world import WorldState

WORLD = WorldState(robot_at="s1", objects={"r20-1": "R20", "r20-2": "R20", "m20-1": "M20"},
                   on={"r20-1": "s1", "r20-2": "s2", "m20-1": "s1"})


def test_typed_sightings_confirm_instances_here_then_elsewhere() -> None:
    obs = location_observation(WORLD, "s1", ["R20", "R20", "M20"])
    assert obs.location == "s1" and sorted(obs.objects) == ["m20-1", "r20-1", "r20-2"]


def test_unknown_sighting_confirms_no_instance_and_finds_no_lost_one() -> None:
    obs = location_observation(WORLD, "s1", ["R20", UNKNOWN], lost={"o9-1": "unknown"})
    assert obs.objects == ("r20-1",)  # the M20 believed here stays unconfirmed
    assert location_observation(WORLD, "s1", [UNKNOWN, UNKNOWN]).objects == ()
