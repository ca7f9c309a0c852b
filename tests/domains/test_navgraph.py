"""Tests of navigation costs: path lengths over the inflated grid, integer costs, grid paths,
the caches, and broken arenas."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import pytest

from domains import navgraph as navcost
from domains.arena import Arena, load_arena
from domains.errors import ConfigError
from domains.navgraph import grid_path, nav_graph, path_lengths, polyline_length
from domains.paths import domain_dir
from planning.navcost import integer_costs

LENGTHS_2016 = {  # metres, experiments-2016.md
    ("START", "S1"): 2.4995, ("START", "S2"): 2.5352, ("START", "S3"): 6.234,
    ("START", "S4"): 6.2278, ("START", "S5"): 5.7254, ("START", "S6"): 5.836,
    ("S1", "S2"): 3.1637, ("S1", "S3"): 5.6923, ("S1", "S4"): 5.971, ("S1", "S5"): 5.4699,
    ("S1", "S6"): 5.5775, ("S2", "S3"): 5.9866, ("S2", "S4"): 5.701, ("S2", "S5"): 5.1964,
    ("S2", "S6"): 5.2838, ("S3", "S4"): 1.0066, ("S3", "S5"): 2.028, ("S3", "S6"): 3.1154,
    ("S4", "S5"): 1.0206, ("S4", "S6"): 2.1078, ("S5", "S6"): 1.0854,
}


@pytest.fixture(scope="module")
def arena() -> Arena:
    return load_arena()


@pytest.fixture(scope="module")
def lengths(arena: Arena) -> dict[tuple[str, str], float]:
    return path_lengths(arena, use_disk_cache=False)


def test_every_ordered_pair_symmetric_and_at_least_the_straight_line(arena, lengths) -> None:
    names = list(arena.places)
    assert set(lengths) == {(a, b) for a in names for b in names}
    for (a, b), d in lengths.items():
        assert d == lengths[(b, a)]
        pa, pb = arena.places[a], arena.places[b]
        straight = math.dist((pa.x, pa.y), (pb.x, pb.y))
        assert (d == 0.0) == (a == b)
        assert straight - 1e-4 <= d <= 3.0 * straight + 0.5, (a, b)


def test_triangle_inequality_holds_up_to_grid_error(arena, lengths) -> None:
    names = list(arena.places)
    for a in names:
        for b in names:
            for c in names:
                assert lengths[(a, c)] <= lengths[(a, b)] + lengths[(b, c)] + 0.1


def test_the_divider_forces_a_detour_between_south_east_and_south_west(arena, lengths) -> None:
    s1, s3 = arena.places["S1"], arena.places["S3"]
    assert lengths[("S1", "S3")] > math.dist((s1.x, s1.y), (s3.x, s3.y)) + 1.0


def test_magnitudes_match_the_2016_table(lengths) -> None:
    for pair, published in LENGTHS_2016.items():
        assert 0.65 * published <= lengths[pair] <= 1.35 * published, pair


def test_integer_costs_formula_and_all_pairs(lengths) -> None:
    costs = integer_costs(lengths)
    names = {a for a, _ in lengths}
    assert set(costs) == {(a, b) for a in names for b in names}
    assert all(isinstance(v, int) for v in costs.values())
    assert costs[("S1", "S1")] == 100
    assert costs[("START", "S1")] == math.floor(lengths[("START", "S1")] + 0.5) + 1
    scaled = integer_costs(lengths, scale=10.0, offset=0, self_cost=7)
    assert scaled[("S3", "S4")] == math.floor(10 * lengths[("S3", "S4")] + 0.5)
    assert scaled[("S4", "S4")] == 7
    assert integer_costs({("a", "b"): 2.5, ("b", "a"): 2.5}, offset=0)[("a", "b")] == 3  # half up


def test_integer_costs_reject_missing_pairs_and_negative_parameters() -> None:
    with pytest.raises(ConfigError, match="no path length for a -> c"):
        integer_costs({("a", "b"): 1.0, ("b", "c"): 1.0})
    with pytest.raises(ConfigError, match="scale, offset, self_cost >= 0"):
        integer_costs({("a", "b"): 1.0}, scale=-1.0)


def test_grid_path_is_collision_free_and_matches_path_lengths(arena, lengths) -> None:
    graph = nav_graph(arena)
    start, goal = arena.places["START"], arena.places["S3"]
    path = grid_path(arena, (start.x, start.y), (goal.x, goal.y))
    assert path[0] == (start.x, start.y) and path[-1] == (goal.x, goal.y)
    for a, b in itertools.pairwise(path):
        assert graph.segment_free(a, b)
    assert polyline_length(path) == pytest.approx(lengths[("START", "S3")], abs=1e-3)
    raw = grid_path(arena, (start.x, start.y), (goal.x, goal.y), smooth=False)
    assert len(raw) > len(path) and polyline_length(raw) >= polyline_length(path)
    assert polyline_length(raw) <= 1.09 * polyline_length(path)  # octile vs pulled


def test_grid_path_snaps_near_obstacles_and_fails_far_inside(arena) -> None:
    s4 = arena.places["S4"]
    table = arena.places["S4"].table
    assert table is not None
    inside_inflation = (s4.x - 0.2, s4.y)  # 0.15 m from the table edge: inside the inflation
    path = grid_path(arena, (3.9, -11.9), inside_inflation)
    assert path and path[-1] == inside_inflation
    assert grid_path(arena, (3.9, -11.9), (table.x, table.y)) == []  # centre of a table
    assert grid_path(arena, (3.9, -11.9), (20.0, 20.0)) == []  # outside the map


def test_larger_inflation_gives_longer_or_equal_paths(arena, lengths) -> None:
    wide = path_lengths(arena, inflate_m=0.25, use_disk_cache=False)
    assert wide[("S1", "S3")] >= lengths[("S1", "S3")] - 1e-6


def test_disk_cache_is_written_and_read(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setenv("YOUBOT_AGENT_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.delenv("YOUBOT_AGENT_NO_CACHE", raising=False)
    copy = tmp_path / "arena-copy.yaml"
    copy.write_text((domain_dir() / "arena-2015.yaml").read_text() + "\n# a comment\n")
    arena = load_arena(copy)
    first = path_lengths(arena)
    files = list((tmp_path / "cache" / "navcost").glob("*.json"))
    assert len(files) == 1
    navcost._LENGTHS.clear()

    def boom(*_args: object) -> None:
        raise AssertionError("recomputed despite the disk cache")

    monkeypatch.setattr(navcost, "_compute_lengths", boom)
    again = path_lengths(arena)
    assert again == first
    # the same order too: the fact base asserts path-length facts in this order
    assert list(again) == list(first)
    assert list(first)[:2] == [(next(iter(arena.places)),) * 2, tuple(list(arena.places)[:2])]


def test_unreachable_place_is_named(tmp_path: Path) -> None:
    text = (domain_dir() / "arena-2015.yaml").read_text()
    text = text.replace(  # a box of walls around EXIT's doorway alcove
        "walls:\n",
        "walls:\n  - {name: trap, x: 0.55, y: -9.9, size_x: 1.6, size_y: 0.1}\n"
        "  - {name: trap-w, x: -0.2, y: -9.4, size_x: 0.1, size_y: 1.0}\n"
        "  - {name: trap-e, x: 1.3, y: -9.4, size_x: 0.1, size_y: 1.0}\n", 1)
    bad = tmp_path / "arena-trapped.yaml"
    bad.write_text(text)
    with pytest.raises(ConfigError, match=r"arena-trapped\.yaml: no path from \w+ to EXIT"):
        path_lengths(load_arena(bad), use_disk_cache=False)


def test_arenas_built_in_code_are_cached_by_geometry(arena: Arena) -> None:
    from domains.arena import Arena as A
    walls = [w for w in arena.walls if w.name != "divider"]
    open_arena = A(name="open", places=arena.places, walls=walls, bounds=arena.bounds,
                   resolution=arena.resolution, robot=arena.robot)
    same = A(name="open", places=arena.places, walls=list(walls), bounds=arena.bounds,
             resolution=arena.resolution, robot=arena.robot)
    lengths = path_lengths(open_arena, use_disk_cache=False)
    assert lengths == path_lengths(same, use_disk_cache=False)
    s1, s3 = arena.places["S1"], arena.places["S3"]
    # without the divider S1 -> S3 is (nearly) straight
    assert lengths[("S1", "S3")] < math.dist((s1.x, s1.y), (s3.x, s3.y)) + 0.1
