"""The arena: named places with navigation poses and tables, walls, and an occupancy grid.

Loaded from `domains/<world>/arena-<name>.yaml` (`load_arena("2015")`) or any YAML path.
A place's `table` is derived from the pose unless given explicitly: the table's front
edge stands `standoff` metres ahead of the base centre along `theta`, it is `depth`
deep along that direction (`size_x`) and `width` wide across it (`size_y`), and its yaw
is `theta`. Walls are boxes (centre, size, yaw).

`Arena.occupancy(inflate_m)` rasterises walls and tables (every table is an obstacle,
height 0 included) into a boolean grid; a cell is occupied when its centre lies within
`inflate_m` of an obstacle (rounded inflation). Cells outside `bounds` count as
occupied. Grids are cached on the arena per inflation.

Every number must be finite and within `COORD_LIMIT_M` metres (sizes and heights
>= 0), and the grid may have at most `MAX_CELLS` cells, so a typo such as a
resolution of 0.0001 is an error naming the file and the key, not a 31 GiB grid.
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from domains.errors import ConfigError
from domains.files import read_capped
from domains.paths import domain_dir
from domains.yaml_files import MAX_BYTES, parse_yaml

COORD_LIMIT_M = 1000.0  # |x|, |y|, sizes, heights: an arena is not larger than this
MAX_CELLS = 4_000_000  # occupancy grid cells (the 2015 arena at 2 cm has 105,450)


@dataclass(frozen=True)
class Table:
    """A service-area table: centre (x, y), yaw, footprint size_x (depth) by size_y, height."""

    x: float
    y: float
    yaw: float
    size_x: float
    size_y: float
    height: float

    def corners(self) -> list[tuple[float, float]]:
        """The four footprint corners in world coordinates (counter-clockwise)."""
        return _box_corners(self.x, self.y, self.size_x, self.size_y, self.yaw)


@dataclass(frozen=True)
class Place:
    """A named place: the navigation pose (x, y, theta) and its table, if any."""

    name: str
    x: float
    y: float
    theta: float
    table: Table | None = None

    @property
    def pose(self) -> tuple[float, float, float]:
        """(x, y, theta) of the navigation pose."""
        return (self.x, self.y, self.theta)


@dataclass(frozen=True)
class Wall:
    """A wall box on the floor: centre (x, y), size_x by size_y, yaw, and a name."""

    name: str
    x: float
    y: float
    size_x: float
    size_y: float
    yaw: float = 0.0
    height: float = 0.30

    def corners(self) -> list[tuple[float, float]]:
        """The four footprint corners in world coordinates (counter-clockwise)."""
        return _box_corners(self.x, self.y, self.size_x, self.size_y, self.yaw)


@dataclass(frozen=True)
class RobotFootprint:
    """The base footprint used for navigation and the default inflation radius."""

    length: float = 0.58
    width: float = 0.38
    inflate: float = 0.20


@dataclass(frozen=True)
class OccupancyGrid:
    """A boolean occupancy grid: `occupied[row, col]`, row along y, col along x.

    `origin` is the world (x, y) of the lower-left corner of cell (0, 0).
    """

    occupied: np.ndarray
    origin: tuple[float, float]
    resolution: float

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, cols)."""
        return (int(self.occupied.shape[0]), int(self.occupied.shape[1]))

    def world_to_cell(self, x: float, y: float) -> tuple[int, int]:
        """The (row, col) of the cell containing world point (x, y) (may be out of bounds)."""
        col = math.floor((x - self.origin[0]) / self.resolution)
        row = math.floor((y - self.origin[1]) / self.resolution)
        return (row, col)

    def cell_to_world(self, row: int, col: int) -> tuple[float, float]:
        """World (x, y) of the centre of cell (row, col)."""
        return (
            self.origin[0] + (col + 0.5) * self.resolution,
            self.origin[1] + (row + 0.5) * self.resolution,
        )

    def in_bounds(self, row: int, col: int) -> bool:
        """Whether (row, col) is inside the grid."""
        rows, cols = self.shape
        return 0 <= row < rows and 0 <= col < cols

    def is_free(self, x: float, y: float) -> bool:
        """Whether world point (x, y) is inside the grid and not occupied."""
        row, col = self.world_to_cell(x, y)
        return self.in_bounds(row, col) and not bool(self.occupied[row, col])


