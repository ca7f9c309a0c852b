"""`bench perception`: every type at every table height meets the accuracy targets; JSON keys."""

from __future__ import annotations

import json

from agent.bench.perception import samples, summarise
from agent.cli.main import main


def test_every_type_every_height_meets_the_targets():
    records = samples(poses=1, seed=0)
    figures = summarise(records)
    assert figures["types"] == 17 and figures["table_heights"] == [0.0, 0.05, 0.1, 0.15]
    assert figures["position_error_mm_median"] <= 5.0
    assert figures["yaw_error_deg_median"] <= 5.0
    assert figures["classification_accuracy"] >= 0.98, figures["confusion"]


def test_cli_json_has_the_documented_keys(capsys):
    assert main(["bench", "perception", "--json", "--poses", "1", "--types", "R20,M30"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("position_error_mm_median", "position_error_mm_p95", "yaw_error_deg_median",
                "classification_accuracy", "confusion", "frame_ms", "render_ms",
                "reference_render_160x120_ms", "load_1min"):
        assert key in out, key
    assert out["samples"] == 8 and set(out["confusion"]) == {"R20", "M30"}
