"""The arena's navigation graph: shortest paths between places over the occupancy grid.

One implementation serves the planner (`path_lengths` between all named places, turned
into integer `path-length` costs by `planning.navcost`) and the simulation's base path
planner (`grid_path`):

- the grid is `arena.occupancy(inflate)` with `inflate` = the arena's robot
  inflation (half the base width plus a margin, `robot.inflate` in the arena YAML)
  unless given: obstacles grown by it, so the base centre may go wherever a cell
  is free;
- 8-connected graph over the free cells, edge weights resolution / resolution*sqrt(2)
  (octile), no corner cutting (a diagonal step needs both orthogonal neighbours free);
- scipy's Dijkstra from every place at once (one multi-source call);
- the cell path is then shortened by string pulling (a point is dropped while the
  straight segment stays in free cells), and its length measured. Grid paths are up
  to 8 % longer than straight ones; the pulled path is what a base would drive.
- a pose whose cell is occupied (inside the inflation) is joined to the nearest free
  cell within `MAX_SNAP_M`.

`path_lengths(arena)` is cached in-process and on disk (under the user cache dir,
`$YOUBOT_AGENT_CACHE_DIR` or `$XDG_CACHE_HOME/youbot-agent` or `~/.cache/youbot-agent`,
keyed by the arena file's hash, the inflation and this module's algorithm version;
`YOUBOT_AGENT_NO_CACHE=1` turns the disk cache off). An arena file may also come with
its table, `<arena>.lengths.json` beside it (`write_table`; `make arena-tables` renews
the shipped arena's): it is used only while the arena file's hash, the inflation and
the algorithm version it names all match, so a map ships its distance table the way a
map server ships its costmap, and an edited arena falls back to computing (about 0.3 s).
The table also ships the route trees (Dijkstra predecessors) from the cells of the arena's
places, where a base sets off (`station_trees`, one neighbour code per cell, zlib +
base64, about 2 kB each): used only while, besides that header, a hash of the graph and
scipy's version (its tie-breaking) match, so each is the tree `grid_path` would compute.
"""

from __future__ import annotations

import base64
import hashlib
import itertools
import json
import logging
import math
import os
import tempfile
import zlib
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from domains.arena import Arena, OccupancyGrid
from domains.errors import ConfigError
from domains.files import read_capped
from domains.paths import cache_dir

log = logging.getLogger(__name__)

ALGORITHM_VERSION = 1
MAX_SNAP_M = 0.3

Point = tuple[float, float]


@dataclass(frozen=True)
class NavGraph:
    """The 8-connected graph over the free cells of one inflated occupancy grid."""

    grid: OccupancyGrid
    inflate_m: float
    index: np.ndarray  # (rows, cols) int: node index of a free cell, -1 if occupied
    cells: np.ndarray  # (n, 2) int: (row, col) of each node
    matrix: csr_matrix  # symmetric adjacency with metric edge weights

    @property
    def free(self) -> np.ndarray:
        """Boolean (rows, cols): cells the base centre may occupy."""
        return self.index >= 0

    def node_of(self, x: float, y: float, max_snap_m: float = MAX_SNAP_M) -> int | None:
        """Node of the cell at (x, y), or of the nearest free cell within max_snap_m."""
        row, col = self.grid.world_to_cell(x, y)
        if self.grid.in_bounds(row, col) and self.index[row, col] >= 0:
            return int(self.index[row, col])
        if len(self.cells) == 0:
            return None
        res = self.grid.resolution
        cx = self.grid.origin[0] + (self.cells[:, 1] + 0.5) * res
        cy = self.grid.origin[1] + (self.cells[:, 0] + 0.5) * res
        d2 = (cx - x) ** 2 + (cy - y) ** 2
        best = int(np.argmin(d2))
        return best if d2[best] <= max_snap_m * max_snap_m else None

    def point_of(self, node: int) -> Point:
        """World centre of a node's cell."""
        row, col = self.cells[node]
        return self.grid.cell_to_world(int(row), int(col))

    def segment_free(self, a: Point, b: Point) -> bool:
        """Whether the straight segment a-b stays in free cells (sampled at res/2)."""
        return bool(_segments_free(self, a, [b])[0])


_GRAPHS: dict[tuple[str, float], NavGraph] = {}
_LENGTHS: dict[tuple[str, float], dict[tuple[str, str], float]] = {}


def _arena_key(arena: Arena) -> str:
    """The arena file's hash, or a hash of the geometry for an arena built in code."""
    if arena.source_hash:
        return arena.source_hash
    geometry = repr((arena.name, arena.places, arena.walls, arena.bounds, arena.resolution,
                     arena.robot))
    return "geometry-" + hashlib.sha256(geometry.encode()).hexdigest()


