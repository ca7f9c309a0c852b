"""`youbot-agent bench planner`: the 2016 scalability and cost-range experiments, rerunnable.

Scalability: random seeded transport tasks with 1..25 objects on the 2015 arena
(objects on service areas, robot at START), each configuration with a time limit
(60 s as in 2016); per size and configuration the median over --runs seeds of the
first-plan time, the best cost, its length and the time it was found.
Cost range: 15 objects in the world, 9 to transport, 4 of them into a container,
every move costing C (1..1000), other actions 1: plan length, planning time and
the redundant actions (planning.redundancy) of the returned plan.
Writes scalability.csv, cost_range.csv and PNG plots into --out; shows progress.

examples:
  youbot-agent bench planner --quick
  youbot-agent bench planner --configs default lama-first 2016-c2-w5 --sizes 5 10 25 --runs 3
  youbot-agent bench planner --user-pddl --sizes 5 10 15 20 25 --runs 10   # plain PDDL files
  youbot-agent bench planner --user-pddl --sizes 25 --first-run 20 --configs default lama
  youbot-agent bench planner --user-pddl --rescore out/bench-planner/user_pddl.csv --out out/r
"""

from __future__ import annotations

import argparse
import csv
import re
import statistics
from pathlib import Path

from agent.cli import args as types

