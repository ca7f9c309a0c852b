"""The skill lifecycle: state table, sim-time budget, terminate once, preemption, outcome."""

from __future__ import annotations

from typing import ClassVar

import pytest
from skillkit import GRIPPER, ROBOT, make_world

from domains.errors import SkillError
from domains.skill_contract import SkillResult
from skills.base import Skill, Status
from skills.registry import create


class _Wait(Skill):
    """Waits `args[0]` sim seconds in WAIT, then finishes in DONE; counts its terminations."""

    action = "wait"
    arities = (1,)
    budget_s = 1.0
    START = "WAIT"
    STATES: ClassVar[dict[str, str]] = {"WAIT": "_wait", "DONE": "_done"}

    def bind(self, args):
        self.seconds = float(args[0])
        self.terminated = 0
        self.entered = []

    def _wait(self):
        if self.entering:
            self.entered.append(self.world.time)
        if self.world.time - self._run.sim_start >= self.seconds:
            self.advance()

    def _done(self):
        self.succeed()

    def terminate(self, status):
        self.terminated += 1
        super().terminate(status)


def _tick(w, skill, limit=2000):
    for _ in range(limit):
        if skill.update() is not Status.RUNNING:
            return skill.outcome
        w.step()
    raise AssertionError("skill did not finish")


def test_states_budget_and_outcome(worlds):
    w = make_world("S1", ["R20"])
    worlds.append(w)
    skill = _Wait()
    skill.setup(w)
    skill.initialise(("0.5",))
    out = _tick(w, skill)
    assert out.succeeded and out.reason == "NONE"
    assert out.states == ("WAIT", "DONE")
    assert skill.entered == [pytest.approx(0.0)]  # `entering` only on the first tick
    assert 0.5 <= out.sim_s <= 0.5 + 2 * w.dt
    assert out.wall_s > 0
    assert skill.terminated == 1
    assert skill.update() is Status.SUCCEEDED and skill.terminated == 1  # idempotent after end
    assert out.to_result(7) == SkillResult(7, "SUCCEEDED", "NONE", "")
    assert out.observations.platform == dict.fromkeys(
        ("platform-left", "platform-middle", "platform-right"))
    assert out.observations.holding is None


def test_budget_exceeded_is_timeout(worlds):
    w = make_world("S1", ["R20"])
    worlds.append(w)
    skill = _Wait(budget_s=0.25)
    skill.setup(w)
    skill.initialise(("5",))
    out = _tick(w, skill)
    assert out.outcome == "FAILED" and out.reason == "TIMEOUT"
    assert "in state WAIT" in out.message
    assert out.sim_s == pytest.approx(0.25, abs=2 * w.dt)
    assert out.to_result(3).reason == "TIMEOUT"


def test_real_skill_times_out_within_its_budget(worlds):
    w = make_world("S1", ["R20"])
    worlds.append(w)
    skill = create("perceive_location", w, budget_s=0.3)
    skill.initialise(("s1", ROBOT, GRIPPER))
    out = _tick(w, skill)
    assert out.reason == "TIMEOUT" and out.sim_s < 0.35
    assert not w.perception.last  # it never got to look


def test_stop_preempts_once(worlds):
    w = make_world("S1", ["R20"])
    worlds.append(w)
    skill = _Wait()
    skill.setup(w)
    skill.initialise(("5",))
    skill.update()
    w.step()
    skill.stop()
    skill.stop()
    assert skill.outcome.reason == "PREEMPTED" and skill.terminated == 1
    assert skill.update() is Status.FAILED


def test_unknown_reason_and_state_are_misuse(worlds):
    w = make_world("S1", ["R20"])
    worlds.append(w)
    skill = _Wait()
    skill.setup(w)
    skill.initialise(("1",))
    with pytest.raises(SkillError, match="unknown reason code"):
        skill.fail("OOPS")
    with pytest.raises(SkillError, match="no state"):
        skill.goto("FLY")
