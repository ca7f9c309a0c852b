"""Tests of the path-length tables shipped beside arena files and of the batched string
pulling: the shipped table is what the arena computes today, a stale table is never
used, and pulling candidates in batches gives the one-at-a-time answer."""

from __future__ import annotations

import glob
import json
import math
import random
import shutil
from pathlib import Path

import numpy as np
import pytest

from domains import navgraph
from domains.arena import load_arena
from domains.paths import domains_dir


def _shipped_arenas() -> list[str]:
    return sorted(glob.glob(str(domains_dir() / "*" / "arena-*.yaml")))


@pytest.mark.parametrize("arena_file", _shipped_arenas())
def test_shipped_table_matches_what_the_arena_computes(arena_file: str) -> None:
    arena = load_arena(arena_file)
    table = navgraph.table_file(arena)
    assert table is not None and table.is_file(), f"run `make arena-tables` ({table} missing)"
    inflate = navgraph._inflation(arena, None)
    shipped = navgraph._read_table(arena, inflate)
    assert shipped is not None, f"{table} does not match {arena_file}: run `make arena-tables`"
    assert shipped == navgraph._compute_lengths(arena, inflate)


def _copy_arena(tmp_path: Path, edit: str = "") -> Path:
    source = Path(_shipped_arenas()[0])
    target = tmp_path / source.name
    target.write_text(source.read_text(encoding="utf-8") + edit, encoding="utf-8")
    shutil.copy(source.with_name(source.stem + navgraph.TABLE_SUFFIX),
                tmp_path / (source.stem + navgraph.TABLE_SUFFIX))
    return target


def test_a_table_is_read_without_computing(tmp_path, monkeypatch) -> None:
    arena = load_arena(str(_copy_arena(tmp_path)))
    navgraph._LENGTHS.clear()

    def no_compute(*_args):
        raise AssertionError("computed although the table matches")

    monkeypatch.setattr(navgraph, "_compute_lengths", no_compute)
    lengths = navgraph.path_lengths(arena)
    assert len(lengths) == len(arena.places) ** 2


@pytest.mark.parametrize("spoil", ["arena", "inflation", "algorithm", "garbage"])
def test_a_stale_or_broken_table_is_ignored(tmp_path, monkeypatch, spoil: str) -> None:
    arena_file = _copy_arena(tmp_path, edit="\n# edited\n" if spoil == "arena" else "")
    table = arena_file.with_name(arena_file.stem + navgraph.TABLE_SUFFIX)
    if spoil == "garbage":
        table.write_text("{not json", encoding="utf-8")
    elif spoil != "arena":
        doc = json.loads(table.read_text(encoding="utf-8"))
        doc["inflate_m" if spoil == "inflation" else "algorithm"] += 1
        doc["lengths"][1][2] = 999.0  # a wrong value that must not come through
        table.write_text(json.dumps(doc), encoding="utf-8")
    monkeypatch.setenv("YOUBOT_AGENT_NO_CACHE", "1")
    navgraph._LENGTHS.clear()
    arena = load_arena(str(arena_file))
    computed = navgraph._compute_lengths(arena, navgraph._inflation(arena, None))
    assert navgraph.path_lengths(arena) == computed


def _segment_free_linspace(graph: navgraph.NavGraph, a, b) -> bool:
    """The segment test as first written: np.linspace samples, one segment per call."""
    res = graph.grid.resolution
    n = max(2, math.ceil(math.dist(a, b) / (res * 0.5)) + 1)
    t = np.linspace(0.0, 1.0, n)
    cols = np.floor((a[0] + (b[0] - a[0]) * t - graph.grid.origin[0]) / res).astype(int)
    rows = np.floor((a[1] + (b[1] - a[1]) * t - graph.grid.origin[1]) / res).astype(int)
    rmax, cmax = graph.index.shape
    if rows.min() < 0 or cols.min() < 0 or rows.max() >= rmax or cols.max() >= cmax:
        return False
    return bool(np.all(graph.index[rows, cols] >= 0))


def _pull_one_at_a_time(graph: navgraph.NavGraph, points: list) -> list:
    """The string pulling as first written: one segment test per path point."""
    if len(points) <= 2:
        return list(points)
    out = [points[0]]
    anchor, last_ok = 0, 1
    for j in range(2, len(points)):
        if _segment_free_linspace(graph, points[anchor], points[j]):
            last_ok = j
        else:
            out.append(points[last_ok])
            anchor = last_ok
            last_ok = j
    out.append(points[-1])
    return out


def test_batched_pulling_equals_one_segment_at_a_time() -> None:
    arena = load_arena()
    x0, y0, x1, y1 = arena.bounds
    rng = random.Random(7)
    compared = 0
    for inflate in (None, 0.3):
        graph = navgraph.nav_graph(arena, inflate)
        for _ in range(150):
            start = (rng.uniform(x0, x1), rng.uniform(y0, y1))
            goal = (rng.uniform(x0, x1), rng.uniform(y0, y1))
            raw = navgraph.grid_path(arena, start, goal, inflate, smooth=False)
            if len(raw) < 3:
                continue
            compared += 1
            assert navgraph._pull(graph, raw) == _pull_one_at_a_time(graph, raw)
    assert compared > 100


