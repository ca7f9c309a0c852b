"""Per-skill sim seconds and wall seconds (medians over seeded runs, both fidelity modes).

  python -m agent.bench.skills [--runs 5] [--modes kinematic dynamic] [--json]
  youbot-agent bench skills ...          (the same, through the bench registry)

Each run is one seeded carry-and-insert scenario driven by calling the skills
directly: START -> S1 (move), perceive, pick + stage two objects, S1 -> S2,
perceive, unstage + place one, unstage + insert the other into a container.
A skill that fails ends the run; the table counts successes and failures, and
the medians are over successful executions only.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
from collections import defaultdict

from agent.cli import args as types

R, G = "youbot", "gripper"
SCENARIO: tuple[tuple[str, ...], ...] = (
    ("move_base_safe", "start", "s1", R, G),
    ("perceive_location", "s1", R, G),
    ("pick", "r20-1", "s1", R, G),
    ("stage", "r20-1", "platform-left", G),
    ("pick", "m20_100-1", "s1", R, G),
    ("stage", "m20_100-1", "platform-middle", G),
    ("move_base_safe", "s1", "s2", R, G),
    ("perceive_location", "s2", R, G),
    ("unstage", "r20-1", "platform-left", G),
    ("place", "r20-1", "s2", R, G),
    ("unstage", "m20_100-1", "platform-middle", G),
    ("insert", "m20_100-1", "container_b-1", G, R, "s2"),
)
INITIAL = {"S1": ["R20", "M20_100"], "S2": ["CONTAINER_B"]}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the skill benchmark."""
    parser.add_argument("--runs", type=types.positive_int, default=5,
                        help="seeded runs per mode (default 5)")
    parser.add_argument("--modes", nargs="+", default=["kinematic", "dynamic"],
                        choices=["kinematic", "dynamic"], help="fidelity modes")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")


def measure(mode: str, runs: int) -> dict[str, dict[str, list]]:
    """skill -> {'sim': [...], 'wall': [...], 'failed': [reasons]} over `runs` seeds."""
    from sim.world import World
    from skills.runner import run_skill

    out: dict[str, dict[str, list]] = defaultdict(lambda: {"sim": [], "wall": [], "failed": []})
    for seed in range(runs):
        with World(mode=mode, seed=seed) as w:
            w.populate(INITIAL)
            for step in SCENARIO:
                res = run_skill(w, *step)
                rec = out[step[0]]
                if not res.succeeded:
                    rec["failed"].append(res.reason)
                    break
                rec["sim"].append(res.sim_s)
                rec["wall"].append(res.wall_s)
    return dict(out)


def table(results: dict[str, dict[str, dict[str, list]]]) -> str:
    """A markdown table: skill x mode -> median sim s, median wall s, ok / failed."""
    lines = ["| skill | mode | median sim s | median wall s | ok | failed |",
             "|---|---|---:|---:|---:|---|"]
    for skill in dict.fromkeys(s[0] for s in SCENARIO):
        for mode, res in results.items():
            rec = res.get(skill, {"sim": [], "wall": [], "failed": []})
            sim = f"{statistics.median(rec['sim']):.2f}" if rec["sim"] else "-"
            # 0.1 ms resolution: a kinematic stage takes well under a millisecond now
            wall = f"{statistics.median(rec['wall']):.4f}" if rec["wall"] else "-"
            failed = ", ".join(rec["failed"]) or "0"
            lines.append(f"| {skill} | {mode} | {sim} | {wall} | {len(rec['sim'])} | {failed} |")
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Measure and print."""
    results = {mode: measure(mode, args.runs) for mode in args.modes}
    if args.json:
        print(json.dumps(results, indent=2))
    else:
        print(table(results))
    return 0


def main(argv: list[str] | None = None) -> int:
    """`python -m agent.bench.skills`."""
    parser = argparse.ArgumentParser(prog="python -m agent.bench.skills", description=__doc__)
    add_arguments(parser)
    return run(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
