"""The report of `bench strategies`: CSV files, the markdown summary and the PNG plots.

Files (in the output folder):
  results.csv   one row per episode, only what the seeds determine (status, goals,
                sim time, distance, actions, failed actions, replans, plans, ...):
                a rerun with the same arguments reproduces it byte for byte
  timings.csv   the same keys with the measured times (episode wall time, setup
                time, planning time, rule time, CPU time), which vary from run to run
  summary.md    per strategy x fault profile: success rate (Wilson 95 % CI), goal
                share, sim time to complete, failed actions, replans (Student-t 95 %
                CI), decision share of wall time; which differences are within the CIs
  success_vs_faults.png, time_to_complete.png, decision_share.png

An ERROR episode (the episode raised) counts as not completed with no goal achieved.
"""

from __future__ import annotations

import csv
import math
from collections import defaultdict
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from agent.bench.stats import Estimate, mean_ci, wilson
from domains.errors import ConfigError

KEY_COLUMNS: tuple[str, ...] = ("task_index", "strategy", "faults", "seed")
RESULT_COLUMNS: tuple[str, ...] = (
    "task_index", "task", "strategy", "faults", "seed", "mode", "status", "goals_total",
    "goals_achieved", "sim_time_s", "distance_m", "actions", "failed_actions", "replans",
    "plans", "fault_events", "message",
)
TIMING_COLUMNS: tuple[str, ...] = (
    *KEY_COLUMNS, "wall_time_s", "setup_s", "planning_time_s", "rules_time_s", "cpu_time_s",
)
INT_COLUMNS = frozenset({"task_index", "seed", "goals_total", "goals_achieved", "actions",
                         "failed_actions", "replans", "plans", "fault_events"})
FLOAT_COLUMNS = frozenset({"sim_time_s", "distance_m", "wall_time_s", "setup_s",
                           "planning_time_s", "rules_time_s", "cpu_time_s"})
RESULTS_FILE = "results.csv"
TIMINGS_FILE = "timings.csv"
SUMMARY_FILE = "summary.md"
PLOTS = ("success_vs_faults.png", "time_to_complete.png", "decision_share.png")

Row = dict[str, Any]
UNIT = (0.0, 1.0)  # shares: intervals clipped to 0..1
COUNT = (0.0, math.inf)  # counts and durations: never below 0


# ---- CSV ----
def sort_key(row: Row, fault_order: Sequence[str]) -> tuple:
    """Task index, strategy name, fault level (order of `fault_order`), seed."""
    faults = str(row["faults"])
    rank = fault_order.index(faults) if faults in fault_order else len(fault_order)
    return int(row["task_index"]), str(row["strategy"]), rank, faults, int(row["seed"])


def _cell(value: Any) -> str:
    if isinstance(value, float):
        return repr(value)
    return str(value)


def write_csv(path: Path, rows: Iterable[Row], columns: Sequence[str],
              fault_order: Sequence[str]) -> Path:
    """`rows` sorted by `sort_key`, only `columns`, `\\n` line ends."""
    ordered = sorted(rows, key=lambda r: sort_key(r, fault_order))
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(columns)
        for row in ordered:
            writer.writerow([_cell(row.get(c, "")) for c in columns])
    return path


def write_results(out: Path, rows: Iterable[Row], fault_order: Sequence[str]) -> list[Path]:
    """results.csv and timings.csv in `out`."""
    rows = list(rows)
    return [write_csv(out / RESULTS_FILE, rows, RESULT_COLUMNS, fault_order),
            write_csv(out / TIMINGS_FILE, rows, TIMING_COLUMNS, fault_order)]


def read_csv(path: Path) -> list[Row]:
    """Rows of a results or timings file, numbers converted."""
    try:
        with path.open(newline="", encoding="utf-8") as handle:
            raw = list(csv.DictReader(handle))
    except OSError as exc:
        raise ConfigError(f"cannot read {path}: {exc}") from None
    rows = []
    for line, row in enumerate(raw, start=2):
        out: Row = {}
        for key, value in row.items():
            try:
                if key in INT_COLUMNS:
                    out[key] = int(value)
                elif key in FLOAT_COLUMNS:
                    out[key] = float(value)
                else:
                    out[key] = value
            except (TypeError, ValueError):
                raise ConfigError(f"{path}:{line}: column {key}: not a number: "
                                  f"{value!r}") from None
        rows.append(out)
    return rows


