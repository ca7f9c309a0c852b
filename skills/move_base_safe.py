"""move_base_safe ?from ?to ?r ?g: fold the arm, drive to the goal's navigation pose, verify.

States: FOLD_ARM -> DRIVE (the base controller plans over the occupancy grid,
follows the path and fine-aligns at the goal) -> VERIFY_POSE. When the path is
blocked (an obstacle in front for 2 s), the skill stops and waits for it to clear
(WAIT_FOR_CLEAR, then DRIVE again every RETRY_S) for up to PATIENCE_S sim seconds
before it fails with NAV_BLOCKED, as a navigation stack's recovery would. The perception
memory is forgotten as soon as the base starts to move (succeeded or not, what
was perceived is no longer in view). Base failures map to reason codes:
BLOCKED / COLLISION -> NAV_BLOCKED, NO_PATH -> NO_PATH, TIMEOUT -> TIMEOUT.
"""

from __future__ import annotations

import math
from typing import ClassVar

from sim.angles import wrap
from skills.base import Skill

PATIENCE_S = 12.0  # how long a blocked path may stay blocked before the skill fails
RETRY_S = 3.0  # pause between attempts to drive on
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
        "WAIT_FOR_CLEAR": "_wait_for_clear",
        "VERIFY_POSE": "_verify_pose",
    }

    def bind(self, args: tuple[str, ...]) -> None:
        self.source = self.place(args[0])
        self.goal = self.place(args[1])
        self.report_location(self.goal.name.lower())
        self.blocked_since: float | None = None

    def _fold_arm(self) -> None:
        if self.entering:
            self.world.arm.command_config("folded")
            return
        self.advance_when(self.world.arm.status, "ARM_FAILED", "folding the arm")

    def _drive(self) -> None:
        base = self.world.base
        if self.entering:
            self.memory.forget()
            base.command_place(self.goal.name, resume=self.blocked_since is not None)
            if base.status.failed:
                self._base_failed()
            return
        if base.status.failed:
            self._base_failed()
        elif base.status.done:
            self.goto("VERIFY_POSE")

    def _base_failed(self) -> None:
        status = self.world.base.status
        if status.reason == "BLOCKED":
            if self.blocked_since is None:
                self.blocked_since = self.world.time
            if self.world.time - self.blocked_since < PATIENCE_S:
                self.goto("WAIT_FOR_CLEAR")
                return
        reason = BASE_REASONS.get(status.reason, "BASE_FAILED")
        self.fail(reason, f"driving to {self.goal.name}: base {status.reason} "
                  f"at {status.progress:.0%} of the path")

    def _wait_for_clear(self) -> None:
        if self.entering:
            self.world.base.stop()
            self.retry_at = self.world.time + RETRY_S
            self.wait_until(self.retry_at)
        elif self.wait_until(self.retry_at):
            self.goto("DRIVE")

    def _verify_pose(self) -> None:
        x, y, th = self.world.robot.base_pose()
        gx, gy, gth = self.goal.pose
        dist, dyaw = math.hypot(gx - x, gy - y), abs(wrap(gth - th))
        if dist <= POSE_TOL_M and dyaw <= POSE_TOL_RAD:
            self.succeed()
        else:
            self.fail("BASE_FAILED", f"ended {dist:.3f} m / {dyaw:.3f} rad from the "
                      f"navigation pose of {self.goal.name}")
