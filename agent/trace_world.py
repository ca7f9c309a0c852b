"""What the episode adds to its trace so a viewer can draw the world: arena, path, ground truth.

Events (all optional for readers; old traces simply lack them):
  `arena`       once at the start: bounds, places (pose and table outline), walls (as `obstacles`:
                keys starting with `wall` are wall-clock values in a trace)
  `pose`        the robot's true base pose, sampled while it moves (`t` sim seconds, x, y, theta;
                looked at every 0.1 sim s, written after 5 cm or 0.15 rad of motion)
  `truth`       after every finished skill: the robot pose and each object's true (x, y, place)
  `task-goals`  whenever a task goal changes: id, object type, place, assigned, state, reason
  `camera-frame` after a perception: the arm-camera image written to `frames/` in the run folder

Poses are rounded to millimetres and milliradians: enough for a map, small in the file.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

POSE_PERIOD_S = 0.1  # the base pose is looked at every this many sim seconds...
POSE_STEP_M = 0.05  # ...and a new `pose` event written once the base moved this far...
POSE_TURN_RAD = 0.15  # ...or turned this much
FRAMES_DIR = "frames"


def _r(value: float, digits: int = 3) -> float:
    return round(float(value), digits)


def _outline(corners: list[tuple[float, float]]) -> list[list[float]]:
    return [[_r(x), _r(y)] for x, y in corners]


def arena_fields(arena: Any) -> dict[str, Any]:
    """The arena as plain data: name, bounds, places with table outlines, wall outlines."""
    places = []
    for name, place in sorted(arena.places.items()):
        places.append({"name": name, "x": _r(place.x), "y": _r(place.y),
                       "theta": _r(place.theta),
                       "table": _outline(place.table.corners()) if place.table else None})
    return {"name": arena.name, "bounds": [_r(b) for b in arena.bounds], "places": places,
            "obstacles": [_outline(w.corners()) for w in arena.walls]}


def pose_fields(world: Any) -> dict[str, float]:
    """The robot's true base pose at the world's time."""
    x, y, theta = world.robot.base_pose()
    return {"t": _r(world.time, 4), "x": _r(x), "y": _r(y), "theta": _r(theta)}


def truth_fields(world: Any) -> dict[str, Any]:
    """Ground truth: the robot pose and every object's type, position and place."""
    objects = {}
    for name in sorted(world.objects):
        pose = world.object_pose(name)
        objects[name] = {"type": world.objects[name].type, "x": _r(pose.x), "y": _r(pose.y),
                         "place": world.object_place(name)}
    return {"robot": pose_fields(world), "objects": objects}


def task_goal_rows(gateway: Any) -> list[dict[str, Any]]:
    """The task-goal facts as rows (id order)."""
    rows = [{"id": int(f["id"]), "object_type": str(f["object-type"]), "place": str(f["place"]),
             "assigned": str(f["assigned"]), "state": str(f["state"]),
             "reason": str(f["reason"])} for f in gateway.facts("task-goal")]
    return sorted(rows, key=lambda r: r["id"])


class PoseSampler:
    """Decides when the base moved enough for a new `pose` event."""

    def __init__(self) -> None:
        self.last: tuple[float, float, float] | None = None

    def due(self, x: float, y: float, theta: float) -> bool:
        """Whether (x, y, theta) is far enough from the last sampled pose (and take it)."""
        if self.last is not None:
            lx, ly, lt = self.last
            turn = abs(math.atan2(math.sin(theta - lt), math.cos(theta - lt)))
            if math.hypot(x - lx, y - ly) < POSE_STEP_M and turn < POSE_TURN_RAD:
                return False
        self.last = (x, y, theta)
        return True


def save_camera_frame(world: Any, out: Path, seq: int) -> str | None:
    """Write the arm camera's latest frame under out/frames/; the path relative to `out`."""
    from sim.camera import save_png

    frame = getattr(world.camera, "last", None)
    if frame is None:
        return None
    rel = f"{FRAMES_DIR}/frame-{seq:06d}.png"
    save_png(frame, out / rel)
    return rel
