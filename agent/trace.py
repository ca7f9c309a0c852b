"""The episode trace: one JSON object per line, flushed per event, readable after a crash.

Every event carries `seq` (0, 1, 2, ...), `kind` and `sim_time_s`; keys that hold
wall-clock values start with `wall` so determinism checks can drop them. Fact
changes are recorded as CLIPS prints them under `(watch facts)`:
`{"kind": "assert", "fact": "f-12", "text": "(at youbot START)"}` and
`{"kind": "retract", "fact": "f-12", "text": ...}`, so replay needs no knowledge of
the templates. A run killed with SIGKILL leaves at most one partial last line;
`read_trace` stops before it.
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

from domains.errors import AgentError


class TraceError(AgentError):
    """A trace file cannot be read (names the file and line)."""


class TraceWriter:
    """Appends events to `trace.jsonl`, flushing after each so nothing is lost on a kill."""

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._fh: IO[str] | None = self.path.open("w", encoding="utf-8")
        self._seq = 0
        self.sim_time_s = 0.0

    def emit(self, kind: str, **fields: Any) -> dict[str, Any]:
        """Write one event of `kind` with `fields`; returns the event as written."""
        if self._fh is None:
            raise TraceError(f"{self.path}: trace already closed")
        event = {"seq": self._seq, "kind": kind, "sim_time_s": round(self.sim_time_s, 6),
                 **fields, "wall_time": time.time()}
        self._fh.write(json.dumps(event, separators=(",", ":"), sort_keys=False) + "\n")
        self._fh.flush()
        self._seq += 1
        return event

    @property
    def events_written(self) -> int:
        """How many events this writer has written."""
        return self._seq

    def close(self) -> None:
        """Flush and close the file; further `emit` calls raise."""
        if self._fh is not None:
            self._fh.close()
            self._fh = None

    def __enter__(self) -> TraceWriter:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def read_trace(path: Path) -> Iterator[dict[str, Any]]:
    """Yield the events of a trace in order; a truncated last line (killed writer) ends it.

    A malformed line that is not the last one is an error naming the file and line.
    """
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8").split("\n")
    except OSError as exc:
        raise TraceError(f"cannot read trace {path}: {exc.strerror}") from exc
    complete = lines[:-1]  # everything before the final newline
    tail = lines[-1]
    for lineno, line in enumerate(complete, start=1):
        if not line.strip():
            continue
        try:
            yield json.loads(line)
        except json.JSONDecodeError as exc:
            raise TraceError(f"{path}:{lineno}: not a JSON event ({exc.msg})") from exc
    if tail.strip():
        try:  # a last line without newline is complete only if it parses
            yield json.loads(tail)
        except json.JSONDecodeError:
            return


def strip_wall(event: dict[str, Any]) -> dict[str, Any]:
    """The event without wall-clock keys (those starting with `wall`), for determinism checks."""
    return {k: v for k, v in event.items() if not k.startswith("wall")}
