"""The object catalogue: RoboCup@Work object types with shape, size, mass, colour, grasp width.

Loaded from `domains/atwork/objects.yaml` (`load_catalogue()`), a mapping from the
canonical type name (`R20`, `S40_40_G`, `CONTAINER_B`, ...) to `ObjectType`.
`resolve_type(token)` maps a task-string token to a canonical name: catalogue names
case-insensitively, aliases (`V20` -> `R20`), and generic tokens matching the
catalogue's `generic.pattern` (`o1`, `o2`, ...: the symbolic objects of the reference
examples) which resolve to themselves in lower case and take the generic template's
shape, `o<k>` in the k-th colour of `generic.palette` (so that perception can tell
them apart; the palette repeats after its last colour). `Catalogue.resolve` returns
None for any other token so that callers report it their way (the task parser names
the column); the module-level `resolve_type` raises ConfigError.
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, replace
from functools import cache
from pathlib import Path
from typing import Any

from domains.errors import ConfigError
from domains.paths import domain_dir
from domains.yaml_files import load_yaml, user_file

SHAPES = ("box", "cylinder")
UNKNOWN = "unknown"  # what perception reports for an object it cannot tell; no type's name


@dataclass(frozen=True)
class ObjectType:
    """One object type: primitive shape, bounding size (x, y, z) in m, mass, colour."""

    name: str
    shape: str
    size: tuple[float, float, float]
    mass_kg: float
    rgba: tuple[float, float, float, float]
    container: bool = False
    cavity_plate: bool = False
    grasp_width: float | None = None  # extent across the fingers; None for containers
    axis: str = "z"  # cylinder axis in the resting pose: "x" (lying rod) or "z" (nut)
    generic: bool = False  # a symbolic `o<k>` type from a task string

    @property
    def graspable(self) -> bool:
        """Whether the planner may pick this type (containers are insertion targets)."""
        return not self.container


class Catalogue(Mapping[str, ObjectType]):
    """Canonical type name -> ObjectType, with aliases and generic `o<k>` types."""

    def __init__(self, types: dict[str, ObjectType], aliases: dict[str, str],
                 generic_pattern: str | None, generic_template: ObjectType | None,
                 jaw_m: float, stock_jaw_m: float, source: Path | None = None,
                 palette: tuple[tuple[float, float, float, float], ...] = ()) -> None:
        self._types = types
        self.aliases = aliases
        self._generic = re.compile(generic_pattern, re.IGNORECASE) if generic_pattern else None
        self._template = generic_template
        self._palette = palette
        self.jaw_m = jaw_m
        self.stock_jaw_m = stock_jaw_m
        self.source = source

    def __getitem__(self, token: str) -> ObjectType:
        name = self.resolve(token)
        if name is None:
            raise KeyError(token)
        if name in self._types:
            return self._types[name]
        assert self._template is not None
        k = int(re.sub(r"\D", "", name) or 1)
        rgba = self._palette[(k - 1) % len(self._palette)] if self._palette else None
        return replace(self._template, name=name, rgba=rgba or self._template.rgba)

    def __iter__(self) -> Iterator[str]:
        return iter(self._types)

    def __len__(self) -> int:
        return len(self._types)

    def __contains__(self, token: object) -> bool:
        return isinstance(token, str) and self.resolve(token) is not None

    def resolve(self, token: str) -> str | None:
        """Canonical type name for a token, or None if it names no type."""
        upper = token.upper()
        if upper in self._types:
            return upper
        if upper in self.aliases:
            return self.aliases[upper]
        if self._generic is not None and self._generic.fullmatch(token):
            return token.lower()
        return None

    def containers(self) -> list[str]:
        """Names of the container and cavity-plate types."""
        return [n for n, t in self._types.items() if t.container]

    def cavity_plate(self) -> str:
        """The type used as the cavity plate of a precision-placement (PPT) task."""
        for n, t in self._types.items():
            if t.cavity_plate:
                return n
        raise ConfigError(f"{self.source}: no type has cavity_plate: true")

    def standard_types(self) -> list[str]:
        """Names of the graspable (non-container) catalogue types."""
        return [n for n, t in self._types.items() if not t.container]

    def appearances(self) -> list[ObjectType]:
        """Every type perception can tell apart by its looks: the catalogue's types and one
        generic type per palette colour (`o1` .. `o<n>`; `o<n+1>` looks like `o1` again)."""
        out = list(self._types.values())
        if self._template is not None:
            out += [self[f"o{k}"] for k in range(1, max(len(self._palette), 1) + 1)]
        return out


def resolve_type(token: str) -> str:
    """Canonical name of an object-type token (`V20` -> `R20`, `o1` -> `o1`).

    Raises ConfigError for a token that names no type.
    """
    cat = load_catalogue()
    name = cat.resolve(token)
    if name is None:
        raise ConfigError(f"unknown object type {token!r} (known: {', '.join(cat)})")
    return name


def catalogue_path() -> Path:
    """The catalogue file: `$YOUBOT_AGENT_DATA/objects.yaml` if there, else the shipped one."""
    return user_file("objects.yaml", domain_dir() / "objects.yaml")


@cache
def load_catalogue(path: str | Path | None = None) -> Catalogue:
    """Load (and cache) the object catalogue; ConfigError names the file and the bad key."""
    file = Path(path) if path is not None else catalogue_path()
    data = load_yaml(file, "object catalogue")
    if not isinstance(data, dict) or not isinstance(data.get("types"), dict):
        raise ConfigError(f"{file}: types: missing or not a mapping")
    types = {str(n).upper(): _object_type(file, f"types.{n}", str(n).upper(), spec)
             for n, spec in data["types"].items()}
    if UNKNOWN.upper() in types:
        raise ConfigError(f"{file}: types.{UNKNOWN}: reserved for objects perception cannot "
                          f"tell")
    aliases = {}
    for alias, target in _mapping(file, "aliases", data.get("aliases")).items():
        if str(target).upper() not in types:
            raise ConfigError(f"{file}: aliases.{alias}: unknown type {target!r}")
        aliases[str(alias).upper()] = str(target).upper()
    generic = _mapping(file, "generic", data.get("generic"))
    template = None
    pattern = generic.get("pattern")
    if pattern is not None:
        try:
            re.compile(str(pattern))
        except re.error as exc:
            raise ConfigError(f"{file}: generic.pattern: not a regular expression "
                              f"({exc})") from None
    if generic:
        template = replace(
            _object_type(file, "generic.template", "generic", generic.get("template")),
            generic=True)
    gripper = _mapping(file, "gripper", data.get("gripper"))
    jaw = {key: _bounded(file, f"gripper.{key}", gripper.get(key, 0.023), 0.5)
           for key in ("jaw_m", "stock_jaw_m")}
    palette = []
    for k, colour in enumerate(generic.get("palette") or []):
        if (not isinstance(colour, list) or len(colour) != 4
                or not all(isinstance(v, int | float) and not isinstance(v, bool) and 0 <= v <= 1
                           for v in colour)):
            raise ConfigError(f"{file}: generic.palette[{k}]: expected 4 numbers in 0..1, "
                              f"got {colour!r}")
        palette.append(tuple(float(v) for v in colour))
    return Catalogue(types, aliases, None if pattern is None else str(pattern), template,
                     jaw_m=jaw["jaw_m"], stock_jaw_m=jaw["stock_jaw_m"], source=file,
                     palette=tuple(palette))  # type: ignore[arg-type]


def _mapping(file: Path, where: str, value: Any) -> dict[Any, Any]:
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise ConfigError(f"{file}: {where}: expected a mapping, got {_short(value)}")
    return value


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def _bounded(file: Path, where: str, value: Any, high: float, low: float = 0.0) -> float:
    """A number in (low, high] (rgba: [0, 1]); ConfigError naming the key otherwise."""
    if isinstance(value, bool) or not isinstance(value, int | float) or not (
            low < value <= high or (low == value == 0.0 and high == 1.0)):
        raise ConfigError(f"{file}: {where}: expected a number in ({low:g}, {high:g}], got "
                          f"{_short(value)}")
    return float(value)


def _object_type(file: Path, where: str, name: str, spec: Any) -> ObjectType:
    if not isinstance(spec, dict):
        raise ConfigError(f"{file}: {where}: expected a mapping, got {_short(spec)}")

    def floats(key: str, n: int, high: float) -> tuple[float, ...]:
        value = spec.get(key)
        if (not isinstance(value, list) or len(value) != n
                or not all(isinstance(v, int | float) and not isinstance(v, bool)
                           for v in value)):
            raise ConfigError(f"{file}: {where}.{key}: expected a list of {n} numbers, "
                              f"got {_short(value)}")
        if key == "rgba":
            return tuple(_bounded(file, f"{where}.{key}", v, 1.0, 0.0) if v else 0.0
                         for v in value)
        return tuple(_bounded(file, f"{where}.{key}", v, high) if v > 0 else float(v)
                     for v in value)

    shape = spec.get("shape")
    if shape not in SHAPES:
        raise ConfigError(f"{file}: {where}.shape: expected one of {SHAPES}, got {shape!r}")
    size = floats("size", 3, 2.0)
    if min(size) <= 0:
        raise ConfigError(f"{file}: {where}.size: sizes must be positive, got {list(size)}")
    mass = spec.get("mass_kg")
    if isinstance(mass, bool) or not isinstance(mass, int | float) or mass <= 0:
        raise ConfigError(f"{file}: {where}.mass_kg: expected a positive number, got "
                          f"{_short(mass)}")
    _bounded(file, f"{where}.mass_kg", mass, 100.0)
    container = bool(spec.get("container", False))
    grasp = spec.get("grasp_width")
    if not container and not isinstance(grasp, int | float):
        raise ConfigError(f"{file}: {where}.grasp_width: missing for a graspable type")
    if grasp is not None:
        _bounded(file, f"{where}.grasp_width", grasp, 0.5)
    axis = spec.get("axis", "z")
    if axis not in ("x", "z"):
        raise ConfigError(f"{file}: {where}.axis: expected 'x' or 'z', got {axis!r}")
    return ObjectType(
        name=name, shape=shape, size=size,  # type: ignore[arg-type]
        mass_kg=float(mass), rgba=floats("rgba", 4, 1.0),  # type: ignore[arg-type]
        container=container, cavity_plate=bool(spec.get("cavity_plate", False)),
        grasp_width=float(grasp) if grasp is not None else None, axis=axis)
