"""The agent loop end to end: real CLIPS, real Fast Downward, real PyBullet together."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from agent.episode import EpisodeConfig, run_episode
from agent.replay import replay
from agent.trace import read_trace, strip_wall
from domains.task_files import read_task_file

SUMMARY_KEYS = {"status", "goals_total", "goals_achieved", "sim_time_s", "wall_time_s",
                "actions", "failed_actions", "replans", "planning_time_s"}


def test_default_episode_kinematic_completes_and_writes_everything(tmp_path: Path) -> None:
    summary = run_episode(EpisodeConfig(mode="kinematic", out=tmp_path))
    assert summary.status == "COMPLETED"
    assert (summary.goals_achieved, summary.goals_total) == (3, 3)
    assert summary.actions == 19 and summary.failed_actions == 0 and summary.replans == 0
    assert summary.distance_m > 5.0 and summary.sim_time_s > 30.0
    data = json.loads((tmp_path / "summary.json").read_text())
    assert set(data) >= SUMMARY_KEYS and data["status"] == "COMPLETED"
    for name in ("map.png", "timeline.png"):
        assert (tmp_path / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    events = list(read_trace(tmp_path / "trace.jsonl"))
    kinds = {e["kind"] for e in events}
    assert {"assert", "retract", "fire", "tick", "plan", "skill-request", "skill-result",
            "observation", "kb-goal", "kb-plan-action"} <= kinds
    assert events[-1]["kind"] == "episode-end" and events[-1]["status"] == "COMPLETED"
    assert [e["seq"] for e in events] == list(range(len(events)))
    # the replayed beliefs at the end hold the three objects on S5
    facts = replay(events).facts.values()
    on_s5 = [f for f in facts if f.startswith("(wm-fact (predicate on)") and " s5)" in f]
    assert len(on_s5) == 3, on_s5


def test_same_seed_same_faults_same_trace(tmp_path: Path) -> None:
    traces = []
    for run in ("a", "b"):
        cfg = EpisodeConfig(mode="kinematic", faults="moderate", seed=2,
                            strategy="retry-then-replan", out=tmp_path / run, pictures=False)
        run_episode(cfg)
        traces.append([strip_wall(e) for e in read_trace(tmp_path / run / "trace.jsonl")])
    assert len(traces[0]) > 500
    assert traces[0] == traces[1]


def test_sigkilled_run_leaves_a_trace_replay_reads(tmp_path: Path) -> None:
    out = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "agent", "run", "--mode", "kinematic",
                             "--quiet", "--out", str(out)],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    trace = out / "trace.jsonl"
    deadline = time.monotonic() + 60
    try:
        while time.monotonic() < deadline:
            if trace.exists() and trace.read_bytes().count(b'"kind":"skill-result"') >= 4:
                break  # mid-episode: four skills done, fifteen to go
            time.sleep(0.02)
        assert proc.poll() is None, "the episode ended before it could be killed"
    finally:
        if proc.poll() is None:
            os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    assert proc.returncode == -signal.SIGKILL
    events = list(read_trace(trace))
    assert len(events) > 100
    assert [e["seq"] for e in events] == list(range(len(events)))
    state = replay(events)
    assert state.last_seq == len(events) - 1 and state.facts
    done = subprocess.run([sys.executable, "-m", "agent", "replay", str(trace), "--json"],
                          capture_output=True, text=True, check=True)
    assert json.loads(done.stdout)["last_step"] == len(events) - 1


REFERENCE = [line.spec for line in read_task_file("reference")]


@pytest.mark.parametrize("spec", REFERENCE, ids=[s.split("<")[0] + str(i)
                                                 for i, s in enumerate(REFERENCE)])
def test_reference_tasks_complete_in_kinematic_mode(spec: str) -> None:
    summary = run_episode(EpisodeConfig(task=spec, mode="kinematic"))
    assert summary.status == "COMPLETED", summary.message
    assert summary.goals_achieved == summary.goals_total


BENCH_4 = read_task_file("bench-5")[3].spec


@pytest.mark.parametrize("strategy", ["replan-on-failure", "give-up-after-k"])
def test_two_base_shuffles_at_one_table_do_not_trap_the_base(strategy: str) -> None:
    # Bench-5 task 4, seed 0: both picks at S3 shuffle the base towards the table. They
    # added up to 5.7 cm (of the 6 cm between bumper and table), and every drive from S3
    # then failed with COLLISION at 0 % (its first turn swept a corner into the table):
    # PARTIAL 2 / 5. Shuffles are now bounded from the navigation pose, move what they
    # ask, and a drive that starts too close backs off before it turns.
    summary = run_episode(EpisodeConfig(task=BENCH_4, strategy=strategy, seed=0,
                                        mode="kinematic"))
    assert summary.status == "COMPLETED", summary.message
    assert summary.goals_achieved == summary.goals_total == 5
    assert summary.failed_actions == 0


@pytest.mark.parametrize("strategy", ["learned-costs", "revalidate-learned"])
def test_objects_placed_on_a_crowded_table_nobody_has_looked_at(strategy: str) -> None:
    # Bench-5 task 5, seed 3, no faults: both F20s were placed on S1 before S1 was
    # perceived, one 2.6 cm from the M20_100 the task put there; the camera then read the
    # pair as one M20_100, the pick took the F20_20_G, and the M20_100 was never found
    # again: PARTIAL 4 / 5. place now looks first; one view's masks stay apart.
    spec = read_task_file("bench-5")[4].spec
    summary = run_episode(EpisodeConfig(task=spec, strategy=strategy, seed=3,
                                        mode="kinematic"))
    assert summary.status == "COMPLETED", summary.message
    assert summary.goals_achieved == summary.goals_total == 5
    assert summary.failed_actions == 0


def test_a_grasp_that_closes_on_nothing_looks_again_before_the_next() -> None:
    # Bench-5 task 1, seed 1, perception-high: the R20's sighting on S1 was off by more
    # than the jaw's clearance (the profile's pose noise), and every strategy grasped the
    # same remembered pose until it gave up: FAILED 0 / 5 with 8 GRASP_FAILED. A missed
    # grasp now makes the location unperceived (monitor-pick-failed-perception-stale):
    # the plan looks again.
    spec = read_task_file("bench-5")[0].spec
    summary = run_episode(EpisodeConfig(task=spec, strategy="replan-on-failure", seed=1,
                                        faults="perception-high", mode="kinematic"))
    assert summary.status == "COMPLETED", summary.message
    assert summary.goals_achieved == 5
    assert summary.failed_actions <= 3


@pytest.mark.parametrize("strategy", ["replan-on-failure", "rules-only"])
def test_an_object_the_task_put_on_its_goal_table_stays_there(strategy: str) -> None:
    # A random task: an R20 on S2 and one on S7, goals an R20 on S5 and one on S7. The S7
    # goal was achieved at the start by the R20 already there; the plan then carried that
    # R20 to S5 and the S7 goal stayed believed achieved: PARTIAL 5 / 6 for every strategy.
    spec = ("BTT<initialsituation(<S2,R20><S3,(S40_40_G,S40_40_B)><S4,M30><S5,M30><S7,R20>);"
            "goalsituation(<S1,M30><S4,S40_40_G><S5,R20><S6,S40_40_B><S7,(R20,M30)>)>")
    summary = run_episode(EpisodeConfig(task=spec, strategy=strategy, seed=0,
                                        mode="kinematic"))
    assert summary.status == "COMPLETED", summary.message
    assert summary.goals_achieved == summary.goals_total == 6


def test_two_goals_of_one_kind_at_one_place_each_keep_their_instance() -> None:
    # formats.txt: two R20 to S4. rules-only assigns each goal an instance; the first one
    # placed achieved the goal assigned to the other (still on the platform), whose goal
    # then stayed open for the one already placed: "no applicable action", PARTIAL 1 / 2.
    spec = "BTT<initialsituation(<S2,V20><S7,R20>);goalsituation(<S4,(R20,R20)>)>"
    summary = run_episode(EpisodeConfig(task=spec, strategy="rules-only", mode="kinematic"))
    assert summary.status == "COMPLETED", summary.message
    assert summary.goals_achieved == summary.goals_total == 2


def test_a_pick_of_a_misclassified_object_leaves_the_gripper_believed_full(tmp_path: Path) -> None:
    # Bench-5 task 3, seed 0, perception-high: a pick took an object perception had
    # reported with another type. The grasp monitor read the held type, unlike the believed
    # one, and the fact base believed the gripper free while it held the object: every
    # pick after it failed GRIPPER_NOT_FREE, FAILED 0 / 5. Now the held instance is named by
    # its type (monitor-gripper-holds-another) and the gripper stays believed full.
    spec = read_task_file("bench-5")[2].spec
    summary = run_episode(EpisodeConfig(task=spec, strategy="replan-on-failure", seed=0,
                                        faults="perception-high", mode="kinematic",
                                        out=tmp_path, pictures=False))
    events = list(read_trace(tmp_path / "trace.jsonl"))
    assert any(e.get("kind") == "fire" and e.get("rule") == "monitor-gripper-holds-another"
               for e in events)
    assert not [e for e in events if e.get("kind") == "skill-result"
                and e.get("reason") == "GRIPPER_NOT_FREE"]
    assert summary.status == "COMPLETED", summary.message


def test_a_nut_on_the_middle_slot_is_unstaged() -> None:
    # formats.txt, learned-costs: the M30 staged on platform-middle (right behind the arm)
    # could not be unstaged at the yaw perception gave it: IK_UNREACHABLE ten times, PARTIAL.
    # A nut lying flat grips alike at any yaw, and the arm reaches some of them there.
    spec = ("BTT<initialsituation(<S1,line(R20,M30)><T2,S40_40_B>);"
            "goalsituation(<S6,zigzag(M30,R20)><T3,S40_40_B>)>")
    summary = run_episode(EpisodeConfig(task=spec, strategy="learned-costs", mode="kinematic"))
    assert summary.status == "COMPLETED", summary.message
    assert summary.failed_actions == 0


@pytest.mark.slow
def test_default_episode_dynamic_completes(tmp_path: Path) -> None:
    # how long it takes is `youbot-agent bench episode`'s to say; a wall-clock bound here
    # failed on a loaded machine while the episode itself completed
    summary = run_episode(EpisodeConfig(out=tmp_path))
    assert summary.status == "COMPLETED", summary.message
    assert summary.goals_achieved == summary.goals_total == 3


def test_sim_and_fact_base_name_every_instance_alike() -> None:
    """A place listed twice: the sim must count instances per type in task order, as
    domains.task_world does, so r20-2 is the one on S2 in both."""
    from agent.episode import Episode
    from domains.task_world import task_world

    spec = ("BTT<initialsituation(<S1,R20><S2,R20><S1,R20>);"
            "goalsituation(<S5,line(R20,R20,R20)>)>")
    episode = Episode(EpisodeConfig(task=spec, mode="kinematic"))
    try:
        believed = task_world(episode.task, episode.arena).on
        actual = {n: episode.world.object_place(n).lower() for n in episode.world.objects}
        assert actual == believed == {"r20-1": "s1", "r20-2": "s2", "r20-3": "s1"}
    finally:
        episode.close()
