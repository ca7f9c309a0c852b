"""Static arena bodies (floor, walls, tables, START/EXIT marks) and catalogue objects in PyBullet.

Walls are one compound static body and tables another, so a collision query
against "the arena" is two calls. A height-0 service area is a flat mark on the
floor (objects rest on the floor). Objects are primitive shapes from the
catalogue: boxes, lying rods (cylinder axis x), nuts (cylinder axis z), and
containers as open boxes (bottom and four walls) so that a peg can be inserted.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pybullet as p

WALL_RGBA = (0.75, 0.75, 0.78, 1.0)
TABLE_RGBA = (0.72, 0.55, 0.35, 1.0)
MARK_THICKNESS = 0.002
CONTAINER_WALL = 0.006


@dataclass
class ArenaBodies:
    """Body ids of the static arena."""

    floor: int
    walls: int | None
    tables: int | None
    marks: list[int] = field(default_factory=list)

    def obstacles(self) -> list[int]:
        """Bodies the base must not touch."""
        return [b for b in (self.walls, self.tables) if b is not None]


def quat_yaw(yaw: float) -> tuple[float, float, float, float]:
    """Quaternion of a rotation about z."""
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def _compound(client: int, boxes: list[tuple[tuple[float, float, float], tuple[float, ...],
                                             float]], rgba) -> int | None:
    """One static body made of boxes (half extents, centre, yaw)."""
    if not boxes:
        return None
    half = [b[0] for b in boxes]
    pos = [b[1] for b in boxes]
    orn = [quat_yaw(b[2]) for b in boxes]
    col = p.createCollisionShapeArray([p.GEOM_BOX] * len(boxes), halfExtents=half,
                                      collisionFramePositions=pos,
                                      collisionFrameOrientations=orn, physicsClientId=client)
    vis = p.createVisualShapeArray([p.GEOM_BOX] * len(boxes), halfExtents=half,
                                   visualFramePositions=pos, visualFrameOrientations=orn,
                                   physicsClientId=client)
    body = p.createMultiBody(0.0, col, vis, physicsClientId=client)
    p.changeVisualShape(body, -1, rgbaColor=rgba, physicsClientId=client)
    p.changeDynamics(body, -1, lateralFriction=1.0, physicsClientId=client)
    return body


def _mark(client: int, x: float, y: float, yaw: float, sx: float, sy: float, rgba) -> int:
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=(sx / 2, sy / 2, MARK_THICKNESS / 2),
                              rgbaColor=rgba, physicsClientId=client)
    return p.createMultiBody(0.0, -1, vis, (x, y, MARK_THICKNESS / 2), quat_yaw(yaw),
                             physicsClientId=client)


def build_arena(client: int, arena) -> ArenaBodies:
    """Floor, walls, tables (height > 0) and floor marks for START, EXIT and height-0 areas."""
    plane = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=client)
    plane_vis = p.createVisualShape(p.GEOM_BOX, halfExtents=(50, 50, 0.0005),
                                    rgbaColor=(0.93, 0.93, 0.9, 1), physicsClientId=client)
    floor = p.createMultiBody(0.0, plane, plane_vis, (0, 0, 0), physicsClientId=client)
    p.changeDynamics(floor, -1, lateralFriction=1.0, physicsClientId=client)
    walls = _compound(client, [((w.size_x / 2, w.size_y / 2, w.height / 2),
                                (w.x, w.y, w.height / 2), w.yaw) for w in arena.walls], WALL_RGBA)
    boxes, marks = [], []
    for place in arena.places.values():
        t = place.table
        if t is None:
            continue
        if t.height > 0:
            boxes.append(((t.size_x / 2, t.size_y / 2, t.height / 2), (t.x, t.y, t.height / 2),
                          t.yaw))
        else:
            marks.append(_mark(client, t.x, t.y, t.yaw, t.size_x, t.size_y, TABLE_RGBA))
    tables = _compound(client, boxes, TABLE_RGBA)
    for name, rgba in (("START", (0.1, 0.7, 0.2, 1)), ("EXIT", (0.8, 0.2, 0.2, 1))):
        if name in arena.places:
            pl = arena.places[name]
            marks.append(_mark(client, pl.x, pl.y, pl.theta, 0.6, 0.4, rgba))
    return ArenaBodies(floor, walls, tables, marks)


def rest_rotation(otype) -> tuple[float, float, float, float]:
    """Orientation of the body in its resting pose at yaw 0 (lying rods turn z onto x)."""
    if otype.shape == "cylinder" and otype.axis == "x":
        return p.getQuaternionFromEuler((0.0, math.pi / 2, 0.0))
    return (0.0, 0.0, 0.0, 1.0)


def rest_orientation(otype, yaw: float) -> tuple[float, float, float, float]:
    """Orientation of an object of `otype` resting on a flat surface, long axis at `yaw`."""
    return p.multiplyTransforms((0, 0, 0), quat_yaw(yaw), (0, 0, 0), rest_rotation(otype))[1]


def long_axis(otype) -> np.ndarray:
    """The body-frame vector that points along the object's x (its long axis) at rest."""
    if otype.shape == "cylinder" and otype.axis == "x":
        return np.array([0.0, 0.0, -1.0])  # Ry(+pi/2) maps body -z onto world +x
    return np.array([1.0, 0.0, 0.0])


