"""The execution interface between the knowledge base and whatever runs the skills.

Out of the fact base: `SkillRequest` (a `skill-request` fact: id, PDDL action
name, arguments). Into it: `SkillResult` (id, SUCCEEDED or FAILED, a reason code)
and `Observation` (platform contents; objects seen at a location). The episode
loop (or a test double) takes requests from `Executive.step()`, runs them, and
hands back results with `Executive.report()` and sensor readings with
`Executive.observe()`.
"""

from __future__ import annotations

from dataclasses import dataclass

# Reason codes a failed skill may report (a skill may use others; they are symbols).
REASONS: tuple[str, ...] = (
    "NONE",
    "GRASP_FAILED",
    "OBJECT_NOT_PERCEIVED",
    "NAV_BLOCKED",
    "PLACE_FAILED",
    "INSERT_FAILED",
    "SLOT_OCCUPIED",
    "TIMEOUT",
)

OUTCOMES: tuple[str, ...] = ("SUCCEEDED", "FAILED")
OBSERVATION_KINDS: tuple[str, ...] = ("platform-contents", "objects-at", "gripper-contents")


@dataclass(frozen=True)
class SkillRequest:
    """Run PDDL action `action` with `args`; answer with a `SkillResult` of the same id."""

    id: int
    action: str
    args: tuple[str, ...]
    plan_action_id: int
    goal_id: int

    def __str__(self) -> str:
        return f"#{self.id} ({' '.join((self.action, *self.args))})"


@dataclass(frozen=True)
class SkillResult:
    """The outcome of request `id`."""

    id: int
    outcome: str  # SUCCEEDED | FAILED
    reason: str = "NONE"
    message: str = ""

    def __post_init__(self) -> None:
        if self.outcome not in OUTCOMES:
            raise ValueError(f"skill outcome must be one of {OUTCOMES}, got {self.outcome!r}")
        if not self.reason or not self.reason.replace("_", "").isalnum():
            raise ValueError(f"reason must be a code like GRASP_FAILED, got {self.reason!r}")

    @classmethod
    def success(cls, request: SkillRequest) -> SkillResult:
        return cls(request.id, "SUCCEEDED")

    @classmethod
    def failure(cls, request: SkillRequest, reason: str, message: str = "") -> SkillResult:
        return cls(request.id, "FAILED", reason, message)


@dataclass(frozen=True)
class Observation:
    """A sensor reading: `platform-contents` (objects now on the platform), `objects-at`
    (objects perception recognised at `location`) or `gripper-contents` (the object the
    grasp monitor says is held, or none)."""

    kind: str
    objects: tuple[str, ...]
    location: str | None = None

    def __post_init__(self) -> None:
        if self.kind not in OBSERVATION_KINDS:
            raise ValueError(f"observation kind must be one of {OBSERVATION_KINDS}, "
                             f"got {self.kind!r}")
        if self.kind == "objects-at" and not self.location:
            raise ValueError("an objects-at observation needs a location")

    @classmethod
    def platform(cls, *objects: str) -> Observation:
        return cls("platform-contents", tuple(objects))

    @classmethod
    def gripper(cls, *objects: str) -> Observation:
        """What the grasp monitor says the gripper holds (no object: empty)."""
        return cls("gripper-contents", tuple(objects))

    @classmethod
    def seen_at(cls, location: str, *objects: str) -> Observation:
        return cls("objects-at", tuple(objects), location)
