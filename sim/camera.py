"""Cameras: the arm camera (on the gripper palm, looking along the tool axis) and an overview view.

Renders with PyBullet's ER_TINY_RENDERER (works headless) and returns RGB,
depth and the segmentation mask (body id per pixel). `save_png` writes any
frame with matplotlib's PNG writer.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as p

from sim import model as m

NEAR, FAR = 0.02, 4.0


@dataclass
class Frame:
    """One rendered image: rgb (h, w, 3) uint8, depth (h, w) metres, seg (h, w) body ids."""

    rgb: np.ndarray
    depth: np.ndarray
    seg: np.ndarray


def render(client: int, eye, target, up, width: int, height: int,
           fov_deg: float = m.CAMERA_FOV_DEG, far: float = FAR) -> Frame:
    """Render a view from `eye` towards `target` with the tiny renderer."""
    view = p.computeViewMatrix(list(map(float, eye)), list(map(float, target)),
                               list(map(float, up)), physicsClientId=client)
    proj = p.computeProjectionMatrixFOV(fov_deg, width / height, NEAR, far,
                                        physicsClientId=client)
    w, h, rgba, depth, seg = p.getCameraImage(width, height, view, proj,
                                              renderer=p.ER_TINY_RENDERER,
                                              physicsClientId=client)
    rgb = np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3]
    zbuf = np.asarray(depth, dtype=np.float32).reshape(h, w)
    metres = far * NEAR / (far - (far - NEAR) * zbuf)
    return Frame(rgb=rgb, depth=metres, seg=np.asarray(seg, dtype=np.int32).reshape(h, w))


def save_png(frame: Frame, path: Path) -> Path:
    """Write the frame's RGB image as PNG."""
    import matplotlib.image

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    matplotlib.image.imsave(path, frame.rgb)
    return path


class ArmCamera:
    """The camera on the gripper palm."""

    def __init__(self, world) -> None:
        self.world = world
        self.last: Frame | None = None  # the latest rendered frame (the viewer shows it)

    def pose(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Eye position, viewing direction and image-up vector in the world."""
        pos, orn = self.world.robot.link_pose("camera_link")
        rot = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
        return pos, rot[:, 2], rot[:, 0]

    def render(self, width: int = 160, height: int = 120) -> Frame:
        """Render the arm camera's view."""
        eye, forward, up = self.pose()
        self.last = render(self.world.client, eye, eye + forward, up, width, height)
        return self.last

    def save_png(self, path: Path, width: int = 320, height: int = 240) -> Path:
        """Render and write the arm camera's view."""
        return save_png(self.render(width, height), path)
