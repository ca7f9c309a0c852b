"""Benchmarks, each a command anyone can rerun; results are medians of several runs.

  youbot-agent bench planner [--quick]   2016 scalability and cost-range experiments
  youbot-agent bench kb [--json]         fact changes/s, rule firings/s, replan latency
  youbot-agent bench sim [--json]        simulation steps/s in both modes, camera frame cost
  youbot-agent bench strategies ...      every strategy on identical tasks, seeds and faults
  youbot-agent bench skills [--runs N]   sim and wall seconds per skill, both fidelity modes
  youbot-agent bench perception [--json] pose and type errors of the camera-only perception
  youbot-agent bench episode [--json]    episode real-time factor, both modes, cold/warm cache
  youbot-agent bench view [--runs N]     episode wall time with and without `run --serve`
"""

from __future__ import annotations

import argparse
import importlib

from agent.cli.args import verbose_parent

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
    "episode": ("agent.bench.episode",
                "real-time factor of whole episodes, both modes side by side, cold/warm cache"),
    "view": ("agent.bench.view", "episode wall time with and without the live viewer"),
}


# bench name -> examples shown by `youbot-agent bench NAME --help` (after the module's
# own description, unless its docstring already has an examples section).
EXAMPLES: dict[str, tuple[str, ...]] = {
    "planner": ("youbot-agent bench planner --quick", "youbot-agent bench planner --out out/p"),
    "kb": ("youbot-agent bench kb", "youbot-agent bench kb --json --runs 3"),
    "sim": ("youbot-agent bench sim", "youbot-agent bench sim --json"),
    "strategies": ("youbot-agent bench strategies --seeds 5 --faults none,moderate",),
    "skills": ("youbot-agent bench skills --runs 3",),
    "perception": ("youbot-agent bench perception --json",
                   "youbot-agent bench perception --types R20,M30 --poses 2"),
}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """One sub-parser per benchmark, described by its module's docstring and examples;
    each benchmark module adds its own options."""
    sub = parser.add_subparsers(dest="bench", metavar="BENCH", required=True)
    for name, (module_name, help_text) in BENCHES.items():
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name != module_name:
                raise
            continue  # that benchmark has not landed yet; the others still work
        doc = (module.__doc__ or help_text).strip()
        epilog = None if "examples:" in doc else "examples:\n" + "\n".join(
            f"  {line}" for line in EXAMPLES.get(name, ()))
        bench = sub.add_parser(name, help=help_text, description=doc, epilog=epilog,
                               parents=[verbose_parent()],
                               formatter_class=argparse.RawDescriptionHelpFormatter)
        bench.set_defaults(_bench_module=module_name)
        module.add_arguments(bench)


def run(args: argparse.Namespace) -> int:
    """Run the chosen benchmark."""
    return int(importlib.import_module(args._bench_module).run(args) or 0)
