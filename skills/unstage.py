"""unstage ?o ?rp ?g: take an object of ?o's type from a rear-platform slot into the gripper.

States: CHECK_GRIPPER_FREE -> CHECK_SLOT (the platform monitor says the slot is
occupied, and the memory does not believe another type staged there, else SLOT_EMPTY;
the true type is never compared) -> OPEN_GRIPPER -> UNFOLD (to `hold` if the
arm is folded) -> LOOK_AT_SLOT (`look_at_platform_<slot>`: the camera's axis on
the slot) -> LOCATE_ON_SLOT (the arm camera finds the object on the slot: it may
have rolled against a rim) -> PRE_PLATFORM (`pre_platform_<slot>`) -> GRASP_IK
(the most top-down grasp on it where it lies) -> APPROACH -> CLOSE -> VERIFY_GRASP ->
LIFT (`pre_platform_<slot>`) -> LIFT_TO_HOLD (`hold`). A grasp lost while
lifting fails with GRASP_LOST. Without a slot argument (the compact domain's
macros) the skill takes the first slot holding an object of the type.
"""

from __future__ import annotations

import math
from typing import ClassVar

from sim import ik
from sim import model as m
from sim.angles import wrap
from sim.classify import UNKNOWN
from sim.grasp import grasp_tcp_z, grasp_yaw, open_width
from sim.robot import SLOTS
from skills.base import slot_name
from skills.manipulation import ManipulationSkill

RAISE_STEP_M = 0.001
ALONG_STEP_M = 0.01  # grasp points along the long axis, this far apart
ALONG_MARGIN_M = 0.005  # a finger stays this far inside the object's end
SEEN_LENGTH = 0.8  # an unnamed report locates the object if it shows this share of its length
TOP_MARGIN_M = 0.001  # the TCP stays this far below the top: the fingertips reach beyond it
SYMMETRIC_YAW_STEP = math.radians(15)  # grasp yaws tried for a nut lying flat


