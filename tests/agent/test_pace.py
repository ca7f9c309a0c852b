"""`run --pace X`: a kinematic episode held to at most X sim seconds per wall second, so a
person (or the browser test) can watch it live; the trace is the unpaced one."""

from __future__ import annotations

from pathlib import Path

from agent.episode import EpisodeConfig, run_episode
from agent.trace import read_trace, strip_wall

TASK = "BTT<initialsituation(<S1,R20>);goalsituation(<S2,R20>)>"


def _run(out: Path, pace: float | None):
    config = EpisodeConfig(task=TASK, mode="kinematic", out=out, pictures=False, pace=pace)
    return run_episode(config)


def test_paced_episode_is_slower_and_traces_the_same(tmp_path: Path) -> None:
    fast = _run(tmp_path / "fast", None)
    paced = _run(tmp_path / "paced", 40.0)
    assert fast.status == paced.status == "COMPLETED"
    assert paced.sim_time_s == fast.sim_time_s
    assert paced.wall_time_s >= 0.9 * paced.sim_time_s / 40.0
    same = [strip_wall(e) for e in read_trace(tmp_path / "fast" / "trace.jsonl")]
    assert same == [strip_wall(e) for e in read_trace(tmp_path / "paced" / "trace.jsonl")]
