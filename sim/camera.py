"""Cameras: the arm camera (on the gripper palm, looking along the tool axis) and an overview view.

Renders with PyBullet's ER_TINY_RENDERER (works headless) and returns RGB,
depth and the segmentation mask (body id per pixel). `save_png` writes any
frame with matplotlib's PNG writer. `Intrinsics` is the pinhole model of a
rendered frame (square pixels, vertical field of view `CAMERA_FOV_DEG`);
`camera_in_base(q)` is the arm camera's frame from the arm's forward kinematics
(`sim.ik.chain`, the model's numbers), never the simulator's link pose;
`back_project` turns depth pixels into points of any frame. `render_regions` renders
only boxes of a frame (an off-axis projection each: the same pixels there), and
`body_boxes` finds the boxes that hold every pixel of some bodies (the renderer's
culling, as any renderer culls by bounding boxes): perception renders only those.
"""

from __future__ import annotations

import math
import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as p

from sim import ik
from sim import model as m

NEAR, FAR = 0.02, 4.0
REGION_MARGIN_PX = 5  # pixels kept around a body's projected bounding box (perception's ring: 3)
REGION_COST_PX = 600  # one region render's fixed cost, in pixels of a frame (measured: ~0.2 ms)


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


def render_regions(client: int, eye, target, up, width: int, height: int,
                   boxes: list[tuple[int, int, int, int]], fov_deg: float = m.CAMERA_FOV_DEG,
                   far: float = FAR) -> Frame:
    """A `width` x `height` frame rendered only inside `boxes` (u0, v0, u1, v1: pixel
    columns u0..u1-1, rows v0..v1-1), each through the matching part of the full frustum
    (an off-axis projection), so each box holds the pixels the full render has there
    (segmentation and colour the same, depth within a few micrometres). Outside them:
    no body (-1), depth `far`, black."""
    view = p.computeViewMatrix(list(map(float, eye)), list(map(float, target)),
                               list(map(float, up)), physicsClientId=client)
    top = NEAR * math.tan(math.radians(fov_deg) / 2)
    right = top * width / height
    px, py = 2 * right / width, 2 * top / height
    rgb = np.zeros((height, width, 3), dtype=np.uint8)
    depth = np.full((height, width), far, dtype=np.float32)
    seg = np.full((height, width), -1, dtype=np.int32)
    for u0, v0, u1, v1 in boxes:
        proj = p.computeProjectionMatrix(-right + u0 * px, -right + u1 * px, top - v1 * py,
                                         top - v0 * py, NEAR, far, physicsClientId=client)
        w, h, rgba, zbuf, ids = p.getCameraImage(u1 - u0, v1 - v0, view, proj,
                                                 renderer=p.ER_TINY_RENDERER,
                                                 physicsClientId=client)
        rgb[v0:v1, u0:u1] = np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)[:, :, :3]
        z = np.asarray(zbuf, dtype=np.float32).reshape(h, w)
        depth[v0:v1, u0:u1] = far * NEAR / (far - (far - NEAR) * z)
        seg[v0:v1, u0:u1] = np.asarray(ids, dtype=np.int32).reshape(h, w)
    return Frame(rgb=rgb, depth=depth, seg=seg)


def _merged(boxes: list[list[int]]) -> list[tuple[int, int, int, int]]:
    """Boxes with every overlapping pair replaced by its union, until none overlap."""
    out = [list(b) for b in boxes]
    merged = True
    while merged:
        merged = False
        for i in range(len(out)):
            for j in range(i + 1, len(out)):
                a, b = out[i], out[j]
                if a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]:
                    out[i] = [min(a[0], b[0]), min(a[1], b[1]), max(a[2], b[2]),
                              max(a[3], b[3])]
                    del out[j]
                    merged = True
                    break
            if merged:
                break
    return [(a, b, c, d) for a, b, c, d in sorted(out)]


# Corner i of a box (lo, hi): bit 2 of i picks x's bound, bit 1 y's, bit 0 z's.
_CORNER = np.array([[(i >> 2) & 1, (i >> 1) & 1, i & 1] for i in range(8)])
_XYZ = np.array([0, 1, 2])
_BOX_EDGES = tuple((a, b) for a in range(8) for b in range(a + 1, 8) if a ^ b in (1, 2, 4))


def _in_front(corners: np.ndarray, depth: np.ndarray) -> np.ndarray:
    """The corners of a box's part at least NEAR in front of the camera: its `corners`
    (8, 3: bit 2 of the index x, bit 1 y, bit 0 z; `depth` along the viewing direction)
    there, and where its edges cross the near plane. The renderer draws nothing nearer:
    it clips triangles behind the eye at the near plane and discards fragments nearer
    than it (PyBullet's TinyRenderer), so every pixel of the box's contents is a ray
    through this part."""
    out = [corners[depth >= NEAR]]
    for a, b in _BOX_EDGES:
        if (depth[a] < NEAR) != (depth[b] < NEAR):
            t = (NEAR - depth[a]) / (depth[b] - depth[a])
            out.append(corners[a][None] + t * (corners[b] - corners[a])[None])
    return np.concatenate(out)


