"""place ?o ?l ?r ?g: set the held object down on a free spot of the table at ?l.

States: CHECK_HOLDING -> CHOOSE_SPOT (candidate spots from the table geometry, inside
the arm's reach, clear of everything the memory knows is on that table; the first with a
reachable release and pre-place pose wins) -> PRE_PLACE -> LOWER (guarded: stops where
the object meets the table) -> RELEASE -> SETTLE -> RETRACT -> VERIFY_PLACED (the object
rests on the table of ?l, else PLACE_FAILED). Spots and orientations are drawn like the
initial placements (`sim.placement.table_poses`, seeded by the world's seed and step).
The placed object is added to the memory. A table not perceived since the robot came
(the memory holds only what this visit put there) is looked at first, with the held
object in the gripper: LOOK_AT_WORKSPACE, LOOK_LEFT, LOOK_RIGHT and RECOGNISE as in
perceive_location, then NOTE_TABLE (the memory keeps what was seen, with what this visit
placed) and CHOOSE_SPOT again. Without the look, a spot could be drawn right beside an
object the task put there that nobody had seen yet (the jaw then closed on both).
"""

from __future__ import annotations

from typing import Any, ClassVar

from domains.errors import SimError, SkillError
from sim.grasp import release_tcp_z
from sim.placement import GAP, corners, table_poses
from sim.robot import Pose
from skills.manipulation import ManipulationSkill
from skills.memory import Seen
from skills.perceive_location import LookAround, merge

SPOT_TRIES = 12


def footprint(world: Any, type_name: str) -> tuple[float, float]:
    """Length and width of a sighting of `type_name`; a sighting perception could not name
    ("unknown") keeps clear the largest footprint of any object that is no container."""
    cat = world.catalogue
    if type_name in cat:
        size = cat[type_name].size
        return size[0], size[1]
    sizes = [cat[t].size for t in cat if t not in cat.containers()]
    return max(z[0] for z in sizes), max(z[1] for z in sizes)


class Place(ManipulationSkill, LookAround):
    """Put the held object down on the table in front of the robot."""

    action = "place"
    arities = (4,)
    budget_s = 30.0
    START = "CHECK_HOLDING"
    STATES: ClassVar[dict[str, str]] = {
        "CHECK_HOLDING": "_check_holding",
        "CHOOSE_SPOT": "_choose_spot",
        "PRE_PLACE": "_move_arm",
        "LOWER": "_lower",
        "RELEASE": "_release",
        "SETTLE": "_settle",
        "RETRACT": "_move_arm",
        "VERIFY_PLACED": "_verify_placed",
        **LookAround.LOOK_STATES,
        "NOTE_TABLE": "_note_table",
    }
    AFTER_LOOKING = "NOTE_TABLE"
    CARRYING = frozenset({"PRE_PLACE", "LOWER"})

    def bind_args(self, args: tuple[str, ...]) -> None:
        self.location = self.place(args[1])
        self.report_location(self.location.name.lower())
        if self.location.table is None:
            raise SkillError(f"place: location {args[1]!r} has no table to place on")

    def _choose_spot(self) -> None:
        if not self.memory.perceived(self.location.name):
            self.start_looking()
            self.goto("LOOK_AT_WORKSPACE")
            return
        w = self.world
        otype = w.catalogue[w.objects[self.held_name].type]
        table = self.location.table
        taken = [corners(s.pose.x, s.pose.y, s.pose.yaw, *(d + GAP for d in footprint(w, s.type)))
                 for s in self.memory.at(self.location.name)]
        # keyed by what it is for (common random numbers), not by the sim step
        n = w.faults.occurrence("place_spot", self.held_name, self.location.name)
        rng = w.faults.rng("place_spot", self.held_name, self.location.name, n)
        z = release_tcp_z(table.height, otype.size[2], self.memory.grasp_offset_z)
        for _ in range(SPOT_TRIES):
            try:
                (x, y, _, yaw), = table_poses(self.location, [otype], rng, taken)
            except SimError as exc:
                self.fail("PLACE_FAILED", f"no free spot on {self.location.name}: {exc}")
                return
            sol = self.solve_with_approach(x, y, z, yaw, min_z=table.height,
                                           jaw=w.gripper.width())
            if sol is not None:
                at, pre = sol
                self.targets.update(PRE_PLACE=pre.q, LOWER=at.q, RETRACT=pre.q)
                self.spot = Seen(otype.name, Pose(x, y, table.height + otype.size[2] / 2, yaw))
                self.advance()
                return
        self.fail("IK_UNREACHABLE", f"no free spot on {self.location.name} within reach "
                  f"after {SPOT_TRIES} tries")

    def _note_table(self) -> None:
        name = self.location.name
        placed = list(self.memory.at(name))
        self.memory.record(name, merge(self.seen, placed, catalogue=self.world.catalogue))
        self.goto("CHOOSE_SPOT")

    def _verify_placed(self) -> None:
        where = self.world.object_place(self.held_name)
        if where == self.location.name and self.held() is None:
            self.memory.add(self.location.name, self.spot)
            self.succeed()
        else:
            self.fail("PLACE_FAILED", f"{self.held_name} ended at {where}, "
                      f"not on {self.location.name}")
