"""The report of `bench strategies`: CSV files, the markdown summary and the PNG plots.

Files (in the output folder):
  results.csv   one row per episode, only what the seeds determine (status, goals,
                sim time, distance, actions, failed actions, replans, plans, ...):
                a rerun with the same arguments reproduces it byte for byte
  timings.csv   the same keys with the measured times (episode wall time, setup
                time, planning time, rule time, CPU time), which vary from run to run
  summary.md    per strategy x fault profile: success rate (Wilson 95 % CI), goal
                share, goals over ceiling, referee score (2024 and 2016 rules), sim
                time to complete, failed actions, replans (Student-t 95 % CI), recovery
                rate (Wilson) and time to recover, decision share of wall time; the
                paired tests per fault profile (exact McNemar for success, paired
                bootstrap for score, goals over ceiling and time to complete, Holm over
                the strategy pairs) with a sentence per significant difference; the
                faults that fired and what became of them, per kind
  success_vs_faults.png, time_to_complete.png, decision_share.png, score_vs_faults.png,
  paired_differences.png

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

from agent.bench.stats import (
    Estimate,
    PairedResult,
    holm,
    mcnemar,
    mean_ci,
    paired_bootstrap,
    wilson,
)
from domains.errors import ConfigError

KEY_COLUMNS: tuple[str, ...] = ("task_index", "strategy", "faults", "seed")
RESULT_COLUMNS: tuple[str, ...] = (
    "task_index", "task", "strategy", "faults", "seed", "mode", "status", "goals_total",
    "goals_achieved", "goals_ceiling", "score", "score_2016", "sim_time_s", "distance_m",
    "actions", "failed_actions", "replans", "plans", "repairs", "plan_changed", "fault_events",
    "faults_lost", "faults_recovered", "faults_unrecovered", "recovery_rate",
    "time_to_recover_s", "fault_log", "message",
)
TIMING_COLUMNS: tuple[str, ...] = (
    *KEY_COLUMNS, "wall_time_s", "setup_s", "planning_time_s", "rules_time_s", "cpu_time_s",
)
INT_COLUMNS = frozenset({"task_index", "seed", "goals_total", "goals_achieved", "actions",
                         "failed_actions", "replans", "plans", "repairs", "plan_changed",
                         "fault_events", "goals_ceiling", "score", "score_2016", "faults_lost",
                         "faults_recovered", "faults_unrecovered"})
FLOAT_COLUMNS = frozenset({"sim_time_s", "distance_m", "wall_time_s", "setup_s",
                           "planning_time_s", "rules_time_s", "cpu_time_s", "recovery_rate",
                           "time_to_recover_s"})  # nan is written `nan`
RESULTS_FILE = "results.csv"
PAIRED_FILE = "paired.csv"
TIMINGS_FILE = "timings.csv"
SUMMARY_FILE = "summary.md"
PLOTS = ("success_vs_faults.png", "time_to_complete.png", "decision_share.png",
         "score_vs_faults.png", "paired_differences.png")
ALPHA = 0.05  # family-wise error rate of the paired tests (Holm over strategy pairs)
RESAMPLES = 10_000  # paired bootstrap resamples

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
                if value == "" and key in INT_COLUMNS | FLOAT_COLUMNS:
                    out[key] = None  # a column the writer had no value for
                elif key in INT_COLUMNS:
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
    goal_ratio: Estimate  # goals achieved / goals_ceiling (episodes with a ceiling > 0)
    score: Estimate  # RoboCup@Work 2024 points
    score_2016: Estimate
    recovery: Estimate  # recovered / recoverable faults, pooled over the episodes
    time_to_recover: Estimate  # sim seconds, per episode mean over recovered faults
    time_to_complete: Estimate  # sim seconds, COMPLETED episodes only
    failed_actions: Estimate
    replans: Estimate
    repairs: Estimate  # failures / mismatches handled without a replan, per episode
    plan_changed: Estimate  # actions changed in the remaining plan, per episode
    decision_share: Estimate  # (planning + rules) / episode wall time
    planning_share: Estimate
    rules_share: Estimate


def _finite(value: Any) -> bool:
    return isinstance(value, int | float) and math.isfinite(value)


def goal_share(row: Row) -> float:
    """The task's goals achieved, as a share; a task without goals (a navigation task)
    counts 1 when it COMPLETED and 0 otherwise (an ERROR row has goals_total 0 too)."""
    if row["goals_total"]:
        return row["goals_achieved"] / row["goals_total"]
    return 1.0 if row["status"] == "COMPLETED" else 0.0


def goal_ratio(row: Row) -> float | None:
    """Goals achieved over the ceiling (the goals faults left achievable); None when the
    ceiling is 0 or unknown (nothing was achievable)."""
    ceiling = row.get("goals_ceiling")
    if not isinstance(ceiling, int) or ceiling <= 0:
        return None
    return min(1.0, row["goals_achieved"] / ceiling)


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
        goal_shares = [goal_share(r) for r in group]
        plan = [s for r in group if (s := _share(r, "planning_time_s")) is not None]
        rules = [s for r in group if (s := _share(r, "rules_time_s")) is not None]
        decision = [p + q for p, q in zip(plan, rules, strict=False)]
        recovered = sum(int(r.get("faults_recovered", 0) or 0) for r in group)
        recoverable = recovered + sum(int(r.get("faults_unrecovered", 0) or 0) for r in group)
        ttr = [float(r["time_to_recover_s"]) for r in group
               if _finite(r.get("time_to_recover_s"))]
        cells.append(Cell(
            strategy=strategy, faults=faults, episodes=len(group),
            errors=sum(1 for r in group if r["status"] == "ERROR"),
            success=wilson(len(completed), len(group)),
            goal_share=mean_ci(goal_shares, bounds=UNIT),
            goal_ratio=mean_ci([v for r in group if (v := goal_ratio(r)) is not None],
                               bounds=UNIT),
            score=mean_ci([float(r.get("score", 0) or 0) for r in group], bounds=COUNT),
            score_2016=mean_ci([float(r.get("score_2016", 0) or 0) for r in group],
                               bounds=COUNT),
            recovery=wilson(recovered, recoverable),
            time_to_recover=mean_ci(ttr, bounds=COUNT),
            time_to_complete=mean_ci([r["sim_time_s"] for r in completed], bounds=COUNT),
            failed_actions=mean_ci([r["failed_actions"] for r in group], bounds=COUNT),
            replans=mean_ci([r["replans"] for r in group], bounds=COUNT),
            repairs=mean_ci([int(r.get("repairs", 0) or 0) for r in group], bounds=COUNT),
            plan_changed=mean_ci([int(r.get("plan_changed", 0) or 0) for r in group],
                                 bounds=COUNT),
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
        "| goals / ceiling | score 2024 | score 2016 "
        "| sim time to complete, s [95 % CI] | failed actions | replans | repairs "
        "| plan changed | recovery [95 % CI] | time to recover, s "
        "| decision share of wall time (planning + rules) |",
        "|---|---|---:|---|---|---|---|---|---|---|---|---|---|---|---|---|",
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
        recovery = _pct(c.recovery)
        if c.recovery.known:
            recovery += f" (n={c.recovery.n})"
        lines.append(f"| {c.faults} | {c.strategy} | {c.episodes}{errors} | {_pct(c.success)} "
                     f"| {_pct(c.goal_share)} | {_pct(c.goal_ratio)} "
                     f"| {c.score.format(0) if c.score.known else 'n/a'} "
                     f"| {c.score_2016.format(0) if c.score_2016.known else 'n/a'} "
                     f"| {ttc} | {_num(c.failed_actions)} "
                     f"| {_num(c.replans)} | {_num(c.repairs)} | {_num(c.plan_changed)} "
                     f"| {recovery} | {_secs(c.time_to_recover)} "
                     f"| {decision} |")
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
                   note: str = "", workers: int | None = None,
                   tests: Sequence[PairedTest] | None = None) -> str:
    """The whole summary.md (`tests`: the paired tests, computed when not given)."""
    cells = summarize(rows, fault_order)
    if tests is None:
        tests = paired_tests(rows, fault_order)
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
        "mean over the COMPLETED episodes; failed actions, replans, repairs (failures and "
        "mismatches handled without a replan) and plan changed (actions that differ between "
        "the old and the new remaining plan, over repairs and replans) are per-episode means; "
        "intervals of means are Student-t 95 %. Decision share = (planning + rule-engine wall "
        "time) / episode wall time (the rest is acting: simulation and skills). ERROR "
        "episodes count as not completed with no goal achieved. Goals / ceiling = goals "
        "achieved over the goals the faults left achievable (episodes with a ceiling above "
        "0). Score = RoboCup@Work referee points of the run (agent/referee.py: 2024 rules "
        "with the BTT1 / BTT2 time limit by task size, and 2016 rules). Recovery = "
        "recovered over recoverable faults, pooled (Wilson); time to recover = mean of the "
        "episodes' mean sim seconds from a fault to its recovery (agent/fault_record.py).",
        "",
        "## Per strategy and fault profile", "", summary_table(cells), "",
        "## Paired tests", "",
        "Strategies are paired on (task, seed): with common random numbers both met the "
        "same fault on the same logical event. Cells: difference A - B (success and goals "
        "over ceiling in percentage points, score in points, time in sim seconds) with its "
        f"paired bootstrap 95 % CI ({RESAMPLES} resamples, seeded by profile, metric and "
        "pair), the p-value (success: exact McNemar, discordant pairs A:B in parentheses; "
        "the rest: the larger of the two-sided bootstrap p and the Wilcoxon signed-rank p, "
        "both in paired.csv) and Holm's adjustment over the strategy pairs of that profile and "
        f"metric; ** marks Holm-adjusted p < {ALPHA:g}. The intervals are not adjusted.",
        "", paired_text(tests, cells), "",
        "## Faults and recovery", "",
        "Every fault that fired, by kind (agent/fault_record.py): lost a goal = its object "
        "ended on the floor (no strategy can deliver it; it lowers the ceiling); no goal "
        "at stake = an object of a type no goal wants; recovered = every goal of the "
        "object's type achieved later (blocked path: the base later reached the place).",
        "", fault_table(rows, fault_order), "",
        "## Interval overlap (per strategy, conservative)", "",
        "Two strategies count as distinguishable here only when their unpaired 95 % "
        "intervals are disjoint; the paired tests above are the sharper comparison.", "",
        differences(cells), "",
        "## Per task (COMPLETED / episodes)", "", per_task_table(rows, fault_order), "",
    ]
    return "\n".join(parts)


# ---- paired tests per fault profile ----
# metric -> (label, higher is better, the value of a row or None (pair left out))
PAIRED_METRICS: dict[str, tuple[str, bool, Any]] = {
    "success": ("success", True, lambda r: r["status"] == "COMPLETED"),
    "score": ("score (2024 rules)", True, lambda r: float(r.get("score", 0) or 0)),
    "goal_ratio": ("goals achieved / ceiling", True, goal_ratio),
    "time_to_complete": ("sim time to complete", False,
                         lambda r: r["sim_time_s"] if r["status"] == "COMPLETED" else None),
}


@dataclass(frozen=True)
class PairedTest:
    """Strategy a against b under one fault profile on one metric (a - b)."""

    faults: str
    metric: str
    a: str
    b: str
    result: PairedResult
    p_holm: float

    @property
    def significant(self) -> bool:
        """Holm-adjusted p below ALPHA."""
        return not math.isnan(self.p_holm) and self.p_holm < ALPHA


def paired_tests(rows: Sequence[Row], fault_order: Sequence[str],
                 resamples: int = RESAMPLES) -> list[PairedTest]:
    """Every strategy pair under every fault profile on every paired metric, paired on
    (task index, seed); Holm over the pairs of one profile and metric. Success: exact
    McNemar; the rest: paired bootstrap of the mean difference (a pair enters only when
    both episodes have a value: time to complete needs both COMPLETED, goals over
    ceiling a ceiling above 0 in both)."""
    from itertools import combinations

    by: dict[str, dict[str, dict[tuple[int, int], Row]]] = defaultdict(lambda: defaultdict(dict))
    for r in rows:
        by[str(r["faults"])][str(r["strategy"])][(int(r["task_index"]), int(r["seed"]))] = r
    faults_sorted = sorted(by, key=lambda f: (fault_order.index(f) if f in fault_order
                                              else len(fault_order), f))
    out: list[PairedTest] = []
    for faults in faults_sorted:
        strategies = sorted(by[faults])
        for metric, (_label, _higher, value) in PAIRED_METRICS.items():
            results = []
            for a, b in combinations(strategies, 2):
                ra, rb = by[faults][a], by[faults][b]
                pairs = [(value(ra[k]), value(rb[k])) for k in sorted(set(ra) & set(rb))]
                pairs = [(x, y) for x, y in pairs if x is not None and y is not None]
                key = f"{faults}|{metric}|{a}|{b}"
                if metric == "success":
                    res = mcnemar([x for x, _ in pairs], [y for _, y in pairs], key, resamples)
                else:
                    res = paired_bootstrap([x - y for x, y in pairs], key, resamples)
                results.append((a, b, res))
            adjusted = holm([decision_p(res) for _, _, res in results])
            out += [PairedTest(faults, metric, a, b, res, ph)
                    for (a, b, res), ph in zip(results, adjusted, strict=True)]
    return out


def decision_p(result: PairedResult) -> float:
    """The p-value a paired test is decided on: exact McNemar's for success; for a
    bootstrap comparison the larger of the bootstrap and Wilcoxon signed-rank p-values
    (both must reject: the bootstrap p alone is too small on a handful of pairs)."""
    if result.test == "mcnemar" or math.isnan(result.check_p):
        return result.p
    return max(result.p, result.check_p)


def _p(value: float, prefix: str = "") -> str:
    if math.isnan(value):
        return f"{prefix}n/a"
    return f"{prefix}{value:.2g}" if value >= 0.001 else f"{prefix.rstrip(' =')} < 0.001"


def paired_sentence(t: PairedTest, rows_by: dict[tuple[str, str], Estimate]) -> str:
    """One plain sentence for a significant difference."""
    _label, higher, _ = PAIRED_METRICS[t.metric]
    r = t.result
    a_better = (r.diff > 0) == higher
    win, lose = (t.a, t.b) if a_better else (t.b, t.a)
    d, lo, hi = (r.diff, r.low, r.high) if win == t.a else (-r.diff, -r.high, -r.low)
    tail = f"{_p(decision_p(r), 'p = ')}, Holm-adjusted {_p(t.p_holm, 'p = ')}"
    if t.metric == "success":
        sw, sl = rows_by[(win, t.faults)], rows_by[(lose, t.faults)]
        wins, losses = (r.a_only, r.b_only) if win == t.a else (r.b_only, r.a_only)
        return (f"Under `{t.faults}`, {win} completes more episodes than {lose}: "
                f"{sw.value * 100:.0f} % against {sl.value * 100:.0f} % ({wins} against "
                f"{losses} discordant pairs of {r.n}; exact McNemar {tail}).")
    if t.metric == "score":
        return (f"Under `{t.faults}`, {win} scores more than {lose}: by {d:.0f} points "
                f"[{lo:.0f}, {hi:.0f}] a run (paired bootstrap 95 % CI over {r.n} pairs; "
                f"{tail}).")
    if t.metric == "goal_ratio":
        return (f"Under `{t.faults}`, {win} achieves more of the achievable goals than "
                f"{lose}: by {d * 100:.1f} points [{lo * 100:.1f}, {hi * 100:.1f}] of the "
                f"ceiling (paired bootstrap 95 % CI over {r.n} pairs; {tail}).")
    return (f"Under `{t.faults}`, {win} completes faster than {lose}: by {-d:.1f} s "
            f"[{-hi:.1f}, {-lo:.1f}] of sim time (paired bootstrap 95 % CI over the {r.n} "
            f"pairs both completed; {tail}).")


def paired_text(tests: Sequence[PairedTest], cells: Sequence[Cell]) -> str:
    """Per fault profile: a table of every pair and metric, then a sentence per
    significant difference, or one saying there is none."""
    success = {(c.strategy, c.faults): c.success for c in cells}
    by_faults: dict[str, list[PairedTest]] = defaultdict(list)
    for t in tests:
        by_faults[t.faults].append(t)
    parts = []
    for faults, group in by_faults.items():
        n_pairs = len({(t.a, t.b) for t in group})
        parts += [f"### `{faults}`", "",
                  "| A - B | " + " | ".join(PAIRED_METRICS[m][0] for m in PAIRED_METRICS)
                  + " |", "|---|" + "---|" * len(PAIRED_METRICS)]
        pairs = list(dict.fromkeys((t.a, t.b) for t in group))
        at = {(t.a, t.b, t.metric): t for t in group}
        for a, b in pairs:
            cells_text = []
            for metric in PAIRED_METRICS:
                t = at[(a, b, metric)]
                r = t.result
                if r.n == 0 or math.isnan(r.diff):
                    cells_text.append("no pairs")
                    continue
                scale, digits = (100.0, 1) if metric in ("success", "goal_ratio") else (1.0, 1)
                text = f"{r.diff * scale:+.{digits}f}"
                if not math.isnan(r.low):
                    text += f" [{r.low * scale:+.{digits}f}, {r.high * scale:+.{digits}f}]"
                if metric == "success":
                    text += f" ({r.a_only}:{r.b_only})"
                text += (f", {_p(decision_p(r), 'p ')}, {_p(t.p_holm, 'Holm ')}"
                         + (" **" if t.significant else ""))
                cells_text.append(f"{text} (n={r.n})")
            parts.append(f"| {a} - {b} | " + " | ".join(cells_text) + " |")
        parts.append("")
        significant = [t for t in group if t.significant]
        if significant:
            parts += [f"- {paired_sentence(t, success)}" for t in significant]
            quiet = [PAIRED_METRICS[m][0] for m in PAIRED_METRICS
                     if not any(t.metric == m for t in significant)]
            if quiet:
                parts.append(f"- No significant difference on {', '.join(quiet)}.")
        else:
            parts.append(f"- Under `{faults}`, no difference between the strategies is "
                         f"significant after Holm's correction over the {n_pairs} strategy "
                         f"pairs (family-wise alpha {ALPHA:g}), on any of success, score, "
                         f"goals over ceiling or time to complete.")
        parts.append("")
    return "\n".join(parts).rstrip()


# ---- faults and recovery ----
def fault_table(rows: Sequence[Row], fault_order: Sequence[str]) -> str:
    """Per fault profile, strategy and fault kind: fired, lost a goal, no stake,
    recovered / recoverable (Wilson 95 % CI), mean time to recover (from fault_log)."""
    counts: dict[tuple[str, str, str], dict[str, Any]] = defaultdict(
        lambda: {"fired": 0, "lost": 0, "no-stake": 0, "recovered": 0, "unrecovered": 0,
                 "times": []})
    for r in rows:
        for item in str(r.get("fault_log", "") or "").split(";"):
            if not item:
                continue
            parts = item.split(":")  # kind:target:outcome[+seconds]
            kind = parts[0]
            outcome, _, secs = parts[-1].partition("+")
            c = counts[(str(r["faults"]), str(r["strategy"]), kind)]
            c["fired"] += 1
            c[outcome] = c.get(outcome, 0) + 1
            if secs:
                c["times"].append(float(secs))
    if not counts:
        return "No fault fired."
    lines = ["| faults | strategy | fault | fired | lost a goal | no goal at stake "
             "| recovered [95 % CI] | time to recover, s |", "|---|---|---|---:|---:|---:|---|---|"]
    for (faults, strategy, kind) in sorted(counts, key=lambda k: (
            fault_order.index(k[0]) if k[0] in fault_order else len(fault_order), k)):
        c = counts[(faults, strategy, kind)]
        rec = wilson(c["recovered"], c["recovered"] + c["unrecovered"])
        lines.append(f"| {faults} | {strategy} | {kind} | {c['fired']} | {c['lost']} "
                     f"| {c['no-stake']} | {_pct(rec)} (n={rec.n}) "
                     f"| {_secs(mean_ci(c['times'], bounds=COUNT))} |")
    return "\n".join(lines)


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


def _legend_below(ax: Any, entries: int) -> None:
    """A legend under the axes, so it never covers a bar or a point."""
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.2),
              ncol=min(entries, 4), frameon=False)


def _estimate_points(ax: Any, at: dict[tuple[str, str], Cell], strategies: Sequence[str],
                     faults: Sequence[str], metric: str, scale: float, label: str) -> None:
    """One metric's estimates with their intervals: a series per strategy over the fault
    levels (legend below), or, with one fault level, the strategies along x."""
    single = len(faults) == 1  # one fault level: strategies along x, no legend needed
    for k, strategy in enumerate(strategies):
        xs, ys, lo, hi = [], [], [], []
        for i, f in enumerate(faults):
            c = at.get((strategy, f))
            if c is None or not getattr(c, metric).known:
                continue
            xs.append(k if single else i + (k - (len(strategies) - 1) / 2) * 0.06)
            ys.append(getattr(c, metric).value * scale)
            low, high = _err(getattr(c, metric), scale)
            lo.append(low)
            hi.append(high)
        ax.errorbar(xs, ys, yerr=[lo, hi], marker="o", capsize=4, label=strategy,
                    color=f"C{k}", linestyle="none" if single else "-", markersize=7)
        for x, y in zip(xs, ys, strict=True):
            ax.annotate(label.format(y), (x, y), xytext=(7, 0), textcoords="offset points",
                        fontsize=8, va="center", color=f"C{k}")
    if single:
        ax.set_xticks(range(len(strategies)), strategies, fontsize=8)
        ax.set_xlim(-0.6, len(strategies) - 0.4)
        ax.set_xlabel(f"strategy (fault profile {faults[0]})")
    else:
        ax.set_xticks(range(len(faults)), faults, rotation=20 if len(faults) > 4 else 0)
        ax.set_xlim(-0.5, len(faults) - 0.5)
        ax.set_xlabel("fault profile")
        _legend_below(ax, len(strategies))


def plot_report(rows: Sequence[Row], out: Path, fault_order: Sequence[str],
                tests: Sequence[PairedTest] | None = None) -> list[Path]:
    """The PNG plots into `out` (`tests`: the paired tests, computed when not given)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cells = summarize(rows, fault_order)
    faults, strategies = _ordered(cells, fault_order)
    at = {(c.strategy, c.faults): c for c in cells}
    paths = []
    single = len(faults) == 1  # one fault level: strategies along x, no legend needed

    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    _estimate_points(ax, at, strategies, faults, "success", 100.0, "{:.0f} %")
    ax.set_ylabel("episodes COMPLETED (%)")
    ax.set_ylim(-5, 105)
    ax.set_title("Success rate against fault level (Wilson 95 % CI)")
    ax.grid(alpha=0.3)
    paths.append(_save(fig, out / PLOTS[0]))

    width = 0.6 if single else 0.8 / max(1, len(strategies))
    fig, ax = plt.subplots(figsize=(7.5, 4.6))
    never: list[str] = []
    for k, strategy in enumerate(strategies):
        xs, ys, lo, hi = [], [], [], []
        for i, f in enumerate(faults):
            c = at.get((strategy, f))
            if c is None or not c.time_to_complete.known:
                continue
            xs.append(k if single else i - 0.4 + width * (k + 0.5))
            ys.append(c.time_to_complete.value)
            low, high = _err(c.time_to_complete)
            lo.append(low)
            hi.append(high)
        if not xs:
            never.append(strategy)
            continue
        bars = ax.bar(xs, ys, width, yerr=[lo, hi], capsize=3, label=strategy, color=f"C{k}")
        ax.bar_label(bars, fmt="%.0f s", label_type="center", fontsize=8, color="white")
    if single:
        ax.set_xticks(range(len(strategies)), strategies, fontsize=8)
        ax.set_xlabel(f"strategy (fault profile {faults[0]})")
    else:
        ax.set_xticks(range(len(faults)), faults)
        ax.set_xlabel("fault profile")
        _legend_below(ax, len(strategies))
    ax.set_ylabel("sim time to complete (s)")
    ax.set_title("Time to complete, COMPLETED episodes (mean, t 95 % CI)")
    if never:
        ax.text(0.01, 0.98, "never COMPLETED: " + ", ".join(never), transform=ax.transAxes,
                va="top", fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    paths.append(_save(fig, out / PLOTS[1]))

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
    for x, p, r in zip(xs, plan, rules, strict=True):
        ax.annotate(f"decisions {p + r:.1f} %", (x, p + r), xytext=(0, 4),
                    textcoords="offset points", ha="center", fontsize=8)
    ax.set_ylim(0, 100)
    ax.set_title("Where the wall time goes (mean per episode)")
    _legend_below(ax, 3)
    paths.append(_save(fig, out / PLOTS[2]))

    fig, ax = plt.subplots(figsize=(max(7.5, 0.8 * len(faults) + 3), 4.6))
    _estimate_points(ax, at, strategies, faults, "score", 1.0, "{:.0f}")
    ax.set_ylabel("referee score, 2024 rules (points)")
    ax.set_title("RoboCup@Work score against faults (mean, t 95 % CI)")
    ax.grid(alpha=0.3)
    paths.append(_save(fig, out / PLOTS[3]))
    paths.append(plot_paired(tests if tests is not None else paired_tests(rows, fault_order),
                             out / PLOTS[4], faults))
    return paths


def _save(fig: Any, path: Path) -> Path:
    """Lay out, write (110 dpi) and close one figure; its path."""
    import matplotlib.pyplot as plt

    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_paired(tests: Sequence[PairedTest], path: Path, faults: Sequence[str]) -> Path:
    """Forest plot: paired score difference of every strategy against the reference
    (rules-only when present, else the first strategy) per fault profile, bootstrap 95 %
    CI, filled where Holm-significant."""
    import matplotlib.pyplot as plt

    score = [t for t in tests if t.metric == "score" and t.result.n > 0]
    names = sorted({t.a for t in score} | {t.b for t in score})
    ref = "rules-only" if "rules-only" in names else (names[0] if names else "")
    items = []
    for f in faults:
        for t in score:
            if t.faults == f and ref in (t.a, t.b):
                sign = 1.0 if t.a != ref else -1.0
                other = t.a if t.a != ref else t.b
                lo, hi = sorted((sign * t.result.low, sign * t.result.high))
                items.append((f"{f}: {other}", sign * t.result.diff, lo, hi, t.significant))
    fig, ax = plt.subplots(figsize=(7, max(2.5, 0.28 * len(items) + 1.2)))
    for y, (_label, d, lo, hi, sig) in enumerate(items):
        ax.plot([lo, hi], [y, y], color="C0" if sig else "0.5")
        ax.plot([d], [y], marker="o", color="C0" if sig else "0.5",
                fillstyle="full" if sig else "none")
    ax.axvline(0.0, color="k", linewidth=0.8)
    ax.set_yticks(range(len(items)), [i[0] for i in items], fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel(f"score difference against {ref} (points, paired bootstrap 95 % CI)")
    ax.set_title("Paired score differences (filled: Holm-significant)")
    ax.grid(axis="x", alpha=0.3)
    return _save(fig, path)


def write_report(out: Path, rows: Sequence[Row], fault_order: Sequence[str],
                 header: str = "", note: str = "", plots: bool = True,
                 workers: int | None = None) -> list[Path]:
    """results.csv, timings.csv, summary.md and (unless `plots` is False) the PNGs."""
    out.mkdir(parents=True, exist_ok=True)
    paths = write_results(out, rows, fault_order)
    tests = paired_tests(rows, fault_order)
    paths.append(write_paired(out / PAIRED_FILE, tests))
    text = render_summary(rows, fault_order, header, note, workers, tests)
    (out / SUMMARY_FILE).write_text(text + "\n", encoding="utf-8")
    paths.append(out / SUMMARY_FILE)
    if plots and rows:
        paths += plot_report(rows, out, fault_order, tests)
    return paths


PAIRED_COLUMNS = ("faults", "metric", "a", "b", "test", "n", "diff", "low", "high", "p",
                  "p_holm", "significant", "a_only", "b_only", "wilcoxon_p")


def write_paired(path: Path, tests: Sequence[PairedTest]) -> Path:
    """paired.csv: one row per paired test (seed-determined: reruns are identical)."""
    with path.open("w", newline="", encoding="utf-8") as handle:
        writer = csv.writer(handle, lineterminator="\n")
        writer.writerow(PAIRED_COLUMNS)
        for t in tests:
            r = t.result
            writer.writerow([t.faults, t.metric, t.a, t.b, r.test, r.n, *(
                _cell(float(v)) for v in (r.diff, r.low, r.high, r.p, t.p_holm)),
                int(t.significant), r.a_only, r.b_only, _cell(float(r.check_p))])
    return path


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