QUICK_SIZES = (1, 3, 5)
QUICK_CONFIGS = ("fast", "2016-c2-w5", "default")
QUICK_COSTS = (1, 2, 10, 205)
FULL_COSTS = (1, 2, 4, 8, 11, 20, 50, 100, 205, 500, 1000)
OWN_CONFIGS = ("lama-first", "fast", "anytime", "default")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of the planner benchmark."""
    parser.add_argument("--quick", action="store_true", help="a small subset (< 1 minute)")
    parser.add_argument("--out", type=types.path, default=Path("out/bench-planner"), metavar="DIR")
    parser.add_argument("--configs", nargs="+", metavar="NAME",
                        help="configurations (default: the ten 2016 sets + own)")
    parser.add_argument("--sizes", nargs="+", type=types.positive_int, metavar="N",
                        help="object counts (default 1..25)")
    parser.add_argument("--runs", type=types.positive_int, default=None,
                        help="seeds per cell (default 3)")
    parser.add_argument("--time-limit", type=types.seconds, default=None, metavar="S",
                        help="per-run planner limit (default 60, quick 3)")
    parser.add_argument("--costs", nargs="+", type=int, metavar="C",
                        help="navigation costs of the cost-range experiment")
    parser.add_argument("--cost-range-configs", nargs="+", metavar="NAME",
                        help="configurations of the cost-range experiment "
                             "(default: 2016-c2-w5 and default; quick: fast)")
    parser.add_argument("--skip-cost-range", action="store_true")
    parser.add_argument("--skip-scalability", action="store_true")
    parser.add_argument("--user-pddl", action="store_true",
                        help="plan quality on plain PDDL files instead (agent/bench/planner_user"
                             ".py): default vs seq-sat-fdss-2023 and lama, first plan and cost "
                             "at --checkpoints; --sizes (default 5 10 15 20 25), --runs "
                             "problems per size (default 10)")
    parser.add_argument("--checkpoints", nargs="+", type=types.seconds, metavar="S",
                        help="with --user-pddl: the times costs are read at (default 1 3 10)")
    parser.add_argument("--reference-time", type=types.seconds, default=None, metavar="S",
                        help="with --user-pddl: also plan every problem with every config for "
                             "S seconds; the best cost found is the reference of the ratios")
    parser.add_argument("--reference-configs", nargs="+", metavar="NAME",
                        help="with --reference-time: the configs of the long runs "
                             "(default: --configs)")
    parser.add_argument("--references", type=types.path, default=None, metavar="FILE",
                        help="with --user-pddl: known best costs per problem (default "
                             "agent/bench/data/user_pddl_references.csv); ratios use the "
                             "lower of it and this run's best")
    parser.add_argument("--write-references", action="store_true",
                        help="with --user-pddl: merge this run's best costs into --references")
    parser.add_argument("--rescore", type=types.path, default=None, metavar="CSV",
                        help="with --user-pddl: rate an earlier run's user_pddl.csv against "
                             "--references again (no planning); writes into --out")
    parser.add_argument("--first-run", type=types.seed, default=0, metavar="K",
                        help="with --user-pddl: seeds 1000 (K + k) + n, k < --runs (held-out "
                             "problems; default 0)")


def _median(values: list[float]) -> float | None:
    return statistics.median(values) if values else None


def scalability(configs, sizes, runs, time_limit, costs, places, progress) -> list[dict]:
    """One row per (size, config): medians over `runs` seeds."""
    from planning.fd import PlanStatus
    from planning.pipeline import plan_world
    from planning.randomtask import random_world

    rows = []
    for n in sizes:
        for name in configs:
            first, best_t, cost, length, solved = [], [], [], [], 0
            for run in range(runs):
                world = random_world(n, seed=1000 * run + n, places=places)
                res = plan_world(world, costs=costs, config=name, time_limit_s=time_limit)
                progress.update(1)
                if res.status is PlanStatus.SOLVED and res.valid:
                    solved += 1
                    first.append(res.anytime[0][0])
                    best_t.append(res.anytime[-1][0])
                    cost.append(res.cost)
                    length.append(len(res.plan))
            rows.append({"objects": n, "config": name, "runs": runs, "solved": solved,
                         "first_plan_s": _median(first), "best_plan_s": _median(best_t),
                         "cost": _median(cost), "length": _median(length),
                         "time_limit_s": time_limit})
    return rows


def cost_range(nav_costs, config, time_limit, places, progress) -> list[dict]:
    """One row per navigation cost: plan length, time, redundancy of the returned plan."""
    from domains.paths import domain_dir
    from planning.fd import PlanStatus
    from planning.pddl_model import load_domain, parse_problem
    from planning.pipeline import plan_world
    from planning.problem import write_problem
    from planning.randomtask import cost_range_world, uniform_costs
    from planning.redundancy import find_redundancy

    domain = load_domain(domain_dir() / "domain.pddl")
    world = cost_range_world(seed=0, places=places)
    rows = []
    for c in nav_costs:
        costs = uniform_costs(("start", *places), c)
        res = plan_world(world, costs=costs, config=config, time_limit_s=time_limit)
        progress.update(1)
        row = {"nav_cost": c, "config": config, "status": res.status.value,
               "length": len(res.plan), "cost": res.cost,
               "planning_time_s": res.anytime[-1][0] if res.anytime else None,
               "redundant_singles": None, "redundant_pairs": None, "removable": None}
        if res.status is PlanStatus.SOLVED:
            problem = parse_problem(write_problem(world, costs).text)
            rep = find_redundancy(domain, problem, res.plan, max_pairs=5000)
            row.update(redundant_singles=len(rep.singles), redundant_pairs=len(rep.pairs),
                       removable=rep.removed)
        rows.append(row)
    return rows


def _write_csv(path: Path, rows: list[dict]) -> None:
    if not rows:
        return
    with open(path, "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def _plot_scalability(rows: list[dict], out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for name in dict.fromkeys(r["config"] for r in rows):
        mine = [r for r in rows if r["config"] == name and r["cost"] is not None]
        xs = [r["objects"] for r in mine]
        axes[0].plot(xs, [r["first_plan_s"] for r in mine], marker="o", label=name)
        axes[1].plot(xs, [r["cost"] for r in mine], marker="o", label=name)
        axes[2].plot(xs, [r["length"] for r in mine], marker="o", label=name)
    axes[0].set_yscale("log")
    for ax, title in zip(axes, ("first plan time [s]", "best cost", "plan length"), strict=True):
        ax.set_xlabel("objects")
        ax.set_title(title)
    axes[2].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "scalability.png", dpi=110)
    plt.close(fig)


def _plot_cost_range(rows: list[dict], out: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.5))
    for name in dict.fromkeys(r["config"] for r in rows):
        ok = [r for r in rows if r["length"] and r["config"] == name]
        xs = [r["nav_cost"] for r in ok]
        axes[0].plot(xs, [r["length"] for r in ok], marker="o", label=name)
        axes[1].plot(xs, [r["planning_time_s"] for r in ok], marker="o", label=name)
        axes[2].plot(xs, [r["removable"] for r in ok], marker="o", label=name)
    axes[2].legend(fontsize=7)
    for ax, title in zip(axes, ("plan length", "planning time [s]", "removable actions"),
                         strict=True):
        ax.set_xscale("log")
        ax.set_xlabel("navigation cost")
        ax.set_title(title)
    fig.tight_layout()
    fig.savefig(out / "cost_range.png", dpi=110)
    plt.close(fig)


def _table(rows: list[dict], keys: list[str]) -> str:
    def fmt(v):
        return f"{v:.3f}" if isinstance(v, float) else str(v)
    lines = [" | ".join(keys)]
    lines += [" | ".join(fmt(r[k]) for k in keys) for r in rows]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    """Run the chosen experiments and write CSV + PNG into --out."""
    from tqdm import tqdm

    from planning.configs import CONFIGS, get_config

    if args.user_pddl:
        return _run_user_pddl(args)
    quick = args.quick
    configs = args.configs or (QUICK_CONFIGS if quick else
                               tuple(f"2016-c{c}-w{w}" for c in (1, 2) for w in range(1, 6))
                               + OWN_CONFIGS)
    for name in configs:
        get_config(name)  # unknown names fail before any run
    sizes = args.sizes or (QUICK_SIZES if quick else tuple(range(1, 26)))
    runs = args.runs or (1 if quick else 3)
    limit = args.time_limit or (3.0 if quick else 60.0)
    nav = args.costs or (QUICK_COSTS if quick else FULL_COSTS)
    cr_configs = args.cost_range_configs or (("fast",) if quick else ("2016-c2-w5", "default"))
    for name in cr_configs:
        get_config(name)
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    costs, places = _layout_costs()
    total = (0 if args.skip_scalability else len(sizes) * len(configs) * runs) \
        + (0 if args.skip_cost_range else len(nav) * len(cr_configs))
    with tqdm(total=total, desc="bench planner", unit="run") as progress:
        if not args.skip_scalability:
            rows = scalability(configs, sizes, runs, limit, costs, places, progress)
            _write_csv(out / "scalability.csv", rows)
            _plot_scalability(rows, out)
            print(_table(rows, ["objects", "config", "solved", "first_plan_s", "best_plan_s",
                                "cost", "length"]))
        if not args.skip_cost_range:
            cr = [row for name in cr_configs
                  for row in cost_range(nav, name, min(limit, 10.0), places[:6], progress)]
            _write_csv(out / "cost_range.csv", cr)
            _plot_cost_range(cr, out)
            print(_table(cr, ["nav_cost", "config", "status", "length", "cost", "planning_time_s",
                              "redundant_singles", "redundant_pairs", "removable"]))
    print(f"written to {out} ({len(CONFIGS)} configurations known)")
    return 0


def _layout_costs() -> tuple[dict[tuple[str, str], int], tuple[str, ...]]:
    """The 2016 layout of the 2015 arena: START, S1..S7, EXIT (the arena's other places unused)."""
    from planning.pipeline import world_costs

    keep = {"start", "exit", *(f"s{k}" for k in range(1, 8))}
    costs = {(a, b): v for (a, b), v in world_costs("2015").items()
             if a.lower() in keep and b.lower() in keep}
    places = tuple(sorted({p.lower() for p, _ in costs if re.fullmatch(r"s\d+", p.lower())}))
    return costs, places


def _rescore(args: argparse.Namespace, references: dict) -> int:
    """--user-pddl --rescore CSV: the earlier rows against the current references."""
    from agent.bench import planner_user as user

    rows, checkpoints = user.rescore(args.rescore, references)
    configs = tuple(dict.fromkeys(r["config"] for r in rows))
    summary = user.summarise(rows, configs, checkpoints)
    args.out.mkdir(parents=True, exist_ok=True)
    user.write_csv(args.out / "user_pddl.csv", rows)
    user.write_csv(args.out / "user_pddl_summary.csv", summary)
    print(_table(summary, list(summary[0])))
    print(f"written to {args.out}")
    return 0


def _run_user_pddl(args: argparse.Namespace) -> int:
    """The --user-pddl mode (see agent/bench/planner_user.py)."""
    from tqdm import tqdm

    from agent.bench import planner_user as user
    from planning.configs import get_config

    configs = tuple(args.configs or user.USER_CONFIGS)
    ref_configs = tuple(args.reference_configs or configs)
    for name in configs + ref_configs:
        get_config(name)
    ref_path = args.references or user.REFERENCES
    references = user.load_references(ref_path)
    if args.rescore:
        return _rescore(args, references)
    sizes = args.sizes or ((5, 25) if args.quick else (5, 10, 15, 20, 25))
    runs = args.runs or (2 if args.quick else 10)
    checkpoints = tuple(args.checkpoints or ((1.0, 3.0) if args.quick else user.CHECKPOINTS))
    out: Path = args.out
    out.mkdir(parents=True, exist_ok=True)
    costs, places = _layout_costs()
    problems = user.write_problems(sizes, runs, costs, places, out, args.first_run)
    total = len(problems) * (len(configs) + (len(ref_configs) if args.reference_time else 0))
    with tqdm(total=total, desc="bench planner --user-pddl", unit="run") as progress:
        rows = user.measure(problems, configs, checkpoints, progress, args.reference_time,
                            references, ref_configs)
    summary = user.summarise(rows, configs, checkpoints)
    user.write_csv(out / "user_pddl.csv", rows)
    user.write_csv(out / "user_pddl_summary.csv", summary)
    print(_table(summary, list(summary[0])))
    if args.write_references:
        long = (f", {' + '.join(ref_configs)} for {args.reference_time:g} s"
                if args.reference_time else "")
        source = f"bench: {' + '.join(configs)} for {max(checkpoints):g} s{long}"
        changed = user.merge_references(ref_path, rows, source)
        print(f"{changed} reference(s) added or lowered in {ref_path}")
    print(f"written to {out}")
    return 0
