"""The episode trace: one JSON object per line, flushed per event, readable after a crash.

Every event carries `seq` (0, 1, 2, ...), `kind` and `sim_time_s`; keys that hold
wall-clock values start with `wall` so determinism checks can drop them. Fact
changes are recorded as CLIPS prints them under `(watch facts)`:
`{"kind": "assert", "fact": "f-12", "text": "(at youbot START)"}` and
`{"kind": "retract", "fact": "f-12", "text": ...}`, so replay needs no knowledge of
the templates. A run killed with SIGKILL leaves at most one partial last line;
`read_trace` stops before it; it reads regular files only, a line at most
`MAX_LINE_BYTES` long.
"""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from pathlib import Path
from typing import IO, Any

from domains.errors import AgentError
from domains.files import open_regular

MAX_LINE_BYTES = 16 * 1024 * 1024  # a longer trace line is an error (events are < 100 KiB)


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
    def closed(self) -> bool:
        """Whether `close` was called."""
        return self._fh is None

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

    A malformed line that is not the last one (not UTF-8, not JSON, NaN, not an object,
    `seq` / `kind` / `sim_time_s` / `fact` / `text` of the wrong type) is a `TraceError`
    `trace.jsonl:N: reason`.
    """
    path = Path(path)
    try:
        fh = open_regular(path)
    except OSError as exc:
        raise TraceError(f"cannot read trace {path}: {exc.strerror}") from exc
    with fh:
        lineno = 0
        while raw := fh.readline(MAX_LINE_BYTES + 1):
            lineno += 1
            complete = raw.endswith(b"\n")
            if len(raw) > MAX_LINE_BYTES:
                raise TraceError(f"{path}:{lineno}: a line longer than "
                                 f"{MAX_LINE_BYTES // (1024 * 1024)} MiB; not read")
            if not raw.strip():
                continue
            try:
                event = _event(raw)
            except ValueError as exc:
                if not complete:
                    return  # the partial last line of a killed writer
                raise TraceError(f"{path}:{lineno}: {exc}") from None
            yield event


class _BadConstant(ValueError):
    """NaN or Infinity in a trace line."""


def _reject_constant(name: str) -> float:
    raise _BadConstant(f"{name} is not a number JSON allows")


def _event(raw: bytes) -> dict[str, Any]:
    """One trace line as an event; ValueError saying what is wrong with it."""
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"not UTF-8 text (byte {exc.start})") from None
    try:
        event = json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as exc:
        raise ValueError(f"not a JSON event ({exc.msg} at column {exc.colno})") from None
    except RecursionError:
        raise ValueError("not a JSON event (nested too deeply)") from None
    except _BadConstant:
        raise
    except ValueError:  # e.g. an integer of more than 4300 digits
        raise ValueError("not a JSON event (a number too long to read)") from None
    if not isinstance(event, dict):
        raise ValueError(f"expected a JSON object, got {_kind(event)}")
    kind = event.get("kind")
    if not isinstance(kind, str):
        raise ValueError(f"'kind' must be a string, got {_kind(kind)}")
    seq = event.get("seq", 0)
    if isinstance(seq, bool) or not isinstance(seq, int) or seq < 0:
        raise ValueError(f"'seq' must be an integer >= 0, got {_kind(seq)}")
    t = event.get("sim_time_s", 0.0)
    if isinstance(t, bool) or not isinstance(t, int | float):
        raise ValueError(f"'sim_time_s' must be a number, got {_kind(t)}")
    if kind in ("assert", "retract"):
        for key in ("fact", "text") if kind == "assert" else ("fact",):
            if not isinstance(event.get(key), str):
                raise ValueError(f"an {kind} event needs a string '{key}', got "
                                 f"{_kind(event.get(key))}")
    return event


def _kind(value: Any) -> str:
    text = json.dumps(value) if not isinstance(value, str) else repr(value)
    short = text if len(text) <= 80 else text[:77] + "..."
    return f"{type(value).__name__ if value is not None else 'nothing'} {short}"


def strip_wall(event: dict[str, Any]) -> dict[str, Any]:
    """The event without wall-clock keys (those starting with `wall`), for determinism checks."""
    return {k: v for k, v in event.items() if not k.startswith("wall")}