def _shapes(client: int, otype):
    sx, sy, sz = otype.size
    rgba = tuple(otype.rgba)
    if otype.container and not otype.cavity_plate:
        t = CONTAINER_WALL
        parts = [((sx / 2, sy / 2, t / 2), (0, 0, -sz / 2 + t / 2)),
                 ((t / 2, sy / 2, sz / 2), (sx / 2 - t / 2, 0, 0)),
                 ((t / 2, sy / 2, sz / 2), (-sx / 2 + t / 2, 0, 0)),
                 ((sx / 2, t / 2, sz / 2), (0, sy / 2 - t / 2, 0)),
                 ((sx / 2, t / 2, sz / 2), (0, -sy / 2 + t / 2, 0))]
        kw = dict(halfExtents=[h for h, _ in parts], physicsClientId=client)
        col = p.createCollisionShapeArray([p.GEOM_BOX] * 5, collisionFramePositions=[c for _, c in
                                          parts], **kw)
        vis = p.createVisualShapeArray([p.GEOM_BOX] * 5, visualFramePositions=[c for _, c in
                                       parts], **kw)
        return col, vis, rgba
    if otype.shape == "cylinder":
        length = sx if otype.axis == "x" else sz
        radius = (sz if otype.axis == "x" else sx) / 2
        col = p.createCollisionShape(p.GEOM_CYLINDER, radius=radius, height=length,
                                     physicsClientId=client)
        vis = p.createVisualShape(p.GEOM_CYLINDER, radius=radius, length=length,
                                  rgbaColor=rgba, physicsClientId=client)
        return col, vis, rgba
    half = (sx / 2, sy / 2, sz / 2)
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=rgba,
                              physicsClientId=client)
    return col, vis, rgba


def spawn_object(client: int, otype, x: float, y: float, z: float, yaw: float) -> int:
    """Create an object of catalogue type `otype` resting with its centre at (x, y, z)."""
    col, vis, rgba = _shapes(client, otype)
    orn = rest_orientation(otype, yaw)
    body = p.createMultiBody(otype.mass_kg, col, vis, (x, y, z), orn, physicsClientId=client)
    p.changeVisualShape(body, -1, rgbaColor=rgba, physicsClientId=client)
    p.changeDynamics(body, -1, lateralFriction=1.0, spinningFriction=0.001,
                     rollingFriction=0.001, restitution=0.0,
                     activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING, physicsClientId=client)
    return body


def spawn_obstacle(client: int, x: float, y: float, size: float = 0.25,
                   height: float = 0.40) -> int:
    """A static box obstacle (the blocked-path fault)."""
    half = (size / 2, size / 2, height / 2)
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=client)
    vis = p.createVisualShape(p.GEOM_BOX, halfExtents=half, rgbaColor=(0.9, 0.8, 0.1, 1),
                              physicsClientId=client)
    return p.createMultiBody(0.0, col, vis, (x, y, height / 2), physicsClientId=client)