@dataclass(frozen=True)
class Arena:
    """Places, walls, bounds (x_min, y_min, x_max, y_max) and grid resolution of one arena."""

    name: str
    places: dict[str, Place]
    walls: list[Wall]
    bounds: tuple[float, float, float, float]
    resolution: float
    robot: RobotFootprint = RobotFootprint()
    source: Path | None = None
    source_hash: str = ""
    _grids: dict[float, OccupancyGrid] = field(
        default_factory=dict, compare=False, repr=False, hash=False
    )

    @property
    def origin(self) -> tuple[float, float]:
        """World (x, y) of the grid's lower-left corner."""
        return (self.bounds[0], self.bounds[1])

    def tables(self) -> dict[str, Table]:
        """Place name -> table, for the places that have one."""
        return {n: p.table for n, p in self.places.items() if p.table is not None}

    def occupancy(self, inflate_m: float = 0.0) -> OccupancyGrid:
        """The occupancy grid with obstacles grown by `inflate_m` metres (cached)."""
        key = round(float(inflate_m), 6)
        grid = self._grids.get(key)
        if grid is None:
            grid = self._rasterise(key)
            self._grids[key] = grid
        return grid

    def boxes(self) -> list[tuple[float, float, float, float, float]]:
        """(x, y, size_x, size_y, yaw) of every wall, then every table."""
        return [*((w.x, w.y, w.size_x, w.size_y, w.yaw) for w in self.walls),
                *((t.x, t.y, t.size_x, t.size_y, t.yaw) for t in self.tables().values())]

    def _rasterise(self, inflate_m: float) -> OccupancyGrid:
        x_min, y_min, x_max, y_max = self.bounds
        cols = round((x_max - x_min) / self.resolution)
        rows = round((y_max - y_min) / self.resolution)
        xs = x_min + (np.arange(cols) + 0.5) * self.resolution
        ys = y_min + (np.arange(rows) + 0.5) * self.resolution
        gx, gy = np.meshgrid(xs, ys)  # shape (rows, cols)
        occupied = np.zeros((rows, cols), dtype=bool)
        for cx, cy, sx, sy, yaw in self.boxes():
            # only the cells near the box can be within inflate_m of it
            win = box_window(self.origin, self.resolution, (rows, cols), (cx, cy, sx, sy, yaw),
                             inflate_m)
            c, s = math.cos(yaw), math.sin(yaw)
            dx, dy = gx[win] - cx, gy[win] - cy
            u = np.abs(c * dx + s * dy) - sx / 2.0
            v = np.abs(-s * dx + c * dy) - sy / 2.0
            du, dv = np.maximum(u, 0.0), np.maximum(v, 0.0)
            occupied[win] |= (du * du + dv * dv) <= inflate_m * inflate_m + 1e-12
        occupied.setflags(write=False)
        return OccupancyGrid(occupied=occupied, origin=self.origin, resolution=self.resolution)


def box_window(origin: tuple[float, float], resolution: float, shape: tuple[int, int],
               box: tuple[float, float, float, float, float], reach: float) -> tuple[slice, slice]:
    """(rows, cols) slices of a grid (cell centres at origin + (index + 0.5) * resolution)
    holding every cell whose centre may lie within `reach` of the box (x, y, size_x,
    size_y, yaw): its axis-aligned bounds grown by `reach`, with two cells to spare
    (the centres of the cells outside are farther than `reach` + 2 cells from it)."""
    x, y, sx, sy, yaw = box
    c, s = abs(math.cos(yaw)), abs(math.sin(yaw))
    grow = reach + 2.0 * resolution
    rows, cols = shape

    def span(centre: float, half: float, start: float, n: int) -> slice:
        lo = math.floor((centre - half - start) / resolution) - 1
        hi = math.ceil((centre + half - start) / resolution) + 1
        return slice(min(max(lo, 0), n), min(max(hi, 0), n))

    return (span(y, s * sx / 2.0 + c * sy / 2.0 + grow, origin[1], rows),
            span(x, c * sx / 2.0 + s * sy / 2.0 + grow, origin[0], cols))