def _where(arena: Arena) -> str:
    return str(arena.source) if arena.source is not None else f"arena {arena.name}"


def _inflation(arena: Arena, inflate_m: float | None) -> float:
    return round(float(arena.robot.inflate if inflate_m is None else inflate_m), 6)


def nav_graph(arena: Arena, inflate_m: float | None = None) -> NavGraph:
    """The (cached) navigation graph of an arena at an inflation (default: the robot's)."""
    inflate = _inflation(arena, inflate_m)
    key = (_arena_key(arena), inflate)
    graph = _GRAPHS.get(key)
    if graph is None:
        graph = _build_graph(arena.occupancy(inflate), inflate)
        _GRAPHS[key] = graph
    return graph


def _build_graph(grid: OccupancyGrid, inflate: float) -> NavGraph:
    free = ~grid.occupied
    rows, cols = free.shape
    index = np.full(free.shape, -1, dtype=np.int64)
    cells = np.argwhere(free)
    index[cells[:, 0], cells[:, 1]] = np.arange(len(cells))
    res = grid.resolution
    src: list[np.ndarray] = []
    dst: list[np.ndarray] = []
    weight: list[np.ndarray] = []
    # Half of the 8 directions; the graph is undirected.
    for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
        r0, r1 = 0, rows - dr
        c0, c1 = max(0, -dc), cols - max(0, dc)
        a = free[r0:r1, c0:c1]
        b = free[r0 + dr:r1 + dr, c0 + dc:c1 + dc]
        ok = a & b
        if dr and dc:  # no corner cutting
            ok &= free[r0 + dr:r1 + dr, c0:c1] & free[r0:r1, c0 + dc:c1 + dc]
        rr, cc = np.nonzero(ok)
        rr, cc = rr + r0, cc + c0
        src.append(index[rr, cc])
        dst.append(index[rr + dr, cc + dc])
        weight.append(np.full(len(rr), res * (math.sqrt(2.0) if dr and dc else 1.0)))
    n = len(cells)
    matrix = csr_matrix((np.concatenate(weight), (np.concatenate(src), np.concatenate(dst))),
                        shape=(n, n))
    return NavGraph(grid=grid, inflate_m=inflate, index=index, cells=cells, matrix=matrix)


def _cell_path(graph: NavGraph, predecessors: np.ndarray, source: int, target: int) -> list[int]:
    path = [target]
    node = target
    while node != source:
        node = int(predecessors[node])
        if node < 0:
            return []
        path.append(node)
    path.reverse()
    return path


PULL_BATCH = 16  # candidate segments from one anchor checked in one vectorised call


def _segments_free(graph: NavGraph, a: Point, ends: list[Point]) -> np.ndarray:
    """For every b of `ends`: whether the segment a-b stays in free cells, sampled at res/2
    (the samples `np.linspace` gives, bit for bit; a sample off the grid is not free)."""
    res = graph.grid.resolution
    counts = np.array([max(2, math.ceil(math.dist(a, b) / (res * 0.5)) + 1) for b in ends])
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    k = np.arange(int(counts.sum())) - np.repeat(starts, counts)
    n = np.repeat(counts, counts)
    t = k * (1.0 / (n - 1))  # what np.linspace(0, 1, n) computes ...
    t[k == n - 1] = 1.0  # ... with its last sample exactly at the end point
    bx = np.repeat([b[0] for b in ends], counts)
    by = np.repeat([b[1] for b in ends], counts)
    cols = np.floor((a[0] + (bx - a[0]) * t - graph.grid.origin[0]) / res).astype(int)
    rows = np.floor((a[1] + (by - a[1]) * t - graph.grid.origin[1]) / res).astype(int)
    rmax, cmax = graph.index.shape
    inside = (rows >= 0) & (cols >= 0) & (rows < rmax) & (cols < cmax)
    ok = inside.copy()
    ok[inside] = graph.index[rows[inside], cols[inside]] >= 0
    return np.logical_and.reduceat(ok, starts)


