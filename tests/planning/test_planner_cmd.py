"""Any IPC planner: `plan --planner-cmd TEMPLATE` and YAML-named commands, with Fast
Downward's own driver standing in as the "external" planner; every plan file validated."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from agent.cli.main import main
from domains.errors import PlanningError
from planning.configs import command_config, get_config
from planning.fd import PlanStatus, locate_planner
from planning.pipeline import plan_files, plan_world
from planning.reference import load_cost_table, reference_world

DATA = Path(__file__).parent / "data" / "ipc"
FERRY = (DATA / "ferry-domain.pddl", DATA / "ferry-problem.pddl")


def _driver(alias: str) -> str:
    return (f"{sys.executable} {locate_planner().driver} --plan-file {{plan}} "
            f"--alias {alias} {{domain}} {{problem}}")


def test_plan_cmd_runs_the_driver_and_validates_every_plan(capsys):
    code = main(["plan", "--domain", str(FERRY[0]), "--problem", str(FERRY[1]),
                 "--time-limit", "8", "--planner-cmd", _driver("lama"), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert code == 0 and out["status"] == "SOLVED" and out["valid"]
    assert (out["cost"], out["metric"]) == (20, 27) and out["config"] == "command"
    assert len(out["anytime"]) >= 1 and out["anytime"][-1][1] == 20


FAKE = '''import shutil, sys
plan = sys.argv[1]
open(plan + ".1", "w").write("(sail home p2)\\n(fly c1)\\n; cost = 3 (general cost)\\n")
open(plan + ".2", "w").write("""(sail home p1)
(board c1 p1)
(sail p1 p2)
(debark c1 p2)
(board c2 p2)
(sail p2 p1)
(debark c2 p1)
(sail p1 home)
""")
'''


def test_an_invalid_plan_file_is_rejected_and_a_valid_one_kept(tmp_path):
    script = tmp_path / "fake.py"
    script.write_text(FAKE)
    cfg = command_config(f"{sys.executable} {script} {{plan}} {{domain}} {{problem}}")
    result = plan_files(*FERRY, config=cfg, time_limit_s=8)
    assert result.status is PlanStatus.SOLVED and result.valid and result.cost == 20
    assert "plan 1 of 2 is invalid at step 1 (fly c1)" in result.reason


def test_a_planner_without_plans_is_not_solved(tmp_path):
    cfg = command_config(f"{sys.executable} -c pass {{plan}} {{domain}} {{problem}}")
    result = plan_files(*FERRY, config=cfg, time_limit_s=5)
    assert result.status is PlanStatus.ERROR and not result.valid


def test_a_command_that_overruns_is_killed(tmp_path):
    cfg = command_config(f"{sys.executable} -c 'import time; time.sleep(30)' "
                         "{plan} {domain} {problem}")
    result = plan_files(*FERRY, config=cfg, time_limit_s=1)
    assert result.status is PlanStatus.TIMEOUT and result.planning_time_s < 5


def test_template_needs_all_placeholders():
    with pytest.raises(PlanningError, match=r"lacks \{plan\}"):
        command_config("planner {domain} {problem}")


def test_yaml_named_command_plans_a_world_like_any_config(tmp_path):
    yaml_file = tmp_path / "planners.yaml"
    yaml_file.write_text("planners:\n  fd-optimal:\n    description: FD driver, LM-cut\n"
                         f"    command: \"{_driver('seq-opt-lmcut')}\"\n    anytime: false\n")
    cfg = get_config(f"{yaml_file}:fd-optimal")
    assert cfg.command and not cfg.anytime and cfg.variant == "main"
    result = plan_world(reference_world(), costs=load_cost_table(),
                        config=f"{yaml_file}:fd-optimal", time_limit_s=20)
    assert result.status is PlanStatus.SOLVED and result.valid and result.cost == 31
    with pytest.raises(PlanningError, match="no planner 'nope'"):
        get_config(f"{yaml_file}:nope")
    bad = tmp_path / "bad.yaml"
    bad.write_text("planners:\n  x: {command: 'p {domain}'}\n")
    with pytest.raises(PlanningError, match=r"lacks \{problem\}, \{plan\}"):
        get_config(f"{bad}:x")
