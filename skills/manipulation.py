"""Arm-and-gripper steps shared by pick, unstage, stage, place and insert.

`ManipulationSkill` adds handlers the manipulation skills put into their state
tables (each advances to the next state of the table when its controller is
done): checks of the gripper (CHECK_GRIPPER_FREE, CHECK_HOLDING), gripper
motions (OPEN_GRIPPER, CLOSE, VERIFY_GRASP, RELEASE), arm motions to a joint
target the skill computed (`self.targets[state]`) or to a named configuration
(`self.configs[state]`), guarded ones for setting an object down (LOWER stops
where the object meets the surface), and the grasp watch: while an object is
carried, any arm state fails with GRASP_LOST the moment the grasp monitor loses
it.
IK is solved (`arm.approach`) before anything moves, so an unreachable target
fails with IK_UNREACHABLE without a motion.
"""

from __future__ import annotations

from sim.arm import configurations
from sim.grasp import open_width
from sim.ik import IKResult
from skills.base import Skill

APPROACH_M = 0.08  # pregrasp / pre-place distance along the tool axis
SETTLE_S = 0.25  # s for a released object to come to rest
FOLDED_TOL = 0.1  # rad: the arm counts as folded within this of the folded pose
STALL_PROGRESS = 0.01  # a guarded move whose progress gains less than this ...
STALL_S = 0.8  # ... for this long has met a surface


class ManipulationSkill(Skill):
    """Shared states and IK helpers of the skills that move the arm and the gripper."""

    budget_s = 40.0
    CARRYING: frozenset[str] = frozenset()  # states in which an object is in the gripper

    def bind(self, args: tuple[str, ...]) -> None:
        self.targets: dict[str, tuple[float, ...]] = {}
        self.configs: dict[str, str] = {}
        self.held_name: str | None = None
        self.contact = False  # a guarded move stopped at a surface
        self.open_to: float | None = None  # jaw width for opening / releasing (None: fully)
        self.bind_args(args)

    def bind_args(self, args: tuple[str, ...]) -> None:
        """Read the PDDL arguments (subclasses)."""

    def on_failure(self) -> None:
        """Leave the arm where it is (a held object stays held); stop the base."""
        self.world.base.stop()

    # --- gripper ----------------------------------------------------------------------
    def _check_gripper_free(self) -> None:
        name = self.held()
        if name is not None:
            self.fail("GRIPPER_NOT_FREE", f"the gripper already holds a {self.holding_type()}")
        else:
            self.advance()

    def _check_holding(self) -> None:
        name = self.held()
        if name is None:
            self.fail("NOT_HOLDING", "the gripper holds nothing")
        else:
            self.held_name = name
            width = self.world.catalogue[self.world.objects[name].type].size[1]
            self.open_to = open_width(width)  # release no wider than a grasp of it opens
            self.advance()

    def _open_gripper(self) -> None:
        if self.entering:
            self.world.gripper.open(self.open_to)
            return
        self.advance_when(self.world.gripper.status, "GRASP_FAILED", "opening the gripper")

    def _close(self) -> None:
        if self.entering:
            self.world.gripper.close()
            return
        self.advance_when(self.world.gripper.status, "GRASP_FAILED", "closing the gripper")

    def _verify_grasp(self) -> None:
        name = self.held()
        if name is None:
            left, right = self.world.grasp_monitor.finger_contacts()
            self.fail("GRASP_FAILED", f"no grasp after closing (finger contacts: left {left}, "
                      f"right {right}, jaw {self.world.gripper.width() * 1000:.1f} mm)")
            return
        self.held_name = name
        self.advance()

    def _release(self) -> None:
        if self.entering:
            self.world.gripper.release(self.open_to)
            return
        self.advance_when(self.world.gripper.status, "PLACE_FAILED", "releasing")

    def _unfold(self) -> None:
        """Out of the folded pose first (to `configs["UNFOLD"]`): never fold straight into a
        table or the platform."""
        arm = self.world.arm
        if self.entering:
            folded = configurations()["folded"]
            if max(abs(a - b) for a, b in zip(arm.joints(), folded, strict=True)) > FOLDED_TOL:
                self.advance()
            else:
                arm.command_config(self.configs["UNFOLD"])
            return
        self.advance_when(arm.status, "ARM_FAILED", "unfolding the arm")

    def _settle(self) -> None:
        """Wait `SETTLE_S` for a released object to come to rest."""
        if self.entering:
            self.settle_until = self.world.time + SETTLE_S
            self.wait_until(self.settle_until)
        elif self.wait_until(self.settle_until):
            self.advance()

    def _hold_done(self) -> None:
        """Last state of pick / unstage: still holding what was grasped?"""
        if self.grasp_lost():
            self.fail("GRASP_LOST", f"{self.held_name} slipped out of the gripper")
        else:
            self.succeed()

    # --- arm ----------------------------------------------------------------------------
    def _move_arm(self, guarded: bool = False) -> None:
        """Go to `targets[state]` (joint vector) or `configs[state]` (named configuration).

        `guarded` (the LOWER states): a carried object that meets the surface stops
        the arm short of its target; a motion whose progress has not improved by
        `STALL_PROGRESS` for `STALL_S` (or that the arm gives up on with TIMEOUT)
        counts as contact, and the skill goes on (to release) from there; the
        skill's VERIFY state judges the result.
        """
        arm = self.world.arm
        state = self.state
        if self.entering:
            if state in self.targets:
                arm.command_joints(self.targets[state])
            else:
                arm.command_config(self.configs[state])
            self._best = (self.world.time, 0.0)
            return
        if state in self.CARRYING and self.grasp_lost():
            self.fail("GRASP_LOST", f"{self.held_name} slipped out of the gripper in {state}")
            return
        if guarded and arm.status.failed and arm.status.reason == "TIMEOUT":
            self.contact = True  # held up short of the target all along: blocked = contact
            self.advance()
            return
        if self.advance_when(arm.status, "ARM_FAILED", f"arm motion in {state}") or not guarded:
            return
        since, best = self._best
        if arm.status.progress > best + STALL_PROGRESS:
            self._best = (self.world.time, arm.status.progress)
        elif self.world.time - since >= STALL_S and arm.status.running:
            self.contact = True
            self.advance()

    def _lower(self) -> None:
        """A guarded move down to `targets[state]` / `configs[state]` (see `_move_arm`)."""
        self._move_arm(guarded=True)

    def grasp_lost(self) -> bool:
        """Whether the object carried since the grasp is no longer held."""
        return self.held_name is not None and self.held() != self.held_name

    # --- IK -----------------------------------------------------------------------------
    def solve_with_approach(self, x: float, y: float, z: float, yaw: float, min_z: float,
                            approach: float = APPROACH_M,
                            jaw: float | None = None) -> tuple[IKResult, IKResult] | None:
        """IK (at, pre) of a world-frame target and of the pose `approach` back along the tool
        axis (`sim.ik.solve_approach`: one pitch for both); None if either is unreachable."""
        pre, at = self.world.arm.approach(x, y, z, yaw, "world", approach, min_z, jaw)
        return (at, pre) if pre.ok and at.ok else None
