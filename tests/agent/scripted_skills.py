"""TEST DOUBLES: scripted skills that answer skill requests with a given sequence of outcomes.

Not the simulated skills: these never move anything. A `ScriptedSkills` answers
each `SkillRequest` with SUCCEEDED unless a `Script` entry matches the request
(action name and, optionally, an argument), in which case it returns that
entry's next outcome. `Script.observations` are sensor readings to feed the
executive right after the N-th request (counting from 1) has been answered.
`drive(executive, skills)` is a minimal episode loop for the rule tests.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from agent.kb.executive import Executive
from domains.skill_contract import Observation, SkillRequest, SkillResult


@dataclass
class Script:
    """Outcomes for requests of `action` (whose args contain `arg`, if given).

    `outcomes` are reason codes or "SUCCEEDED", used in order; the last one repeats
    when `repeat_last`, otherwise further requests succeed.
    """

    action: str
    outcomes: Sequence[str]
    arg: str | None = None
    repeat_last: bool = False
    used: int = 0

    def matches(self, request: SkillRequest) -> bool:
        return request.action == self.action and (self.arg is None or self.arg in request.args)

    def next_result(self, request: SkillRequest) -> SkillResult:
        if self.used < len(self.outcomes):
            code = self.outcomes[self.used]
        elif self.repeat_last and self.outcomes:
            code = self.outcomes[-1]
        else:
            code = "SUCCEEDED"
        self.used += 1
        if code == "SUCCEEDED":
            return SkillResult.success(request)
        return SkillResult.failure(request, code, f"scripted {code}")


@dataclass
class ScriptedSkills:
    """Answers requests from `scripts`; `observations[n]` is fed after the n-th request."""

    scripts: list[Script] = field(default_factory=list)
    observations: dict[int, list[Observation]] = field(default_factory=dict)
    requests: list[SkillRequest] = field(default_factory=list)

    def answer(self, request: SkillRequest) -> SkillResult:
        self.requests.append(request)
        for script in self.scripts:
            if script.matches(request):
                return script.next_result(request)
        return SkillResult.success(request)


def drive(executive: Executive, skills: ScriptedSkills, max_rounds: int = 500) -> None:
    """Step the executive, answering every request at once, until the task is done."""
    for _ in range(max_rounds):
        requests = executive.step()
        if not requests:
            if executive.status().done:
                return
            if not executive.status().pending:
                raise AssertionError(f"agent idle but not done: {executive.status()}")
        for request in requests:
            executive.report(skills.answer(request))
            for obs in skills.observations.get(len(skills.requests), []):
                executive.observe(obs)
    raise AssertionError(f"task not done after {max_rounds} rounds: {executive.status()}")
