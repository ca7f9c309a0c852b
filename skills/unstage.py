"""unstage ?o ?rp ?g: take an object of ?o's type from a rear-platform slot into the gripper.

States: CHECK_GRIPPER_FREE -> CHECK_SLOT (platform monitor: an object of the
type on the slot, else SLOT_EMPTY) -> OPEN_GRIPPER -> UNFOLD (to `hold` if the
arm is folded) -> GRASP_IK (top-down grasp
over the slot centre, the jaw across the robot as stage left it) ->
PRE_PLATFORM (`pre_platform_<slot>`) -> APPROACH -> CLOSE -> VERIFY_GRASP ->
LIFT (`pre_platform_<slot>`) -> LIFT_TO_HOLD (`hold`). A grasp lost while
lifting fails with GRASP_LOST. Without a slot argument (the compact domain's
macros) the skill takes the first slot holding an object of the type.
"""

from __future__ import annotations

from typing import ClassVar

from sim import ik
from sim import model as m
from sim.grasp import grasp_tcp_z, open_width
from sim.robot import SLOTS
from skills.base import slot_name
from skills.manipulation import ManipulationSkill

RAISE_STEP_M = 0.001
TOP_MARGIN_M = 0.001  # the TCP stays this far below the top: the fingertips reach beyond it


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
        "GRASP_IK": "_grasp_ik",
        "PRE_PLATFORM": "_move_arm",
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

    def _check_slot(self) -> None:
        types = self.platform_types()
        if self.slot is None:
            slots = [s for s in SLOTS if types[s] == self.obj_type]
            if not slots:
                self.fail("SLOT_EMPTY", f"no {self.obj_type} on the platform ({types})")
                return
            self.slot = slots[0]
        if types[self.slot] != self.obj_type:
            self.fail("SLOT_EMPTY", f"{self.slot} holds {types[self.slot] or 'nothing'}, "
                      f"not a {self.obj_type}")
            return
        short = self.slot.removeprefix("platform-")
        self.configs.update(PRE_PLATFORM=f"pre_platform_{short}", LIFT=f"pre_platform_{short}",
                            LIFT_TO_HOLD="hold")
        self.advance()

    def _grasp_ik(self) -> None:
        """A grasp over the slot centre; raised in 1 mm steps while the tilted fingertips
        would touch the plate (the TCP stays below the object's top)."""
        height = self.world.catalogue[self.obj_type].size[2]
        plate = m.slot_height()
        sx, sy = m.SLOT_XY[self.slot]
        z = grasp_tcp_z(plate + height / 2, height, plate)
        res = ik.solve(sx, sy, z, 0.0, None, plate, self.open_to)
        while not res.ok and z + RAISE_STEP_M <= plate + height - TOP_MARGIN_M:
            z += RAISE_STEP_M
            res = ik.solve(sx, sy, z, 0.0, None, plate, self.open_to)
        if not res.ok:
            self.fail("IK_UNREACHABLE", f"grasp over {self.slot}: {res.reason}")
            return
        self.targets["APPROACH"] = res.q
        self.grasp_offset = z - (plate + height / 2)
        self.advance()

    def _verify_grasp(self) -> None:
        super()._verify_grasp()
        if self.held_name is not None:
            self.memory.grasp_offset_z = self.grasp_offset
