"""Run one skill to completion on a world: tick it, advance the simulation, repeat (tests, bench).

The episode loop does the same interleaved with the knowledge base; `run_skill`
is for calling skills directly. The skill's own time budget ends every run; the
step cap here only guards against a skill without one. `advance_world` is the one
rule for how far the world moves between two ticks (both callers use it): one step
in dynamic mode; in kinematic mode a jump to the next event (`World.advance`),
never past a time limit or the skill's deadline, and to the skill's wake time when
nothing runs.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from domains.errors import SkillError
from skills.base import Skill, SkillOutcome, Status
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
        advance_world(world, skill)
    assert skill.outcome is not None
    return skill.outcome


def advance_world(world: World, skill: Skill | None = None, until_s: float | None = None,
                  max_steps: int | None = None) -> int:
    """Move the world on after a tick of `skill` (see the module docstring); the steps taken."""
    if world.mode != "kinematic":
        world.step()
        return 1
    limit = max_steps if max_steps is not None else 1 << 30
    if until_s is not None:
        limit = min(limit, math.ceil((until_s - world.time) / world.dt - 1e-9))
    idle = 1
    if skill is not None and skill.deadline is not None:
        limit = min(limit, math.floor((skill.deadline - world.time) / world.dt) + 1)
        if skill.wake_time is not None:
            idle = math.ceil((skill.wake_time - world.time) / world.dt - 1e-9)
    return world.advance(max(1, limit), max(1, idle))
