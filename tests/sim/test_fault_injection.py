"""Fault profiles load and validate; every fault fires at its configured rate; seeds repeat."""

from __future__ import annotations

import math

import numpy as np
import pytest

from domains.errors import ConfigError
from sim.faults import FaultProfile, FaultSampler, load_profile, profile_names
from sim.world import World

N = 20000


def _within(hits: int, n: int, rate: float) -> bool:
    """Binomial count within 4.5 standard deviations of n * rate."""
    sd = math.sqrt(n * rate * (1 - rate))
    return abs(hits - n * rate) <= 4.5 * sd + 1


def test_profiles_exist_and_grow_harsher():
    assert profile_names()[:4] == ["none", "light", "moderate", "harsh"]
    none, light, moderate, harsh = (load_profile(n) for n in ("none", "light", "moderate",
                                                                "harsh"))
    assert none.grasp_slip == 0 and none.perception_miss == 0
    for key in ("perception_miss", "misclassification", "grasp_slip", "platform_drop_per_m",
                "blocked_path", "object_moved", "pose_noise_m"):
        assert getattr(light, key) < getattr(moderate, key) < getattr(harsh, key), key


def test_bad_profiles_are_reported(tmp_path):
    with pytest.raises(ConfigError, match="unknown fault profile 'nasty'"):
        load_profile("nasty")
    bad = tmp_path / "faults.yaml"
    bad.write_text("profiles:\n  x:\n    grasp_slip: 1.5\n")
    with pytest.raises(ConfigError, match=r"profiles.x.grasp_slip.*<= 1"):
        load_profile("x", bad)
    bad.write_text("profiles:\n  x:\n    slipperiness: 0.1\n")
    with pytest.raises(ConfigError, match="unknown fault"):
        load_profile("x", bad)


@pytest.mark.parametrize("name", ["light", "moderate", "harsh"])
def test_sampler_rates(name):
    prof = load_profile(name)
    s = FaultSampler(prof, seed=11)
    types = ["A", "B", "C"]
    assert _within(sum(s.perception_miss() for _ in range(N)), N, prof.perception_miss)
    wrong = sum(s.misclassify("A", types) != "A" for _ in range(N))
    assert _within(wrong, N, prof.misclassification)
    assert _within(sum(s.grasp_slip() is not None for _ in range(N)), N, prof.grasp_slip)
    assert _within(sum(s.blocked_path()[0] for _ in range(N)), N, prof.blocked_path)
    assert _within(sum(s.object_moved(5) is not None for _ in range(N)), N, prof.object_moved)
    # Platform drop: P(drop within 1 m) = rate per metre; within 10 m = 1 - (1 - rate)^10.
    d = np.array([s.platform_drop_distance() for _ in range(N)])
    assert _within(int((d <= 1.0).sum()), N, prof.platform_drop_per_m)
    p10 = 1 - (1 - prof.platform_drop_per_m) ** 10
    assert _within(int((d <= 10.0).sum()), N, p10)
    noise = np.array([s.pose_noise() for _ in range(N)])
    assert noise[:, 0].std() == pytest.approx(prof.pose_noise_m, rel=0.05)
    assert noise[:, 2].std() == pytest.approx(prof.pose_noise_yaw, rel=0.05)


def test_same_seed_same_faults_and_streams_are_independent():
    prof = load_profile("harsh")
    a, b = FaultSampler(prof, 3), FaultSampler(prof, 3)
    seq_a = [a.perception_miss() for _ in range(500)]
    # Extra draws of another kind on b must not shift its perception stream.
    for _ in range(77):
        b.grasp_slip()
    assert seq_a == [b.perception_miss() for _ in range(500)]
    c = FaultSampler(prof, 4)
    assert seq_a != [c.perception_miss() for _ in range(500)]


def test_no_faults_never_fire():
    s = FaultSampler(load_profile("none"), 0)
    assert not any(s.perception_miss() for _ in range(1000))
    assert all(s.grasp_slip() is None for _ in range(1000))
    assert all(math.isinf(s.platform_drop_distance()) for _ in range(100))
    assert s.pose_noise() == (0.0, 0.0, 0.0)


def test_perception_miss_rate_in_sim():
    prof = FaultProfile(name="half", perception_miss=0.5)
    with World(mode="kinematic", seed=1, faults=prof) as w:
        w.populate({"S1": ["R20", "M20", "S40_40_G"]})
        w.robot.set_base_pose(*w.arena.places["S1"].pose)
        w.arm.command_config("look_at_workspace")
        w.run_until_idle(10)
        assert len(w.perception.visible()) == 3
        n = 120
        seen = sum(len(w.perception.perceive()) for _ in range(n))
        assert _within(3 * n - seen, 3 * n, 0.5)
        assert sum(e.kind == "perception_miss" for e in w.events) == 3 * n - seen


def test_grasp_slip_in_sim(pick):
    with World(mode="kinematic", seed=2, faults=FaultProfile(name="slip", grasp_slip=1.0)) as w:
        w.populate({"S1": ["R20"]})
        pl = w.arena.places["S1"]
        w.robot.set_base_pose(*pl.pose)
        pick(w, "r20-1", pl.table.height)  # grasped; slips within 0.4 m of TCP travel
        w.base.command_goto(pl.x - 0.5, pl.y + 0.5, pl.theta)
        w.run_until_idle(20)
        assert w.grasp_monitor.holding() is None and w.grasp_monitor.lost
        assert [e.kind for e in w.events] == ["grasp_slip"]
        assert w.object_place("r20-1") in ("S1", "floor")  # fell onto the table or floor


@pytest.mark.parametrize("mode", ["kinematic", "dynamic"])
def test_object_moved_and_platform_drop_in_sim(mode):
    prof = FaultProfile(name="move-drop", platform_drop_per_m=1.0, object_moved=1.0)
    with World(mode=mode, seed=2, faults=prof) as w:
        w.populate({"S2": ["M20"], "S3": ["R20"]})
        w.put_on_slot("r20-1", "platform-middle")
        w.step(24)
        assert w.platform.contents()["platform-middle"] == "r20-1"
        w.base.command_place("S1")  # leaving START: someone moves the M20 off S2
        moved = [e for e in w.events if e.kind == "object_moved"]
        assert len(moved) == 1 and moved[0].detail.startswith("m20-1 from S2")
        assert w.object_place("m20-1") not in ("S2", None)
        w.run_until_idle(60)
        assert [e.kind for e in w.events].count("platform_drop") == 1
        assert w.object_place("r20-1") == "floor"
        assert w.platform.contents()["platform-middle"] is None
