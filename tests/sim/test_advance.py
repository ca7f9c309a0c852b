"""Kinematic jumps (World.advance): the same end states as stepping, far fewer updates; the
base's precomputed track against the stepped control law; dynamic mode still steps once."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim import base_controller as bc
from sim.world import World


def _ticks_until_idle(w: World, jump: bool, cap: int = 200_000) -> int:
    ticks = 0
    while any(c.status.running for c in (w.base, w.arm, w.gripper)) and w.steps < cap:
        if jump:
            w.advance(cap)
        else:
            w.step()
        ticks += 1
    return ticks


def test_arm_jump_lands_where_steps_land():
    ends = []
    for jump in (False, True):
        with World(mode="kinematic", seed=1) as w:
            w.arm.command_config("look_at_workspace")
            ticks = _ticks_until_idle(w, jump)
            ends.append((np.array(w.robot.arm_q()), w.steps, ticks, w.arm.status.state))
    (q_step, steps_a, ticks_a, state_a), (q_jump, steps_b, ticks_b, state_b) = ends
    assert state_a == state_b == "DONE"
    assert np.allclose(q_step, q_jump, atol=1e-9)
    assert steps_a == steps_b  # the jump ends on the very step the arm arrives
    assert ticks_b == 1 and ticks_a == steps_a


def test_gripper_jump_finishes_a_close_in_one_update():
    with World(mode="kinematic", seed=1) as w:
        w.gripper.close()
        steps_left = w.gripper.steps_left()
        assert steps_left is not None and steps_left > 100
        assert w.advance(10**6) == steps_left
        assert w.gripper.status.state == "DONE" and max(w.robot.finger_q()) < 2e-4


def test_base_track_matches_the_stepped_law(monkeypatch):
    """The precomputed 20 Hz track against the 240 Hz stepped controller: same goal pose
    (within the controller's tolerances), sim time and distance within 3 %."""
    results = {}
    for tracked in (True, False):
        if not tracked:
            monkeypatch.setattr(bc.BaseController, "_trackable", lambda self: False)
        with World(mode="kinematic", seed=2) as w:
            w.base.command_place("S3")
            assert (w.base._track is not None) == tracked
            ticks = _ticks_until_idle(w, jump=True)
            results[tracked] = (w.robot.base_pose(), w.time, w.base.distance_m, ticks,
                                w.base.status.state)
    (pose_t, time_t, dist_t, ticks_t, state_t), (pose_s, time_s, dist_s, ticks_s, state_s) = (
        results[True], results[False])
    assert state_t == state_s == "DONE"
    assert math.dist(pose_t[:2], pose_s[:2]) < 2 * bc.POS_TOL
    assert abs(time_t - time_s) / time_s < 0.03
    assert abs(dist_t - dist_s) / dist_s < 0.03
    # the stepped law runs ahead up to each 10 Hz platform check (24 steps)
    assert ticks_t == 1 and ticks_s > 1000 / 24


def test_track_stops_at_a_collision(monkeypatch):
    """A footprint that touches the arena somewhere on the track ends it FAILED COLLISION
    there (the stepped law would have stopped at the same spot)."""
    # a fresh route: a kept one takes its collision test from its memo (the same bodies)
    monkeypatch.setattr(bc, "_ROUTES", type(bc._ROUTES)())
    with World(mode="kinematic", seed=2) as w:
        calls = {"n": 0}
        real = w.base_in_collision

        def collide_late() -> bool:
            calls["n"] += 1
            return calls["n"] > 20 or real()

        monkeypatch.setattr(w, "base_in_collision", collide_late)
        w.base.command_place("S3")
        track = w.base._track
        assert track is not None and track[-1][4].reason == "COLLISION"
        w.advance(10**6)
        assert w.base.status.state == "FAILED" and w.base.status.reason == "COLLISION"


def test_near_an_obstacle_the_track_hands_over_to_the_stepped_law():
    """An obstacle on the way: the track ends RUNNING a laser's reach before it and the
    law goes on stepped (laser on) from that state; far away it changes nothing."""
    from sim import scene

    with World(mode="kinematic", seed=2) as w:
        w.base.command_place("S3")
        full = len(w.base._track)
        mx, my = w.base.path[len(w.base.path) // 2]
    with World(mode="kinematic", seed=2) as w:
        far = scene.spawn_obstacle(w.client, w.arena.bounds[0] - 5.0, w.arena.bounds[1] - 5.0)
        w.obstacles.append((far, 1e9))
        w.base.command_place("S3")
        assert len(w.base._track) == full
    with World(mode="kinematic", seed=2) as w:
        w.base.command_place("S3")
        w.base.stop()
        w.obstacles.append((scene.spawn_obstacle(w.client, mx, my), 1e9))
        w.base.command_place("S3")
        track = w.base._track
        assert track is not None and len(track) < full and track[-1][4].state == "RUNNING"
        last = track[-1]
        assert math.hypot(last[0] - mx, last[1] - my) >= bc.NEAR_UNMAPPED_M - 0.05
        w.advance(10**6)
        assert w.base._track is None and w.base.status.running
        # the stepped law's next update: on the next 20 Hz step of the world
        assert w.base.steps_left() == bc.TRACK_STEPS - w.steps % bc.TRACK_STEPS
        assert w.base._phase == last[5][2] and w.base._idx == last[5][1]


def _stepped_run(monkeypatch, one_step: bool, setup) -> tuple:
    """Drive with the law stepped (no track): run ahead (the default) or, with `one_step`,
    one advance() per law update with every pybullet test (the way before run-ahead)."""
    with monkeypatch.context() as mp:
        mp.setattr(bc.BaseController, "_trackable", lambda self: False)
        if one_step:
            mp.setattr(bc.BaseController, "stepped", lambda self: False)
        with World(mode="kinematic", seed=2) as w:
            setup(w)
            ticks = _ticks_until_idle(w, jump=True, cap=20_000)
            return (w.state_hash(), w.steps, w.base.distance_m, w.base.status, ticks)


def _drive_to_s3(w: World, blocked: bool) -> None:
    """Command a drive to S3; `blocked`: with an obstacle half way along its path."""
    from sim import scene

    if blocked:
        w.base.command_place("S3")
        mx, my = w.base.path[len(w.base.path) // 2]
        w.base.stop()
        w.obstacles.append((scene.spawn_obstacle(w.client, mx, my), 1e9))
    w.base.command_place("S3")


@pytest.mark.parametrize("case", ["free", "blocked", "collision"])
def test_running_ahead_is_stepping_one_step_at_a_time(monkeypatch, case):
    """The stepped law run ahead gives bit for bit the states, times, distance and status
    that one advance() per law update gives: on a free route, against an obstacle on the path
    (the laser stops it: BLOCKED) and a velocity move into a table (each colliding step
    is undone, the move ends DONE where the table stopped it)."""
    def setup(w: World) -> None:
        if case == "collision":
            w.base.command_velocity(0.4, 0.0, 0.0, 30.0)
        else:
            _drive_to_s3(w, case == "blocked")

    ahead = _stepped_run(monkeypatch, False, setup)
    steps = _stepped_run(monkeypatch, True, setup)
    assert ahead[:4] == steps[:4]
    assert ahead[3].state == ("FAILED" if case == "blocked" else "DONE")
    if case == "blocked":
        assert ahead[3].reason == "BLOCKED"
    if case == "collision":
        assert ahead[2] < 0.4 * 30.0 - 5.0  # the table stopped it
    # running ahead reaches each 10 Hz platform check in one advance(): a drive's law is
    # updated twice per check (20 Hz), a velocity move's on every step
    assert ahead[4] * (10 if case == "collision" else 1.5) < steps[4]


@pytest.mark.parametrize("case", ["free", "blocked"])
def test_the_20_hz_stepped_law_ends_where_the_240_hz_law_ends(monkeypatch, case):
    """Kinematic mode steps the law of a drive at 20 Hz where it has no track: the same end
    (status, goal pose within the controller's tolerances, sim time and distance within
    3 %) as the law updated on every 1/240 s step (`World.step`)."""
    monkeypatch.setattr(bc.BaseController, "_trackable", lambda self: False)
    ends = []
    for jump in (True, False):
        with World(mode="kinematic", seed=2) as w:
            _drive_to_s3(w, case == "blocked")
            _ticks_until_idle(w, jump=jump, cap=20_000)
            ends.append((w.robot.base_pose(), w.time, w.base.distance_m, w.base.status))
    (pose_a, time_a, dist_a, st_a), (pose_b, time_b, dist_b, st_b) = ends
    assert (st_a.state, st_a.reason) == (st_b.state, st_b.reason) == (
        ("FAILED", "BLOCKED") if case == "blocked" else ("DONE", ""))
    assert math.dist(pose_a[:2], pose_b[:2]) < (2 * bc.POS_TOL if case == "free" else 0.03)
    assert abs(time_a - time_b) / time_b < 0.03
    assert abs(dist_a - dist_b) / dist_b < 0.03


@pytest.mark.parametrize("n", [1, 50])
def test_dynamic_mode_advance_is_one_step(n):
    with World(mode="dynamic", seed=1) as w:
        w.arm.command_config("look_at_workspace")
        assert w.advance(n) == 1 and w.steps == 1


def test_clearance_only_clears_poses_pybullet_finds_free():
    """Where `Clearance` says the footprint is surely free, pybullet's collision test finds
    nothing at any heading; and it does clear most of the open floor."""
    rng = np.random.default_rng(5)
    with World(mode="kinematic", seed=2) as w:
        clearance = bc.Clearance.of(w.arena)
        x0, y0, x1, y1 = w.arena.bounds
        cleared = 0
        for x, y, th in zip(rng.uniform(x0, x1, 3000), rng.uniform(y0, y1, 3000),
                            rng.uniform(-math.pi, math.pi, 3000), strict=True):
            if clearance.clear(float(x), float(y)):
                cleared += 1
                w.robot.set_base_pose(float(x), float(y), float(th))
                assert not w.base_in_collision(), (x, y, th)
        assert cleared > 600  # a third of the arena is open floor


def test_a_kept_route_gives_the_track_a_fresh_plan_gives(monkeypatch):
    """The second command from the same pose to the same goal reuses the route (no new
    path search) and gets the very track a fresh plan gives, its distances summed from
    this command's own odometer."""
    monkeypatch.setattr(bc, "_ROUTES", type(bc._ROUTES)())

    def track(odometer: float) -> list:
        with World(mode="kinematic", seed=2) as w:
            w.base.distance_m = odometer
            w.base.command_place("S3")
            return list(w.base._track)

    first = track(0.0)
    monkeypatch.setattr(bc, "_ROUTES", type(bc._ROUTES)())
    fresh = track(1.2345678)
    assert len(bc._ROUTES) == 1

    def no_search(*_args):
        raise AssertionError("the kept route was not used")

    monkeypatch.setattr(bc.BaseController, "_route", no_search)
    kept = track(1.2345678)
    assert kept == fresh and [r[:3] for r in kept] == [r[:3] for r in first]


def test_out_of_sight_only_where_the_blocked_check_finds_nothing():
    """Where `_out_of_sight` says the blocked check cannot count anything (so running ahead
    casts no rays), the check itself (laser returns and proximity field) finds nothing, for
    poses and directions of travel around an obstacle and an object on the floor."""
    import pybullet as p

    from sim import scene

    rng = np.random.default_rng(11)
    with World(mode="kinematic", seed=2) as w:
        open_floor = w.arena.occupancy(1.0)  # far from walls and tables
        x0, y0, x1, y1 = w.arena.bounds
        mx, my = next((float(x), float(y)) for x in np.arange(x0, x1, 0.1)
                      for y in np.arange(y0, y1, 0.1)
                      if open_floor.is_free(x, y) and open_floor.is_free(x + 0.2, y + 0.9))
        w.obstacles.append((scene.spawn_obstacle(w.client, mx, my), 1e9))
        obj = next(iter(w.populate({"S3": ["CONTAINER_B"]}).values()))  # 7 cm tall
        p.resetBasePositionAndOrientation(obj.body, (mx + 0.2, my + 0.9, 0.036), (0, 0, 0, 1),
                                          physicsClientId=w.client)
        base = w.base
        base._near_obstacles()
        base._seeable = base._in_laser_plane()
        assert any(not seen[3] for seen in base._seeable)  # the floor object counts
        skipped = seen_any = 0
        for k in range(1500):
            cx, cy = (mx, my) if k % 2 else (mx + 0.2, my + 0.9)  # around either
            x, y = cx + rng.uniform(-1.3, 1.3), cy + rng.uniform(-1.3, 1.3)
            th, a = rng.uniform(-math.pi, math.pi, 2)
            w.robot.set_base_pose(float(x), float(y), float(th))
            base._sensed = [float(x), float(y), float(th)]
            d = np.array([math.cos(a), math.sin(a)])
            seen = base._obstacle_ahead(d)
            seen_any += seen
            if base._out_of_sight(float(d[0]), float(d[1])):
                skipped += 1
                assert not seen, (x, y, th, a)
        base._sensed = None
        assert seen_any > 50 and skipped > 300


def test_a_base_waiting_before_an_obstacle_checks_once_per_pose(monkeypatch):
    """Running ahead, the repeated blocked checks of a base standing before an obstacle come
    from `_seen` (one ray cast per pose and direction in a run): the run ends bit for bit
    where it ends when every check casts its rays, with far fewer casts."""

    class Forgetful(dict):
        def __setitem__(self, key, value) -> None:
            pass

    calls = []
    plain = bc.BaseController._obstacle_ahead

    def counted(self, direction, forget=False):
        calls.append((self.robot.base_pose(), tuple(direction)))
        if forget:
            self._seen = Forgetful()  # the run's remaining checks all cast their rays
        return plain(self, direction)

    monkeypatch.setattr(bc.BaseController, "_obstacle_ahead", counted)
    kept = _stepped_run(monkeypatch, False, lambda w: _drive_to_s3(w, True))
    cast = list(calls)
    calls.clear()
    monkeypatch.setattr(bc.BaseController, "_obstacle_ahead",
                        lambda self, d: counted(self, d, forget=True))
    every = _stepped_run(monkeypatch, False, lambda w: _drive_to_s3(w, True))
    assert kept == every and kept[3].reason == "BLOCKED"
    assert set(calls) == set(cast) and len(calls) > len(cast)


def test_corridor_rays_keeps_every_ray_that_reaches_the_corridor():
    """A ray `corridor_rays` drops has no point, up to its reach, inside the corridor the
    blocked check counts (sampled every mm); it drops most rays of the back scanner."""
    rng = np.random.default_rng(3)
    angles = np.linspace(-math.pi / 2, math.pi / 2, 181)[::2]
    lx, ly = bc.m.BASE_COLLISION[0] / 2, bc.m.BASE_COLLISION[1] / 2
    r = np.linspace(0.0, bc.BLOCK_SCAN_RANGE, 901)
    kept = total = 0
    for k in range(400):
        a = rng.uniform(-math.pi, math.pi) if k % 4 else math.pi / 2 * (k // 4 % 4)
        d = np.array([math.cos(a), math.sin(a)])
        ahead, side = abs(lx * d[0]) + abs(ly * d[1]), abs(lx * d[1]) + abs(ly * d[0])
        for (ox, oy, _), yaw in ((bc.m.LASER_FRONT, 0.0), (bc.m.LASER_BACK, math.pi)):
            sel = bc.corridor_rays(ox, oy, angles + yaw, d, ahead, side)
            kept += int(sel.sum())
            total += len(sel)
            px = ox + r[None, :] * np.cos(angles + yaw)[:, None]
            py = oy + r[None, :] * np.sin(angles + yaw)[:, None]
            along, lateral = px * d[0] + py * d[1], -px * d[1] + py * d[0]
            inside = ((along > ahead) & (along < ahead + bc.BLOCK_RANGE)
                      & (np.abs(lateral) < side)).any(axis=1)
            assert not (inside & ~sel).any(), (a, yaw)
    assert kept < total / 2


def test_the_blocked_check_casting_corridor_rays_finds_what_all_rays_find(monkeypatch):
    """`_obstacle_ahead` casting only `corridor_rays` answers as with all rays (the plain
    check), around an obstacle, a floor object and the arena's tables; a selected scan
    gives the same ranges as those rays of the whole scan."""
    import pybullet as p

    from sim import scene

    rng = np.random.default_rng(12)
    with World(mode="kinematic", seed=2) as w:
        open_floor = w.arena.occupancy(1.0)
        x0, y0, x1, y1 = w.arena.bounds
        mx, my = next((float(x), float(y)) for x in np.arange(x0, x1, 0.1)
                      for y in np.arange(y0, y1, 0.1)
                      if open_floor.is_free(x, y) and open_floor.is_free(x + 0.2, y + 0.9))
        w.obstacles.append((scene.spawn_obstacle(w.client, mx, my), 1e9))
        obj = next(iter(w.populate({"S3": ["CONTAINER_B"]}).values()))
        p.resetBasePositionAndOrientation(obj.body, (mx + 0.2, my + 0.9, 0.036), (0, 0, 0, 1),
                                          physicsClientId=w.client)
        places = [(pl.x, pl.y) for pl in w.arena.places.values()]
        seen_any = 0
        for k in range(600):
            cx, cy = ((mx, my), (mx + 0.2, my + 0.9), places[k % len(places)])[k % 3]
            x, y = cx + rng.uniform(-0.9, 0.9), cy + rng.uniform(-0.9, 0.9)
            th, a = rng.uniform(-math.pi, math.pi, 2)
            w.robot.set_base_pose(float(x), float(y), float(th))
            d = np.array([math.cos(a), math.sin(a)])
            monkeypatch.setattr(bc.BaseController, "prune_rays", False)
            plain = w.base._obstacle_ahead(d)
            monkeypatch.setattr(bc.BaseController, "prune_rays", True)
            assert w.base._obstacle_ahead(d) == plain, (x, y, th, a)
            seen_any += plain
            if k % 50 == 0:
                sel = rng.uniform(size=91) < 0.4
                for which in ("front", "back"):
                    full, angles = w.laser.scan_with_angles(which, bc.BLOCK_SCAN_RANGE, 2)
                    part, part_angles = w.laser.scan_with_angles(which, bc.BLOCK_SCAN_RANGE,
                                                                 2, sel)
                    assert np.array_equal(part, full[sel])
                    assert np.array_equal(part_angles, angles[sel])
        assert seen_any > 40


def test_a_kept_route_takes_its_collision_test_only_among_the_same_bodies(monkeypatch):
    """A kept route's collision test (`_clear_rows`) is taken from its memo only among the
    same bodies at the same poses, and gives the track the full test gives: with an
    obstacle near the path (the track is cut), with it elsewhere (tested again), and with
    a collision on the way (the track ends FAILED COLLISION at the same row)."""
    from sim import scene

    with World(mode="kinematic", seed=2) as w:
        w.base.command_place("S3")
        path = list(w.base.path)
    spots = [path[len(path) // 2], path[len(path) // 3]]
    plain = bc.BaseController._first_collision
    calls = {"n": 0}

    def counted(self, start, rows):
        calls["n"] += 1
        return plain(self, start, rows)

    monkeypatch.setattr(bc.BaseController, "_first_collision", counted)

    def track(spot, fresh: bool) -> list:
        if fresh:
            monkeypatch.setattr(bc, "_ROUTES", type(bc._ROUTES)())
        with World(mode="kinematic", seed=2) as w:
            if spot is not None:
                w.obstacles.append((scene.spawn_obstacle(w.client, *spot), 1e9))
            w.base.command_place("S3")
            return list(w.base._track)

    for spot in (spots[0], spots[1], None):
        fresh = track(spot, True)
        n = calls["n"]
        assert track(spot, False) == fresh and calls["n"] == n  # from the memo
    # another obstacle pose: tested again, as a fresh plan tests it
    track(spots[0], True)
    n = calls["n"]
    kept = track(spots[1], False)
    assert calls["n"] == n + 1 and kept == track(spots[1], True)
    # a collision on the way (late on the track): the kept route ends where the test did
    real = World.base_in_collision
    seen = {"n": 0}

    def collide_late(self) -> bool:
        seen["n"] += 1
        return seen["n"] > 20 or real(self)

    monkeypatch.setattr(World, "base_in_collision", collide_late)
    fresh = track(None, True)
    assert fresh[-1][4].reason == "COLLISION"
    n = calls["n"]
    assert track(None, False) == fresh and calls["n"] == n


def test_pose_clearance_only_clears_poses_pybullet_finds_free():
    """Where `Clearance.clear_pose` says the footprint at a heading is farther than the
    slack from every wall and table, pybullet's collision test finds nothing; near the
    tables it clears many poses the heading-free `clear` does not, and none that touch."""
    rng = np.random.default_rng(7)
    with World(mode="kinematic", seed=2) as w:
        clearance = bc.Clearance.of(w.arena)
        places = [(pl.x, pl.y) for pl in w.arena.places.values()]
        extra = touching = 0
        for k in range(3000):
            cx, cy = places[k % len(places)]
            x, y = cx + rng.uniform(-0.8, 0.8), cy + rng.uniform(-0.8, 0.8)
            th = rng.uniform(-math.pi, math.pi)
            w.robot.set_base_pose(float(x), float(y), float(th))
            hit = w.base_in_collision()
            touching += hit
            if clearance.clear_pose(float(x), float(y), float(th)):
                assert not hit, (x, y, th)
                extra += not clearance.clear(float(x), float(y))
            else:
                assert not clearance.clear(float(x), float(y))
        assert extra > 100 and touching > 100
