"""The skill lifecycle (a py_trees-style template method) and the result every skill returns.

A skill is a small explicit state machine. The loop calls `setup(world)` once,
`initialise(args)` with the ground PDDL action's arguments, then `update()` once
per simulation step (never blocking) until it returns SUCCEEDED or FAILED;
`terminate(status)` runs once at the end (also when the loop preempts a running
skill with `stop()`). The base class owns the bookkeeping: the state table
(state name -> handler method), the sim-time budget (exceeded -> FAILED TIMEOUT),
start and end times and the `SkillOutcome` with the observations the fact base
consumes (recognised objects at a location, grasp state, platform contents).

Handlers run once per tick while their state is active; `self.entering` is True
on the first tick of a state (issue the controller command there), later ticks
poll the controller with `advance_when(...)`.
"""

from __future__ import annotations

import re
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING, ClassVar

from domains.errors import SkillError
from domains.skill_contract import REASONS as KB_REASONS
from domains.skill_contract import SkillResult
from skills.memory import PerceptionMemory, Seen, memory_for

if TYPE_CHECKING:
    from domains.arena import Place
    from sim.control import Control
    from sim.world import World


class Status(Enum):
    """What `update()` returns."""

    RUNNING = "RUNNING"
    SUCCEEDED = "SUCCEEDED"
    FAILED = "FAILED"


# Reason codes of failed skills: the fact base's own codes first, then the skills' additions.
SKILL_REASONS: tuple[str, ...] = (
    "IK_UNREACHABLE",  # no arm configuration reaches the target (grasp, place, insert)
    "GRASP_LOST",  # a held object was lost (slip) during a lift, a carry or a stage
    "NO_PATH",  # the base planner found no path to the goal
    "NOT_HOLDING",  # stage / place / insert started with an empty gripper
    "GRIPPER_NOT_FREE",  # pick / unstage started while holding something
    "SLOT_EMPTY",  # unstage: no object of the wanted type on the slot
    "ARM_FAILED",  # an arm motion failed (joint limit, arm timeout)
    "BASE_FAILED",  # the base ended away from its goal pose
    "PREEMPTED",  # the loop stopped the skill before it finished
)
REASONS: tuple[str, ...] = (*KB_REASONS, *(r for r in SKILL_REASONS if r not in KB_REASONS))


@dataclass(frozen=True)
class Observations:
    """Sensor readings at the end of a skill (all in types: instances are interchangeable).

    `objects_at` is None unless the skill perceived (perceive_location): then it is
    what was recognised at `location`, maybe empty. `holding` is the type of the held
    object (grasp monitor) or None; `platform` maps every slot to the type resting on
    it (platform monitor) or None.
    """

    location: str | None
    objects_at: tuple[Seen, ...] | None
    holding: str | None
    platform: dict[str, str | None]


@dataclass(frozen=True)
class SkillOutcome:
    """The value a finished skill returns: outcome, reason code, observations, durations."""

    action: str
    args: tuple[str, ...]
    outcome: str  # SUCCEEDED | FAILED
    reason: str  # NONE on success, else one of REASONS
    message: str
    observations: Observations
    sim_start: float
    sim_end: float
    wall_s: float
    states: tuple[str, ...] = ()  # the states the machine went through, in order

    @property
    def succeeded(self) -> bool:
        """Whether the skill succeeded."""
        return self.outcome == "SUCCEEDED"

    @property
    def sim_s(self) -> float:
        """Simulated seconds the skill took."""
        return self.sim_end - self.sim_start

    def to_result(self, request_id: int) -> SkillResult:
        """The fact base's `SkillResult` for request `request_id`."""
        return SkillResult(request_id, self.outcome, self.reason, self.message)

    def __str__(self) -> str:
        why = "" if self.succeeded else f" {self.reason}: {self.message}"
        return (f"({' '.join((self.action, *self.args))}) {self.outcome}{why} "
                f"[{self.sim_s:.2f} sim s, {self.wall_s:.3f} wall s]")


@dataclass
class _Run:
    """Bookkeeping of one initialise..terminate run."""

    args: tuple[str, ...]
    sim_start: float
    wall_start: float
    state: str
    entering: bool = True
    status: Status = Status.RUNNING
    reason: str = "NONE"
    message: str = ""
    trail: list[str] = field(default_factory=list)
    objects_at: tuple[Seen, ...] | None = None
    location: str | None = None
    wake: float | None = None  # sim time a waiting state needs its next tick (wait_until)