def _pull(graph: NavGraph, points: list[Point]) -> list[Point]:
    """String pulling: keep a point only where the straight segment would leave free space.

    From each anchor the path's next points are tried in order until a segment leaves
    free space; the last point that could be reached straight becomes the next anchor.
    The candidates are checked `PULL_BATCH` at a time (`_segments_free`).
    """
    if len(points) <= 2:
        return list(points)
    out = [points[0]]
    anchor, last_ok, j = 0, 1, 2
    while j < len(points):
        batch = points[j:j + PULL_BATCH]
        free = _segments_free(graph, points[anchor], batch)
        blocked = np.flatnonzero(~free)
        if len(blocked) == 0:
            last_ok = j + len(batch) - 1
            j += len(batch)
            continue
        first = j + int(blocked[0])
        if first > j:
            last_ok = first - 1
        out.append(points[last_ok])
        anchor, last_ok, j = last_ok, first, first + 1
    out.append(points[-1])
    return out


def polyline_length(points: list[Point]) -> float:
    """Total length of a polyline in metres."""
    return float(sum(math.dist(a, b) for a, b in itertools.pairwise(points)))


def _route(graph: NavGraph, predecessors: np.ndarray, source: int, target: int,
           start_xy: Point, goal_xy: Point, smooth: bool) -> list[Point]:
    cells = _cell_path(graph, predecessors, source, target)
    if not cells:
        return []
    points = [graph.point_of(c) for c in cells]
    points = [start_xy, *points[1:-1], goal_xy]
    return _pull(graph, points) if smooth else points


def grid_path(arena: Arena, start_xy: Point, goal_xy: Point, inflate_m: float | None = None,
              smooth: bool = True) -> list[Point]:
    """A collision-free path (list of (x, y), start and goal included) on the inflated grid.

    Returns [] when no path exists (start or goal farther than MAX_SNAP_M from free
    space, or disconnected). `smooth=False` gives every cell centre of the grid path.
    """
    graph = nav_graph(arena, inflate_m)
    start_xy = (float(start_xy[0]), float(start_xy[1]))
    goal_xy = (float(goal_xy[0]), float(goal_xy[1]))
    s, g = graph.node_of(*start_xy), graph.node_of(*goal_xy)
    if s is None or g is None:
        return []
    if s == g:
        return [start_xy, goal_xy]
    if id(graph) not in _SHIPPED:
        station_trees(arena, inflate_m)
    pred = _tree(graph, s)
    if pred[g] < 0:
        return []
    return _route(graph, pred, s, g, start_xy, goal_xy, smooth)


_TREES: OrderedDict[tuple[int, int], np.ndarray] = OrderedDict()
TREES_KEPT = 64  # shortest-path trees kept (one per start cell; ~4 bytes per free cell each)
# The stations' trees shipped in the arena's table (`station_trees`), encoded, per graph
_SHIPPED: dict[int, dict[int, str]] = {}


def _tree(graph: NavGraph, source: int) -> np.ndarray:
    """Dijkstra predecessors from `source` (negative: unreachable), cached per start cell:
    a base sets off from the same few cells (its stations) again and again; a station's
    tree comes from the arena's table when it ships one (`station_trees`)."""
    key = (id(graph), source)
    pred = _TREES.get(key)
    if pred is None:
        pred = _shipped_tree(graph, source)
        if pred is None:
            pred = _dijkstra_tree(graph, source)
        _TREES[key] = pred
        while len(_TREES) > TREES_KEPT:
            _TREES.popitem(last=False)
    else:
        _TREES.move_to_end(key)
    return pred


def _shipped_tree(graph: NavGraph, source: int) -> np.ndarray | None:
    """The tree from `source` the arena's table ships (`station_trees`), or None (none,
    or one that does not decode: then it is computed)."""
    text = _SHIPPED.get(id(graph), {}).get(source)
    if text is None:
        return None
    try:
        return _decode_tree(graph, text)
    except (ValueError, zlib.error) as exc:
        log.debug("ignoring a shipped route tree from node %d: %s", source, exc)
        return None


def _dijkstra_tree(graph: NavGraph, source: int) -> np.ndarray:
    _, pred = dijkstra(graph.matrix, directed=False, indices=source, return_predecessors=True)
    return pred.astype(np.int32)


# A predecessor is one of a cell's 8 neighbours: (row, col) steps, code = position here;
# code 8: none (the source, or unreachable: scipy's -9999).
_STEPS = np.array([(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1), (0, 0)])
_NO_PRED = -9999


def _encode_tree(graph: NavGraph, pred: np.ndarray) -> str:
    """A predecessor array as base64 of zlib of one neighbour code per node."""
    has = pred >= 0
    step = graph.cells[pred[has]] - graph.cells[has]
    codes = np.full(len(pred), 8, dtype=np.uint8)
    codes[has] = (step[:, 0] + 1) * 3 + (step[:, 1] + 1)
    codes[has] -= codes[has] > 4  # (0, 0) is not a step: codes 5..8 -> 4..7
    return base64.b64encode(zlib.compress(codes.tobytes(), 9)).decode("ascii")


