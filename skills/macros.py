"""The compact domain's macro actions as skills: two primitive skills run one after the other.

`domains/atwork/domain-compact.pddl` joins the useful pairs of actions into
macros (pick_stage, pick_insert, unstage_place, unstage_insert). Each macro
skill runs its first step's skill, then its second's, with the arguments
`planning.compact` expands them to; the slot is chosen at dispatch (stage: the
first free slot; unstage: the first slot holding an object of the type). A
failed step fails the macro with that step's reason code.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import ClassVar

from skills.base import Skill, Status
from skills.insert import Insert
from skills.pick import Pick
from skills.place import Place
from skills.stage import Stage
from skills.unstage import Unstage

ArgMap = Callable[[tuple[str, ...]], tuple[str, ...]]


class MacroSkill(Skill):
    """Runs `STEPS` (state name, primitive skill class, argument mapping) in order."""

    STEPS: ClassVar[tuple[tuple[str, type[Skill], ArgMap], ...]] = ()

    def __init_subclass__(cls, **kw) -> None:
        super().__init_subclass__(**kw)
        cls.STATES = {state: "_run_step" for state, _, _ in cls.STEPS}
        cls.START = cls.STEPS[0][0]

    def __init__(self, budget_s: float | None = None) -> None:
        self.step_skills = {state: skill for state, skill, _ in self.STEPS}
        default = sum(s.budget_s for s in self.step_skills.values())
        super().__init__(budget_s if budget_s is not None else default)
        self.child: Skill | None = None
        self.children: list[Skill] = []

    def bind(self, args: tuple[str, ...]) -> None:
        self.args = args
        self.children = []

    def _run_step(self) -> None:
        state = self.state
        if self.entering:
            _, _, argmap = next(s for s in self.STEPS if s[0] == state)
            self.child = self.step_skills[state]()
            self.child.setup(self.world, self.memory)
            self.child.initialise(argmap(self.args))
            self.children.append(self.child)
        status = self.child.update()
        if status is Status.SUCCEEDED:
            if state == self.STEPS[-1][0]:
                self.succeed()
            else:
                self.advance()
        elif status is Status.FAILED:
            out = self.child.outcome
            self.fail(out.reason, f"{out.action}: {out.message}")

    def on_failure(self) -> None:
        if self.child is not None and self.child.outcome is None:
            self.child.stop()
        super().on_failure()


class PickStage(MacroSkill):
    """pick_stage ?o ?l ?r ?g ?n ?m = pick, then stage on the first free slot."""

    action = "pick_stage"
    arities = (6,)
    STEPS = (("PICK", Pick, lambda a: (a[0], a[1], a[2], a[3])),
             ("STAGE", Stage, lambda a: (a[0], a[3], a[4], a[5])))


class PickInsert(MacroSkill):
    """pick_insert ?peg ?hole ?l ?r ?g = pick, then insert."""

    action = "pick_insert"
    arities = (5,)
    STEPS = (("PICK", Pick, lambda a: (a[0], a[2], a[3], a[4])),
             ("INSERT", Insert, lambda a: (a[0], a[1], a[4], a[3], a[2])))


class UnstagePlace(MacroSkill):
    """unstage_place ?o ?l ?r ?g ?n ?m = unstage (the slot holding the type), then place."""

    action = "unstage_place"
    arities = (6,)
    STEPS = (("UNSTAGE", Unstage, lambda a: (a[0], a[3])),
             ("PLACE", Place, lambda a: (a[0], a[1], a[2], a[3])))


class UnstageInsert(MacroSkill):
    """unstage_insert ?peg ?hole ?l ?r ?g ?n ?m = unstage, then insert."""

    action = "unstage_insert"
    arities = (7,)
    STEPS = (("UNSTAGE", Unstage, lambda a: (a[0], a[4])),
             ("INSERT", Insert, lambda a: (a[0], a[1], a[4], a[3], a[2])))
