"""Opening a file the user named without hanging on it: regular files only, size capped.

A FIFO, a device (`/dev/zero`, `/dev/stdin`), a socket or a folder given where a data
file is expected would block `open()` (a FIFO waits for a writer) or never end
(`/dev/zero`). `open_regular(path)` opens without blocking and refuses anything but
a regular file; `read_capped(path, max_bytes)` also reads at most `max_bytes` (the
file's size is checked after opening, and the read stops there even if it grows).
Both raise `OSError` whose `strerror` says why, so every caller keeps its one line
`cannot read <what> <path>: <why>`.
"""

from __future__ import annotations

import errno
import os
import stat
from pathlib import Path
from typing import BinaryIO

MAX_BYTES = 4 * 1024 * 1024  # a data file (YAML, JSON, task list, .clp): larger is not read


def open_regular(path: str | Path) -> BinaryIO:
    """`path` opened for binary reading; OSError unless it is a regular file."""
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    try:
        mode = os.fstat(fd).st_mode
        if stat.S_ISDIR(mode):
            raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), str(path))
        if not stat.S_ISREG(mode):
            raise OSError(errno.EINVAL, "not a regular file (a pipe or a device?)",
                          str(path))
        os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def read_capped(path: str | Path, max_bytes: int) -> bytes:
    """The bytes of regular file `path`; OSError if it holds more than `max_bytes`."""
    with open_regular(path) as fh:
        data = fh.read(max_bytes + 1)
    if len(data) > max_bytes:
        raise OSError(errno.EFBIG, f"larger than {_size(max_bytes)}; not read", str(path))
    return data


def _size(n: int) -> str:
    return f"{n // (1024 * 1024)} MiB" if n % (1024 * 1024) == 0 else f"{n} bytes"
