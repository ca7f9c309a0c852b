"""`youbot-agent bench sim [--json]`: simulation steps per second in both modes, camera frame cost.

The scene is the 2015 arena, the robot and 12 objects on four tables; the
robot drives from START towards S3 while the steps are timed (the objects rest
and sleep). Figures are medians of several runs. Heavy imports happen inside
`run()`, never at import.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

from agent.cli import args as types

OBJECTS = {"S1": ["R20", "M20", "F20_20_B"], "S2": ["M30", "M20_100", "F20_20_G"],
           "S4": ["S40_40_B", "M20", "R20"], "S5": ["F20_20_B", "S40_40_G", "M30"]}


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the sim benchmark."""
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--runs", type=types.positive_int, default=3,
                        help="runs per figure (median)")
    parser.add_argument("--steps", type=types.positive_int, default=2400, help="steps per run")


def _steps_per_s(mode: str, steps: int, objects: bool, seed: int) -> float:
    from sim.world import World

    with World(mode=mode, seed=seed) as w:
        if objects:
            w.populate(OBJECTS)
        w.step(240)  # let everything settle and fall asleep
        w.base.command_place("S3")
        t0 = time.perf_counter()
        w.step(steps)
        return steps / (time.perf_counter() - t0)


def _camera_ms(frames: int, seed: int) -> float:
    from sim.world import World

    with World(mode="kinematic", seed=seed) as w:
        w.populate(OBJECTS)
        w.robot.set_base_pose(*w.arena.places["S1"].pose)
        w.arm.command_config("look_at_workspace")
        w.run_until_idle(10)
        times = []
        for _ in range(frames):
            t0 = time.perf_counter()
            w.camera.render()
            times.append((time.perf_counter() - t0) * 1000)
        return statistics.median(times)


def measure(runs: int = 3, steps: int = 2400) -> dict[str, float]:
    """All figures (medians over `runs`)."""
    out: dict[str, float] = {}
    for key, mode, objects in (("dynamic_steps_per_s", "dynamic", True),
                               ("kinematic_steps_per_s", "kinematic", True),
                               ("robot_only_dynamic_steps_per_s", "dynamic", False)):
        out[key] = round(statistics.median(
            _steps_per_s(mode, steps, objects, seed) for seed in range(runs)), 1)
    out["camera_frame_ms"] = round(statistics.median(_camera_ms(20, s) for s in range(runs)), 2)
    out["camera_resolution"] = "160x120"
    out["objects"] = sum(len(v) for v in OBJECTS.values())
    out["runs"] = runs
    out["steps_per_run"] = steps
    return out


def run(args: argparse.Namespace) -> int:
    """Run the benchmark and print the figures."""
    figures = measure(args.runs, args.steps)
    if args.json:
        print(json.dumps(figures))
    else:
        for key, value in figures.items():
            print(f"{key:34s} {value}")
    return 0