def _box_corners(x: float, y: float, sx: float, sy: float, yaw: float) -> list[tuple[float, float]]:
    c, s = math.cos(yaw), math.sin(yaw)
    out = []
    for u, v in ((sx / 2, sy / 2), (-sx / 2, sy / 2), (-sx / 2, -sy / 2), (sx / 2, -sy / 2)):
        out.append((x + c * u - s * v, y + s * u + c * v))
    return out


def arena_path(name_or_path: str | Path) -> Path:
    """Resolve an arena name ("2015") or a path to its YAML file."""
    candidate = Path(name_or_path)
    if candidate.suffix in (".yaml", ".yml") or candidate.exists():
        return candidate
    return domain_dir() / f"arena-{name_or_path}.yaml"


def available_arenas() -> list[str]:
    """Names of the arenas shipped in the default world model."""
    return sorted(p.stem.removeprefix("arena-") for p in domain_dir().glob("arena-*.yaml"))


_CACHE: dict[tuple[str, str], Arena] = {}


def load_arena(name_or_path: str | Path = "2015") -> Arena:
    """Load an arena by name (`domains/atwork/arena-<name>.yaml`) or by YAML path.

    Raises ConfigError naming the file and the bad key. Loaded arenas are cached by
    resolved path and content hash (the same object comes back, grids included).
    """
    path = arena_path(name_or_path)
    try:
        raw = read_capped(path, MAX_BYTES)
    except OSError as exc:
        known = ", ".join(available_arenas())
        raise ConfigError(f"arena {str(name_or_path)!r}: cannot read {path} ({exc.strerror}); "
                          f"known arenas: {known}") from None
    digest = hashlib.sha256(raw).hexdigest()
    key = (str(path.resolve()), digest)
    if key in _CACHE:
        return _CACHE[key]
    data = parse_yaml(raw, path)
    arena = _build(data, path, digest)
    _CACHE[key] = arena
    return arena


