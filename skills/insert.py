"""insert ?peg ?hole ?g ?r ?l: put the held peg into a perceived container or cavity plate at ?l.

States: CHECK_HOLDING -> LOOKUP_CONTAINER (the perception memory of ?l, by the
container's type) -> INSERT_IK (release points along the container's long axis,
centre first, the peg's long axis along the container's; a pre-insert pose high
enough to clear the walls) -> PRE_INSERT -> LOWER (guarded) -> RELEASE -> SETTLE ->
RETRACT -> VERIFY_INSERTED (the camera, from the retract pose, sees a peg of the
type whose centre lies inside a container's footprint, else INSERT_FAILED). An open container's
support is its inner bottom; a cavity plate's is its top. The peg is added to
the memory at ?l.
"""

from __future__ import annotations

import math
from typing import ClassVar

from domains.catalogue import UNKNOWN
from domains.errors import SkillError
from sim.grasp import release_tcp_z
from sim.robot import Pose
from sim.scene import CONTAINER_WALL
from skills.manipulation import ManipulationSkill
from skills.memory import Seen

ALONG_M = (0.0, 0.03, -0.03, 0.06, -0.06)  # release points along the container's long axis
INSERT_APPROACH_M = 0.15  # pre-insert distance: a held peg clears a 70 mm wall with room
NEAR_M = 0.08  # a peg seen this close to the release point is the one released
SIZE_TOL_M = 0.01  # an unnamed report no larger than the peg by this much may be the peg


def inside_footprint(pose: Pose, box: Pose, size_x: float, size_y: float) -> bool:
    """Whether a point's (x, y) lies within a box's footprint (centre, yaw, size)."""
    c, s = math.cos(box.yaw), math.sin(box.yaw)
    u = c * (pose.x - box.x) + s * (pose.y - box.y)
    v = -s * (pose.x - box.x) + c * (pose.y - box.y)
    return abs(u) <= size_x / 2 and abs(v) <= size_y / 2


class Insert(ManipulationSkill):
    """Insert the held peg into a container or cavity plate on the table."""

    action = "insert"
    arities = (5,)
    budget_s = 30.0
    START = "CHECK_HOLDING"
    STATES: ClassVar[dict[str, str]] = {
        "CHECK_HOLDING": "_check_holding",
        "LOOKUP_CONTAINER": "_lookup_container",
        "INSERT_IK": "_insert_ik",
        "PRE_INSERT": "_move_arm",
        "LOWER": "_lower",
        "RELEASE": "_release",
        "SETTLE": "_settle",
        "RETRACT": "_move_arm",
        "VERIFY_INSERTED": "_verify_inserted",
    }
    CARRYING = frozenset({"PRE_INSERT", "LOWER"})

    def bind_args(self, args: tuple[str, ...]) -> None:
        self.hole_type = self.object_type(args[1])
        self.location = self.place(args[4])
        if not self.world.catalogue[self.hole_type].container or self.location.table is None:
            raise SkillError(f"insert: {args[1]!r} is not a container type or {args[4]!r} "
                             f"has no table")
        self.report_location(self.location.name.lower())
        self.container: Seen | None = None

    def _lookup_container(self) -> None:
        found = self.memory.of_type(self.location.name, self.hole_type)
        if not found:
            self.fail("OBJECT_NOT_PERCEIVED", f"no {self.hole_type} known at "
                      f"{self.location.name.lower()}")
            return
        self.container = found[0]
        self.advance()

    def _insert_ik(self) -> None:
        w = self.world
        box = self.container.pose
        ctype = w.catalogue[self.hole_type]
        peg = w.catalogue[w.objects[self.held_name].type]
        bottom = box.z - ctype.size[2] / 2
        support = bottom + (ctype.size[2] if ctype.cavity_plate else CONTAINER_WALL)
        z = release_tcp_z(support, peg.size[2], self.memory.grasp_offset_z)
        table = self.location.table.height
        for d in ALONG_M:
            x, y = box.x + d * math.cos(box.yaw), box.y + d * math.sin(box.yaw)
            for yaw in (box.yaw, box.yaw + math.pi):
                sol = self.solve_with_approach(x, y, z, yaw, min_z=table,
                                               approach=INSERT_APPROACH_M, jaw=w.gripper.width())
                if sol is not None:
                    at, pre = sol
                    self.targets.update(PRE_INSERT=pre.q, LOWER=at.q, RETRACT=pre.q)
                    self.spot = Seen(peg.name, Pose(x, y, support + peg.size[2] / 2, box.yaw))
                    self.advance()
                    return
        self.fail("IK_UNREACHABLE", f"no release point over the {self.hole_type} at "
                  f"({box.x:.3f}, {box.y:.3f}) is reachable")

    def _verify_inserted(self) -> None:
        """Look again from the retract pose: is a peg of the type inside a container's footprint?"""
        w = self.world
        ctype = w.catalogue[self.hole_type]
        peg_type = self.spot.type
        reports = w.perception.perceive()
        # From the retract pose a container or plate is seen close up, often cut off by the
        # image border or hidden by the peg: then the pose perceived before stands for it
        # (it does not move when a peg is let go).
        boxes = [r for r in reports if r.type == self.hole_type] or [self.container]
        # The one just released; close up the fingers or the border may cut it off, and
        # then a cut profile can look like a wider one ("unknown"): an object of the peg's
        # size where it was let go is the peg all the same.
        peg = w.catalogue[peg_type].size
        pegs = [r for r in reports
                if (r.type == peg_type or (r.type == UNKNOWN and r.size[0] <= peg[0] + SIZE_TOL_M
                                           and r.size[1] <= peg[1] + SIZE_TOL_M))
                and math.hypot(r.pose.x - self.spot.pose.x, r.pose.y - self.spot.pose.y) < NEAR_M]
        inside = [(b, g) for b in boxes for g in pegs
                  if inside_footprint(g.pose, b.pose, ctype.size[0], ctype.size[1])]
        if inside and self.held() is None:
            box, peg = inside[0]
            loc = self.location.name
            self.memory.remove(loc, self.container)
            self.memory.add(loc, Seen(box.type, box.pose, box.pixels))
            self.memory.add(loc, Seen(peg.type, peg.pose, peg.pixels))
            self.succeed()
        else:
            self.fail("INSERT_FAILED", f"after the release the camera sees {len(boxes)} "
                      f"{self.hole_type} and {len(pegs)} {peg_type}, none inside one "
                      f"(sim: {self.held_name} at {w.object_place(self.held_name)})")
