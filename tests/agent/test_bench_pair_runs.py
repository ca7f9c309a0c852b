"""agent.bench.pair_runs: rows of two runs paired on (task, seed, faults)."""

from __future__ import annotations

from pathlib import Path

import pytest

from agent.bench.pair_runs import report

HEAD = "task_index,strategy,faults,seed,status,goals_total,goals_achieved,score,sim_time_s\n"


def _write(path: Path, rows: list[str]) -> Path:
    path.mkdir()
    (path / "results.csv").write_text(HEAD + "".join(r + "\n" for r in rows), encoding="utf-8")
    return path


def test_two_runs_pair_on_task_seed_and_faults(tmp_path: Path) -> None:
    a = _write(tmp_path / "a", [f"1,x,f,{s},COMPLETED,5,5,100,{100 + s}" for s in range(6)]
               + ["1,x,f,6,PARTIAL,5,3,50,300", "1,y,f,0,COMPLETED,5,5,0,1"])
    b = _write(tmp_path / "b", [f"1,x,f,{s},COMPLETED,5,5,90,{110 + s}" for s in range(7)])
    text = report(f"{a}:x", str(b))
    assert "7 pairs, 6 both completed" in text
    assert "sim time to complete, s: -10.00 [-10.00, -10.00]" in text
    assert "-8.9 % of B's mean 112.5" in text
    assert "lost goals per episode: +0.29" in text and "2 against 0 in all" in text
    assert "success: 6 against 7 of 7, exact McNemar p = 1.0000 (discordant 0:1)" in text
    with pytest.raises(SystemExit, match="several strategies"):
        report(str(a), str(b))