class _Reader:
    """Typed access to YAML mappings with errors naming the file and the key path."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def fail(self, where: str, what: str) -> ConfigError:
        return ConfigError(f"{self.path}: {where}: {what}")

    def mapping(self, value: Any, where: str) -> Mapping[str, Any]:
        if not isinstance(value, Mapping):
            raise self.fail(where, f"expected a mapping, got {_short(value)}")
        return value

    def number(self, m: Mapping[str, Any], key: str, where: str, default: float | None = None,
               minimum: float | None = None) -> float:
        if key not in m:
            if default is None:
                raise self.fail(f"{where}.{key}", "missing")
            return default
        value = m[key]
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(f"{where}.{key}", f"expected a number, got {_short(value)}")
        if abs(value) > COORD_LIMIT_M or not math.isfinite(value):
            raise self.fail(f"{where}.{key}", f"must be a finite number within "
                            f"+-{COORD_LIMIT_M:g}, got {_short(value)}")
        if minimum is not None and value < minimum:
            raise self.fail(f"{where}.{key}", f"must be >= {minimum}, got {value!r}")
        return float(value)


def _build(data: Any, path: Path, digest: str) -> Arena:
    r = _Reader(path)
    top = r.mapping(data, "top level")
    for key in ("name", "resolution", "bounds", "places"):
        if key not in top:
            raise r.fail(key, "missing")
    resolution = r.number(top, "resolution", "arena", minimum=1e-4)
    b = r.mapping(top["bounds"], "bounds")
    bounds = tuple(r.number(b, k, "bounds") for k in ("x_min", "y_min", "x_max", "y_max"))
    if bounds[2] <= bounds[0] or bounds[3] <= bounds[1]:
        raise r.fail("bounds", f"empty box {bounds}")
    cells = round((bounds[2] - bounds[0]) / resolution) * round((bounds[3] - bounds[1])
                                                                / resolution)
    if cells > MAX_CELLS:
        raise r.fail("resolution", f"{resolution:g} m over bounds {bounds[2] - bounds[0]:g} x "
                     f"{bounds[3] - bounds[1]:g} m makes {cells:,} grid cells; at most "
                     f"{MAX_CELLS:,} (use a coarser resolution)")
    rb = r.mapping(top.get("robot", {}), "robot")
    robot = RobotFootprint(
        length=r.number(rb, "length", "robot", 0.58, 0.0),
        width=r.number(rb, "width", "robot", 0.38, 0.0),
        inflate=r.number(rb, "inflate", "robot", 0.20, 0.0),
    )
    td = r.mapping(top.get("table_defaults", {}), "table_defaults")
    defaults = {k: r.number(td, k, "table_defaults", d, 0.0)
                for k, d in (("standoff", 0.35), ("depth", 0.40), ("width", 0.70))}

    places: dict[str, Place] = {}
    for name, spec in r.mapping(top["places"], "places").items():
        where = f"places.{name if len(str(name)) <= 80 else _short(name)}"
        if not isinstance(name, str) or not name.isalnum() or not name.isupper():
            raise r.fail(where, "place names are upper-case letters and digits")
        p = r.mapping(spec, where)
        x, y = r.number(p, "x", where), r.number(p, "y", where)
        theta = r.number(p, "theta", where)
        table = None
        if p.get("table") is not None:
            table = _table(r, r.mapping(p["table"], f"{where}.table"), f"{where}.table",
                           x, y, theta, defaults)
        places[name] = Place(name=name, x=x, y=y, theta=theta, table=table)
    for required in ("START", "EXIT"):
        if required not in places:
            raise r.fail(f"places.{required}", "missing (every arena needs START and EXIT)")

    walls: list[Wall] = []
    raw_walls = top.get("walls", [])
    if not isinstance(raw_walls, list):
        raise r.fail("walls", f"expected a list, got {raw_walls!r}")
    for i, spec in enumerate(raw_walls):
        where = f"walls[{i}]"
        w = r.mapping(spec, where)
        walls.append(Wall(
            name=str(w.get("name", f"wall-{i}")),
            x=r.number(w, "x", where), y=r.number(w, "y", where),
            size_x=r.number(w, "size_x", where, minimum=0.0),
            size_y=r.number(w, "size_y", where, minimum=0.0),
            yaw=r.number(w, "yaw", where, 0.0),
            height=r.number(w, "height", where, 0.30, 0.0),
        ))
    return Arena(name=str(top["name"]), places=places, walls=walls,
                 bounds=bounds, resolution=resolution,  # type: ignore[arg-type]
                 robot=robot, source=path, source_hash=digest)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _table(r: _Reader, t: Mapping[str, Any], where: str, x: float, y: float, theta: float,
           defaults: dict[str, float]) -> Table:
    height = r.number(t, "height", where, minimum=0.0)
    depth = r.number(t, "depth", where, defaults["depth"], 0.0)
    width = r.number(t, "width", where, defaults["width"], 0.0)
    standoff = r.number(t, "standoff", where, defaults["standoff"], 0.0)
    yaw = r.number(t, "yaw", where, theta)
    ahead = standoff + depth / 2.0
    cx = r.number(t, "x", where, x + ahead * math.cos(theta))
    cy = r.number(t, "y", where, y + ahead * math.sin(theta))
    return Table(x=cx, y=cy, yaw=yaw, size_x=depth, size_y=width, height=height)
