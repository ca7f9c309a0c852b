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
    seen = [s.perception("a-1", "S1", "A", types) for _ in range(N)]
    assert _within(sum(miss for miss, _, _ in seen), N, prof.perception_miss)
    assert _within(sum(t != "A" for _, t, _ in seen), N, prof.misclassification)
    assert _within(sum(s.grasp_slip("a-1") is not None for _ in range(N)), N, prof.grasp_slip)
    assert _within(sum(s.blocked_path("S3")[0] for _ in range(N)), N, prof.blocked_path)
    moved = sum(s.object_moved("S3", ["a-1", "b-1"]) is not None for _ in range(N))
    assert _within(moved, N, prof.object_moved)
    # Platform drop: P(drop within 1 m) = rate per metre; within 10 m = 1 - (1 - rate)^10.
    d = np.array([s.platform_drop_distance("a-1") for _ in range(N)])
    assert _within(int((d <= 1.0).sum()), N, prof.platform_drop_per_m)
    p10 = 1 - (1 - prof.platform_drop_per_m) ** 10
    assert _within(int((d <= 10.0).sum()), N, p10)
    noise = np.array([noise for _, _, noise in seen])
    assert noise[:, 0].std() == pytest.approx(prof.pose_noise_m, rel=0.05)
    assert noise[:, 2].std() == pytest.approx(prof.pose_noise_yaw, rel=0.05)


def test_draws_are_keyed_by_their_event_not_by_call_order():
    """Common random numbers: the n-th grasp of an object slips or not whatever other
    draws (other kinds, other objects, other places) came before it."""
    prof = load_profile("harsh")
    a, b = FaultSampler(prof, 3), FaultSampler(prof, 3)
    seq_a = [a.grasp_slip("r20-1") for _ in range(300)]
    seq_b = []
    for k in range(300):
        b.perception("r20-1", "S1", "R20", ["R20", "M20"])
        b.grasp_slip(f"m20-{k % 3}")
        b.blocked_path(f"S{k % 7}")
        seq_b.append(b.grasp_slip("r20-1"))
    assert seq_a == seq_b
    assert any(t is not None for t in seq_a) and any(t is None for t in seq_a)
    # another object, another seed: other draws
    assert seq_a != [FaultSampler(prof, 3).grasp_slip("r20-2") for _ in range(1)] * 300
    c = FaultSampler(prof, 4)
    assert seq_a != [c.grasp_slip("r20-1") for _ in range(300)]
    # the same sighting of the same object on the same place: the same verdict
    first = FaultSampler(prof, 9).perception("m20-1", "S2", "M20", ["M20", "R20"])
    other = FaultSampler(prof, 9)
    other.perception("m20-1", "S5", "M20", ["M20", "R20"])  # elsewhere: its own count
    assert other.perception("m20-1", "S2", "M20", ["M20", "R20"]) == first


def test_drop_hazard_grows_with_the_load():
    prof = FaultProfile(name="load", platform_drop_per_m=0.01, platform_drop_per_extra_m=0.02)
    s = FaultSampler(prof, 0)
    assert s.drop_hazard(1) == pytest.approx(-math.log(0.99))
    assert s.drop_hazard(3) == pytest.approx(-math.log(1 - 0.05))
    assert s.drop_hazard(0) == s.drop_hazard(1)
    # the same staging has the same budget; a heavier load spends it sooner
    assert FaultSampler(prof, 0).platform_drop_distance("x", 3) < \
        FaultSampler(prof, 0).platform_drop_distance("x", 1)
    assert FaultSampler(prof, 1).platform_drop_budget("x") == \
        FaultSampler(prof, 1).platform_drop_budget("x")


def test_no_faults_never_fire():
    s = FaultSampler(load_profile("none"), 0)
    assert not any(s.perception("a", "S1", "A", ["A", "B"])[0] for _ in range(1000))
    assert all(s.grasp_slip("a") is None for _ in range(1000))
    assert all(math.isinf(s.platform_drop_distance("a")) for _ in range(100))
    assert s.perception("a", "S1", "A", ["A", "B"])[1:] == ("A", (0.0, 0.0, 0.0))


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
        w.judge_fault_losses(now=True)
        verdicts = {e.kind: (e.obj, e.unachievable) for e in w.events}
        assert verdicts == {"object_moved": ("m20-1", False),
                            "platform_drop": ("r20-1", True)}


