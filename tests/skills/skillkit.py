"""Helpers of the skill tests: a real PyBullet world with objects on one table and the robot
standing at that table's navigation pose."""

from __future__ import annotations

from collections.abc import Sequence

from sim.faults import FaultProfile
from sim.world import World

ROBOT, GRIPPER = "youbot", "gripper"
# One place per RoboCup@Work table height (0, 5, 10, 15 cm) in the 2015 arena.
PLACE_BY_HEIGHT = {0.00: "S5", 0.05: "S6", 0.10: "S1", 0.15: "S3"}
STANDARD_TYPES = ("F20_20_B", "F20_20_G", "S40_40_B", "S40_40_G", "M20_100", "M20", "M30", "R20")


def make_world(place: str, types: Sequence[str], mode: str = "kinematic", seed: int = 0,
               faults: str | FaultProfile = "none", at: str | None = None) -> World:
    """A world with `types` on the table of `place` and the robot at `at` (default: `place`)."""
    w = World(mode=mode, seed=seed, faults=faults)
    w.populate({place: list(types)})
    w.robot.set_base_pose(*w.arena.places[at or place].pose)
    return w