def body_boxes(client: int, eye, forward, up, width: int, height: int, bodies: list[int],
               fov_deg: float = m.CAMERA_FOV_DEG) -> list[tuple[int, int, int, int]] | None:
    """The image boxes (`render_regions`) that hold every pixel of `bodies`: each body's
    axis-aligned bounding box projected into the frame (of a box across the near plane,
    its part beyond it, `_in_front`), REGION_MARGIN_PX around it, overlapping boxes merged
    (bodies behind the camera have none); None when the whole frame is as cheap (boxes
    covering about the frame)."""
    k = Intrinsics.from_fov(width, height, fov_deg)
    f = np.asarray(forward, dtype=float)
    u = np.asarray(up, dtype=float)
    r = cross(f, u)
    e = np.asarray(eye, dtype=float)
    boxes = []
    for body in bodies:
        corners = np.array(p.getAABB(body, physicsClientId=client))[_CORNER, _XYZ] - e
        depth = corners @ f
        if depth.max() <= NEAR:
            continue  # behind the camera
        if depth.min() < NEAR:
            corners = _in_front(corners, depth)  # across the near plane: the part beyond it
            depth = corners @ f
        cols = k.cx + k.fx * (corners @ r) / depth
        rows = k.cy - k.fy * (corners @ u) / depth - 1
        u0 = max(math.floor(cols.min()) - REGION_MARGIN_PX, 0)
        u1 = min(math.ceil(cols.max()) + REGION_MARGIN_PX + 1, width)
        v0 = max(math.floor(rows.min()) - REGION_MARGIN_PX, 0)
        v1 = min(math.ceil(rows.max()) + REGION_MARGIN_PX + 1, height)
        if u0 < u1 and v0 < v1:
            boxes.append([u0, v0, u1, v1])
    out = _merged(boxes)
    cost = sum((b[2] - b[0]) * (b[3] - b[1]) + REGION_COST_PX for b in out)
    return None if cost >= width * height else out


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
    `CAMERA_MOUNT`. Columns: image up (palm x), jaw y, viewing direction (tool z).
    Remembered by the angles' bits (an arm at rest is looked from many times): a copy
    of what `plain_camera_in_base` computes."""
    key = struct.pack(f"{len(q)}d", *q)
    hit = _CAMERA_IN_BASE.get(key)
    if hit is None:
        if len(_CAMERA_IN_BASE) >= CAMERA_MEMO_SIZE:
            _CAMERA_IN_BASE.clear()
        hit = _CAMERA_IN_BASE[key] = plain_camera_in_base(q)
    return hit.copy()


CAMERA_MEMO_SIZE = 512
_CAMERA_IN_BASE: dict[bytes, np.ndarray] = {}


def plain_camera_in_base(q) -> np.ndarray:
    """`camera_in_base` computed: the arm's forward kinematics, then the camera mount."""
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


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """`np.cross` of two 3-vectors, bit for bit (the same products and differences), without
    its general machinery."""
    a0, a1, a2 = (float(v) for v in a)
    b0, b1, b2 = (float(v) for v in b)
    return np.array((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0))


def back_project(depth: np.ndarray, rows: np.ndarray, cols: np.ndarray, k: Intrinsics,
                 camera: np.ndarray) -> np.ndarray:
    """(n, 3) points of the pixels (rows, cols) of a depth image (metres along the viewing
    direction) in the frame in which `camera` (4x4, columns up / jaw / view) is given."""
    z = depth[rows, cols].astype(float)
    right = (cols - k.cx) / k.fx * z  # image right = view x up (an OpenGL camera)
    down = (rows + 1 - k.cy) / k.fy * z
    rot, eye = camera[:3, :3], camera[:3, 3]
    up_axis, view = rot[:, 0], rot[:, 2]
    # np.outer(a, b) is a[:, None] * b[None, :]
    return (eye + z[:, None] * view[None, :] + right[:, None] * cross(view, up_axis)[None, :]
            - down[:, None] * up_axis[None, :])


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
        self._last: Frame | None = None
        self._view: tuple | None = None  # where `render_bodies` last looked from

    @property
    def last(self) -> Frame | None:
        """The latest frame in full (the episode's pictures and the viewer show it): after
        `render_bodies`, the whole view from where it looked, rendered when first asked for."""
        if self._last is None and self._view is not None:
            eye, target, up, width, height = self._view
            self._last = render(self.world.client, eye, target, up, width, height)
        return self._last

    def pose(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Eye position, viewing direction and image-up vector in the world."""
        pos, orn = self.world.robot.link_pose("camera_link")
        rot = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
        return pos, rot[:, 2], rot[:, 0]

    def render(self, width: int = 160, height: int = 120) -> Frame:
        """Render the arm camera's view."""
        eye, forward, up = self.pose()
        self._last, self._view = render(self.world.client, eye, eye + forward, up, width,
                                        height), None
        return self._last

    def render_bodies(self, width: int, height: int, bodies: list[int]) -> Frame:
        """The view rendered only where `bodies` can show (`body_boxes`, the renderer's
        culling): each of their pixels, and those around them, as `render` has them; the
        rest of the frame is empty. The whole frame when that is as cheap."""
        eye, forward, up = self.pose()
        client = self.world.client
        boxes = body_boxes(client, eye, forward, up, width, height, bodies)
        if boxes is None:
            return self.render(width, height)
        self._last, self._view = None, (eye, eye + forward, up, width, height)
        return render_regions(client, eye, eye + forward, up, width, height, boxes)

    def save_png(self, path: Path, width: int = 320, height: int = 240) -> Path:
        """Render and write the arm camera's view."""
        return save_png(self.render(width, height), path)