def _decode_tree(graph: NavGraph, text: str) -> np.ndarray:
    codes = np.frombuffer(zlib.decompress(base64.b64decode(text)), dtype=np.uint8)
    if len(codes) != len(graph.cells) or codes.max(initial=0) > 8:
        raise ValueError("a shipped tree that does not fit the graph")
    cols = graph.index.shape[1]
    flat = graph.cells[:, 0] * cols + graph.cells[:, 1]
    flat += (_STEPS[:, 0] * cols + _STEPS[:, 1])[codes]
    pred = graph.index.ravel()[flat].astype(np.int32)
    pred[codes == 8] = _NO_PRED
    return pred


def _graph_digest(graph: NavGraph) -> str:
    """What a tree depends on besides the solver: the graph's cells and edge weights."""
    h = hashlib.sha256(repr((graph.index.shape, graph.grid.resolution)).encode())
    h.update(np.ascontiguousarray(graph.free).tobytes())
    h.update(np.ascontiguousarray(graph.matrix.data).tobytes())
    return h.hexdigest()


def _trees_header(graph: NavGraph) -> dict[str, str]:
    # scipy's Dijkstra breaks ties its own way: a tree is only reused from the same version
    return {"graph_sha256": _graph_digest(graph), "scipy": scipy.__version__}


def _station_nodes(arena: Arena, graph: NavGraph) -> list[int]:
    return sorted({n for p in arena.places.values()
                   if (n := graph.node_of(p.x, p.y)) is not None})


def station_trees(arena: Arena, inflate_m: float | None = None) -> int:
    """Make the route trees from the arena's places (its stations: where a base sets off)
    that its table ships known to `grid_path` (they are decoded when first used). A tree
    is used only while the table matches the arena file, the inflation and the algorithm
    (`_read_table`'s header) and its graph and scipy's version match too, so it is the
    tree Dijkstra would give. Returns how many trees the table offers."""
    inflate = _inflation(arena, inflate_m)
    graph = nav_graph(arena, inflate)
    if id(graph) not in _SHIPPED:
        doc = _table_doc(arena, inflate)
        trees = doc.get("trees") if doc is not None else None
        offered: dict[int, str] = {}
        if isinstance(trees, dict) and all(
                trees.get(k) == v for k, v in _trees_header(graph).items()):
            try:
                offered = {int(k): str(v) for k, v in trees.get("nodes", {}).items()}
            except (ValueError, TypeError, AttributeError) as exc:
                log.debug("ignoring the route trees of %s: %s", _where(arena), exc)
        _SHIPPED[id(graph)] = offered
    return len(_SHIPPED[id(graph)])


def _cache_file(arena: Arena, inflate: float) -> Path | None:
    root = cache_dir()
    if root is None or not arena.source_hash:
        return None
    key = hashlib.sha256(f"{arena.source_hash}:{inflate}:{ALGORITHM_VERSION}".encode())
    return root / "navcost" / f"{key.hexdigest()[:32]}.json"


def _read_cache(path: Path | None) -> dict[tuple[str, str], float] | None:
    if path is None or not path.exists():
        return None
    try:
        rows = json.loads(path.read_text(encoding="utf-8"))
        return {(str(a), str(b)): float(v) for a, b, v in rows}
    except (OSError, ValueError, TypeError) as exc:
        log.debug("ignoring unreadable navigation-cost cache %s: %s", path, exc)
        return None


def _write_cache(path: Path | None, lengths: dict[tuple[str, str], float]) -> None:
    if path is None:
        return
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump([[a, b, v] for (a, b), v in sorted(lengths.items())], fh)
        os.replace(tmp, path)
    except OSError as exc:
        log.debug("cannot write navigation-cost cache %s: %s", path, exc)


TABLE_SUFFIX = ".lengths.json"
MAX_TABLE_BYTES = 8 << 20


def table_file(arena: Arena) -> Path | None:
    """Where the arena file's own path-length table would be (None for an arena built
    in code)."""
    if arena.source is None:
        return None
    source = Path(arena.source)
    return source.with_name(source.stem + TABLE_SUFFIX)


def _table_header(arena: Arena, inflate: float) -> dict[str, object]:
    return {"arena_sha256": arena.source_hash, "inflate_m": inflate,
            "algorithm": ALGORITHM_VERSION}


