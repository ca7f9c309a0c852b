"""The referee's points (RoboCup@Work 2024 and 2016 tables) on hand-made tallies, the
BTT1 / BTT2 limit by task size, and a real kinematic episode whose platform drops lose
objects: score, goals_ceiling, fault outcomes, summary.json and the trace's score events."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from agent.episode import Episode, EpisodeConfig
from agent.referee import Tally, btt_level, rules_2016, rules_2024, score
from domains.arena import load_arena
from domains.taskspec import parse_task
from sim.faults import FaultProfile, FaultSampler

ARENA = load_arena("2015")
FIVE = parse_task("BTT<initialsituation(<S1,(R20,M20)><S2,F20_20_B><S3,M20_100><S4,F20_20_G>);"
                  "goalsituation(<S5,line(R20,M20,F20_20_B)><S6,line(M20_100,F20_20_G)>)>", ARENA)
FOUR = parse_task("BTT<initialsituation(<S1,(R20,M20)><S2,F20_20_B><S3,M20_100>);"
                  "goalsituation(<S5,(R20,M20)><S6,(M20_100,F20_20_B)>)>", ARENA)


def test_btt_level_and_time_limits_follow_the_task_size():
    assert (btt_level(FOUR), rules_2024(FOUR).limit_s) == ("BTT1", 360.0)
    assert (btt_level(FIVE), rules_2024(FIVE).limit_s) == ("BTT2", 480.0)
    assert rules_2016(FIVE).limit_s == rules_2016(FOUR).limit_s == 300.0


def test_perfect_run_points():
    areas = ("S1", "S2", "S3", "S4", "S5", "S6")
    perfect = Tally(time_s=150.0, goals_total=5, goals_achieved=5, service_areas=areas,
                    grasps=5)
    s24 = score(perfect, rules_2024(FIVE))
    # 6 areas + 5 grasps + 5 places + bonus 10 x (5 + 5) + (480 - 150) s
    assert s24.points == 600 + 500 + 500 + 100 + 330
    assert s24.items["perfect_bonus"] == 100 and s24.items["time_bonus"] == 330
    # 2016: 5 grasps + 5 places + whole task + 0.75 x (300 - 150) s
    assert score(perfect, rules_2016(FIVE)).points == 500 + 500 + 100 + 112
    with_finish = Tally(time_s=150.0, goals_total=5, goals_achieved=5, service_areas=areas,
                        grasps=5, finish=True)
    assert score(with_finish, rules_2024(FIVE)).points == s24.points + 100


def test_penalties_bonus_conditions_and_the_floor():
    lossy = Tally(time_s=100.0, goals_total=5, goals_achieved=2, service_areas=("S1", "S5",
                  "S6"), grasps=3, lost=1)
    assert score(lossy, rules_2024(FIVE)).points == 300 + 300 + 200 - 100  # no bonuses
    assert score(lossy, rules_2016(FIVE)).points == 300 + 200 - 100
    # completed but with an incorrect placement: time bonus (2024), no perfect bonus
    sloppy = Tally(time_s=200.0, goals_total=4, goals_achieved=4, service_areas=("S1",),
                   grasps=4, incorrect=1)
    s24 = score(sloppy, rules_2024(FOUR))
    assert s24.items["perfect_bonus"] == 0 and s24.items["time_bonus"] == 160
    assert s24.points == 100 + 400 + 400 - 50 + 160
    assert score(sloppy, rules_2016(FOUR)).items["time_bonus"] == 0  # 2016: perfect only
    assert score(Tally(goals_total=5, lost=4), rules_2024(FIVE)).points == 0  # never < 0
    late = Tally(time_s=500.0, goals_total=5, goals_achieved=5, grasps=5)
    assert score(late, rules_2024(FIVE)).items["time_bonus"] == 0


def test_a_lossy_episode_is_scored_and_its_ceiling_drops(tmp_path: Path):
    config = EpisodeConfig(strategy="rules-only", seed=0, mode="kinematic", pictures=False,
                           out=tmp_path, budget_s=400.0)
    episode = Episode(config)
    # everything staged falls off as soon as the base drives
    episode.world.faults = FaultSampler(FaultProfile(name="drop", platform_drop_per_m=1.0), 0)
    try:
        summary = episode.run()
        types = {n: o.type for n, o in episode.world.objects.items()}
        floor = [n for n in types if episode.world.object_place(n) == "floor"]
    finally:
        episode.close()
    lost = sorted({f["obj"] for f in summary.faults_fired if f["outcome"] == "lost"})
    assert lost and summary.faults_lost >= len(lost)
    assert all(f["kind"] == "platform_drop" for f in summary.faults_fired)
    wanted = [g["object_type"] for g in episode.task.goals()]
    left = [t for n, t in types.items() if n not in lost]
    assert summary.goals_ceiling == sum(min(wanted.count(t), left.count(t)) for t in set(wanted))
    assert summary.goals_ceiling < summary.goals_total
    assert summary.goals_achieved <= summary.goals_ceiling
    items = summary.score_items["2024"]["items"]
    assert items["lost_objects"] == -100 * len(floor)
    assert summary.score == max(0, int(sum(items.values())))
    assert summary.test_level == "BTT1"
    data = json.loads((tmp_path / "summary.json").read_text())
    assert data["score"] == summary.score and data["goals_ceiling"] == summary.goals_ceiling
    events = [json.loads(line) for line in (tmp_path / "trace.jsonl").open()]
    scores = [e for e in events if e["kind"] == "score"]
    assert len(scores) == summary.actions
    assert {"score_2024", "score_2016", "goals_ceiling"} <= set(scores[-1])
    ceilings = [e["goals_ceiling"] for e in scores]
    assert ceilings == sorted(ceilings, reverse=True) and ceilings[0] == summary.goals_total
    end = next(e for e in events if e["kind"] == "episode-end")
    assert (end["score"], end["goals_ceiling"]) == (summary.score, summary.goals_ceiling)


@pytest.mark.parametrize("faults", ["none"])
def test_a_clean_episode_scores_a_perfect_run(faults: str):
    config = EpisodeConfig(strategy="rules-only", faults=faults, seed=0, mode="kinematic",
                           pictures=False)
    episode = Episode(config)
    try:
        summary = episode.run()
    finally:
        episode.close()
    assert summary.status == "COMPLETED"
    assert summary.goals_ceiling == summary.goals_total == summary.goals_achieved
    items = summary.score_items["2024"]["items"]
    n = summary.goals_total
    assert items["grasps"] == items["places"] == 100 * n
    assert items["perfect_bonus"] == 10 * 2 * n
    assert items["time_bonus"] == pytest.approx(360.0 - summary.sim_time_s, abs=1e-3)
    assert summary.fault_events == 0 and summary.fault_log == ""
