"""align_base ?l ?h ?p ?r ?g: turn on the spot at a place to a compass heading, hold still.

Basic navigation (BNT) waypoints say where to stand, which way to face (N, E, S,
W) and how long to pause (1-3 s). The arena frame has x to the east and y to the
north, so N = pi/2, E = 0, S = -pi/2, W = pi. States: TURN (the base controller
rotates in place and fine-aligns) -> PAUSE (the robot stands still for the
pause, in sim seconds) -> VERIFY_POSE.
"""

from __future__ import annotations

import math
from typing import ClassVar

from domains.errors import SkillError
from sim.angles import wrap
from skills.base import Skill
from skills.move_base_safe import BASE_REASONS, POSE_TOL_M, POSE_TOL_RAD

HEADINGS: dict[str, float] = {"n": math.pi / 2, "e": 0.0, "s": -math.pi / 2, "w": math.pi}


class AlignBase(Skill):
    """Face a heading at a place and pause there."""

    action = "align_base"
    arities = (5,)
    budget_s = 30.0
    START = "TURN"
    STATES: ClassVar[dict[str, str]] = {
        "TURN": "_turn",
        "PAUSE": "_pause",
        "VERIFY_POSE": "_verify_pose",
    }

    def bind(self, args: tuple[str, ...]) -> None:
        self.location = self.place(args[0])
        heading, pause = args[1].lower(), args[2].lower()
        if not heading.startswith("heading-") or heading[8:] not in HEADINGS:
            raise SkillError(f"align_base: heading must be heading-n/e/s/w, got {args[1]!r}")
        if not pause.startswith("pause-") or not pause[6:].isdigit():
            raise SkillError(f"align_base: pause must be pause-<seconds>, got {args[2]!r}")
        self.theta = HEADINGS[heading[8:]]
        self.pause_s = float(pause[6:])
        self.report_location(self.location.name.lower())

    def _turn(self) -> None:
        base = self.world.base
        if self.entering:
            base.command_goto(self.location.x, self.location.y, self.theta)
            return
        if base.status.failed:
            self.fail(BASE_REASONS.get(base.status.reason, "BASE_FAILED"),
                      f"turning at {self.location.name}: base {base.status.reason}")
        elif base.status.done:
            self.pause_until = self.world.time + self.pause_s
            self.goto("PAUSE")

    def _pause(self) -> None:
        if self.wait_until(self.pause_until):
            self.goto("VERIFY_POSE")

    def _verify_pose(self) -> None:
        x, y, th = self.world.robot.base_pose()
        dist = math.hypot(self.location.x - x, self.location.y - y)
        dyaw = abs(wrap(self.theta - th))
        if dist <= POSE_TOL_M and dyaw <= POSE_TOL_RAD:
            self.succeed()
        else:
            self.fail("BASE_FAILED", f"ended {dist:.3f} m / {dyaw:.3f} rad from waypoint "
                      f"{self.location.name} facing {math.degrees(self.theta):.0f} deg")
