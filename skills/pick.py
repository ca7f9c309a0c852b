"""pick ?o ?l ?r ?g: grasp an object of ?o's type from the table at ?l, top-down, and hold it.

States: CHECK_GRIPPER_FREE -> OPEN_GRIPPER (to the object's width plus clearance)
-> LOOKUP_OBJECT (the perception memory of ?l, by type: objects of one type are
interchangeable) -> UNFOLD (to look_at_workspace if the arm is folded) -> PREGRASP_IK
(grasp and pregrasp IK for each candidate, the first reachable one wins; if none
is, ADJUST_BASE shuffles the base a few cm once, towards the first, and the IK
runs again; the shuffles at one table stay within a few cm of its navigation
pose) -> PREGRASP -> APPROACH -> CLOSE -> VERIFY_GRASP (grasp monitor) -> LIFT (back
to the pregrasp) -> LIFT_TO_HOLD (the `hold` configuration). A grasp lost during LIFT /
LIFT_TO_HOLD fails with GRASP_LOST. The picked object leaves the memory.
"""

from __future__ import annotations

import math
from typing import ClassVar

from domains.errors import SkillError
from sim.grasp import grasp_tcp_z, grasp_yaw, open_width
from skills.manipulation import ManipulationSkill
from skills.memory import Seen

COMFORT_X = (0.32, 0.40)  # base-frame x band of grasps with room to spare
COMFORT_Y = 0.12
ADJUST_FORWARD_M = 0.03  # at most this far towards the table from the navigation pose
# (6 cm between bumper and table there)
ADJUST_SIDE_M = 0.15  # at most this far back or sideways from the navigation pose
ADJUST_LEFT_M = 0.05  # give up when the object would stay this far from the comfortable band
ADJUST_SPEED = 0.08  # m/s


def _bounded(move: float, offset: float, low: float, high: float) -> float:
    """`move` along one axis, clipped so that the move stays within [low, high] and the
    offset after it (`offset` + move) does too, or at least gets no further outside."""
    return min(max(move, low, min(low - offset, 0.0)), high, max(high - offset, 0.0))


class Pick(ManipulationSkill):
    """Grasp a perceived object from a table."""

    action = "pick"
    arities = (4,)
    START = "CHECK_GRIPPER_FREE"
    STATES: ClassVar[dict[str, str]] = {
        "CHECK_GRIPPER_FREE": "_check_gripper_free",
        "OPEN_GRIPPER": "_open_gripper",
        "LOOKUP_OBJECT": "_lookup_object",
        "UNFOLD": "_unfold",
        "PREGRASP_IK": "_pregrasp_ik",
        "PREGRASP": "_move_arm",
        "APPROACH": "_move_arm",
        "CLOSE": "_close",
        "VERIFY_GRASP": "_verify_grasp",
        "LIFT": "_move_arm",
        "LIFT_TO_HOLD": "_move_arm",
        "DONE": "_hold_done",
        "ADJUST_BASE": "_adjust_base",
    }
    CARRYING = frozenset({"LIFT", "LIFT_TO_HOLD", "DONE"})

    def bind_args(self, args: tuple[str, ...]) -> None:
        self.obj_type = self.object_type(args[0])
        self.location = self.place(args[1])
        self.report_location(self.location.name.lower())
        if self.location.table is None:
            raise SkillError(f"pick: location {args[1]!r} has no table to pick from")
        self.candidates: list[Seen] = []
        self.adjusted = False
        self.target: Seen | None = None
        self.configs.update(LIFT_TO_HOLD="hold", UNFOLD="look_at_workspace")
        self.open_to = open_width(self.world.catalogue[self.obj_type].size[1])

    def _lookup_object(self) -> None:
        loc = self.location.name.lower()
        self.candidates = self.memory.of_type(loc, self.obj_type)
        if not self.candidates:
            known = ", ".join(sorted({s.type for s in self.memory.at(loc)})) or "nothing"
            where = "seen" if self.memory.perceived(loc) else "perceived (location not perceived)"
            self.fail("OBJECT_NOT_PERCEIVED", f"no {self.obj_type} {where} at {loc}; "
                      f"memory has: {known}")
            return
        self.advance()

    def _pregrasp_ik(self) -> None:
        otype = self.world.catalogue[self.obj_type]
        support = self.location.table.height
        reasons = []
        for seen in self.candidates:
            z = grasp_tcp_z(seen.pose.z, otype.size[2], support)
            sol = self.solve_with_approach(seen.pose.x, seen.pose.y, z, grasp_yaw(seen.pose.yaw),
                                           min_z=support, jaw=self.open_to)
            if sol is None:
                reasons.append(f"({seen.pose.x:.3f}, {seen.pose.y:.3f})")
                continue
            at, pre = sol
            self.target = seen
            self.targets.update(PREGRASP=pre.q, APPROACH=at.q, LIFT=pre.q)
            self.grasp_z = z
            self.advance()
            return
        shift = None if self.adjusted else self._base_shift(self.candidates[0])
        if shift is not None:
            self.shift = shift
            self.goto("ADJUST_BASE")
            return
        self.fail("IK_UNREACHABLE", f"no grasp of a {self.obj_type} reachable at "
                  f"{', '.join(reasons)}")

    def _base_shift(self, seen: Seen) -> tuple[float, float] | None:
        """Base-frame (dx, dy) that brings `seen` into the comfortable part of the reach, or
        None if a small move cannot. The move is at most ADJUST_FORWARD_M towards the table
        and ADJUST_SIDE_M back or along it, and so is the base's offset from the place's
        navigation pose after it: the shuffles of earlier picks at the place count."""
        robot = self.world.robot
        bx, by, _ = robot.world_to_base(seen.pose.x, seen.pose.y)
        nx, ny, _ = robot.world_to_base(self.location.x, self.location.y)
        ox, oy = -nx, -ny  # where the base stands, in its own frame, from the navigation pose
        want_x = min(max(bx, COMFORT_X[0]), COMFORT_X[1])
        want_y = min(max(by, -COMFORT_Y), COMFORT_Y)
        dx = _bounded(bx - want_x, ox, -ADJUST_SIDE_M, ADJUST_FORWARD_M)
        dy = _bounded(by - want_y, oy, -ADJUST_SIDE_M, ADJUST_SIDE_M)
        left = math.hypot(bx - want_x - dx, by - want_y - dy)
        if math.hypot(dx, dy) < 0.005 or left > ADJUST_LEFT_M:
            return None
        return dx, dy

    def _adjust_base(self) -> None:
        """Shuffle the base a few cm (once) so the object comes within reach, then IK again."""
        base = self.world.base
        if self.entering:
            self.adjusted = True
            base.command_shift(*self.shift, ADJUST_SPEED)
            return
        self.advance_when(base.status, "NAV_BLOCKED", "adjusting the base",
                          next_state="PREGRASP_IK")

    def _verify_grasp(self) -> None:
        super()._verify_grasp()
        if self.held_name is not None:
            self.memory.grasp_offset_z = self.grasp_z - self.target.pose.z
            self.memory.remove(self.location.name.lower(), self.target)
