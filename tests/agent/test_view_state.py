"""The viewer's state at a step, the story of a trace, and the pictures drawn from it.

A hand-written trace with known answers: which preconditions hold, where beliefs and
ground truth disagree, which failed action a replan answers, how identical failures
are listed, and that the map and timeline draw from it.
"""

from __future__ import annotations

from agent.episode_map import plot_episode_map
from agent.timeline import plot_timeline
from agent.trace_story import failure_lines
from agent.view.state import facts_delta, render, state_at, step_at_time

ARENA = {"kind": "arena", "name": "t", "bounds": [0, 0, 4, 3], "obstacles": [],
         "places": [{"name": "S1", "x": 1.0, "y": 1.0, "theta": 0.0,
                     "table": [[1.5, 0.5], [1.5, 1.5], [1.2, 1.5], [1.2, 0.5]]},
                    {"name": "S2", "x": 3.0, "y": 1.0, "theta": 0.0, "table": None}]}


def _events() -> list[dict]:
    raw = [
        {"kind": "episode-start", "task": "BTT<x>", "strategy": "s", "faults": "none",
         "seed": 0, "mode": "kinematic"},
        ARENA,
        {"kind": "truth", "robot": {"t": 0, "x": 0.5, "y": 0.5, "theta": 0},
         "objects": {"r20-1": {"type": "R20", "x": 1.3, "y": 1.0, "place": "S1"}}},
        {"kind": "pose", "t": 0.0, "x": 0.5, "y": 0.5, "theta": 0.0},
        {"kind": "assert", "fact": "f-1", "text": "(wm-fact (predicate on) (args r20-1 s2))"},
        {"kind": "assert", "fact": "f-2", "text": "(wm-fact (predicate at) (args youbot s1))"},
        {"kind": "assert", "fact": "f-3", "text": "(pa-precondition (action-id 5) (predicate "
                                                  "at) (args youbot s1) (negated FALSE))"},
        {"kind": "assert", "fact": "f-4", "text": "(pa-precondition (action-id 5) (predicate "
                                                  "holding) (args gripper r20-1) (negated "
                                                  "TRUE))"},
        {"kind": "assert", "fact": "f-5", "text": "(pa-precondition (action-id 5) (predicate "
                                                  "on) (args r20-1 s1) (negated FALSE))"},
        {"kind": "kb-goal", "id": 1, "mode": "DISPATCHED", "outcome": "UNKNOWN",
         "replans": None, "message": ""},
        {"kind": "plan", "goal": 1, "status": "solved", "length": 1, "sim_time_s": 0.0},
        {"kind": "kb-plan-action", "id": 5, "goal": 1, "state": "RUNNING", "reason": None,
         "message": "", "action": "(pick r20-1 s1 youbot gripper)"},
        {"kind": "tick", "step": 1},
        {"kind": "pose", "t": 2.0, "x": 1.0, "y": 1.0, "theta": 0.0},
        {"kind": "skill-result", "action": "pick", "args": ["r20-1", "s1"],
         "outcome": "FAILED", "reason": "GRASP_FAILED", "message": "no grasp",
         "start_s": 1.0, "end_s": 3.0, "sim_time_s": 3.0},
        {"kind": "kb-plan-action", "id": 5, "goal": 1, "state": "FAILED",
         "reason": "GRASP_FAILED", "message": "", "action": "(pick r20-1 s1 youbot gripper)"},
        {"kind": "kb-goal", "id": 2, "mode": "EXPANDED", "outcome": "UNKNOWN", "replans": 1,
         "message": ""},
        {"kind": "plan", "goal": 2, "status": "solved", "length": 1, "sim_time_s": 3.0},
        {"kind": "kb-plan-action", "id": 6, "goal": 2, "state": "PENDING", "reason": None,
         "message": "", "action": "(pick r20-1 s1 youbot gripper)"},
        {"kind": "skill-result", "action": "pick", "args": ["r20-1", "s1"],
         "outcome": "FAILED", "reason": "GRASP_FAILED", "message": "no grasp",
         "start_s": 3.0, "end_s": 5.0, "sim_time_s": 5.0},
        {"kind": "fault", "kind_": "grasp_slip", "detail": "r20-1", "at_s": 5.5,
         "sim_time_s": 5.5},
        {"kind": "referee-score", "points": 75, "sim_time_s": 6.0},
        {"kind": "task-goals", "goals": [{"id": 1, "object_type": "R20", "place": "s2",
                                          "assigned": "r20-1", "state": "OPEN",
                                          "reason": ""}], "sim_time_s": 6.0},
    ]
    return [{"seq": k, "sim_time_s": 0.0, **e} for k, e in enumerate(raw)]


