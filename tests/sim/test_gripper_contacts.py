"""The kinematic close's contact search (`Gripper._contact_step`: the bodies near the TCP found
once, the right finger asked only about what the left one touches, a bisection) stops on the
step a plain scan of `finger_contacts` at every step stops on."""

from __future__ import annotations

import pybullet as p
import pytest

from sim.gripper import Gripper
from sim.world import World


def _first_contact_scan(g: Gripper, q: tuple[float, float], steps: int) -> int | None:
    """The first of steps 0..`steps` with both fingers on one object, asking `finger_contacts`
    (its own candidates, both fingers) at every step."""
    try:
        for k in range(steps + 1):
            g.robot.set_finger_q(g._after(q, k))
            left, right = g.finger_contacts()
            if left & right:
                return k
        return None
    finally:
        g.robot.set_finger_q(q[0])


@pytest.mark.parametrize("types", [["M20_100", "R20"], ["S40_40_G", "F20_20_B"], ["M30"]])
def test_contact_step_equals_a_scan_of_finger_contacts(reach, types):
    with World(mode="kinematic", seed=5) as w:
        w.populate({"S2": types})
        pl = w.arena.places["S2"]
        w.robot.set_base_pose(*pl.pose)
        name, *others = sorted(w.objects)
        x, y, _ = w.body_position(w.objects[name].body)
        for k, other in enumerate(others, 1):  # a neighbour near the TCP: a candidate too
            body = w.objects[other].body
            pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=w.client)
            p.resetBasePositionAndOrientation(body, (x + 0.09 * k, y, pos[2]), orn,
                                              physicsClientId=w.client)
        reach(w, name, pl.table.height)
        g = w.gripper
        g.close()
        q = w.robot.finger_q()
        total = g._steps_to_target(q)
        found = []
        for steps in sorted({0, 1, 2, 5, 17, total // 3, total // 2, total, total + 10}):
            got = g._contact_step(q, steps)
            assert got == _first_contact_scan(g, q, steps), steps
            assert w.robot.finger_q() == q  # the search puts the fingers back
            found.append(got)
        assert found[0] is None and found[-1] is not None  # open at first, closed on it at last
        assert len(g._candidates(None)) == len(types)
        w.run_until_idle(5)
        assert g.holding == name
