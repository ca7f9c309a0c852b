"""stage ?o ?rp ?g: put the held object on a rear-platform slot (platform-slot configurations).

States: CHECK_HOLDING -> CHECK_SLOT (platform monitor: the slot must be free, else
SLOT_OCCUPIED) -> PRE_PLATFORM (`pre_platform_<slot>`) -> LOWER (`platform_<slot>`,
guarded: stops where the object meets the plate) -> RELEASE -> SETTLE (a few steps for
the object to come to rest) -> RETRACT (`pre_platform_<slot>`) -> VERIFY_STAGED (the
platform monitor shows the object on the slot, else PLACE_FAILED). A grasp lost while
carrying fails with GRASP_LOST. The compact domain's `stage ?o ?g ?n ?m` (no slot) takes
the first free slot in slot order, as `planning.compact` expands it.
"""

from __future__ import annotations

from typing import ClassVar

from sim.robot import SLOTS
from skills.base import slot_name
from skills.manipulation import ManipulationSkill


class Stage(ManipulationSkill):
    """Put the held object on the robot's rear platform."""

    action = "stage"
    arities = (3, 4)
    budget_s = 30.0
    START = "CHECK_HOLDING"
    STATES: ClassVar[dict[str, str]] = {
        "CHECK_HOLDING": "_check_holding",
        "CHECK_SLOT": "_check_slot",
        "PRE_PLATFORM": "_move_arm",
        "LOWER": "_lower",
        "RELEASE": "_release",
        "SETTLE": "_settle",
        "RETRACT": "_move_arm",
        "VERIFY_STAGED": "_verify_staged",
    }
    CARRYING = frozenset({"CHECK_SLOT", "PRE_PLATFORM", "LOWER"})

    def bind_args(self, args: tuple[str, ...]) -> None:
        self.slot = slot_name(args[1]) if len(args) == 3 else None
        self.believed_type = self.object_type(args[0])  # what the plan believes it holds

    def _check_slot(self) -> None:
        contents = self.world.platform.contents()
        if self.slot is None:
            free = [s for s in SLOTS if contents[s] is None]
            if not free:
                self.fail("SLOT_OCCUPIED", "every platform slot is occupied")
                return
            self.slot = free[0]
        if contents[self.slot] is not None:
            self.fail("SLOT_OCCUPIED", f"{self.slot} holds a "
                      f"{self.memory.staged.get(self.slot, 'object staged by no one')}")
            return
        short = self.slot.removeprefix("platform-")
        self.configs.update(PRE_PLATFORM=f"pre_platform_{short}", LOWER=f"platform_{short}",
                            RETRACT=f"pre_platform_{short}")
        self.advance()

    def _verify_staged(self) -> None:
        on_slot = self.world.platform.contents()[self.slot]
        if on_slot == self.held_name:
            self.memory.staged[self.slot] = self.believed_type
            self.succeed()
        else:
            where = self.world.object_place(self.held_name)
            self.fail("PLACE_FAILED", f"{self.held_name} did not come to rest on {self.slot} "
                      f"(it is at {where})")
