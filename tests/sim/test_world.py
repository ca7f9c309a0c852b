"""World building, naming, sensors, pictures, determinism (same seed, same state hash), bench."""

from __future__ import annotations

import argparse
import json
import math

import numpy as np
import pytest

from agent.bench import sim as bench
from domains.arena import load_arena
from domains.errors import SimError
from sim.world import World

INITIAL = {"S1": ["R20", "M20", "R20"], "S2": ["F20_20_B", "CONTAINER_B"]}


def _activity(w: World, steps: int) -> None:
    """Drive, move the arm and the gripper at once for `steps` steps."""
    w.base.command_place("S2")
    w.arm.command_config("look_at_workspace")
    w.gripper.close()
    w.step(steps)


@pytest.mark.parametrize("mode", ["dynamic", "kinematic"])
def test_same_seed_same_state_hash(mode):
    hashes = []
    for _ in range(2):
        with World(mode=mode, seed=7, faults="harsh") as w:
            w.populate(INITIAL)
            _activity(w, 600)
            hashes.append(w.state_hash())
            events = [(e.time, e.kind, e.detail) for e in w.events]
    assert hashes[0] == hashes[1]
    with World(mode=mode, seed=8, faults="harsh") as w:
        w.populate(INITIAL)
        _activity(w, 600)
        assert w.state_hash() != hashes[0]
    assert isinstance(events, list)


def test_rebuild_repeats_the_world():
    with World(mode="dynamic", seed=3) as w:
        w.populate(INITIAL)
        start = w.state_hash()
        _activity(w, 300)
        after = w.state_hash()
        w.rebuild()
        assert w.state_hash() == start
        _activity(w, 300)
        assert w.state_hash() == after


def test_populate_names_places_and_errors():
    with World(mode="kinematic", seed=0) as w:
        made = w.populate(INITIAL)
        assert sorted(made) == ["container_b-1", "f20_20_b-1", "m20-1", "r20-1", "r20-2"]
        assert {n: w.object_place(n) for n in made} == {
            "r20-1": "S1", "m20-1": "S1", "r20-2": "S1", "f20_20_b-1": "S2",
            "container_b-1": "S2"}
        more = w.populate({"S3": ["V20"]})  # alias of R20: counting continues
        assert list(more) == ["r20-3"]
        with pytest.raises(SimError, match="'S99'"):
            w.populate({"S99": ["R20"]})
        with pytest.raises(SimError, match="'BANANA'"):
            w.populate({"S1": ["BANANA"]})
        with pytest.raises(SimError, match="start place"):
            World(start="NOWHERE")
    with pytest.raises(SimError, match="fidelity mode"):
        World(mode="fast")


def test_robot_starts_at_start_folded_and_open():
    with World(mode="dynamic", seed=0) as w:
        x, y, th = w.robot.base_pose()
        assert (x, y, th) == pytest.approx(w.arena.places["START"].pose)
        w.step(240)  # the arm holds its folded pose against gravity
        assert w.arm.joints() == pytest.approx((0.0100693, 0.0100693, -0.015708, 0.0221239,
                                                0.11062), abs=0.02)
        assert w.robot.base_pose()[:2] == pytest.approx((x, y), abs=1e-3)


def test_laser_sees_walls_at_their_distance():
    with World(mode="kinematic", seed=0) as w:
        w.robot.set_base_pose(3.5, -11.5, 0.0)  # facing the east wall (inner face x = 4.50)
        front = w.laser.scan("front")
        assert front.shape == (181,)
        laser_x = 3.5 + 0.30
        assert front[90] == pytest.approx(4.50 - laser_x, abs=0.01)
        back = w.laser.scan("back")
        assert back.min() > 0.3
        assert np.all(front <= w.laser.max_range)


