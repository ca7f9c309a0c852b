"""Analytic IK: reaches graspable poses over every service-area table height, rejects the rest."""

from __future__ import annotations

import math

import numpy as np
import pytest

from domains.arena import load_arena
from domains.catalogue import load_catalogue
from sim import ik
from sim import model as m
from sim.arm import configurations
from sim.grasp import grasp_tcp_z, open_width
from sim.placement import APPROACH, table_poses


def _check(res: ik.IKResult, x: float, y: float, z: float, yaw: float) -> None:
    assert res.ok, res.reason
    assert ik.within_limits(res.q) == ""
    pos, rot = ik.forward(res.q)
    assert pos == pytest.approx((x, y, z), abs=1e-6)
    # The jaw (gripper y axis) closes along yaw + pi/2 (up to the symmetric flip).
    jaw = rot[:2, 1] / np.linalg.norm(rot[:2, 1])
    want = np.array([math.cos(yaw + math.pi / 2), math.sin(yaw + math.pi / 2)])
    assert abs(float(jaw @ want)) > 0.95
    # The approach pitch: the tool axis points down for a top-down grasp.
    if abs(abs(res.pitch) - math.pi) < 1e-9:
        assert rot[:, 2] == pytest.approx((0, 0, -1), abs=1e-6)


@pytest.mark.parametrize("height", [0.0, 0.05, 0.10, 0.15])
def test_reaches_graspable_poses_in_front_at_every_table_height(height):
    # Nav poses stand 0.35 m from the table edge. Any gripper yaw near the edge ...
    z = grasp_tcp_z(height + 0.01, 0.02, height)
    for x in np.linspace(0.37, 0.41, 5):
        for y in np.linspace(-0.12, 0.12, 7):
            for yaw in np.linspace(-math.pi, math.pi, 13):
                _check(ik.solve(x, y, z, yaw, min_z=height), x, y, z, yaw)
    # ... and deeper into the table with the yaws objects are laid out with.
    for x in np.linspace(0.37, 0.42, 6):
        for y in np.linspace(-0.10, 0.10, 5):
            for yaw in np.linspace(-0.35, 0.35, 5):
                _check(ik.solve(x, y, z, yaw, min_z=height), x, y, z, yaw)


def test_fingertips_stay_above_the_support():
    # Tilted approaches are rejected where an open fingertip would dig into the table.
    for height in (0.0, 0.15):
        for x in np.linspace(0.37, 0.5, 8):
            res = ik.solve(x, 0.1, height + 0.012, 1.2, min_z=height)
            if res.ok:
                tips = ik.chain(res.q)[5] @ ik._TIPS
                assert tips[2].min() >= height + ik.TIP_MARGIN - 1e-9


def test_reaches_every_seeded_object_pose_on_every_service_area():
    arena, cat = load_arena("2015"), load_catalogue()
    rng = np.random.default_rng(0)
    types = [cat[t] for t in ("S40_40_G", "R20", "M30")]
    for place in arena.places.values():
        if place.table is None:
            continue
        for t, (x, y, z, yaw) in zip(types, table_poses(place, types, rng), strict=True):
            c, s = math.cos(place.theta), math.sin(place.theta)
            bx, by = c * (x - place.x) + s * (y - place.y), -s * (x - place.x) + c * (y - place.y)
            byaw = yaw - place.theta
            tz = grasp_tcp_z(z, t.size[2], place.table.height)
            jaw = open_width(t.size[1])
            pre, at = ik.solve_approach(bx, by, tz, byaw, APPROACH, place.table.height, jaw)
            _check(at, bx, by, tz, byaw)
            assert pre.ok  # a straight approach along the tool axis, else from straight above


def test_platform_slots_reachable():
    for slot, (sx, sy) in m.SLOT_XY.items():
        for lift in (0.03, 0.12):
            res = ik.solve(sx, sy, m.slot_height() + lift, 0.0)
            assert res.ok, (slot, res.reason)


def test_rejects_unreachable_with_a_reason():
    far = ik.solve(1.2, 0.0, 0.05, 0.0)
    assert not far.ok and "out of reach" in far.reason
    too_high = ik.solve(0.2, 0.0, 1.2, 0.0)
    assert not too_high.ok and too_high.reason
    below_table = ik.solve(0.40, 0.0, 0.05, 0.0, min_z=0.10)
    assert not below_table.ok and "below" in below_table.reason
    # Straight up at the J1 axis but lower than the fold allows with a top-down pitch.
    under = ik.solve(m.ARM_J1[0], 0.0, -0.05, 0.0)
    assert not under.ok


def test_fixed_pitch_is_honoured_or_rejected():
    res = ik.solve(0.42, 0.0, 0.12, 0.0, pitch=math.pi)
    _check(res, 0.42, 0.0, 0.12, 0.0)
    assert res.pitch == pytest.approx(math.pi)
    assert not ik.solve(0.55, 0.0, 0.02, 0.0, pitch=math.pi).ok


def test_named_configurations_within_limits():
    configs = configurations()
    for name in ("folded", "candle", "look_at_workspace", "hold", "pre_platform_left",
                 "platform_left", "pre_platform_middle", "platform_middle",
                 "pre_platform_right", "platform_right"):
        assert ik.within_limits(configs[name]) == "", name
    # pre/at slot configurations put the TCP over the slot.
    for slot, (sx, sy) in m.SLOT_XY.items():
        short = slot.removeprefix("platform-")
        pos, _ = ik.forward(configs[f"platform_{short}"])
        assert pos[:2] == pytest.approx((sx, sy), abs=1e-6)
        assert pos[2] < ik.forward(configs[f"pre_platform_{short}"])[0][2]


def test_solve_memo_is_keyed_by_the_exact_arguments():
    """A kept answer is the one a fresh solve gives, for the very same bits only: one ulp
    away, -0.0 for 0.0 or another argument is solved again."""
    rng = np.random.default_rng(11)
    ik._SOLVED.clear()
    for x, y, z, yaw in rng.uniform((-0.3, -0.3, 0.0, -3.0), (0.5, 0.3, 0.4, 3.0), (200, 4)):
        args = (float(x), float(y), float(z), float(yaw), None, 0.05, 0.04)
        first = ik.solve(*args)
        assert ik.solve(*args) is first and first == ik._solve(*args)
        near = ik.solve(math.nextafter(args[0], 1.0), *args[1:])
        assert near is not first and near == ik._solve(math.nextafter(args[0], 1.0), *args[1:])
    zero = ik.solve(0.3, 0.0, 0.1, 0.0)
    assert ik.solve(0.3, 0.0, 0.1, -0.0) is not zero
    assert ik.solve(0.3, 0.0, 0.1, 0.0, None, 0.0, 0.03) is not zero
    # A pitch or jaw of 0 is not "none given" (the key packs None as 0).
    assert ik.solve(0.3, 0.0, 0.1, 0.0, 0.0) is not zero
    assert ik.solve(0.3, 0.0, 0.1, 0.0, None, 0.0, 0.0) is not zero
    assert ik.solve(0.3, 0.0, 0.1, 0.0, None, 0.0, None) is zero
    assert len(ik._SOLVED) <= ik.SOLVE_MEMO