class Skill:
    """Base class of every skill: lifecycle, state table, time budget, result.

    Subclasses set `action` (the PDDL name), `arities`, `budget_s`, `START` and
    `STATES` (state name -> handler method name), implement `bind(args)` to read
    the PDDL arguments, and write one handler per state.
    """

    action: ClassVar[str] = ""
    arities: ClassVar[tuple[int, ...]] = ()
    budget_s: ClassVar[float] = 30.0
    START: ClassVar[str] = ""
    STATES: ClassVar[dict[str, str]] = {}

    def __init__(self, budget_s: float | None = None) -> None:
        self.budget = float(budget_s if budget_s is not None else type(self).budget_s)
        if self.budget <= 0:
            raise SkillError(f"{self.action}: time budget must be > 0 s, got {self.budget}")
        self.world: World | None = None
        self.memory: PerceptionMemory | None = None
        self._run: _Run | None = None
        self._outcome: SkillOutcome | None = None
        self._handlers: dict[str, Callable[[], None]] = {}

    # --- lifecycle ------------------------------------------------------------------
    def setup(self, world: World, memory: PerceptionMemory | None = None) -> None:
        """Attach to a world (and its perception memory, one per world unless given)."""
        self.world = world
        self.memory = memory if memory is not None else memory_for(world)
        self._handlers = {state: getattr(self, method) for state, method in self.STATES.items()}
        if self.START not in self._handlers:
            raise SkillError(f"{type(self).__name__}: start state {self.START!r} has no handler")

    def initialise(self, args: tuple[str, ...] | list[str]) -> None:
        """Start a run with the ground action's PDDL arguments."""
        if self.world is None:
            raise SkillError(f"{self.action}: initialise before setup")
        args = tuple(str(a) for a in args)
        if len(args) not in self.arities:
            raise SkillError(f"{self.action}: expected {' or '.join(map(str, self.arities))} "
                             f"arguments, got {len(args)}: {args}")
        self._outcome = None
        self._run = _Run(args, self.world.time, time.perf_counter(), self.START,
                         trail=[self.START])
        self.bind(args)

    def update(self) -> Status:
        """One tick: run the current state's handler; check the budget; never blocks."""
        run = self._require_run()
        if run.status is not Status.RUNNING:
            return run.status
        if self.world.time - run.sim_start > self.budget:
            self.fail("TIMEOUT", f"{self.action} exceeded its {self.budget:.1f} s budget "
                      f"in state {run.state}")
        else:
            entering = run.entering
            state = run.state
            run.wake = None
            self._handlers[state]()
            if run.state == state and run.status is Status.RUNNING and entering:
                run.entering = False
        if run.status is not Status.RUNNING:
            self.terminate(run.status)
        return run.status

    def terminate(self, status: Status) -> None:
        """End the run: stop what still moves on a failure, build the outcome."""
        run = self._require_run()
        if self._outcome is not None:
            return
        if status is Status.FAILED:
            self.on_failure()
        obs = Observations(run.location, run.objects_at, self.holding_type(),
                           self.platform_types())
        outcome = "SUCCEEDED" if status is Status.SUCCEEDED else "FAILED"
        self._outcome = SkillOutcome(self.action, run.args, outcome,
                                     "NONE" if outcome == "SUCCEEDED" else run.reason,
                                     run.message, obs, run.sim_start, self.world.time,
                                     time.perf_counter() - run.wall_start, tuple(run.trail))

    def stop(self) -> None:
        """Preempt a running skill (FAILED PREEMPTED)."""
        run = self._require_run()
        if run.status is Status.RUNNING:
            self.fail("PREEMPTED", f"stopped in state {run.state}")
            self.terminate(run.status)

    # --- for subclasses -------------------------------------------------------------
    def bind(self, args: tuple[str, ...]) -> None:
        """Read the PDDL arguments (raise SkillError on misuse)."""

    def on_failure(self) -> None:
        """Stop motions a failed run leaves behind (default: stop the base)."""
        self.world.base.stop()

    @property
    def state(self) -> str:
        """The current state's name."""
        return self._require_run().state

    @property
    def entering(self) -> bool:
        """True on the first tick of the current state."""
        return self._require_run().entering

    @property
    def outcome(self) -> SkillOutcome | None:
        """The outcome once the run has finished, else None."""
        return self._outcome

    def goto(self, state: str) -> None:
        """Switch to `state`; its handler runs from the next tick, `entering` set."""
        run = self._require_run()
        if state not in self._handlers:
            raise SkillError(f"{self.action}: no state {state!r}")
        run.state = state
        run.entering = True
        run.trail.append(state)

    def wait_until(self, sim_time: float) -> bool:
        """True once the sim time reaches `sim_time`; until then False, and the loop may
        skip ahead to that time when nothing else runs (kinematic mode)."""
        if self.world.time >= sim_time:
            return True
        self._require_run().wake = sim_time
        return False

    @property
    def wake_time(self) -> float | None:
        """The sim time the current state waits for (set by `wait_until` this tick)."""
        return self._run.wake if self._run is not None else None

    @property
    def deadline(self) -> float | None:
        """The sim time after which the running skill fails TIMEOUT."""
        return self._run.sim_start + self.budget if self._run is not None else None

    def succeed(self) -> None:
        """Finish with SUCCEEDED."""
        self._require_run().status = Status.SUCCEEDED

    def fail(self, reason: str, message: str = "") -> None:
        """Finish with FAILED and a reason code."""
        if reason not in REASONS:
            raise SkillError(f"{self.action}: unknown reason code {reason!r}")
        run = self._require_run()
        run.status = Status.FAILED
        run.reason = reason
        run.message = message

    def next_state(self) -> str:
        """The state after the current one in `STATES` order (most skills are sequences)."""
        order = list(self.STATES)
        i = order.index(self.state)
        if i + 1 >= len(order):
            raise SkillError(f"{self.action}: state {self.state} is the last one")
        return order[i + 1]

    def advance(self) -> None:
        """Go to the next state in `STATES` order."""
        self.goto(self.next_state())

    def advance_when(self, control: Control, reason: str, what: str = "",
                     next_state: str | None = None) -> bool:
        """Poll a controller: DONE -> `next_state` (default: the next in order); FAILED ->
        fail(reason). True when done."""
        if control.done:
            self.goto(next_state or self.next_state())
            return True
        if control.failed or control.state == "IDLE":
            detail = control.reason or control.state
            self.fail(reason, f"{what or self.state}: {detail}")
        return False

    def report_seen(self, location: str, seen: tuple[Seen, ...]) -> None:
        """Put what was recognised at `location` into the outcome's observations."""
        run = self._require_run()
        run.location = location
        run.objects_at = seen

    def report_location(self, location: str) -> None:
        """The location the outcome's observations refer to."""
        self._require_run().location = location

    # --- shared helpers -------------------------------------------------------------
    def place(self, location: str) -> Place:
        """The arena place of a PDDL location name (`s1` -> S1)."""
        places = self.world.arena.places
        for name, place in places.items():
            if name.lower() == location.lower():
                return place
        raise SkillError(f"{self.action}: unknown location {location!r} "
                         f"(arena {self.world.arena.name} has: {', '.join(places)})")

    def object_type(self, obj: str) -> str:
        """The catalogue type of a PDDL object name (`r20-1` -> R20, `o1-2` -> o1)."""
        token = re.sub(r"-\d+$", "", obj)
        name = self.world.catalogue.resolve(token)
        if name is None:
            raise SkillError(f"{self.action}: object {obj!r} names no catalogue type "
                             f"(expected <type>-<k>, e.g. r20-1)")
        return name

    def held(self) -> str | None:
        """Sim name of the object the grasp monitor says is held."""
        return self.world.grasp_monitor.holding()

    def holding_type(self) -> str | None:
        """Type of the held object, or None."""
        name = self.held()
        return None if name is None else self.world.objects[name].type

    def platform_types(self) -> dict[str, str | None]:
        """Slot -> type of the object on it (platform monitor), or None."""
        return {slot: None if name is None else self.world.objects[name].type
                for slot, name in self.world.platform.contents().items()}

    def _require_run(self) -> _Run:
        if self._run is None:
            raise SkillError(f"{self.action}: not initialised")
        return self._run


def slot_name(arg: str) -> str:
    """A PDDL platform name as a slot (`platform-left`); SkillError if it is none."""
    from sim.robot import SLOTS

    if arg not in SLOTS:
        raise SkillError(f"unknown platform slot {arg!r}; known: {', '.join(SLOTS)}")
    return arg