def _table_doc(arena: Arena, inflate: float) -> dict | None:
    """The arena file's table as read, if it was made for this arena file, inflation and
    algorithm (else None)."""
    path = table_file(arena)
    if path is None or not arena.source_hash or not path.is_file():
        return None
    try:
        doc = json.loads(read_capped(path, MAX_TABLE_BYTES).decode("utf-8"))
    except (OSError, ValueError) as exc:
        log.debug("ignoring unreadable path-length table %s: %s", path, exc)
        return None
    if not isinstance(doc, dict) or any(
            doc.get(k) != v for k, v in _table_header(arena, inflate).items()):
        return None  # made for another arena file, inflation or algorithm
    return doc


def _read_table(arena: Arena, inflate: float) -> dict[tuple[str, str], float] | None:
    doc = _table_doc(arena, inflate)
    if doc is None:
        return None
    try:
        return {(str(a), str(b)): float(v) for a, b, v in doc["lengths"]}
    except (ValueError, TypeError, KeyError) as exc:
        log.debug("ignoring unreadable path-length table of %s: %s", _where(arena), exc)
        return None


def write_table(arena: Arena, inflate_m: float | None = None) -> Path:
    """Compute the arena's path lengths and write them beside its file (`table_file`)."""
    path = table_file(arena)
    if path is None or not arena.source_hash:
        raise ConfigError(f"{_where(arena)}: only an arena read from a file has a table")
    inflate = _inflation(arena, inflate_m)
    lengths = _compute_lengths(arena, inflate)
    head = json.dumps(_table_header(arena, inflate))[:-1]  # one pair per line below
    rows = ",\n".join(json.dumps([a, b, v]) for (a, b), v in sorted(lengths.items()))
    graph = nav_graph(arena, inflate)
    nodes = {str(n): _encode_tree(graph, _dijkstra_tree(graph, n))
             for n in _station_nodes(arena, graph)}
    trees = json.dumps({**_trees_header(graph), "nodes": nodes}, indent=0)
    path.write_text(f'{head}, "lengths": [\n{rows}\n],\n"trees": {trees}}}\n',
                    encoding="utf-8")
    return path


def path_lengths(arena: Arena, inflate_m: float | None = None,
                 use_disk_cache: bool = True) -> dict[tuple[str, str], float]:
    """Metres of the shortest path between every ordered pair of places (self pairs 0.0).

    Symmetric by construction. Raises ConfigError naming a place that is not
    reachable from the others (a broken arena).
    """
    inflate = _inflation(arena, inflate_m)
    key = (_arena_key(arena), inflate)
    if key in _LENGTHS:
        return dict(_LENGTHS[key])
    pairs = {(a, b) for a in arena.places for b in arena.places}
    lengths = _read_table(arena, inflate) if use_disk_cache else None
    if lengths is None or set(lengths) != pairs:
        cache_file = _cache_file(arena, inflate) if use_disk_cache else None
        lengths = _read_cache(cache_file)
        if lengths is None or set(lengths) != pairs:
            lengths = _compute_lengths(arena, inflate)
            _write_cache(cache_file, lengths)
    # One order whatever the source (computed or read from the sorted disk cache): the fact
    # base asserts path-length facts in this order, so traces must not depend on the cache.
    lengths = {(a, b): lengths[(a, b)] for a in arena.places for b in arena.places}
    _LENGTHS[key] = lengths
    return dict(lengths)


def _compute_lengths(arena: Arena, inflate: float) -> dict[tuple[str, str], float]:
    graph = nav_graph(arena, inflate)
    names = list(arena.places)
    nodes: list[int] = []
    for name in names:
        p = arena.places[name]
        node = graph.node_of(p.x, p.y)
        if node is None:
            raise ConfigError(f"{_where(arena)}: place {name} at ({p.x:.3f}, {p.y:.3f}) is more "
                              f"than {MAX_SNAP_M} m from free space (inflation {inflate} m)")
        nodes.append(node)
    dist, pred = dijkstra(graph.matrix, directed=False, indices=nodes, return_predecessors=True)
    lengths: dict[tuple[str, str], float] = {(n, n): 0.0 for n in names}
    for i, a in enumerate(names):
        for j in range(i + 1, len(names)):
            b = names[j]
            if not np.isfinite(dist[i, nodes[j]]):
                raise ConfigError(f"{_where(arena)}: no path from {a} to {b} in arena "
                                  f"{arena.name} (inflation {inflate} m)")
            pa, pb = arena.places[a], arena.places[b]
            route = _route(graph, pred[i], nodes[i], nodes[j], (pa.x, pa.y), (pb.x, pb.y), True)
            lengths[(a, b)] = lengths[(b, a)] = round(polyline_length(route), 4)
    return lengths
