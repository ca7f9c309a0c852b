"""`youbot-agent bench view`: one round of the three conditions, in real processes and Chromium.

The figures depend on the machine, so the test checks what the report must hold: every
condition ran once per round, times are positive, and the paired ratio of plain to itself
is exactly 1. .ci/run installs Chromium when it is missing.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
pytestmark = pytest.mark.slow


def test_one_round_reports_every_condition_paired_to_plain() -> None:
    proc = subprocess.run([sys.executable, "-m", "agent", "bench", "view", "--runs", "1",
                           "--json"], capture_output=True, text=True, cwd=REPO, timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    result = json.loads(proc.stdout.strip().splitlines()[-1])
    assert result["runs"] == 1
    conditions = result["conditions"]
    assert set(conditions) == {"plain", "serve", "serve+page"}
    for row in conditions.values():
        assert len(row["wall_s"]) == 1 and row["wall_s"][0] > 0
        low, high = row["paired_ratio_range"]
        assert low <= row["paired_ratio"] <= high
    assert conditions["plain"]["paired_ratio"] == 1.0


def test_rounds_below_one_are_refused() -> None:
    proc = subprocess.run([sys.executable, "-m", "agent", "bench", "view", "--runs", "0"],
                          capture_output=True, text=True, cwd=REPO, timeout=120)
    assert proc.returncode != 0
    assert "--runs must be at least 1" in proc.stderr
    assert "Traceback" not in proc.stderr
