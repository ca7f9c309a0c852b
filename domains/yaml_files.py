"""Reading the project's YAML files (arena, catalogue, strategies, faults, cost tables).

One place turns an unreadable or malformed file into a `ConfigError` that names
the file, the line and the column: where the YAML parser stopped, or the value it
refuses. Stricter than `yaml.safe_load`: a key given twice in one mapping, a number
that is not finite (`.nan`, `.inf`, `1e999`), text that is not UTF-8 and aliases that
expand to more than `MAX_VALUES` values (a "billion laughs" file) are errors,
and a file larger than `MAX_BYTES`, or not a regular file (a FIFO, `/dev/zero`), is not
read (`domains.files`).

`user_file(name)` is how a user points the program at their own copy of a shipped
data file: with `YOUBOT_AGENT_DATA=/some/folder`, a file of the same name there
(`objects.yaml`, `strategies.yaml`, `faults.yaml`) is read instead of the shipped one.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import yaml

from domains.errors import ConfigError
from domains.files import MAX_BYTES, read_capped

DATA_ENV = "YOUBOT_AGENT_DATA"
QUOTE_MAX = 80
MAX_VALUES = 1_000_000  # values in one file, aliases expanded (the shipped ones: < 5,000)


def _quoted(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= QUOTE_MAX else text[: QUOTE_MAX - 3] + "..."


class _StrictLoader(yaml.SafeLoader):
    """SafeLoader that rejects duplicate keys and non-finite numbers, with their marks."""

    path = ""

    def _where(self, node: yaml.Node) -> str:
        mark = node.start_mark
        return f"{self.path}:{mark.line + 1}:{mark.column + 1}"

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: dict[Any, yaml.Node] = {}
        for key_node, _value in node.value:
            key = self.construct_object(key_node, deep=True)
            try:
                hash(key)
            except TypeError:
                raise ConfigError(f"{self._where(key_node)}: a mapping key must be a plain "
                                  f"value, got {_quoted(key)}") from None
            if key in seen:
                first = seen[key].start_mark
                raise ConfigError(f"{self._where(key_node)}: duplicate key {_quoted(key)} "
                                  f"(first given at line {first.line + 1})")
            seen[key] = key_node
        return super().construct_mapping(node, deep=deep)

    def construct_yaml_float(self, node: yaml.ScalarNode) -> float:
        value = super().construct_yaml_float(node)
        if not math.isfinite(value):
            raise ConfigError(f"{self._where(node)}: {_quoted(node.value)} is not a finite "
                              f"number")
        return value


_StrictLoader.add_constructor("tag:yaml.org,2002:float", _StrictLoader.construct_yaml_float)


def _expanded_size(root: yaml.Node) -> int:
    """How many values `root` holds once every alias is expanded (each node counted once
    per reference), without expanding anything."""
    sizes: dict[int, int] = {}
    order: list[yaml.Node] = []
    stack = [root]
    while stack:  # the nodes, children after their parents (a DAG: aliases share nodes)
        node = stack.pop()
        if id(node) in sizes:
            continue
        sizes[id(node)] = 1
        order.append(node)
        if isinstance(node, yaml.SequenceNode):
            stack.extend(node.value)
        elif isinstance(node, yaml.MappingNode):
            stack.extend(v for pair in node.value for v in pair)
    for node in reversed(order):  # children first
        if isinstance(node, yaml.SequenceNode):
            kids = node.value
        elif isinstance(node, yaml.MappingNode):
            kids = [v for pair in node.value for v in pair]
        else:
            continue
        sizes[id(node)] = min(1 + sum(sizes[id(k)] for k in kids), MAX_VALUES + 1)
    return sizes[id(root)]


def parse_yaml(text: str | bytes, path: str | Path) -> Any:
    """The data of YAML `text` read from `path`; ConfigError with file:line:column."""
    if isinstance(text, bytes):
        try:
            text = text.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise ConfigError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    loader: _StrictLoader | None = None
    try:
        loader = _StrictLoader(text)  # reads the first characters: may raise already
        loader.path = str(path)
        node = loader.get_single_node()
        if node is None:
            return None
        if _expanded_size(node) > MAX_VALUES:
            raise ConfigError(f"{path}: its aliases expand to more than {MAX_VALUES:,} values "
                              f"(an alias bomb?); not read")
        return loader.construct_document(node)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"{path}:{mark.line + 1}:{mark.column + 1}" if mark is not None else str(path)
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ConfigError(f"{where}: not valid YAML: {problem}") from None
    except RecursionError:
        raise ConfigError(f"{path}: nested too deeply to read") from None
    finally:
        if loader is not None:
            loader.dispose()


def load_yaml(path: str | Path, what: str = "file") -> Any:
    """The data of the YAML file at `path` (`what` names it in the error, e.g. 'arena')."""
    path = Path(path)
    try:
        raw = read_capped(path, MAX_BYTES)
    except OSError as exc:
        raise ConfigError(f"cannot read {what} {path}: {exc.strerror}") from None
    return parse_yaml(raw, path)


def user_file(name: str, shipped: Path) -> Path:
    """`$YOUBOT_AGENT_DATA/<name>` when that variable is set and the file exists there,
    else `shipped`; ConfigError when the variable names no folder."""
    folder = os.environ.get(DATA_ENV)
    if not folder:
        return shipped
    if not Path(folder).is_dir():
        raise ConfigError(f"{DATA_ENV}={_quoted(folder)}: not a folder")
    candidate = Path(folder) / name
    if candidate.exists() and not candidate.is_file():
        raise ConfigError(f"{DATA_ENV}: {candidate} is not a regular file")
    return candidate if candidate.is_file() else shipped