def test_perception_platform_and_camera(tmp_path):
    with World(mode="kinematic", seed=4) as w:
        w.populate({"S1": ["R20", "M30"]})
        w.robot.set_base_pose(*w.arena.places["S1"].pose)
        w.arm.command_config("look_at_workspace")
        w.run_until_idle(10)
        # From the middle view the R20 is cut off at the image border: too little of it to
        # tell, so it is "unknown", not a guess; the left view shows it whole.
        seen = {r.truth: r for r in w.perception.perceive()}
        assert (seen["m30-1"].type, seen["r20-1"].type) == ("M30", "unknown")
        w.arm.command_config("look_at_workspace_left")
        w.run_until_idle(10)
        seen = {r.truth: r for r in w.perception.perceive()}
        assert (seen["m30-1"].type, seen["r20-1"].type) == ("M30", "R20")
        for r in seen.values():
            true = w.object_pose(r.truth)
            assert math.hypot(r.pose.x - true.x, r.pose.y - true.y) < 0.005  # the camera alone
            assert r.pixels >= 12
        frame = w.camera.render(160, 120)
        assert frame.rgb.shape == (120, 160, 3) and frame.seg.shape == (120, 160)
        assert w.platform.contents() == dict.fromkeys(
            ("platform-left", "platform-middle", "platform-right"))
        w.put_on_slot("m30-1", "platform-right")
        assert w.platform.contents()["platform-right"] == "m30-1"
        assert w.object_place("m30-1") == "platform-right"
        for view in ("overview", "robot", "arm"):
            path = w.snapshot(tmp_path / f"{view}.png", view=view, width=160, height=120)
            assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_kinematic_riders_follow_the_base():
    with World(mode="kinematic", seed=0) as w:
        w.populate({"S1": ["S40_40_G"]})
        w.put_on_slot("s40_40_g-1", "platform-left")
        w.base.command_place("S2")
        w.run_until_idle(60)
        assert w.base.status.done
        assert w.object_place("s40_40_g-1") == "platform-left"


def test_bench_measures(capsys):
    figures = bench.measure(runs=1, steps=120)
    for key in ("dynamic_steps_per_s", "kinematic_steps_per_s", "camera_frame_ms"):
        assert figures[key] > 0
    assert figures["objects"] == 12
    assert bench.run(argparse.Namespace(json=True, runs=1, steps=60)) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"dynamic_steps_per_s", "kinematic_steps_per_s", "camera_frame_ms"} <= set(out)


def test_kinematic_release_just_inside_a_table_top_lands_on_the_table():
    """A guarded lower can leave the object's centre a hair below the top: the drop ray
    then starts inside the table, and the object must still rest on it (not the floor)."""
    import pybullet as p

    with World(mode="kinematic", seed=0) as w:
        (name,) = w.populate({"S1": ["F20_20_G"]})
        table = w.arena.places["S1"].table
        pose = w.object_pose(name)
        sunk = table.height + w.catalogue["F20_20_G"].size[2] / 2 - 0.012
        p.resetBasePositionAndOrientation(w.objects[name].body, (pose.x, pose.y, sunk),
                                          (0, 0, 0, 1), physicsClientId=w.client)
        w.on_release(name)
        assert w.object_place(name) == "S1"
        assert w.object_pose(name).z > table.height


def test_world_takes_the_arena_object_it_is_given_not_a_name():
    arena = load_arena("2015")
    with World(arena=arena, mode="kinematic", seed=0) as w:
        assert w.arena is arena
    with pytest.raises(SimError, match="takes an Arena"):
        World(arena="2015")


def test_a_closed_kinematic_world_hands_its_emptied_client_to_the_next():
    """A kinematic world's headless client is reset and reused by the next kinematic world
    of the process, which builds the same state as on a fresh client; dynamic worlds
    always connect afresh."""
    import sim.world as sw

    with World(mode="kinematic", seed=4) as first:
        first.populate({"S1": ["R20", "M20"]})
        client, fresh = first.client, first.state_hash()
    assert client in sw._IDLE_CLIENTS
    with World(mode="kinematic", seed=4) as again:
        again.populate({"S1": ["R20", "M20"]})
        assert again.client == client and again.state_hash() == fresh
    with World(mode="dynamic", seed=4) as dyn:
        assert dyn.client != client
    assert client in sw._IDLE_CLIENTS
