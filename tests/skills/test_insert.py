"""A held peg goes into a perceived container or onto a cavity plate, at every table height."""

from __future__ import annotations

import pytest
from skillkit import GRIPPER, PLACE_BY_HEIGHT, ROBOT, make_world

from skills.insert import inside_footprint
from skills.runner import run_skill

CASES = [("CONTAINER_B", "R20"), ("CONTAINER_R", "M20_100"), ("CONTAINER_B", "S40_40_B"),
         ("CAVITY_PLATE", "M30"), ("CAVITY_PLATE", "F20_20_G")]


def _insert(w, place: str, container: str, peg: str) -> None:
    obj, hole, loc = f"{peg.lower()}-1", f"{container.lower()}-1", place.lower()
    assert run_skill(w, "perceive_location", loc, ROBOT, GRIPPER).succeeded
    picked = run_skill(w, "pick", obj, loc, ROBOT, GRIPPER)
    assert picked.succeeded, picked
    out = run_skill(w, "insert", obj, hole, GRIPPER, ROBOT, loc)
    assert out.succeeded, out
    assert out.observations.holding is None
    assert w.object_place(obj) == place
    box = w.object_pose(hole)
    size = w.catalogue[container].size
    assert inside_footprint(w.object_pose(obj), box, size[0], size[1])
    if not w.catalogue[container].cavity_plate:  # inside the open box: below its rim
        assert w.object_pose(obj).z < box.z + size[2] / 2


@pytest.mark.parametrize("height", sorted(PLACE_BY_HEIGHT))
@pytest.mark.parametrize("container,peg", CASES)
def test_kinematic_insert(worlds, height, container, peg):
    place = PLACE_BY_HEIGHT[height]
    w = make_world(place, [container, peg], seed=2)
    worlds.append(w)
    _insert(w, place, container, peg)


def test_inside_footprint_geometry():
    from sim.robot import Pose

    box = Pose(1.0, 1.0, 0.0, 0.5)
    assert inside_footprint(Pose(1.0, 1.0, 0.0), box, 0.25, 0.15)
    assert not inside_footprint(Pose(1.0, 1.2, 0.0), box, 0.25, 0.15)


@pytest.mark.slow
@pytest.mark.parametrize("container,peg", [("CONTAINER_B", "R20"), ("CONTAINER_R", "M30")])
def test_dynamic_insert_into_container(worlds, container, peg):
    w = make_world("S1", [container, peg], mode="dynamic", seed=2)
    worlds.append(w)
    _insert(w, "S1", container, peg)