def read_results(folder: Path) -> list[Row]:
    """results.csv of `folder` joined with its timings.csv (when present) on the keys."""
    rows = read_csv(folder / RESULTS_FILE)
    timings_path = folder / TIMINGS_FILE
    if timings_path.exists():
        timings = {tuple(t[k] for k in KEY_COLUMNS): t for t in read_csv(timings_path)}
        for row in rows:
            row.update(timings.get(tuple(row[k] for k in KEY_COLUMNS), {}))
    return rows


def compare_results(a: Path, b: Path) -> list[str]:
    """Differences between two results.csv files (or folders holding one); [] if identical."""
    pa = a / RESULTS_FILE if a.is_dir() else a
    pb = b / RESULTS_FILE if b.is_dir() else b
    try:
        la = pa.read_text(encoding="utf-8").splitlines()
        lb = pb.read_text(encoding="utf-8").splitlines()
    except OSError as exc:
        raise ConfigError(f"cannot compare: {exc}") from None
    diffs = []
    if la[:1] != lb[:1]:
        diffs.append(f"header: {pa}: {la[:1]} vs {pb}: {lb[:1]}")
    for line, (x, y) in enumerate(zip(la[1:], lb[1:], strict=False), start=2):
        if x != y:
            diffs.append(f"line {line}:\n  {pa}: {x}\n  {pb}: {y}")
    if len(la) != len(lb):
        diffs.append(f"{pa} has {len(la) - 1} rows, {pb} has {len(lb) - 1}")
    return diffs


# ---- statistics per strategy x fault profile ----
@dataclass(frozen=True)
class Cell:
    """The aggregate of one strategy under one fault profile (over tasks and seeds)."""

    strategy: str
    faults: str
    episodes: int
    errors: int
    success: Estimate
    goal_share: Estimate
    time_to_complete: Estimate  # sim seconds, COMPLETED episodes only
    failed_actions: Estimate
    replans: Estimate
    decision_share: Estimate  # (planning + rules) / episode wall time
    planning_share: Estimate
    rules_share: Estimate


def _share(row: Row, column: str) -> float | None:
    wall = row.get("wall_time_s")
    if not isinstance(wall, float) or wall <= 0 or not isinstance(row.get(column), float):
        return None
    return row[column] / wall


def summarize(rows: Sequence[Row], fault_order: Sequence[str]) -> list[Cell]:
    """One Cell per (strategy, fault profile), ordered by fault level then strategy."""
    groups: dict[tuple[str, str], list[Row]] = defaultdict(list)
    for row in rows:
        groups[(str(row["strategy"]), str(row["faults"]))].append(row)

    def order(key: tuple[str, str]) -> tuple:
        strategy, faults = key
        rank = fault_order.index(faults) if faults in fault_order else len(fault_order)
        return rank, faults, strategy

    cells = []
    for strategy, faults in sorted(groups, key=order):
        group = groups[(strategy, faults)]
        completed = [r for r in group if r["status"] == "COMPLETED"]
        goal_shares = [r["goals_achieved"] / r["goals_total"] if r["goals_total"] else 0.0
                       for r in group]
        plan = [s for r in group if (s := _share(r, "planning_time_s")) is not None]
        rules = [s for r in group if (s := _share(r, "rules_time_s")) is not None]
        decision = [p + q for p, q in zip(plan, rules, strict=False)]
        cells.append(Cell(
            strategy=strategy, faults=faults, episodes=len(group),
            errors=sum(1 for r in group if r["status"] == "ERROR"),
            success=wilson(len(completed), len(group)),
            goal_share=mean_ci(goal_shares, bounds=UNIT),
            time_to_complete=mean_ci([r["sim_time_s"] for r in completed], bounds=COUNT),
            failed_actions=mean_ci([r["failed_actions"] for r in group], bounds=COUNT),
            replans=mean_ci([r["replans"] for r in group], bounds=COUNT),
            decision_share=mean_ci(decision, bounds=UNIT),
            planning_share=mean_ci(plan, bounds=UNIT), rules_share=mean_ci(rules, bounds=UNIT)))
    return cells