def test_preconditions_hold_or_not_against_the_beliefs():
    facts, story = state_at(_events(), 12)
    state = render(facts, story)
    (plan,) = state["plans"]
    pre = {p["text"]: p["held"] for p in plan["actions"][0]["preconditions"]}
    assert pre == {"(at youbot s1)": True, "not (holding gripper r20-1)": True,
                   "(on r20-1 s1)": False}  # the belief says s2
    assert state["current_goal"] == 1 and state["replans"] == []


def test_beliefs_next_to_truth_mark_the_mismatch():
    (obj,) = render(*state_at(_events(), 12))["objects"]
    assert (obj["believed"], obj["true"], obj["match"]) == ("s2", "S1", False)
    assert obj["true_xy"] == [1.3, 1.0] and obj["believed_xy"] == [3.0, 1.0]


def test_replans_name_the_failed_action_and_the_score_shows():
    state = render(*state_at(_events()))
    (replan,) = state["replans"]
    assert replan["goal"] == 2 and replan["replans"] == 1
    assert replan["failed"]["action"] == "(pick r20-1 s1 youbot gripper)"
    assert replan["failed"]["reason"] == "GRASP_FAILED"
    assert state["score"]["points"] == 75
    assert [f["why"] for f in state["map"]["failures"]] == ["GRASP_FAILED", "GRASP_FAILED",
                                                            "r20-1"]
    assert state["map"]["failures"][0]["xy"] == [1.0, 1.0]  # where the robot was
    assert state["task_goals"][0]["assigned"] == "r20-1"


def test_step_at_time_and_facts_delta():
    events = [{"seq": k, "sim_time_s": t} for k, t in enumerate([0.0, 0.0, 1.0, 2.5, 4.0])]
    assert [step_at_time(events, t) for t in (-1, 0, 2.6, 9)] == [-1, 1, 3, 4]
    delta = facts_delta({"f-1": "a", "f-2": "b"}, {"f-2": "c", "f-3": "d"})
    assert delta == {"set": [["f-2", "c"], ["f-3", "d"]], "del": ["f-1"]}


def test_identical_failures_are_listed_once():
    failures = [{"t": t, "kind": "skill", "what": "pick r20-1 s1", "why": "GRASP_FAILED",
                 "message": "m"} for t in (1.0, 2.0, 3.0)]
    failures.append({"t": 4.0, "kind": "fault", "what": "grasp_slip", "why": "r20-1",
                     "message": ""})
    assert failure_lines(failures) == [
        "  1-3. t=1.0-3.0 s  failed pick r20-1 s1 (3 times): GRASP_FAILED (m)",
        "    4. t=   4.0 s  fault grasp_slip: r20-1"]


def test_map_and_timeline_draw_a_trace(tmp_path):
    events = _events()
    assert plot_episode_map(events, tmp_path / "map.png").stat().st_size > 10_000
    assert plot_timeline(events, tmp_path / "timeline.png").stat().st_size > 10_000


def test_video_from_the_overhead_camera(tmp_path):
    import imageio.v2 as imageio
    import pytest

    from agent.episode_video import VideoRecorder
    from domains.errors import ConfigError
    from sim.world import World

    with World(mode="kinematic") as world:  # the default arena (2015)
        with pytest.raises(ConfigError, match=r"\.gif or \.mp4"):
            VideoRecorder(world, tmp_path / "x.avi")
        for name in ("episode.gif", "episode.mp4"):
            video = VideoRecorder(world, tmp_path / name, every_s=0.5, width=120)
            for _ in range(3):
                video.capture()  # one frame per 0.5 sim s, not one per call
                world.step(60)  # 0.25 s
                video.capture()
                world.step(60)
            assert len(video.frames) == 3
            frames = imageio.mimread(video.close())
            # Nothing moved: Pillow folds identical GIF frames into one; the MP4 keeps all.
            assert len(frames) == (1 if name.endswith(".gif") else 3)
            assert frames[0].shape[:2] == (92, 120)
