"""Cameras: the arm camera (on the gripper palm, looking along the tool axis) and an overview view.

Renders with PyBullet's ER_TINY_RENDERER (works headless) and returns RGB,
depth and the segmentation mask (body id per pixel). `save_png` writes any
frame with matplotlib's PNG writer. `Intrinsics` is the pinhole model of a
rendered frame (square pixels, vertical field of view `CAMERA_FOV_DEG`);
`camera_in_base(q)` is the arm camera's frame from the arm's forward kinematics
(`sim.ik.chain`, the model's numbers), never the simulator's link pose;
`back_project` turns depth pixels into points of any frame.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as p

from sim import ik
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


@dataclass(frozen=True)
class Intrinsics:
    """Pinhole intrinsics of a `width` x `height` frame: focal lengths and principal point in
    pixels, row 0 at the top. The tiny renderer samples column u at its left edge and row v
    at its lower edge (it rasterises bottom-up at integer coordinates, then flips the rows),
    so pixel (v, u) is the ray through (u - cx, v + 1 - cy): measured, a half-pixel centre
    offset instead puts points 1-2 mm off at 0.3 m."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float

    @classmethod
    def from_fov(cls, width: int, height: int, fov_deg: float = m.CAMERA_FOV_DEG) -> Intrinsics:
        """The intrinsics of `render` (vertical field of view, aspect width / height)."""
        f = (height / 2) / math.tan(math.radians(fov_deg) / 2)
        return cls(width, height, f, f, width / 2, height / 2)


def camera_in_base(q) -> np.ndarray:
    """4x4 pose of the arm camera in the base frame from the arm joint angles `q` (URDF
    convention): the wrist frame of `sim.ik.chain` (the palm is fixed to it) moved by
    `CAMERA_MOUNT`. Columns: image up (palm x), jaw y, viewing direction (tool z)."""
    mount = np.eye(4)
    mount[:3, 3] = m.CAMERA_MOUNT
    return ik.chain(q)[5] @ mount


def base_in_world(x: float, y: float, theta: float) -> np.ndarray:
    """4x4 pose of the base frame (floor under the base centre) in the world."""
    c, s = math.cos(theta), math.sin(theta)
    t = np.eye(4)
    t[:2, :2] = ((c, -s), (s, c))
    t[:2, 3] = (x, y)
    return t


def back_project(depth: np.ndarray, rows: np.ndarray, cols: np.ndarray, k: Intrinsics,
                 camera: np.ndarray) -> np.ndarray:
    """(n, 3) points of the pixels (rows, cols) of a depth image (metres along the viewing
    direction) in the frame in which `camera` (4x4, columns up / jaw / view) is given."""
    z = depth[rows, cols].astype(float)
    right = (cols - k.cx) / k.fx * z  # image right = view x up (an OpenGL camera)
    down = (rows + 1 - k.cy) / k.fy * z
    rot, eye = camera[:3, :3], camera[:3, 3]
    up_axis, view = rot[:, 0], rot[:, 2]
    return (eye + np.outer(z, view) + np.outer(right, np.cross(view, up_axis))
            - np.outer(down, up_axis))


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