def _separation(cells: Sequence[Cell], metric: str, label: str, higher_is_better: bool,
                fmt: Any) -> str:
    known = [c for c in cells if getattr(c, metric).known]
    if len(known) < 2:
        return f"- {label}: fewer than two strategies with a value; nothing to compare."
    best = sorted(known, key=lambda c: getattr(c, metric).value,
                  reverse=higher_is_better)[0]
    b = getattr(best, metric)
    within = [c.strategy for c in known if c is not best and getattr(c, metric).overlaps(b)]
    apart = [c.strategy for c in known if c is not best and not getattr(c, metric).overlaps(b)]
    text = f"- {label}: best {best.strategy} ({fmt(b)})"
    if within:
        text += f"; within its 95 % CI (not distinguishable): {', '.join(within)}"
    if apart:
        text += f"; separated (CIs disjoint): {', '.join(apart)}"
    return text + "."


def _pct(e: Estimate) -> str:
    return e.format(0, 100.0, " %") if e.known else "n/a"


def _secs(e: Estimate) -> str:
    return e.format(1) if e.known else "n/a"


def _num(e: Estimate) -> str:
    return e.format(2) if e.known else "n/a"


def summary_table(cells: Sequence[Cell]) -> str:
    """The markdown table, one line per strategy x fault profile."""
    lines = [
        "| faults | strategy | episodes | success [95 % CI] | goals achieved [95 % CI] "
        "| sim time to complete, s [95 % CI] | failed actions | replans "
        "| decision share of wall time (planning + rules) |",
        "|---|---|---:|---|---|---|---|---|---|",
    ]
    for c in cells:
        errors = f" ({c.errors} ERROR)" if c.errors else ""
        ttc = _secs(c.time_to_complete)
        if c.time_to_complete.known:
            ttc += f" (n={c.time_to_complete.n})"
        decision = _pct(c.decision_share)
        if c.decision_share.known:
            decision += (f" = {c.planning_share.value * 100:.1f} % + "
                         f"{c.rules_share.value * 100:.1f} %")
        lines.append(f"| {c.faults} | {c.strategy} | {c.episodes}{errors} | {_pct(c.success)} "
                     f"| {_pct(c.goal_share)} | {ttc} | {_num(c.failed_actions)} "
                     f"| {_num(c.replans)} | {decision} |")
    return "\n".join(lines)


def differences(cells: Sequence[Cell]) -> str:
    """Per fault profile: the best strategy per metric and who is within its CI."""
    by_faults: dict[str, list[Cell]] = defaultdict(list)
    for c in cells:
        by_faults[c.faults].append(c)
    parts = []
    for faults, group in by_faults.items():
        parts.append(f"Fault profile `{faults}`:")
        parts.append(_separation(group, "success", "success rate", True, _pct))
        parts.append(_separation(group, "goal_share", "goals achieved", True, _pct))
        parts.append(_separation(group, "time_to_complete", "sim time to complete", False,
                                 lambda e: f"{_secs(e)} s"))
        parts.append(_separation(group, "failed_actions", "failed actions", False, _num))
        parts.append("")
    return "\n".join(parts).rstrip()


