"""Private temporary folders of planner calls: named by owner pid, removed on every path.

`planner_dir(kind)` makes `youbot-fd-<kind>-<pid>-XXXX` in the system temp dir.
Callers remove it in a `finally`; a run killed before that leaves it behind, so
`sweep_stale()` (called once per process by the planner runner) removes every
`youbot-fd-*` folder whose owner pid is gone, and folders of the older naming
(no pid, e.g. `youbot-fd-log-*`) once they are an hour old.
"""

from __future__ import annotations

import os
import re
import shutil
import tempfile
import time
from pathlib import Path

_PREFIX = "youbot-fd-"
_OWNED = re.compile(r"^youbot-fd-[a-z]+-(\d+)-")
_OLD_AGE_S = 3600.0
_swept = False


def planner_dir(kind: str) -> Path:
    """A new private folder for one planner call."""
    return Path(tempfile.mkdtemp(prefix=f"{_PREFIX}{kind}-{os.getpid()}-"))


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def sweep_stale(root: Path | None = None, force: bool = False) -> list[Path]:
    """Remove stale planner folders (once per process unless `force`); returns them."""
    global _swept
    if _swept and not force:
        return []
    _swept = True
    root = Path(root or tempfile.gettempdir())
    removed: list[Path] = []
    now = time.time()
    for path in root.glob(_PREFIX + "*"):
        try:
            if not path.is_dir() or path.stat().st_uid != os.getuid():
                continue
            match = _OWNED.match(path.name)
            if match:
                stale = int(match.group(1)) != os.getpid() and not _alive(int(match.group(1)))
            else:
                stale = now - path.stat().st_mtime > _OLD_AGE_S
        except OSError:
            continue
        if stale:
            shutil.rmtree(path, ignore_errors=True)
            removed.append(path)
    return removed
