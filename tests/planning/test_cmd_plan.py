"""`youbot-agent plan`: text and JSON output, files mode, failures without tracebacks."""

from __future__ import annotations

import json

from agent.cli.main import main


def test_default_is_the_reference_problem(capsys):
    assert main(["plan", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["status"] == "SOLVED" and data["valid"] and data["cost"] == 31
    assert len(data["plan"]) == 19 and data["planning_time_s"] < 1.0


def test_task_string(capsys, tmp_path):
    spec = "BTT<initialsituation(<S1,(M20,R20)>);goalsituation(<S5,line(M20,R20)>)>"
    assert main(["plan", "--task", spec, "--config", "fast", "--pddl-out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "(place m20-1 s5 youbot gripper)" in out and "valid True" in out
    assert (tmp_path / "problem.pddl").exists() and (tmp_path / "plan.txt").exists()
    assert (tmp_path / "domain-compact.pddl").exists() and (tmp_path / "problem-main.pddl").exists()
    from planning.plan import parse_plan_file
    from planning.validate import validate_files
    plan = parse_plan_file(tmp_path / "plan.txt")
    assert validate_files(tmp_path / "domain.pddl", tmp_path / "problem-main.pddl",
                          plan.actions, plan.reported_cost).valid


def test_files_mode_and_unsolvable_exit_code(capsys, ref_files, tmp_path):
    assert main(["plan", "--domain", str(ref_files[0]), "--problem", str(ref_files[1]),
                 "--config", "lama-first"]) == 0
    unsolvable = tmp_path / "u.pddl"
    unsolvable.write_text(ref_files[1].read_text().replace("(on o1 s1)", "(on o1 s1) (heavy o1)"))
    code = main(["plan", "--domain", str(ref_files[0]), "--problem", str(unsolvable)])
    err = capsys.readouterr().err
    assert code == 3 and "UNSOLVABLE" in err and "planner exit code" in err and "log" in err
    assert "Traceback" not in err


def test_malformed_pddl_names_file_and_line(capsys, ref_files, tmp_path):
    bad = tmp_path / "bad.pddl"
    bad.write_text(ref_files[1].read_text().replace("(= (total-cost) 0)", "(= (total-cost) x)"))
    assert main(["plan", "--domain", str(ref_files[0]), "--problem", str(bad)]) == 1
    err = capsys.readouterr().err
    assert f"{bad}:" in err and "'x' is not an integer" in err


def test_list_configs(capsys):
    assert main(["plan", "--list-configs"]) == 0
    out = capsys.readouterr().out
    assert "2016-c2-w5" in out and "lazy_wastar" in out and "default" in out


def test_task_default_and_task_file(capsys):
    assert main(["plan", "--task", "default", "--config", "bounded", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "SOLVED" and out["valid"] and out["length"] == 19
    assert main(["plan", "--task", "@reference", "--config", "fast", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)  # the first line: one o1 from S1 to S5
    assert out["valid"] and out["plan"][-1] == "(place o1-1 s5 youbot gripper)"