def per_task_table(rows: Sequence[Row], fault_order: Sequence[str]) -> str:
    """COMPLETED / episodes per task (rows) and strategy x fault profile (columns)."""
    cols = sorted({(str(r["faults"]), str(r["strategy"])) for r in rows},
                  key=lambda k: (fault_order.index(k[0]) if k[0] in fault_order
                                 else len(fault_order), k[0], k[1]))
    tasks = sorted({(int(r["task_index"]), str(r.get("task", ""))) for r in rows})
    count: dict[tuple, list[int]] = defaultdict(lambda: [0, 0])
    for r in rows:
        key = (int(r["task_index"]), str(r["faults"]), str(r["strategy"]))
        count[key][1] += 1
        count[key][0] += r["status"] == "COMPLETED"
    head = "| task | " + " | ".join(f"{s} / {f}" for f, s in cols) + " |"
    lines = [head, "|---|" + "---:|" * len(cols)]
    for index, _spec in tasks:
        cells = [f"{count[(index, f, s)][0]}/{count[(index, f, s)][1]}" for f, s in cols]
        lines.append(f"| {index} | " + " | ".join(cells) + " |")
    lines.append("")
    lines += [f"{index}. `{spec}`" for index, spec in tasks]
    return "\n".join(lines)


def cost_text(rows: Sequence[Row], workers: int | None = None) -> str:
    """Mean wall and CPU seconds per episode, and what the sweep needs on idle cores."""
    walls = [r["wall_time_s"] + r.get("setup_s", 0.0) for r in rows
             if isinstance(r.get("wall_time_s"), float)]
    cpus = [r["cpu_time_s"] for r in rows if isinstance(r.get("cpu_time_s"), float)]
    if not walls or not cpus:
        return ""
    total = math.fsum(cpus)
    text = (f"Cost: {mean_ci(walls).format(1)} s wall and {mean_ci(cpus).format(1)} s CPU "
            f"per episode (setup included; CPU counts the worker and its Fast Downward "
            f"runs); {total:.0f} CPU seconds in all")
    if workers:
        text += f", i.e. about {total / workers:.0f} s on {workers} idle cores"
    return text + "."


def render_summary(rows: Sequence[Row], fault_order: Sequence[str], header: str = "",
                   note: str = "", workers: int | None = None) -> str:
    """The whole summary.md."""
    cells = summarize(rows, fault_order)
    statuses: dict[str, int] = defaultdict(int)
    for r in rows:
        statuses[str(r["status"])] += 1
    status_text = ", ".join(f"{k} {v}" for k, v in sorted(statuses.items()))
    parts = ["# Strategy benchmark", ""]
    if header:
        parts += [header, ""]
    if note:
        parts += [f"**{note}**", ""]
    parts += [
        f"{len(rows)} episodes: {status_text}.", "",
        *([cost, ""] if (cost := cost_text(rows, workers)) else []),
        "Success = share of COMPLETED episodes (Wilson 95 % CI); goals achieved = mean share "
        "of the task's goals met in the simulation's ground truth; sim time to complete = "
        "mean over the COMPLETED episodes; failed actions and replans are per-episode means; "
        "intervals of means are Student-t 95 %. Decision share = (planning + rule-engine wall "
        "time) / episode wall time (the rest is acting: simulation and skills). ERROR "
        "episodes count as not completed with no goal achieved. Two strategies count as "
        "distinguishable on a metric only when their 95 % intervals are disjoint (a "
        "conservative test).", "",
        "## Per strategy and fault profile", "", summary_table(cells), "",
        "## Differences", "", differences(cells), "",
        "## Per task (COMPLETED / episodes)", "", per_task_table(rows, fault_order), "",
    ]
    return "\n".join(parts)


# ---- plots ----
def _ordered(cells: Sequence[Cell], fault_order: Sequence[str]) -> tuple[list[str], list[str]]:
    faults = sorted({c.faults for c in cells},
                    key=lambda f: (fault_order.index(f) if f in fault_order
                                   else len(fault_order), f))
    strategies = sorted({c.strategy for c in cells})
    return faults, strategies


def _err(e: Estimate, scale: float = 1.0) -> tuple[float, float]:
    if not e.has_interval:
        return 0.0, 0.0
    # max(): a Wilson bound can miss its share by a rounding error (p = 1: high = 1 - 1e-16)
    return max(0.0, e.value - e.low) * scale, max(0.0, e.high - e.value) * scale


