"""Suite-wide isolation: every test session gets its own empty user cache folder (plan
cache, navigation costs), so no test reads what another run left behind. Also the
`special_file` factory: a path that is no regular file, or a huge one (hostile tests)."""

from __future__ import annotations

import os

import pytest


@pytest.fixture(autouse=True, scope="session")
def _private_cache_dir(tmp_path_factory):
    old = {k: os.environ.get(k) for k in ("YOUBOT_AGENT_CACHE_DIR", "YOUBOT_AGENT_NO_CACHE")}
    os.environ["YOUBOT_AGENT_CACHE_DIR"] = str(tmp_path_factory.mktemp("youbot-cache"))
    os.environ.pop("YOUBOT_AGENT_NO_CACHE", None)
    yield
    for key, value in old.items():
        if value is None:
            os.environ.pop(key, None)
        else:
            os.environ[key] = value


@pytest.fixture
def special_file(tmp_path):
    """`make(kind, huge_bytes)`: a FIFO, /dev/zero, a folder or a sparse file of
    `huge_bytes` NUL bytes (no line break), where a data file is expected."""
    def make(kind: str, huge_bytes: int = 0):
        from pathlib import Path

        path = tmp_path / "special.data"
        if kind == "fifo":
            os.mkfifo(path)  # opening it for reading would wait for a writer forever
        elif kind == "folder":
            path.mkdir()
        elif kind == "huge":
            with path.open("wb") as fh:
                fh.truncate(huge_bytes)
        else:
            return Path("/dev/zero")  # endless
        return path
    return make
