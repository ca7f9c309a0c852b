"""The `--out` folder of a run: checked before any work, locked while in use, summary atomic.

`RunFolder(path).open()` checks that the folder can be created and written (not a
file, not under a file, not read-only) and takes an exclusive lock on
`<out>/.lock` (`fcntl.flock`, released by the kernel when the process dies, even on
SIGKILL), so a second run on a busy folder refuses with one line instead of
interleaving two traces. `write_summary(data)` replaces `summary.json` atomically
(a temporary file in the same folder, then `os.replace`): a reader never sees half
a file, and a run killed at any moment leaves the last complete summary (status
RUNNING from the start, the final status at the end).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import IO, Any

from domains.errors import AgentError

SUMMARY = "summary.json"
LOCK = ".lock"


class RunFolderError(AgentError):
    """The output folder cannot be used (names the path and why)."""


def check_writable(path: Path, flag: str = "--out") -> Path:
    """`path` as a folder that exists and is writable (created if needed); else one line."""
    path = Path(path)
    for parent in [path, *path.parents]:
        if parent.exists() and not parent.is_dir():
            what = "is a file" if parent == path else f"is under {parent}, which is a file"
            raise RunFolderError(f"{flag} {path}: {what}, not a folder")
        if parent.exists():
            break
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise RunFolderError(f"{flag} {path}: cannot create the folder ({exc.strerror})") from None
    if not os.access(path, os.W_OK | os.X_OK):
        raise RunFolderError(f"{flag} {path}: the folder is not writable")
    return path


class RunFolder:
    """One run's output folder: writable check, exclusive lock, atomic summary."""

    def __init__(self, path: Path, flag: str = "--out") -> None:
        self.path = Path(path)
        self.flag = flag
        self._lock: IO[str] | None = None

    def open(self) -> RunFolder:
        """Check the folder and lock it; `RunFolderError` if another run holds it."""
        import fcntl

        check_writable(self.path, self.flag)
        try:
            fh = (self.path / LOCK).open("a+", encoding="utf-8")
        except OSError as exc:
            raise RunFolderError(f"{self.flag} {self.path}: cannot create {LOCK} "
                                 f"({exc.strerror})") from None
        try:
            fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            fh.seek(0)
            holder = fh.read().strip()[:20] or "unknown"
            fh.close()
            raise RunFolderError(f"{self.flag} {self.path}: in use by another run (pid "
                                 f"{holder}); wait for it or choose another folder") from None
        fh.seek(0)
        fh.truncate()
        fh.write(f"{os.getpid()}\n")
        fh.flush()
        self._lock = fh
        return self

    def write_summary(self, data: dict[str, Any]) -> Path:
        """Replace `summary.json` atomically with `data`."""
        target = self.path / SUMMARY
        tmp = self.path / f".{SUMMARY}.{os.getpid()}.tmp"
        with tmp.open("w", encoding="utf-8") as fh:
            fh.write(json.dumps(data, indent=2) + "\n")
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
        return target

    def close(self) -> None:
        """Release the lock (the lock file stays; it holds no state)."""
        if self._lock is not None:
            self._lock.close()
            self._lock = None

    def __enter__(self) -> RunFolder:
        return self.open()

    def __exit__(self, *exc: object) -> None:
        self.close()
