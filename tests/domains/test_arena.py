"""Tests of the arena YAML and loader: published poses, tables, walls, occupancy grid, errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from domains.arena import Arena, load_arena
from domains.errors import ConfigError
from domains.paths import domain_dir

PUBLISHED = {  # experiments-2016.md
    "START": (3.925776, -11.890519, 3.077088), "S1": (2.510854, -13.377813, -0.005268),
    "S2": (2.544332, -10.275800, -0.083287), "S3": (-1.684375, -13.444420, 3.071386),
    "S4": (-1.684657, -12.554193, 3.140368), "S5": (-1.706570, -11.809244, 3.122768),
    "S6": (-1.712864, -10.988499, 3.120443), "S7": (-1.744885, -10.208173, -3.127836),
    "EXIT": (0.532509, -9.344218, 1.533976),
}
EXTRA = ["D1", "D2", "T1", "T2", "T3", "T4", "C1", "PP1"]


@pytest.fixture(scope="module")
def arena() -> Arena:
    return load_arena()


def test_published_poses(arena: Arena) -> None:
    assert arena.name == "2015"
    for name, pose in PUBLISHED.items():
        assert arena.places[name].pose == pytest.approx(pose)
    assert set(EXTRA) <= set(arena.places)
    assert arena.resolution == 0.02


def test_service_areas_have_tables_with_every_height(arena: Arena) -> None:
    tables = arena.tables()
    assert set(tables) == set(arena.places) - {"START", "EXIT"}
    assert {round(t.height, 3) for t in tables.values()} == {0.0, 0.05, 0.10, 0.15}


def test_table_front_edge_is_just_ahead_of_the_base(arena: Arena) -> None:
    half_length = arena.robot.length / 2
    for name, table in arena.tables().items():
        place = arena.places[name]
        ahead = ((table.x - place.x) * math.cos(place.theta)
                 + (table.y - place.y) * math.sin(place.theta))
        front_edge = ahead - table.size_x / 2
        assert half_length + 0.02 <= front_edge <= half_length + 0.15, name
        assert table.yaw == pytest.approx(place.theta)


def _footprint_points(x: float, y: float, theta: float, length: float, width: float):
    us, vs = np.meshgrid(np.linspace(-length / 2, length / 2, 30),
                         np.linspace(-width / 2, width / 2, 20))
    c, s = math.cos(theta), math.sin(theta)
    return x + c * us - s * vs, y + s * us + c * vs


def test_robot_footprint_at_every_pose_is_collision_free(arena: Arena) -> None:
    grid = arena.occupancy(0.0)
    for name, place in arena.places.items():
        xs, ys = _footprint_points(place.x, place.y, place.theta,
                                   arena.robot.length, arena.robot.width)
        for x, y in zip(xs.ravel(), ys.ravel(), strict=True):
            assert grid.is_free(float(x), float(y)), (name, x, y)


def test_every_pose_is_free_in_the_inflated_grid(arena: Arena) -> None:
    grid = arena.occupancy(arena.robot.inflate)
    for name, place in arena.places.items():
        assert grid.is_free(place.x, place.y), name


def test_tables_do_not_overlap_each_other(arena: Arena) -> None:
    from domains.arena import Arena as A
    single = 0
    for name, place in arena.places.items():
        if place.table is None:
            continue
        one = A(name="one", places={name: place}, walls=[], bounds=arena.bounds,
                resolution=arena.resolution)
        single += int(one.occupancy().occupied.sum())
    tables_only = A(name="tables", places=arena.places, walls=[], bounds=arena.bounds,
                    resolution=arena.resolution)
    assert int(tables_only.occupancy().occupied.sum()) == single


def test_west_and_east_sides_and_a_doorway(arena: Arena) -> None:
    west = [arena.places[f"S{i}"].x for i in range(3, 8)]
    assert all(-1.8 < x < -1.6 for x in west)
    assert all(arena.places[n].x > 2.0 for n in ("START", "S1", "S2"))
    grid = arena.occupancy(0.0)
    exit_ = arena.places["EXIT"]
    assert grid.is_free(exit_.x, -8.85)  # the doorway in the north wall
    assert not grid.is_free(exit_.x - 1.0, -8.85)
    assert not grid.is_free(0.5, -13.0)  # the divider


def test_occupancy_grid_geometry_and_cache(arena: Arena) -> None:
    grid = arena.occupancy(0.1)
    assert arena.occupancy(0.1) is grid
    assert grid.shape == (285, 370)
    assert grid.origin == (-2.70, -14.40)
    row, col = grid.world_to_cell(1.234, -12.345)
    x, y = grid.cell_to_world(row, col)
    assert abs(x - 1.234) <= 0.01 and abs(y - -12.345) <= 0.01
    assert not grid.in_bounds(*grid.world_to_cell(-10.0, 0.0))
    assert not grid.is_free(-10.0, 0.0)
    inflated = arena.occupancy(0.3).occupied
    assert inflated.sum() > grid.occupied.sum() > arena.occupancy(0.0).occupied.sum()
    with pytest.raises(ValueError):
        grid.occupied[0, 0] = True  # read-only: shared through the cache


def test_load_by_path_and_unknown_name(tmp_path: Path) -> None:
    src = domain_dir() / "arena-2015.yaml"
    copy = tmp_path / "mine.yaml"
    copy.write_text(src.read_text())
    assert load_arena(copy).places.keys() == load_arena("2015").places.keys()
    with pytest.raises(ConfigError, match=r"arena 'nosuch'.*known arenas: 2015"):
        load_arena("nosuch")


@pytest.mark.parametrize(("yaml_text", "match"), [
    ("name: x\nresolution: 0.02\nplaces: {}\n", r"bad\.yaml: bounds: missing"),
    ("name: x\nresolution: 0.02\nbounds: {x_min: 0, y_min: 0, x_max: 1, y_max: 1}\n"
     "places:\n  START: {x: 0.5, y: 0.5}\n  EXIT: {x: 0.5, y: 0.5, theta: 0}\n",
     r"bad\.yaml: places\.START\.theta: missing"),
    ("name: x\nresolution: 0.02\nbounds: {x_min: 0, y_min: 0, x_max: 1, y_max: 1}\n"
     "places:\n  START: {x: 0.5, y: 0.5, theta: 0}\n  EXIT: {x: 0.5, y: 0.5, theta: 0}\n"
     "  S1: {x: 0.5, y: zero, theta: 0}\n",
     r"bad\.yaml: places\.S1\.y: expected a number, got 'zero'"),
    ("name: x\nresolution: 0.02\nbounds: {x_min: 0, y_min: 0, x_max: 1, y_max: 1}\n"
     "places:\n  START: {x: 0.5, y: 0.5, theta: 0}\n",
     r"bad\.yaml: places\.EXIT: missing"),
    ("name: x\nresolution: 0.02\nbounds: {x_min: 0, y_min: 0, x_max: 1, y_max: 1}\n"
     "places:\n  START: {x: 0.5, y: 0.5, theta: 0}\n  EXIT: {x: 0.5, y: 0.5, theta: 0}\n"
     "walls:\n  - {x: 0, y: 0, size_x: -1, size_y: 1}\n",
     r"bad\.yaml: walls\[0\]\.size_x: must be >= 0"),
    ("name: [unclosed\n", r"bad\.yaml:\d+:\d+: not valid YAML"),
])
def test_malformed_arena_names_file_and_key(tmp_path: Path, yaml_text: str, match: str) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml_text)
    with pytest.raises(ConfigError, match=match):
        load_arena(bad)
