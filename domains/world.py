"""The world state handed from the knowledge base to the planner (and built from a task in tests).

This is the contract between `agent/` (a fact-base snapshot) and `planning/` (the
problem generator). Names are PDDL object names: lower case, `-` separated.
Object instances are named `<type lower>-<k>`, k counting from 1 per type in the
order the task string lists them (`r20-1`, `r20-2`, `m20_100-1`), containers and
cavity plates likewise (`container_b-1`, ...).
"""

from __future__ import annotations

from dataclasses import dataclass, field

ROBOT = "youbot"
GRIPPER = "gripper"
PLATFORM_SLOTS: tuple[str, ...] = ("platform-left", "platform-middle", "platform-right")


@dataclass(frozen=True)
class GoalSpec:
    """One object instance to deliver: any object of `object_type` on `place`.

    `into` names a container type (or instance) the object must be inserted into
    at `place`; `obj` pins the goal to one instance when the caller already chose.
    """

    object_type: str
    place: str
    into: str | None = None
    obj: str | None = None


@dataclass(frozen=True)
class WorldState:
    """Beliefs the planner needs, mirroring the PDDL atoms of `domains/atwork/domain.pddl`."""

    robot_at: str
    objects: dict[str, str]  # instance name -> object type (containers included)
    on: dict[str, str] = field(default_factory=dict)  # object -> location (on a table)
    stored: dict[str, str] = field(default_factory=dict)  # object -> platform slot
    holding: str | None = None  # object in the gripper
    inserted: dict[str, str] = field(default_factory=dict)  # peg -> container
    containers: frozenset[str] = frozenset()  # instances that are containers / cavity plates
    perceived: frozenset[str] = frozenset()  # locations perceived since the last move
    goals: tuple[GoalSpec, ...] = ()
    slots: tuple[str, ...] = PLATFORM_SLOTS

    def occupied_slots(self) -> frozenset[str]:
        """Platform slots that hold an object."""
        return frozenset(self.stored.values())