def test_segment_test_equals_the_linspace_samples() -> None:
    arena = load_arena()
    graph = navgraph.nav_graph(arena)
    x0, y0, x1, y1 = arena.bounds
    rng = random.Random(3)
    verdicts = set()
    for _ in range(2000):  # some segments leave the grid: not free
        a = (rng.uniform(x0 - 1, x1 + 1), rng.uniform(y0 - 1, y1 + 1))
        b = (rng.uniform(x0 - 1, x1 + 1), rng.uniform(y0 - 1, y1 + 1))
        if rng.random() < 0.5:  # short segments are mostly free
            b = (a[0] + (b[0] - a[0]) * 0.05, a[1] + (b[1] - a[1]) * 0.05)
        expected = _segment_free_linspace(graph, a, b)
        assert graph.segment_free(a, b) == expected
        verdicts.add(expected)
    assert verdicts == {True, False}


@pytest.mark.parametrize("arena_file", _shipped_arenas())
def test_shipped_station_trees_are_what_dijkstra_gives(arena_file: str) -> None:
    arena = load_arena(arena_file)
    graph = navgraph.nav_graph(arena)
    navgraph._SHIPPED.pop(id(graph), None)
    offered = navgraph.station_trees(arena)
    stations = navgraph._station_nodes(arena, graph)
    assert offered == len(stations) > 0, "stale station trees: run `make arena-tables`"
    for node in stations:
        shipped = navgraph._decode_tree(graph, navgraph._SHIPPED[id(graph)][node])
        assert shipped.dtype == np.int32
        assert np.array_equal(shipped, navgraph._dijkstra_tree(graph, node))


def test_tree_codes_round_trip_and_unreachable_cells() -> None:
    """Encoding keeps every predecessor, also in a graph with unreachable cells."""
    arena = load_arena(_shipped_arenas()[0])
    grid = arena.occupancy(arena.robot.inflate)
    occupied = grid.occupied.copy()
    occupied[:, occupied.shape[1] // 2] = True  # a wall cutting the grid in two
    cut = navgraph._build_graph(type(grid)(occupied=occupied, origin=grid.origin,
                                           resolution=grid.resolution), 0.2)
    rng = np.random.default_rng(2)
    for graph in (navgraph.nav_graph(arena), cut):
        for node in rng.choice(len(graph.cells), 5, replace=False):
            pred = navgraph._dijkstra_tree(graph, int(node))
            back = navgraph._decode_tree(graph, navgraph._encode_tree(graph, pred))
            assert np.array_equal(back, pred) and back.dtype == pred.dtype
        assert (pred == -9999).sum() > 1 or graph is not cut


@pytest.mark.parametrize("spoil", ["scipy", "graph_sha256", "arena"])
def test_stale_station_trees_are_not_used(tmp_path, monkeypatch, spoil: str) -> None:
    """Trees made with another scipy, for another graph or arena file are ignored: routes
    are then computed (and are the same)."""
    arena_file = _copy_arena(tmp_path, edit="\n# edited\n" if spoil == "arena" else "")
    table = arena_file.with_name(arena_file.stem + navgraph.TABLE_SUFFIX)
    if spoil != "arena":
        doc = json.loads(table.read_text(encoding="utf-8"))
        doc["trees"][spoil] = "other"
        table.write_text(json.dumps(doc), encoding="utf-8")
    arena = load_arena(str(arena_file))
    graph = navgraph.nav_graph(arena)
    navgraph._SHIPPED.pop(id(graph), None)
    assert navgraph.station_trees(arena) == 0


def test_routes_from_stations_are_the_same_with_shipped_trees(monkeypatch) -> None:
    arena = load_arena(_shipped_arenas()[0])
    graph = navgraph.nav_graph(arena)
    names = sorted(arena.places)

    def routes() -> list:
        monkeypatch.setattr(navgraph, "_TREES", type(navgraph._TREES)())
        return [navgraph.grid_path(arena, (arena.places[a].x, arena.places[a].y),
                                   (arena.places[b].x, arena.places[b].y))
                for a in names for b in names]

    navgraph._SHIPPED.pop(id(graph), None)
    assert navgraph.station_trees(arena) > 0
    shipped = routes()
    monkeypatch.setitem(navgraph._SHIPPED, id(graph), {})  # nothing shipped: computed
    assert routes() == shipped


@pytest.mark.parametrize("spoil", ["nodes", "keys", "tree"])
def test_broken_station_trees_fall_back_to_computing(tmp_path, spoil: str) -> None:
    """Trees under a matching header that do not parse or decode are computed instead."""
    arena_file = _copy_arena(tmp_path)
    table = arena_file.with_name(arena_file.stem + navgraph.TABLE_SUFFIX)
    doc = json.loads(table.read_text(encoding="utf-8"))
    nodes = doc["trees"]["nodes"]
    first = next(iter(nodes))
    if spoil == "nodes":
        doc["trees"]["nodes"] = [1, 2]
    elif spoil == "keys":
        nodes["not a node"] = nodes[first]
    else:
        nodes[first] = "bm90IHpsaWI="  # base64 of something that is not zlib
    table.write_text(json.dumps(doc), encoding="utf-8")
    arena = load_arena(str(arena_file))
    graph = navgraph.nav_graph(arena)
    navgraph._SHIPPED.pop(id(graph), None)
    offered = navgraph.station_trees(arena)
    assert offered == (0 if spoil != "tree" else len(nodes))
    place = next(p for p in arena.places.values() if graph.node_of(p.x, p.y) == int(first))
    navgraph._TREES.pop((id(graph), int(first)), None)
    pred = navgraph._tree(graph, int(first))
    assert np.array_equal(pred, navgraph._dijkstra_tree(graph, int(first))), place.name
