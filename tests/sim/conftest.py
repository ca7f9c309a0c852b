"""Shared helpers for the sim tests: a scripted top-down pick (fixture `pick`)."""

from __future__ import annotations

import pytest

from sim.grasp import grasp_tcp_z, open_width
from sim.world import World


@pytest.fixture
def pick():
    """The scripted pick below, as a fixture."""
    return scripted_pick


def scripted_pick(w: World, name: str, support_z: float) -> bool:
    """Open, look, pre-grasp above, descend, close, lift to `hold`; True if holding it."""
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
    w.gripper.close()
    w.run_until_idle(5)
    w.arm.command_config("hold")
    w.run_until_idle(10)
    return w.gripper.holding == name
