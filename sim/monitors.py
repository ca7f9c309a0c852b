"""Monitors: grasp (finger contacts, held object, loss), platform slots, odometry, laser ranges.

Lasers cast 181 rays over 180 degrees from the front and back scanner frames
with `rayTestBatch` (5.6 m range, like the youBot's Hokuyo scanners).
"""

from __future__ import annotations

import math

import numpy as np
import pybullet as p

from sim import model as m
from sim.robot import SLOTS


class GraspMonitor:
    """What the gripper holds and whether a grasp was lost."""

    def __init__(self, world) -> None:
        self.world = world

    def holding(self) -> str | None:
        """Name of the held object, or None."""
        return self.world.gripper.holding

    def finger_contacts(self) -> tuple[bool, bool]:
        """Whether the left / right finger touches any object."""
        left, right = self.world.gripper.finger_contacts()
        return bool(left), bool(right)

    @property
    def lost(self) -> bool:
        """A held object was lost (slip or drop) since the last grasp."""
        return self.world.gripper.lost


class PlatformMonitor:
    """Which object rests on each rear-platform slot."""

    def __init__(self, world) -> None:
        self.world = world

    def slot_of(self, name: str, base: tuple[float, float, float] | None = None) -> str | None:
        """The slot an object rests on, or None (`base`: the base pose, when the caller
        has it)."""
        if name == self.world.gripper.holding:
            return None
        return self.slot_at(self.world.body_position(self.world.objects[name].body), base)

    def slot_at(self, pos, base: tuple[float, float, float] | None = None) -> str | None:
        """The slot a centre `pos` (x, y, z) rests on, or None (`base` as in `slot_of`)."""
        top = m.slot_height()
        if not top - 0.01 < pos[2] < top + 0.08:
            return None
        bx, by, _ = self.world.robot.world_to_base(pos[0], pos[1], pose=base)
        for slot in SLOTS:
            sx, sy = m.SLOT_XY[slot]
            if abs(bx - sx) <= m.SLOT_HALF[0] and abs(by - sy) <= m.SLOT_HALF[1]:
                return slot
        return None

    def contents(self) -> dict[str, str | None]:
        """Slot -> name of the object resting on it (None if free)."""
        out: dict[str, str | None] = dict.fromkeys(SLOTS)
        base = self.world.robot.base_pose()
        for name in sorted(self.world.objects):
            slot = self.slot_of(name, base)
            if slot is not None and out[slot] is None:
                out[slot] = name
        return out


class Odometry:
    """Base pose and total distance driven."""

    def __init__(self, world) -> None:
        self.world = world

    def pose(self) -> tuple[float, float, float]:
        """(x, y, theta) of the base in the world."""
        return self.world.robot.base_pose()

    @property
    def distance_m(self) -> float:
        """Metres driven since the world was built."""
        return self.world.base.distance_m


class Laser:
    """Front and back 180-degree scanners."""

    def __init__(self, world, rays: int = m.LASER_RAYS, max_range: float = m.LASER_RANGE) -> None:
        self.world = world
        self.angles = np.linspace(-math.pi / 2, math.pi / 2, rays)
        self.max_range = max_range

    def scan_with_angles(self, which: str = "front", max_range: float | None = None,
                         every: int = 1, select: np.ndarray | None = None
                         ) -> tuple[np.ndarray, np.ndarray]:
        """Ranges (m) and their angles in the scanner frame (0 = straight ahead).

        `max_range` and `every` (use every n-th ray) make cheaper short-range scans;
        `select` (a boolean mask over those rays) casts only the rays it marks: each ray
        is cast on its own, so they give what the same rays of the whole scan give.
        """
        link = {"front": "laser_front", "back": "laser_back"}[which]
        reach = self.max_range if max_range is None else max_range
        angles = self.angles[::every]
        if select is not None:
            angles = angles[select]
        pos, orn = self.world.robot.link_pose(link)
        yaw = p.getEulerFromQuaternion(orn)[2]
        dirs = np.stack([np.cos(angles + yaw), np.sin(angles + yaw), np.zeros_like(angles)],
                        axis=1)
        starts = np.repeat(pos[None, :], len(angles), axis=0)
        ends = starts + dirs * reach
        hits = p.rayTestBatch(starts.tolist(), ends.tolist(), physicsClientId=self.world.client)
        ranges = np.array([h[2] if h[0] >= 0 else 1.0 for h in hits]) * reach
        ranges[ranges >= reach - 1e-9] = self.max_range
        return ranges, angles

    def scan(self, which: str = "front") -> np.ndarray:
        """181 ranges over 180 degrees, right to left; max range where nothing was hit."""
        return self.scan_with_angles(which)[0]