def test_family_profiles_set_one_family_each_at_the_mixed_rates():
    from sim.faults import FAMILIES, LEVELS, describe_profiles, family_profile

    keys = {"perception": {"perception_miss", "misclassification", "pose_noise_m",
                           "pose_noise_yaw"},
            "grasp": {"grasp_slip"},
            "transport": {"platform_drop_per_m", "platform_drop_per_extra_m"},
            "navigation": {"blocked_path"},
            "world-change": {"object_moved"}}
    rates = set().union(*keys.values())
    mixed = dict(zip(LEVELS, ("light", "moderate", "harsh"), strict=True))
    for family in FAMILIES:
        for level in LEVELS:
            prof = load_profile(family_profile(family, level))
            assert prof.description.startswith(f"{family} alone, {level}")
            assert {k for k in rates if getattr(prof, k)} == keys[family], (family, level)
            base = load_profile(mixed[level])
            for k in keys[family] - {"platform_drop_per_extra_m"}:
                assert getattr(prof, k) == getattr(base, k), (family, level, k)
        lo, mid, hi = (load_profile(family_profile(family, lv)) for lv in LEVELS)
        for k in keys[family]:
            assert getattr(lo, k) < getattr(mid, k) < getattr(hi, k)
    listing = describe_profiles().splitlines()
    assert len(listing) == len(profile_names()) == 4 + 15 + 2  # + blocked-s2, grasp-s2
    assert [line.split()[0] for line in listing] == profile_names()


def test_a_fuller_platform_drops_sooner_in_sim():
    """transport: the same staging budget is spent faster with three objects aboard."""
    prof = FaultProfile(name="load", platform_drop_per_m=0.02, platform_drop_per_extra_m=0.2)
    dropped_at = {}
    for load in (1, 3):
        with World(mode="kinematic", seed=5, faults=prof) as w:
            w.populate({"S2": ["R20", "M20", "F20_20_B"]})
            names = ["r20-1", "m20-1", "f20_20_b-1"][:load]
            for name, slot in zip(names, ("platform-middle", "platform-left",
                                          "platform-right"), strict=False):
                w.put_on_slot(name, slot)
            w.step(24)
            budget = w.injector.drop_budget("r20-1")
            for _ in range(6):  # drive back and forth until r20-1 falls off
                for place in ("S1", "S5"):
                    w.base.command_place(place)
                    w.run_until_idle(60)
                    if any(e.obj == "r20-1" for e in w.events):
                        break
                if any(e.obj == "r20-1" for e in w.events):
                    break
            drop = [e for e in w.events if e.obj == "r20-1" and e.kind == "platform_drop"]
            assert drop, load
            dropped_at[load] = (budget, w.base.distance_m)
    assert dropped_at[1][0] == dropped_at[3][0]  # common random numbers: same budget
    assert dropped_at[3][1] < dropped_at[1][1]


def _drawn_perception(s: FaultSampler, obj, place, true_type, types, n):
    """The sampler's perception decision drawn from every stream (the code before the
    zero-rate shortcut): the reference."""
    prof = s.profile
    missed = bool(s.rng("perception_miss", obj, place, n).random()
                  < prof.rate("perception_miss", place))
    g = s.rng("misclassification", obj, place, n)
    others = [t for t in types if t != true_type]
    wrong = g.random() < prof.misclassification
    reported = others[int(g.integers(len(others)))] if wrong and others else true_type
    g = s.rng("pose_noise", obj, place, n)
    dx, dy = g.normal(0.0, 1.0, 2) * prof.pose_noise_m
    return missed, reported, (float(dx), float(dy), float(g.normal() * prof.pose_noise_yaw))


def _drawn_slip(s: FaultSampler, obj, place, n):
    from sim.faults import SLIP_TRAVEL

    g = s.rng("grasp_slip", obj, n)
    slip = g.random() < s.profile.rate("grasp_slip", place)
    return float(g.uniform(*SLIP_TRAVEL)) if slip else None


@pytest.mark.parametrize("name", profile_names())
def test_zero_rates_decide_as_drawing_every_stream(name):
    """Zero rates skip their streams: every decision equals the all-streams reference
    (zero noise compares equal to +-0.0), for every shipped profile."""
    prof = load_profile(name)
    s = FaultSampler(prof, seed=3)
    types = ["A", "B", "C"]
    for n in range(200):
        for place in ("S1", "S2", None):
            got = s.perception("a-1", place, "A", types)
            assert got == _drawn_perception(s, "a-1", place, "A", types, n)
    for n in range(300):
        assert s.grasp_slip("b-1", "S2") == _drawn_slip(s, "b-1", "S2", n)
