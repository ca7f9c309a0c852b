"""The episode loop imports nothing of the project or its libraries: everything it needs is
imported while the episode is set up (agent.episode.LOOP_MODULES), so an episode's wall
time, and with it the real-time factor `bench episode` reports, is the episode's own work.
Real CLIPS, Fast Downward and PyBullet, in a fresh interpreter with an empty cache."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

PACKAGES = ("agent", "planning", "sim", "skills", "domains", "scipy", "numpy",
            "fast_downward", "clips", "pybullet", "yaml")

SCRIPT = """
import json, sys
from agent.episode import Episode, EpisodeConfig
episode = Episode(EpisodeConfig(task="default", strategy=sys.argv[1], mode="kinematic"))
before = set(sys.modules)
summary = episode.run()
print(json.dumps({"status": summary.status, "new": sorted(set(sys.modules) - before)}))
"""


@pytest.mark.parametrize("strategy", ["replan-on-failure", "rules-only"])
def test_the_loop_imports_no_package_module(tmp_path, strategy: str) -> None:
    env = {**os.environ, "YOUBOT_AGENT_CACHE_DIR": str(tmp_path / "cache")}
    done = subprocess.run([sys.executable, "-c", SCRIPT, strategy], capture_output=True,
                          text=True, env=env, timeout=300, check=True)
    result = json.loads(done.stdout.strip().splitlines()[-1])
    assert result["status"] == "COMPLETED"
    late = [m for m in result["new"] if m.split(".")[0] in PACKAGES]
    assert late == [], f"imported inside the loop (add to LOOP_MODULES): {late}"
