"""Experience files: how often each action was tried and failed, per place and object kind.

The fact base counts every skill it dispatches (`experience` facts, rules/core/
experience.clp); `--experience FILE` on `run` and `bench strategies` loads the
counts at the start and saves them at the end. The file is JSON, meant to be read:

    {
      "format": "youbot-agent-experience",
      "version": 1,
      "counts": [
        {"action": "pick", "place": "s3", "kind": "R20", "attempts": 12, "failures": 5},
        ...
      ],
      "sources": [{"task": "BTT<...>", "faults": "grasp-s3", "seed": 100,
                   "strategy": "learned-costs"}, ...]
    }

`counts` are sorted by (action, place, kind); `kind` is the catalogue type of the
action's first object argument, `-` when it has none (a move). `sources` lists the
episodes that produced the counts, so a sweep can refuse to test on its training
seeds. Writes are atomic (a temporary file in the same folder, then `os.replace`);
a file that is not valid JSON, has another format or version, or a malformed entry
raises `ConfigError` naming the file and the entry.
"""

from __future__ import annotations

import json
import os
import tempfile
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from domains.errors import ConfigError
from domains.files import MAX_BYTES, read_capped

FORMAT = "youbot-agent-experience"
VERSION = 1
NO_KIND = "-"

Key = tuple[str, str, str]  # (action, place, kind)


@dataclass
class Experience:
    """Attempt and failure counts per (action, place, kind), and the episodes behind them."""

    counts: dict[Key, tuple[int, int]] = field(default_factory=dict)  # -> (attempts, failures)
    sources: list[dict[str, Any]] = field(default_factory=list)

    def add(self, counts: Mapping[Key, tuple[int, int]],
            source: Mapping[str, Any] | None = None) -> None:
        """Add counts (e.g. one episode's) and, optionally, the episode they came from."""
        for key, (attempts, failures) in counts.items():
            a, f = self.counts.get(key, (0, 0))
            self.counts[key] = (a + int(attempts), f + int(failures))
        if source is not None:
            self.sources.append(dict(source))

    def minus(self, base: Experience) -> dict[Key, tuple[int, int]]:
        """The counts added since `base` (what one episode contributed)."""
        out = {}
        for key, (a, f) in self.counts.items():
            a0, f0 = base.counts.get(key, (0, 0))
            if (a - a0, f - f0) != (0, 0):
                out[key] = (a - a0, f - f0)
        return out

    def seeds(self, faults: str | None = None) -> set[int]:
        """The seeds of the source episodes (of one fault profile, if given)."""
        return {int(s["seed"]) for s in self.sources
                if "seed" in s and (faults is None or s.get("faults") == faults)}

    def to_json(self) -> dict[str, Any]:
        """The file's data."""
        return {"format": FORMAT, "version": VERSION,
                "counts": [{"action": a, "place": p, "kind": k, "attempts": n, "failures": f}
                           for (a, p, k), (n, f) in sorted(self.counts.items())],
                "sources": list(self.sources)}


def _int(entry: Mapping[str, Any], key: str, where: str) -> int:
    value = entry.get(key)
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise ConfigError(f"{where}: {key} must be an integer >= 0, got {value!r}")
    return value


def parse_experience(data: Any, path: str | Path) -> Experience:
    """An `Experience` from the JSON data of `path`; ConfigError naming what is wrong."""
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a JSON object with format, version, counts")
    if data.get("format") != FORMAT:
        raise ConfigError(f"{path}: format is {data.get('format')!r}, expected {FORMAT!r}")
    if data.get("version") != VERSION:
        raise ConfigError(f"{path}: version {data.get('version')!r} is not supported "
                          f"(this build reads version {VERSION})")
    counts = data.get("counts", [])
    sources = data.get("sources", [])
    if not isinstance(counts, list) or not isinstance(sources, list):
        raise ConfigError(f"{path}: counts and sources must be lists")
    exp = Experience()
    for k, entry in enumerate(counts):
        where = f"{path}: counts[{k}]"
        if not isinstance(entry, dict):
            raise ConfigError(f"{where}: expected an object, got {entry!r}")
        names = []
        for key in ("action", "place", "kind"):
            value = entry.get(key)
            if not isinstance(value, str) or not value or " " in value:
                raise ConfigError(f"{where}: {key} must be a word, got {value!r}")
            names.append(value)
        attempts, failures = _int(entry, "attempts", where), _int(entry, "failures", where)
        if failures > attempts:
            raise ConfigError(f"{where}: failures ({failures}) exceed attempts ({attempts})")
        key3 = (names[0], names[1], names[2])
        if key3 in exp.counts:
            raise ConfigError(f"{where}: {'/'.join(key3)} is listed twice")
        exp.counts[key3] = (attempts, failures)
    for k, source in enumerate(sources):
        if not isinstance(source, dict):
            raise ConfigError(f"{path}: sources[{k}]: expected an object, got {source!r}")
    exp.sources = [dict(s) for s in sources]
    return exp


def load_experience(path: str | Path, missing_ok: bool = True) -> Experience:
    """The experience in `path`; an empty one when it does not exist and `missing_ok`."""
    path = Path(path)
    if not path.exists():
        if missing_ok:
            return Experience()
        raise ConfigError(f"{path}: experience file not found")
    try:
        text = read_capped(path, MAX_BYTES).decode("utf-8")
    except OSError as exc:
        raise ConfigError(f"{path}: cannot read experience file: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{path}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}") from None
    return parse_experience(data, path)


def save_experience(path: str | Path, exp: Experience) -> Path:
    """Write `exp` to `path` atomically (temporary file + rename); return the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(exp.to_json(), indent=2, sort_keys=False) + "\n"
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def counts_from_rows(rows: Iterable[Mapping[str, Any]]) -> dict[Key, tuple[int, int]]:
    """Counts from dict rows with action, place, kind, attempts, failures (fact dumps)."""
    out: dict[Key, tuple[int, int]] = {}
    for r in rows:
        key = (str(r["action"]), str(r["place"]), str(r["kind"]))
        a, f = out.get(key, (0, 0))
        out[key] = (a + int(r["attempts"]), f + int(r["failures"]))
    return out