def plot_report(rows: Sequence[Row], out: Path, fault_order: Sequence[str]) -> list[Path]:
    """The three PNG plots into `out`."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cells = summarize(rows, fault_order)
    faults, strategies = _ordered(cells, fault_order)
    at = {(c.strategy, c.faults): c for c in cells}
    paths = []

    fig, ax = plt.subplots(figsize=(7, 4.2))
    for k, strategy in enumerate(strategies):
        xs, ys, lo, hi = [], [], [], []
        for i, f in enumerate(faults):
            c = at.get((strategy, f))
            if c is None or not c.success.known:
                continue
            xs.append(i + (k - (len(strategies) - 1) / 2) * 0.04)
            ys.append(c.success.value * 100)
            low, high = _err(c.success, 100.0)
            lo.append(low)
            hi.append(high)
        ax.errorbar(xs, ys, yerr=[lo, hi], marker="o", capsize=3, label=strategy,
                    color=f"C{k}")
    ax.set_xticks(range(len(faults)), faults)
    ax.set_xlabel("fault profile")
    ax.set_ylabel("episodes COMPLETED (%)")
    ax.set_ylim(-5, 105)
    ax.set_title("Success rate against fault level (Wilson 95 % CI)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    paths.append(out / PLOTS[0])
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)

    width = 0.8 / max(1, len(strategies))
    fig, ax = plt.subplots(figsize=(7, 4.2))
    never: list[str] = []
    for k, strategy in enumerate(strategies):
        xs, ys, lo, hi = [], [], [], []
        for i, f in enumerate(faults):
            c = at.get((strategy, f))
            if c is None or not c.time_to_complete.known:
                continue
            xs.append(i - 0.4 + width * (k + 0.5))
            ys.append(c.time_to_complete.value)
            low, high = _err(c.time_to_complete)
            lo.append(low)
            hi.append(high)
        if not xs:
            never.append(strategy)
            continue
        ax.bar(xs, ys, width, yerr=[lo, hi], capsize=3, label=strategy, color=f"C{k}")
    ax.set_xticks(range(len(faults)), faults)
    ax.set_xlabel("fault profile")
    ax.set_ylabel("sim time to complete (s)")
    ax.set_title("Time to complete, COMPLETED episodes (mean, t 95 % CI)")
    if never:
        ax.text(0.01, 0.98, "never COMPLETED: " + ", ".join(never), transform=ax.transAxes,
                va="top", fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    paths.append(out / PLOTS[1])
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)

    labels = [f"{c.strategy}\n{c.faults}" for c in cells]
    plan = [c.planning_share.value * 100 if c.planning_share.known else 0.0 for c in cells]
    rules = [c.rules_share.value * 100 if c.rules_share.known else 0.0 for c in cells]
    acting = [max(0.0, 100 - p - r) for p, r in zip(plan, rules, strict=True)]
    fig, ax = plt.subplots(figsize=(max(6.0, 0.9 * len(cells) + 2), 4.2))
    xs = range(len(cells))
    ax.bar(xs, plan, label="planning (Fast Downward)")
    ax.bar(xs, rules, bottom=plan, label="rules (CLIPS)")
    ax.bar(xs, acting, bottom=[p + r for p, r in zip(plan, rules, strict=True)],
           label="acting (simulation + skills)", color="0.8")
    ax.set_xticks(list(xs), labels, fontsize=7, rotation=30, ha="right")
    ax.set_ylabel("share of episode wall time (%)")
    ax.set_ylim(0, 100)
    ax.set_title("Where the wall time goes (mean per episode)")
    ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    paths.append(out / PLOTS[2])
    fig.savefig(paths[-1], dpi=110)
    plt.close(fig)
    return paths


def write_report(out: Path, rows: Sequence[Row], fault_order: Sequence[str],
                 header: str = "", note: str = "", plots: bool = True,
                 workers: int | None = None) -> list[Path]:
    """results.csv, timings.csv, summary.md and (unless `plots` is False) the PNGs."""
    out.mkdir(parents=True, exist_ok=True)
    paths = write_results(out, rows, fault_order)
    text = render_summary(rows, fault_order, header, note, workers)
    (out / SUMMARY_FILE).write_text(text + "\n", encoding="utf-8")
    paths.append(out / SUMMARY_FILE)
    if plots and rows:
        paths += plot_report(rows, out, fault_order)
    return paths


# ---- the planner benchmark (`bench planner`) in the same style ----
PLANNER_FILES = ("scalability.csv", "cost_range.csv")
PLANNER_METRICS: dict[str, tuple[str, ...]] = {
    # file -> numeric columns summarised per (config, size) group
    "scalability.csv": ("first_plan_s", "best_plan_s", "cost", "length"),
    "cost_range.csv": ("planning_time_s", "length", "cost", "removable"),
}
PLANNER_GROUPS = {"scalability.csv": "objects", "cost_range.csv": "nav_cost"}


def _number(value: Any) -> float | None:
    try:
        number = float(value)
    except (TypeError, ValueError):
        return None
    return None if math.isnan(number) else number


def planner_table(path: Path) -> str:
    """One `bench planner` CSV as a markdown table: mean [95 % CI] per config x size.

    A row per (config, size) group: with several CSV rows per group (one per run) the
    metrics are means with Student-t intervals; with one row (the planner bench's
    per-cell medians) the value is shown as it is, without an interval. The solved
    share is a Wilson interval over `solved` / `runs` (or the rows' statuses).
    """
    name = path.name
    raw = [dict(r) for r in csv.DictReader(path.open(newline="", encoding="utf-8"))]
    size_key = PLANNER_GROUPS.get(name, "objects")
    metrics = [m for m in PLANNER_METRICS.get(name, ()) if raw and m in raw[0]]
    groups: dict[tuple[str, float], list[dict[str, str]]] = defaultdict(list)
    for line, row in enumerate(raw, start=2):
        size = _number(row.get(size_key))
        if size is None:
            raise ConfigError(f"{path}:{line}: column {size_key}: not a number: "
                              f"{row.get(size_key)!r}")
        groups[(row.get("config", ""), size)].append(row)
    head = f"| config | {size_key} | rows | solved [95 % CI] | " + " | ".join(metrics) + " |"
    lines = [head, "|---|---:|---:|---|" + "---|" * len(metrics)]
    configs = list(dict.fromkeys(k[0] for k in groups))
    for config, size in sorted(groups, key=lambda k: (configs.index(k[0]), k[1])):
        rows = groups[(config, size)]
        if all(_number(r.get("runs")) is not None and _number(r.get("solved")) is not None
               for r in rows):
            solved = wilson(int(sum(_number(r["solved"]) or 0 for r in rows)),
                            int(sum(_number(r["runs"]) or 0 for r in rows)))
        else:
            solved = wilson(sum(1 for r in rows if str(r.get("status", "")).lower()
                                == "solved"), len(rows))
        cells = []
        for metric in metrics:
            values = [v for r in rows if (v := _number(r.get(metric))) is not None]
            cells.append(mean_ci(values).format(3) if values else "n/a")
        lines.append(f"| {config} | {size:g} | {len(rows)} | {_pct(solved)} | "
                     + " | ".join(cells) + " |")
    return "\n".join(lines)


def render_planner_report(folder: Path) -> str:
    """The planner bench's CSVs in `folder` as one markdown summary."""
    present = [folder / f for f in PLANNER_FILES if (folder / f).exists()]
    if not present:
        raise ConfigError(f"{folder}: none of {', '.join(PLANNER_FILES)} (run "
                          f"`youbot-agent bench planner --out {folder}` first)")
    parts = ["# Planner benchmark", "",
             "Per configuration and size: CSV rows in the group, solved share (Wilson 95 % "
             "CI), and each metric as mean [Student-t 95 % CI] over the group's rows; a "
             "group of one row (the planner bench writes per-cell medians) has no interval.",
             ""]
    for path in present:
        parts += [f"## {path.name}", "", planner_table(path), ""]
    return "\n".join(parts)


def write_planner_report(folder: Path) -> Path:
    """`folder`/summary.md from the planner bench's CSVs; returns its path."""
    path = folder / SUMMARY_FILE
    path.write_text(render_planner_report(folder) + "\n", encoding="utf-8")
    return path
