"""The skill registry: PDDL action name -> skill class, for every action of every domain file.

`create(action, world)` builds a skill and sets it up on the world (with the
world's shared perception memory unless one is given). The main domain's seven
actions have their own skills; the compact domain's macros run two of them
(`skills.macros`), and its slot-less `stage` is the same skill with four
arguments.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from domains.errors import SkillError
from skills.align_base import AlignBase
from skills.base import Skill
from skills.insert import Insert
from skills.macros import PickInsert, PickStage, UnstageInsert, UnstagePlace
from skills.move_base_safe import MoveBaseSafe
from skills.perceive_location import PerceiveLocation
from skills.pick import Pick
from skills.place import Place
from skills.stage import Stage
from skills.unstage import Unstage

if TYPE_CHECKING:
    from sim.world import World
    from skills.memory import PerceptionMemory

SKILLS: dict[str, type[Skill]] = {cls.action: cls for cls in (
    MoveBaseSafe, PerceiveLocation, Pick, Stage, Unstage, Place, Insert,
    PickStage, PickInsert, UnstagePlace, UnstageInsert, AlignBase)}


def actions() -> tuple[str, ...]:
    """Every action name with a skill."""
    return tuple(SKILLS)


def create(action: str, world: World, memory: PerceptionMemory | None = None,
           budget_s: float | None = None) -> Skill:
    """A skill for PDDL action `action`, set up on `world`; SkillError if there is none."""
    cls = SKILLS.get(action)
    if cls is None:
        raise SkillError(f"no skill for action {action!r}; known: {', '.join(SKILLS)}")
    skill = cls(budget_s)
    skill.setup(world, memory)
    return skill
