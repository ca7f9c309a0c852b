"""Perception: render the arm camera, segment it, report recognised objects with type and pose.

An object counts as seen when at least `MIN_PIXELS` of the segmentation mask
belong to it. Its reported pose is the true pose with the fault profile's
Gaussian noise; the fault profile may also drop it (miss) or report another
standard type (misclassification). Reports carry `truth`, the sim instance
name, for traces and tests only.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.robot import Pose

MIN_PIXELS = 12
WIDTH, HEIGHT = 160, 120


@dataclass(frozen=True)
class Recognised:
    """One recognised object: reported type and pose, pixel count, sim name (truth)."""

    type: str
    pose: Pose
    pixels: int
    truth: str


class Perception:
    """Turns an arm-camera frame into recognised objects."""

    def __init__(self, world) -> None:
        self.world = world
        self.last: list[Recognised] = []

    def visible(self, width: int = WIDTH, height: int = HEIGHT) -> dict[str, int]:
        """Sim object name -> pixel count in the current arm-camera view."""
        frame = self.world.camera.render(width, height)
        ids, counts = np.unique(frame.seg, return_counts=True)
        by_body = {o.body: n for n, o in self.world.objects.items()}
        out = {}
        for body, count in zip(ids.tolist(), counts.tolist(), strict=True):
            held = self.world.gripper.holding
            if body in by_body and count >= MIN_PIXELS and by_body[body] != held:
                out[by_body[body]] = count
        return out

    def perceive(self, width: int = WIDTH, height: int = HEIGHT) -> list[Recognised]:
        """What the arm camera recognises now, with the fault profile applied."""
        faults = self.world.faults
        types = sorted(self.world.catalogue.standard_types())
        out = []
        for name, count in sorted(self.visible(width, height).items()):
            obj = self.world.objects[name]
            # keyed by (object, where it stands, n-th sighting there): common random numbers
            missed, reported, (dx, dy, dyaw) = faults.perception(
                name, self.world.object_place(name), obj.type, types)
            if missed:
                self.world.fault_event("perception_miss", name, obj=name)
                continue
            if reported != obj.type:
                self.world.fault_event("misclassification", f"{name} as {reported}", obj=name)
            true = self.world.object_pose(name)
            pose = Pose(true.x + dx, true.y + dy, true.z,
                        float(np.arctan2(np.sin(true.yaw + dyaw), np.cos(true.yaw + dyaw))))
            out.append(Recognised(reported, pose, count, name))
        self.last = out
        return out
