"""Every skill succeeds in the nominal case for every object type and every table height.

Kinematic mode sweeps all 8 standard types x 4 table heights through perceive ->
pick -> stage -> unstage -> place at one table; dynamic mode (slow) runs the same
chain for one type per height. Each step's observations are checked, and the sim
(not the skill's word) decides where the object ended.
"""

from __future__ import annotations

import pytest
from skillkit import GRIPPER, PLACE_BY_HEIGHT, ROBOT, STANDARD_TYPES, make_world

from sim.robot import SLOTS
from skills.runner import run_skill


def _cycle(w, place: str, otype: str, slot: str) -> None:
    obj, loc = f"{otype.lower()}-1", place.lower()
    seen = run_skill(w, "perceive_location", loc, ROBOT, GRIPPER)
    assert seen.succeeded, seen
    assert [s.type for s in seen.observations.objects_at] == [otype]
    picked = run_skill(w, "pick", obj, loc, ROBOT, GRIPPER)
    assert picked.succeeded, picked
    assert picked.observations.holding == otype and w.object_place(obj) == "gripper"
    staged = run_skill(w, "stage", obj, slot, GRIPPER)
    assert staged.succeeded, staged
    assert staged.observations.platform[slot] == otype and staged.observations.holding is None
    assert w.object_place(obj) == slot
    unstaged = run_skill(w, "unstage", obj, slot, GRIPPER)
    assert unstaged.succeeded, unstaged
    assert unstaged.observations.holding == otype and unstaged.observations.platform[slot] is None
    placed = run_skill(w, "place", obj, loc, ROBOT, GRIPPER)
    assert placed.succeeded, placed
    assert placed.observations.holding is None and w.object_place(obj) == place
    for out in (seen, picked, staged, unstaged, placed):
        assert 0.2 < out.sim_s < out.sim_s + 1 and out.wall_s < 30


@pytest.mark.parametrize("height", sorted(PLACE_BY_HEIGHT))
@pytest.mark.parametrize("otype", STANDARD_TYPES)
def test_kinematic_cycle_every_type_every_height(worlds, otype, height):
    place = PLACE_BY_HEIGHT[height]
    assert worlds is not None
    w = make_world(place, [otype], mode="kinematic", seed=3)
    worlds.append(w)
    assert w.arena.places[place].table.height == pytest.approx(height)
    _cycle(w, place, otype, SLOTS[STANDARD_TYPES.index(otype) % 3])


@pytest.mark.slow
@pytest.mark.parametrize("height,otype", [(0.00, "M20_100"), (0.05, "S40_40_G"),
                                          (0.10, "R20"), (0.15, "M30")])
def test_dynamic_cycle_one_type_per_height(worlds, height, otype):
    place = PLACE_BY_HEIGHT[height]
    w = make_world(place, [otype], mode="dynamic", seed=3)
    worlds.append(w)
    _cycle(w, place, otype, "platform-middle")
