"""Benchmarks, each a command anyone can rerun; results are medians of several runs.

  youbot-agent bench planner [--quick]   2016 scalability and cost-range experiments
  youbot-agent bench kb [--json]         fact changes/s, rule firings/s, replan latency
  youbot-agent bench sim [--json]        simulation steps/s in both modes, camera frame cost
  youbot-agent bench strategies ...      every strategy on identical tasks, seeds and faults
  youbot-agent bench skills [--runs N]   sim and wall seconds per skill, both fidelity modes
  youbot-agent bench perception [--json] pose and type errors of the camera-only perception
"""

from __future__ import annotations

import argparse
import importlib

# bench name -> module defining add_arguments(parser) and run(args) -> int
BENCHES: dict[str, tuple[str, str]] = {
    "planner": ("agent.bench.planner",
                "planner scalability (1..25 objects) and cost-range experiments"),
    "kb": ("agent.bench.kb", "knowledge-base throughput and replan latency"),
    "sim": ("agent.bench.sim", "simulation steps per second and camera frame cost"),
    "strategies": ("agent.bench.strategies", "compare strategies on the same seeds and faults"),
    "skills": ("agent.bench.skills",
               "sim and wall seconds per skill (medians, both fidelity modes)"),
    "perception": ("agent.bench.perception",
                   "pose and type errors of the camera-only perception, ms per frame"),
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """One sub-parser per benchmark; each benchmark module adds its own options."""
    sub = parser.add_subparsers(dest="bench", metavar="BENCH", required=True)
    for name, (module_name, help_text) in BENCHES.items():
        bench = sub.add_parser(name, help=help_text)
        bench.set_defaults(_bench_module=module_name)
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name != module_name:
                raise
            continue  # that benchmark has not landed yet; the others still work
        module.add_arguments(bench)


def run(args: argparse.Namespace) -> int:
    """Run the chosen benchmark."""
    return int(importlib.import_module(args._bench_module).run(args) or 0)
