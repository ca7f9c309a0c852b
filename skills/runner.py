"""Run one skill to completion on a world: tick it, step the simulation, repeat (tests, bench).

The episode loop does the same interleaved with the knowledge base; this helper
is for calling skills directly. The skill's own time budget ends every run; the
step cap here only guards against a skill without one.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from domains.errors import SkillError
from skills.base import SkillOutcome, Status
from skills.registry import create

if TYPE_CHECKING:
    from sim.world import World
    from skills.memory import PerceptionMemory


def run_skill(world: World, action: str, *args: str, memory: PerceptionMemory | None = None,
              budget_s: float | None = None) -> SkillOutcome:
    """Create the skill for `action`, run it with `args` until it finishes, return its outcome."""
    skill = create(action, world, memory, budget_s)
    skill.initialise(args)
    cap = world.steps + int((skill.budget + 5.0) / world.dt)
    while skill.update() is Status.RUNNING:
        if world.steps >= cap:
            raise SkillError(f"{action} still running after {skill.budget + 5.0:.0f} s")
        world.step()
    assert skill.outcome is not None
    return skill.outcome
