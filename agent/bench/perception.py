"""`youbot-agent bench perception [--json]`: pose and type errors of the camera-only perception.

For every catalogue type, several seeded poses per type (drawn like an
episode's: `sim.placement.table_poses`) on a table of each service-area
height, with the robot at the place's navigation pose: the arm camera looks
from the three workspace views of `perceive_location` (nominal viewing
distance), the perception runs with fault profile `none` (the camera alone),
and the view that shows the object with the most pixels is scored against the
true pose (the one place truth is read). Figures: median and 95th-percentile
position error (footprint centre, mm), yaw error (deg, modulo 180, types that
are not rotationally symmetric), classification accuracy (an object no view
showed counts as wrong) and the confusion matrix, and ms per frame (render +
estimate; wall clock, and `frame_cpu_ms` the CPU time of the frame's thread, which
other processes' load changes less) with the render alone and a 160x120
reference render measured in the same run (the machine's load changes every
figure in ms; ratios to the reference are steadier). Heavy imports happen inside `run()`.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import time
from collections import Counter, defaultdict

from agent.cli import args as types

VIEWS = ("look_at_workspace", "look_at_workspace_left", "look_at_workspace_right")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the perception benchmark."""
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--poses", type=types.positive_int, default=5,
                        help="poses per type and table height")
    parser.add_argument("--seed", type=types.seed, default=0, help="seed of the poses")
    parser.add_argument("--types", default="", help="comma-separated types (default: all)")


def _percentile(values: list[float], q: float) -> float:
    if not values:
        return float("nan")
    ordered = sorted(values)
    k = (len(ordered) - 1) * q / 100
    lo, hi = math.floor(k), math.ceil(k)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (k - lo)


def heights_places(arena) -> dict[float, str]:
    """One place per table height (the first by name), lowest height first."""
    out: dict[float, str] = {}
    for name in sorted(arena.places):
        table = arena.places[name].table
        if table is not None and name.startswith("S"):
            out.setdefault(round(table.height, 3), name)
    return dict(sorted(out.items()))


def samples(poses: int = 5, seed: int = 0, types: list[str] | None = None) -> list[dict]:
    """One record per (table height, type, pose): truth, report and frame timings."""
    import numpy as np

    from sim.angles import wrap
    from sim.arm import configurations
    from sim.classify import UNKNOWN
    from sim.perception import preference
    from sim.placement import table_poses
    from sim.world import World

    out = []
    configs = configurations()
    with World(mode="kinematic", seed=seed) as w:
        catalogue = w.catalogue
        wanted = types or [t.name for t in catalogue.appearances()]
        for height, place_name in heights_places(w.arena).items():
            place = w.arena.places[place_name]
            for k_type, type_name in enumerate(wanted):
                otype = catalogue[type_name]
                (name,) = w.populate({place_name: [type_name]})
                rng = np.random.default_rng(np.random.SeedSequence([seed, k_type,
                                                                    int(height * 100)]))
                for k in range(poses):
                    (x, y, z, yaw), = table_poses(place, [otype], rng, [])
                    w.move_object(name, x, y, z, yaw)
                    w.robot.set_base_pose(*place.pose)
                    best = None
                    frames, renders, cpus = [], [], []
                    for view in VIEWS:
                        w.robot.set_arm_q(configs[view])
                        t0, c0 = time.perf_counter(), time.thread_time()
                        found = w.perception.observe()
                        frames.append((time.perf_counter() - t0) * 1000)
                        cpus.append((time.thread_time() - c0) * 1000)
                        renders.append(w.perception.render_ms)
                        for meas in found:
                            if meas.report.truth == name and (
                                    best is None
                                    or preference(meas.report) > preference(best.report)):
                                best = meas
                    truth = w.object_pose(name)
                    rec: dict = {"height": height, "place": place_name, "type": type_name,
                                 "pose": k, "frame_ms": frames, "frame_cpu_ms": cpus,
                                 "render_ms": renders}
                    if best is None:
                        rec.update(reported="not seen")
                    else:
                        r = best.report
                        rec.update(reported=r.type, pixels=r.pixels, cut=best.cut,
                                   position_mm=1000 * math.hypot(r.pose.x - truth.x,
                                                                 r.pose.y - truth.y),
                                   z_mm=1000 * (r.pose.z - truth.z), confidence=r.confidence,
                                   length=best.footprint.length, width=best.footprint.width,
                                   height_m=best.footprint.height, flat=best.footprint.flat,
                                   colour=best.footprint.colour)
                        symmetric = otype.shape == "cylinder" and otype.axis == "z"
                        if not symmetric and r.type != UNKNOWN:
                            d = wrap(2 * (r.pose.yaw - truth.yaw)) / 2
                            rec["yaw_deg"] = abs(math.degrees(d))
                    out.append(rec)
                w.clear_object(name)
    return out


