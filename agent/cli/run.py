"""Run one episode: the CLIPS executive drives the simulated youBot through a task.

The default is a 3-object BTT on the 2015 arena (`domains/atwork/tasks/default.txt`),
the planner with replan-on-failure, no faults, dynamic physics, headless. Progress
(each dispatched action with its goal) goes to stderr, the summary to stdout.
With --out, writes trace.jsonl (every fact change, rule firing, skill request and
result, plan, observation; flushed per event), summary.json, scene.png (the final
scene) and timeline.png (plans and executed actions).

examples:
  youbot-agent run --out out/default
  youbot-agent run --task 'BTT<initialsituation(<S1,(R20,M20)>);goalsituation(<S5,line(R20,M20)>)>'
  youbot-agent run --task @reference --strategy retry-then-replan --faults moderate --seed 3
  youbot-agent run --mode kinematic --strategy rules-only --json
Strategies: see rules/strategies.yaml (`youbot-agent run --list-strategies`).
Exit code: 0 when the episode COMPLETED, 3 otherwise (PARTIAL, FAILED, ...), 1 on bad input.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `youbot-agent run`."""
    parser.add_argument("--task", default="default",
                        help="task string, 'default', or @FILE / a tasks file (its first task)")
    parser.add_argument("--arena", default="2015", help="arena name or YAML path (default 2015)")
    parser.add_argument("--strategy", default="replan-on-failure",
                        help="strategy name from rules/strategies.yaml")
    parser.add_argument("--faults", default="none",
                        help="fault profile: none, light, moderate, harsh (sim/faults.yaml)")
    parser.add_argument("--seed", type=int, default=0, help="seed for poses and faults")
    parser.add_argument("--mode", choices=("dynamic", "kinematic"), default="dynamic",
                        help="physics fidelity (default dynamic)")
    parser.add_argument("--gui", action="store_true", help="open the PyBullet window")
    parser.add_argument("--out", type=Path, default=None,
                        help="folder for trace.jsonl, summary.json and the pictures")
    parser.add_argument("--budget", type=float, default=900.0,
                        help="sim-time budget in seconds (default 900)")
    parser.add_argument("--planner-config", default=None,
                        help="planner configuration (see `youbot-agent plan --list-configs`)")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.add_argument("--quiet", action="store_true", help="no progress lines")
    parser.add_argument("--list-strategies", action="store_true",
                        help="list the strategies and exit")


def run(args: argparse.Namespace) -> int:
    """Play the episode and print its summary."""
    from agent.episode import EpisodeConfig, run_episode

    if args.list_strategies:
        from agent.kb.strategies import load_strategies

        for name, strategy in load_strategies().items():
            print(f"{name:20} {strategy.expansion:8} {strategy.description}")
        return 0
    config = EpisodeConfig(task=args.task, arena=args.arena, strategy=args.strategy,
                           faults=args.faults, seed=args.seed, mode=args.mode, gui=args.gui,
                           out=args.out, budget_s=args.budget,
                           **({"planner_config": args.planner_config}
                              if args.planner_config else {}))

    def progress(line: str) -> None:
        print(line, file=sys.stderr, flush=True)

    summary = run_episode(config, None if args.quiet else progress)
    print(json.dumps(summary.to_json()) if args.json else summary.format())
    return 0 if summary.status == "COMPLETED" else 3
