"""The base controller's map shortcuts give the plain computation's answers: the footprint
table (`Footprint.free_table`, perimeter points pruned by clearance) against testing every
perimeter point at every heading."""

from __future__ import annotations

import math

import numpy as np
import pytest

from domains.arena import load_arena
from sim import base_controller as bc


def _plain_free_table(fp: bc.Footprint, pts: np.ndarray, hs: np.ndarray) -> np.ndarray:
    """Every perimeter point of every pose looked up in the grid (the original code)."""
    c, s = np.cos(hs)[None, :, None], np.sin(hs)[None, :, None]
    u, v = fp.pts[:, 0][None, None, :], fp.pts[:, 1][None, None, :]
    wx = pts[:, 0][:, None, None] + c * u - s * v
    wy = pts[:, 1][:, None, None] + s * u + c * v
    inside, occ = bc.grid_cells(fp.grid, wx, wy)
    return np.all(inside & ~occ, axis=2)


def _plain_in_chunks(fp: bc.Footprint, pts: np.ndarray, hs: np.ndarray) -> np.ndarray:
    return np.concatenate([_plain_free_table(fp, pts[i:i + 100], hs)
                           for i in range(0, len(pts), 100)])


@pytest.mark.parametrize("margin", [bc.FOOTPRINT_MARGIN, 0.0, 0.1])
def test_free_table_is_the_full_perimeter_test(margin):
    arena = load_arena("2015")
    fp = bc.Footprint(arena, margin)
    rng = np.random.default_rng(3)
    x0, y0, x1, y1 = arena.bounds
    # the whole arena and beyond its edges, and points along walls and tables
    pts = np.stack([rng.uniform(x0 - 0.4, x1 + 0.4, 1500),
                    rng.uniform(y0 - 0.4, y1 + 0.4, 1500)], 1)
    boxes = [*arena.walls, *arena.tables().values()]
    near = np.array([(b.x + rng.normal(0, 0.3), b.y + rng.normal(0, 0.3))
                     for b in boxes for _ in range(20)])
    pts = np.concatenate([pts, near])
    fine = np.array([-math.pi + 2 * math.pi * k / 72 for k in range(72)])
    odd = rng.uniform(-math.pi, math.pi, 7)
    for hs in (fine, odd):
        got = fp.free_table(pts, hs)
        want = _plain_in_chunks(fp, pts, hs)
        assert np.array_equal(got, want)
        assert 0 < got.sum() < got.size  # both answers occur


def _plain_occupied(arena, inflate_m: float) -> np.ndarray:
    """Every box tested at every cell (the original rasteriser)."""
    x_min, y_min, x_max, y_max = arena.bounds
    cols = round((x_max - x_min) / arena.resolution)
    rows = round((y_max - y_min) / arena.resolution)
    gx, gy = np.meshgrid(x_min + (np.arange(cols) + 0.5) * arena.resolution,
                         y_min + (np.arange(rows) + 0.5) * arena.resolution)
    occupied = np.zeros((rows, cols), dtype=bool)
    for cx, cy, sx, sy, yaw in arena.boxes():
        c, s = math.cos(yaw), math.sin(yaw)
        dx, dy = gx - cx, gy - cy
        du = np.maximum(np.abs(c * dx + s * dy) - sx / 2.0, 0.0)
        dv = np.maximum(np.abs(-s * dx + c * dy) - sy / 2.0, 0.0)
        occupied |= (du * du + dv * dv) <= inflate_m * inflate_m + 1e-12
    return occupied


def _plain_clear(arena) -> list:
    """`Clearance`'s table from every box's distance at every cell."""
    x0, y0, x1, y1 = arena.bounds
    res = arena.resolution
    cols, rows = math.ceil((x1 - x0) / res), math.ceil((y1 - y0) / res)
    gx, gy = np.meshgrid(x0 + (np.arange(cols) + 0.5) * res, y0 + (np.arange(rows) + 0.5) * res)
    dist = np.full((rows, cols), np.inf)
    for cx, cy, sx, sy, yaw in arena.boxes():
        c, s = math.cos(yaw), math.sin(yaw)
        du = np.maximum(np.abs(c * (gx - cx) + s * (gy - cy)) - sx / 2.0, 0.0)
        dv = np.maximum(np.abs(-s * (gx - cx) + c * (gy - cy)) - sy / 2.0, 0.0)
        dist = np.minimum(dist, np.hypot(du, dv))
    reach = math.hypot(bc.m.BASE_COLLISION[0] / 2, bc.m.BASE_COLLISION[1] / 2) + bc.CLEAR_SLACK
    return (dist - res * math.sqrt(0.5) > reach).tolist()


def _turned(arena, yaw: float):
    """The arena with every wall turned by `yaw` about its centre (boxes at odd angles)."""
    import dataclasses

    walls = tuple(dataclasses.replace(w, yaw=w.yaw + yaw) for w in arena.walls)
    return dataclasses.replace(arena, walls=walls, _grids={})


@pytest.mark.parametrize("yaw", [0.0, 0.37])
def test_windowed_rasterising_and_clearance_are_the_full_grid_computation(yaw):
    arena = _turned(load_arena("2015"), yaw)
    for inflate in (0.0, 0.012, 0.06, arena.robot.inflate, 0.5):
        got = arena.occupancy(inflate).occupied
        assert np.array_equal(got, _plain_occupied(arena, inflate)), inflate
    key = bc._arena_key(arena)
    assert bc.Clearance(*key[:3])._free == _plain_clear(arena)
