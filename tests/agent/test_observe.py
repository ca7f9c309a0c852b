"""Sightings by type become observations by instance; an "unknown" sighting stands for none."""

from __future__ import annotations

from agent.kb.observe import gripper_observation, location_observation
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


def test_gripper_holding_another_type_names_an_instance_of_that_type() -> None:
    # A pick of m20-1 took an R20 that perception had reported as an M20: the gripper is
    # not free, and what it holds is an R20 (a LOST one first, then one at the pick's table).
    holding = WorldState(robot_at="s1", objects=WORLD.objects, on={"r20-1": "s1"},
                         holding="m20-1")
    assert gripper_observation(holding, "M20", "s1").objects == ("m20-1",)
    assert gripper_observation(holding, None, "s1").objects == ()
    assert gripper_observation(holding, "R20", "s1").objects == ("r20-1",)
    assert gripper_observation(holding, "R20", "s1", lost={"r20-2": "R20"}).objects == ("r20-2",)
    # no instance of the held type anywhere: the believed-held object stays held
    assert gripper_observation(holding, "S40_40_B", "s1").objects == ("m20-1",)
    # the beliefs hold nothing (a pick the fact base thinks failed): the held type names one
    free = WorldState(robot_at="s1", objects=WORLD.objects, on={"r20-1": "s1", "m20-1": "s1"})
    assert gripper_observation(free, "M20", "s1").objects == ("m20-1",)
