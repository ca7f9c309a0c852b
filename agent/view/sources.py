"""What the viewer was pointed at: a trace file, a run folder or a `bench strategies` folder.

`open_site(path)` finds the traces (a run folder's `trace.jsonl`; a bench folder's
`episodes/*/trace.jsonl`, written by `bench strategies --traces`) and, for a bench
folder, the results rows, the summary and the plots. Traces are addressed by number,
never by a path from the browser. `TraceFile` reads a trace incrementally, so a trace
still being written (a live episode) grows in the viewer; a rewritten file starts over.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from agent.view.state import Cursor
from domains.errors import AgentError

TRACE_FILE = "trace.jsonl"
HEAD_BYTES = 256
BENCH_PLOTS = ("success_vs_faults.png", "time_to_complete.png", "decision_share.png")
_EPISODE_DIR = re.compile(r"^t(?P<task>\d+)-(?P<strategy>.+)-(?P<faults>[^-]+)-s(?P<seed>\d+)$")


class ViewError(AgentError):
    """The viewer cannot serve the given path (names it)."""


@dataclass
class TraceFile:
    """A trace read so far, with a cursor at its end (see the module docstring)."""

    path: Path
    label: str
    folder: str  # the trace's folder relative to the site root ("" for the root)
    meta: dict[str, Any] = field(default_factory=dict)
    events: list[dict[str, Any]] = field(default_factory=list)
    cursor: Cursor = field(default_factory=Cursor)
    _offset: int = 0
    _head: bytes = b""  # the first bytes read: a rewritten file (same inode) differs here

    def refresh(self) -> int:
        """Read the complete lines added since the last call; returns how many events came."""
        try:
            stat = self.path.stat()
        except FileNotFoundError:
            return 0
        with self.path.open("rb") as handle:
            head = handle.read(len(self._head))
            if stat.st_size < self._offset or head != self._head:
                self.events, self.cursor, self._offset, self._head = [], Cursor(), 0, b""
            if stat.st_size == self._offset:
                return 0
            handle.seek(self._offset)
            chunk = handle.read(stat.st_size - self._offset)
        if not self._head:
            self._head = chunk[:HEAD_BYTES]
        end = chunk.rfind(b"\n")
        if end < 0:
            return 0  # only a partial line so far
        added = 0
        for lineno, line in enumerate(chunk[:end].split(b"\n")):
            if not line.strip():
                continue
            try:
                event = json.loads(line)
            except json.JSONDecodeError as exc:
                raise ViewError(f"{self.path}: event {len(self.events) + lineno + 1} is not "
                                f"JSON ({exc.msg})") from exc
            self.events.append(event)
            self.cursor.apply(event)
            added += 1
        self._offset += end + 1
        return added

    @property
    def finished(self) -> bool:
        """Whether the episode's end event has been read."""
        return self.cursor.story.end is not None

    def describe(self, index: int) -> dict[str, Any]:
        """The trace as listed to the page."""
        return {"id": index, "label": self.label, "folder": self.folder, **self.meta}


@dataclass
class Site:
    """The folder being served and what the page can show from it."""

    root: Path
    kind: str  # "run", "trace" or "bench"
    traces: list[TraceFile]
    bench: dict[str, Any] | None = None

    def describe(self) -> dict[str, Any]:
        """The site as listed to the page."""
        return {"kind": self.kind, "root": self.root.name,
                "traces": [t.describe(i) for i, t in enumerate(self.traces)],
                "bench": self.bench}


def _bench(root: Path) -> dict[str, Any]:
    from agent.bench.report import read_results

    rows = read_results(root)
    summary = root / "summary.md"
    return {"rows": rows, "summary": summary.read_text(encoding="utf-8")
            if summary.is_file() else "",
            "plots": [name for name in BENCH_PLOTS if (root / name).is_file()]}


def _episode_trace(root: Path, folder: Path) -> TraceFile:
    meta: dict[str, Any] = {}
    match = _EPISODE_DIR.match(folder.name)
    if match:
        meta = {"task_index": int(match["task"]), "strategy": match["strategy"],
                "faults": match["faults"], "seed": int(match["seed"])}
    return TraceFile(folder / TRACE_FILE, folder.name, folder.relative_to(root).as_posix(),
                     meta)


def open_site(path: Path) -> Site:
    """The site for a trace file, a run folder or a bench folder (see the module docstring)."""
    path = Path(path)
    if path.is_file():
        root = path.parent.resolve()
        site = Site(root, "trace", [TraceFile(path.resolve(), path.name, "")])
    elif path.is_dir() and (path / "results.csv").is_file():
        root = path.resolve()
        folders = sorted(p.parent for p in root.glob(f"episodes/*/{TRACE_FILE}"))
        site = Site(root, "bench", [_episode_trace(root, f) for f in folders], _bench(root))
    elif path.is_dir():
        root = path.resolve()
        site = Site(root, "run", [TraceFile(root / TRACE_FILE, root.name, "")])
    else:
        raise ViewError(f"{path}: no such file or folder (give a run folder, a trace.jsonl "
                        f"or a `bench strategies` folder)")
    for trace in site.traces:
        trace.refresh()
    return site
