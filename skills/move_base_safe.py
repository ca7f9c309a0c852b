"""move_base_safe ?from ?to ?r ?g: fold the arm, drive to the goal's navigation pose, verify.

States: FOLD_ARM -> DRIVE (the base controller plans over the occupancy grid,
follows the path and fine-aligns at the goal) -> VERIFY_POSE. The perception
memory is forgotten as soon as the base starts to move (succeeded or not, what
was perceived is no longer in view). Base failures map to reason codes:
BLOCKED / COLLISION -> NAV_BLOCKED, NO_PATH -> NO_PATH, TIMEOUT -> TIMEOUT.
"""

from __future__ import annotations

import math
from typing import ClassVar

from skills.base import Skill, wrap

POSE_TOL_M = 0.03
POSE_TOL_RAD = 0.05
BASE_REASONS = {"BLOCKED": "NAV_BLOCKED", "COLLISION": "NAV_BLOCKED", "NO_PATH": "NO_PATH",
                "TIMEOUT": "TIMEOUT"}


class MoveBaseSafe(Skill):
    """Drive between two locations with the arm folded."""

    action = "move_base_safe"
    arities = (4,)
    budget_s = 120.0
    START = "FOLD_ARM"
    STATES: ClassVar[dict[str, str]] = {
        "FOLD_ARM": "_fold_arm",
        "DRIVE": "_drive",
        "VERIFY_POSE": "_verify_pose",
    }

    def bind(self, args: tuple[str, ...]) -> None:
        self.source = self.place(args[0])
        self.goal = self.place(args[1])
        self.report_location(self.goal.name.lower())

    def _fold_arm(self) -> None:
        if self.entering:
            self.world.arm.command_config("folded")
            return
        self.advance_when(self.world.arm.status, "ARM_FAILED", "folding the arm")

    def _drive(self) -> None:
        base = self.world.base
        if self.entering:
            self.memory.forget()
            base.command_place(self.goal.name)
            if base.status.failed:
                self._base_failed()
            return
        if base.status.failed:
            self._base_failed()
        elif base.status.done:
            self.goto("VERIFY_POSE")

    def _base_failed(self) -> None:
        status = self.world.base.status
        reason = BASE_REASONS.get(status.reason, "BASE_FAILED")
        self.fail(reason, f"driving to {self.goal.name}: base {status.reason} "
                  f"at {status.progress:.0%} of the path")

    def _verify_pose(self) -> None:
        x, y, th = self.world.robot.base_pose()
        gx, gy, gth = self.goal.pose
        dist, dyaw = math.hypot(gx - x, gy - y), abs(wrap(gth - th))
        if dist <= POSE_TOL_M and dyaw <= POSE_TOL_RAD:
            self.succeed()
        else:
            self.fail("BASE_FAILED", f"ended {dist:.3f} m / {dyaw:.3f} rad from the "
                      f"navigation pose of {self.goal.name}")
