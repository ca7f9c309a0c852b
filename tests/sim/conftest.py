"""Shared helpers for the sim tests: a scripted top-down pick (fixture `pick`), and its first
part, the open fingers around the object (fixture `reach`)."""

from __future__ import annotations

import pytest

from sim.grasp import grasp_tcp_z, open_width
from sim.world import World


@pytest.fixture
def pick():
    """The scripted pick below, as a fixture."""
    return scripted_pick


@pytest.fixture
def reach():
    """`reach_around` below, as a fixture."""
    return reach_around


def scripted_pick(w: World, name: str, support_z: float) -> bool:
    """Open, look, pre-grasp above, descend, close, lift to `hold`; True if holding it."""
    reach_around(w, name, support_z)
    w.gripper.close()
    w.run_until_idle(5)
    w.arm.command_config("hold")
    w.run_until_idle(10)
    return w.gripper.holding == name


def reach_around(w: World, name: str, support_z: float) -> None:
    """Open, look, pre-grasp above, descend: the open fingers around the object."""
    otype = w.catalogue[w.objects[name].type]
    pose = w.object_pose(name)
    z = grasp_tcp_z(pose.z, otype.size[2], support_z)
    w.gripper.open(open_width(otype.size[1]))
    w.arm.command_config("look_at_workspace")  # never straight from folded into the table
    w.run_until_idle(10)
    for res in w.arm.approach(pose.x, pose.y, z, pose.yaw, min_z=support_z,
                              jaw=open_width(otype.size[1])):
        assert res.ok, res.reason
        w.arm.command_joints(res.q)
        w.run_until_idle(10)
        assert w.arm.status.done, w.arm.status
