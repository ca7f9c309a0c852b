"""Plan a task string, the 2016 reference problem, or a PDDL domain/problem with Fast Downward.

Prints the validated plan, its cost, length and the planning time. Unsolvable,
timeout and planner crashes are reported with the planner's exit code and the
path of its log, and exit with code 3. Without --task or --domain/--problem it
plans the 2016 reference problem (three objects to S5, the 2016 cost table).

examples:
  youbot-agent plan                                   # the 2016 reference problem: cost 31
  youbot-agent plan --task 'BTT<initialsituation(<S1,(M20,R20)>);goalsituation(<S5,line(M20,R20)>)>'
  youbot-agent plan --task '...' --config 2016-c2-w5 --time-limit 30 --pddl-out out/plan --json
  youbot-agent plan --domain domain.pddl --problem p01.pddl --config lama-first
  youbot-agent plan --domain d.pddl --problem p.pddl \\
      --planner-cmd 'my-planner {domain} {problem} --out {plan}'   # any IPC planner
  youbot-agent plan --config planners.yaml:my-planner             # one named in YAML
  youbot-agent plan --list-configs
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from agent.cli import args as types

EXIT_NOT_SOLVED = 3


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `youbot-agent plan`."""
    src = parser.add_mutually_exclusive_group()
    src.add_argument("--task", metavar="SPEC",
                     help="referee-box task string (BTT/BMT/PPT), 'default', or @FILE (first line)")
    src.add_argument("--domain", type=types.path, metavar="D",
                     help="PDDL domain file (with --problem)")
    parser.add_argument("--problem", type=types.path, metavar="P", help="PDDL problem file")
    parser.add_argument("--arena", default=None, metavar="A",
                        help="arena name or YAML path (default 2015)")
    parser.add_argument("--config", default="default", metavar="NAME",
                        help="planner configuration (see --list-configs; FILE.yaml:NAME for "
                             "one defined in YAML; default: default)")
    parser.add_argument("--planner-cmd", metavar="TEMPLATE",
                        help="run an external planner instead: an argument list with {domain} "
                             "{problem} {plan} (no shell); its plan files plan, plan.1, ... "
                             "are all validated")
    parser.add_argument("--time-limit", type=types.seconds, default=10.0, metavar="S",
                        help="planner time limit in seconds (default 10)")
    parser.add_argument("--pddl-out", type=types.path, metavar="DIR",
                        help="keep problem, plan and planner log in DIR")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--list-configs", action="store_true",
                        help="list the named configurations and their search strings")


def _list_configs() -> int:
    from planning.configs import CONFIGS
    for name, cfg in CONFIGS.items():
        print(f"{name:26s} [{cfg.variant}{', anytime' if cfg.anytime else ''}] {cfg.description}")
        print(f"    {cfg.search_string()}")
    return 0


def run(args: argparse.Namespace) -> int:
    """Plan and print; 0 when a validated plan was found, 3 otherwise."""
    from domains.errors import PlanningError
    from planning.fd import PlanStatus
    from planning.pipeline import plan_files, plan_world
    from planning.plan import format_plan

    if args.list_configs:
        return _list_configs()
    if args.planner_cmd is not None and not args.planner_cmd.strip():
        raise PlanningError("--planner-cmd '': an empty planner command")
    if args.planner_cmd:
        from planning.configs import command_config
        args.config = command_config(args.planner_cmd)
    else:
        from planning.configs import get_config
        get_config(args.config)  # an unknown name is an error before any work
    if (args.domain is None) != (args.problem is None):
        raise PlanningError("--domain and --problem go together")
    out: Path | None = args.pddl_out
    if out is not None:
        from agent.run_folder import check_writable
        check_writable(out, "--pddl-out")
    if args.domain is not None:
        result = plan_files(args.domain, args.problem, config=args.config,
                            time_limit_s=args.time_limit, log_dir=out)
    else:
        if args.task:
            from domains.arena import load_arena
            from domains.task_files import first_task_spec
            from domains.task_world import task_world
            from domains.taskspec import parse_task
            arena = load_arena(args.arena or "2015")
            task = parse_task(first_task_spec(args.task), arena)
            world, costs = task_world(task, arena), None
            args.arena = arena
        else:
            from planning.reference import load_cost_table, reference_world
            world, costs = reference_world(), load_cost_table()
        result = plan_world(world, arena=args.arena, costs=costs, config=args.config,
                            time_limit_s=args.time_limit, workdir=out)
    if out is not None and args.domain is None:  # make the folder self-contained
        import shutil

        from planning.configs import get_config
        from planning.pipeline import default_domain
        for variant in dict.fromkeys(("main", get_config(args.config).variant)):
            shutil.copy(default_domain(variant), out / default_domain(variant).name)
    if out is not None and result.plan:
        (out / "plan.txt").write_text(format_plan(result.plan, result.cost), encoding="utf-8")
    if args.json:
        print(result.to_json())
    elif result.status is PlanStatus.SOLVED:
        for step in result.plan:
            print(step)
        metric = f", metric {result.metric}" if result.metric is not None else ""
        print(f"; status {result.status.value}, valid {result.valid}, cost {result.cost}{metric}, "
              f"length {len(result.plan)}, planning time {result.planning_time_s:.3f} s, "
              f"config {result.config}")
        if len(result.anytime) > 1:
            print("; anytime: " + ", ".join(f"{c} at {t:.2f} s" for t, c in result.anytime))
    if result.status is not PlanStatus.SOLVED:
        log = f", log {result.log_path}" if result.log_path else ""
        print(f"youbot-agent plan: {result.status.value}: {result.reason} "
              f"(planner exit code {result.exit_code}{log})", file=sys.stderr)
        return EXIT_NOT_SOLVED
    return 0