def reference_render_ms(frames: int = 20, seed: int = 0) -> float:
    """Median ms of a 160x120 arm-camera render (youbot.md: about 11 ms on idle cores)."""
    from sim.arm import configurations
    from sim.world import World

    with World(mode="kinematic", seed=seed) as w:
        w.robot.set_base_pose(*w.arena.places["S1"].pose)
        w.robot.set_arm_q(configurations()["look_at_workspace"])
        times = []
        for _ in range(frames):
            t0 = time.perf_counter()
            w.camera.render(160, 120)
            times.append((time.perf_counter() - t0) * 1000)
    return statistics.median(times)


def summarise(records: list[dict]) -> dict:
    """The benchmark's figures from the sample records."""
    from sim.perception import HEIGHT, WIDTH

    pos = [r["position_mm"] for r in records if "position_mm" in r]
    yaw = [r["yaw_deg"] for r in records if "yaw_deg" in r]
    frame = [ms for r in records for ms in r["frame_ms"]]
    render = [ms for r in records for ms in r["render_ms"]]
    cpu = [ms for r in records for ms in r.get("frame_cpu_ms", ())]
    correct = sum(1 for r in records if r["reported"] == r["type"])
    confusion: dict[str, dict[str, int]] = defaultdict(dict)
    for (true, reported), n in sorted(Counter((r["type"], r["reported"])
                                              for r in records).items()):
        confusion[true][reported] = n
    per_type = {}
    for t in sorted({r["type"] for r in records}):
        rs = [r for r in records if r["type"] == t]
        ps = [r["position_mm"] for r in rs if "position_mm" in r]
        ys = [r["yaw_deg"] for r in rs if "yaw_deg" in r]
        per_type[t] = {"samples": len(rs),
                       "accuracy": round(sum(r["reported"] == t for r in rs) / len(rs), 4),
                       "position_error_mm_median": round(statistics.median(ps), 2) if ps else None,
                       "yaw_error_deg_median": round(statistics.median(ys), 2) if ys else None}
    return {
        "samples": len(records),
        "types": len({r["type"] for r in records}),
        "table_heights": sorted({r["height"] for r in records}),
        "resolution": f"{WIDTH}x{HEIGHT}",
        "position_error_mm_median": round(statistics.median(pos), 2),
        "position_error_mm_p95": round(_percentile(pos, 95), 2),
        "yaw_error_deg_median": round(statistics.median(yaw), 2),
        "yaw_error_deg_p95": round(_percentile(yaw, 95), 2),
        "classification_accuracy": round(correct / len(records), 4),
        "unknown": sum(1 for r in records if r["reported"] == "unknown"),
        "not_seen": sum(1 for r in records if r["reported"] == "not seen"),
        "frame_ms": round(statistics.median(frame), 2),
        "frame_ms_p95": round(_percentile(frame, 95), 2),
        "frame_cpu_ms": round(statistics.median(cpu), 2) if cpu else None,
        "render_ms": round(statistics.median(render), 2),
        "estimate_ms": round(statistics.median(frame) - statistics.median(render), 2),
        "confusion": dict(confusion),
        "per_type": per_type,
    }


def run(args: argparse.Namespace) -> int:
    """Run the benchmark and print the figures."""
    types = [t.strip() for t in args.types.split(",") if t.strip()] or None
    t0 = time.perf_counter()
    figures = summarise(samples(args.poses, args.seed, types))
    figures["reference_render_160x120_ms"] = round(reference_render_ms(), 2)
    figures["load_1min"] = round(os.getloadavg()[0], 2)
    figures["wall_s"] = round(time.perf_counter() - t0, 1)
    if args.json:
        print(json.dumps(figures))
        return 0
    for key, value in figures.items():
        if key in ("confusion", "per_type"):
            continue
        print(f"{key:30s} {value}")
    print("per type (accuracy, median position mm, median yaw deg):")
    for t, f in figures["per_type"].items():
        print(f"  {t:14s} {f['accuracy']:6.3f} {f['position_error_mm_median']!s:>7} "
              f"{f['yaw_error_deg_median']!s:>7}")
    print("confusion (true -> reported: count):")
    for t, row in figures["confusion"].items():
        print(f"  {t:14s} " + ", ".join(f"{k}: {v}" for k, v in row.items()))
    return 0