class Unstage(ManipulationSkill):
    """Grasp an object from the robot's rear platform and hold it."""

    action = "unstage"
    arities = (2, 3)
    budget_s = 30.0
    START = "CHECK_GRIPPER_FREE"
    STATES: ClassVar[dict[str, str]] = {
        "CHECK_GRIPPER_FREE": "_check_gripper_free",
        "CHECK_SLOT": "_check_slot",
        "OPEN_GRIPPER": "_open_gripper",
        "UNFOLD": "_unfold",
        "LOOK_AT_SLOT": "_move_arm",
        "LOCATE_ON_SLOT": "_locate_on_slot",
        "PRE_PLATFORM": "_move_arm",
        "GRASP_IK": "_grasp_ik",
        "APPROACH": "_move_arm",
        "CLOSE": "_close",
        "VERIFY_GRASP": "_verify_grasp",
        "LIFT": "_move_arm",
        "LIFT_TO_HOLD": "_move_arm",
        "DONE": "_hold_done",
    }
    CARRYING = frozenset({"LIFT", "LIFT_TO_HOLD", "DONE"})

    def bind_args(self, args: tuple[str, ...]) -> None:
        self.obj_type = self.object_type(args[0])
        self.slot = slot_name(args[1]) if len(args) == 3 else None
        self.open_to = open_width(self.world.catalogue[self.obj_type].size[1])
        self.configs["UNFOLD"] = "hold"

    def _believed(self) -> dict[str, str | None]:
        """Slot -> the type believed there: the memory's staged type on an occupied slot
        (the platform monitor tells occupancy), "unknown" for an occupied slot the memory
        has no belief about, None for an empty slot."""
        occupied = self.world.platform.contents()
        return {s: None if occupied[s] is None else self.memory.staged.get(s, UNKNOWN)
                for s in SLOTS}

    def _check_slot(self) -> None:
        believed = self._believed()
        if self.slot is None:
            slots = ([s for s in SLOTS if believed[s] == self.obj_type]
                     or [s for s in SLOTS if believed[s] == UNKNOWN])
            if not slots:
                self.fail("SLOT_EMPTY", f"no {self.obj_type} on the platform ({believed})")
                return
            self.slot = slots[0]
        if believed[self.slot] not in (self.obj_type, UNKNOWN):
            self.fail("SLOT_EMPTY", f"{self.slot} holds {believed[self.slot] or 'nothing'}, "
                      f"not a {self.obj_type}")
            return
        short = self.slot.removeprefix("platform-")
        self.configs.update(LOOK_AT_SLOT=f"look_at_platform_{short}",
                            PRE_PLATFORM=f"pre_platform_{short}", LIFT=f"pre_platform_{short}",
                            LIFT_TO_HOLD="hold")
        self.advance()

    def _hold_done(self) -> None:
        if not self.grasp_lost():
            self.memory.staged.pop(self.slot, None)  # it left the slot
        super()._hold_done()

    def _locate_on_slot(self) -> None:
        """Look at the slot (`look_at_platform_<slot>`: the camera's axis on the slot centre;
        from the pre-pose the fingers would hide it): where on it does the object lie (it may
        have rolled or slid against a rim while driving)? Unseen, or too little of it seen:
        the slot centre."""
        robot = self.world.robot
        sx, sy = m.SLOT_XY[self.slot]
        self.grasp_at = (sx, sy, 0.0)
        otype = self.world.catalogue[self.obj_type]
        seen = []
        for r in self.world.perception.perceive(support_z=m.slot_height()):
            bx, by, _ = robot.world_to_base(r.pose.x, r.pose.y)
            # The platform monitor named the type (CHECK_SLOT); the camera says where it lies,
            # even when a rim hides too much of it to name the type again, as long as it saw
            # most of its length (the fingers hide an object right below them).
            if ((r.type == self.obj_type or (r.type == UNKNOWN and r.size[0] >= SEEN_LENGTH
                                              * otype.size[0]))
                    and abs(bx - sx) <= m.SLOT_HALF[0]
                    and abs(by - sy) <= m.SLOT_HALF[1]):
                seen.append((math.hypot(bx - sx, by - sy), bx, by, r.pose.yaw))
        if seen:
            _, bx, by, yaw = min(seen)
            self.grasp_at = (bx, by, wrap(yaw - robot.base_pose()[2]))
        self.advance()

    def _grasp_ik(self) -> None:
        """The most top-down grasp on the object where it lies: grasp points along its long
        axis (reaching back over the platform tilts the gripper; a point nearer the arm
        may be reachable from straight above), each raised in 1 mm steps while the
        fingertips would touch the plate (the TCP stays below the object's top)."""
        otype = self.world.catalogue[self.obj_type]
        height = otype.size[2]
        plate = m.slot_height()
        bx, by, yaw = self.grasp_at
        reach = max(0.0, otype.size[0] / 2 - m.FINGER_BOX[0] / 2 - ALONG_MARGIN_M)
        z0 = grasp_tcp_z(plate + height / 2, height, plate)
        yaws = [yaw]
        if otype.shape == "cylinder" and otype.axis == "z":
            # A nut lying flat grips alike at any yaw: behind the arm (platform-middle) the
            # 5-DOF arm reaches some yaws only.
            yaws += [wrap(yaw + k * SYMMETRIC_YAW_STEP) for k in
                     range(1, round(math.pi / SYMMETRIC_YAW_STEP))]
        best = None
        for yaw in yaws:
            for d in sorted({min(max(k * ALONG_STEP_M, -reach), reach) for k in range(-4, 5)},
                            key=abs):
                x, y = bx + d * math.cos(yaw), by + d * math.sin(yaw)
                z = z0
                while z <= plate + height - TOP_MARGIN_M:
                    res = ik.solve(x, y, z, grasp_yaw(yaw), None, plate, self.open_to)
                    if res.ok:
                        tilt = math.pi - abs(res.pitch)
                        if best is None or tilt < best[0] - 1e-6:
                            best = (tilt, res, z)
                        break
                    z += RAISE_STEP_M
            if best is not None:
                break
        if best is None:
            self.fail("IK_UNREACHABLE", f"no grasp on {self.slot} at ({bx:.3f}, {by:.3f}) in "
                      f"the base frame")
            return
        _, res, z = best
        self.targets["APPROACH"] = res.q
        self.grasp_offset = z - (plate + height / 2)
        self.advance()

    def _verify_grasp(self) -> None:
        super()._verify_grasp()
        if self.held_name is not None:
            self.memory.grasp_offset_z = self.grasp_offset
