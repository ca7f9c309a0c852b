"""`youbot-agent bench episode`: whole episodes in fresh processes, cold and warm cache, the
real-time factor per mode and its ratio against dynamic mode measured in the same run."""

from __future__ import annotations

import pytest

from agent.bench import episode as bench

TASK = "BTT<initialsituation(<S1,R20>);goalsituation(<S2,R20>)>"


@pytest.mark.slow
def test_rows_for_both_modes_with_ratios():
    rows = bench.measure(TASK, ["kinematic", "dynamic"], ["rules-only"], runs=1)
    assert [(r["mode"], r["cache"]) for r in rows] == [
        ("kinematic", "cold"), ("kinematic", "warm"), ("dynamic", "cold"), ("dynamic", "warm")]
    for r in rows:
        assert r["statuses"] == ["COMPLETED"]
        assert r["sim_s"] > 5 and r["wall_s"] > 0 and r["cpu_s"] > 0
        assert r["rtf"] == pytest.approx(r["sim_s"] / r["wall_s"], rel=1e-3, abs=0.1)
    dyn = {r["cache"]: r["rtf"] for r in rows if r["mode"] == "dynamic"}
    for r in rows:
        assert r["x_dynamic"] == pytest.approx(r["rtf"] / dyn[r["cache"]], abs=0.06)
    table = bench._table(rows)
    assert table.count("\n") == 1 + len(rows) and "x dynamic" in table


def test_bad_mode_is_a_config_error():
    import argparse

    from domains.errors import ConfigError

    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    with pytest.raises(ConfigError, match="unknown mode"):
        bench.run(parser.parse_args(["--modes", "kinematic,fast"]))
