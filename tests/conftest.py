"""Suite-wide isolation: every test session gets its own empty user cache folder (plan
cache, navigation costs), so no test reads what another run left behind."""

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
