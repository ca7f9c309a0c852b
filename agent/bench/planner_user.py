"""`youbot-agent bench planner --user-pddl`: plan quality on the user's path (plain PDDL files).

The 2016 atwork domain (`domains/atwork/domain.pddl`) with random seeded transport
problems of N objects on the 2016 layout, written as plain PDDL files (what a user
hands to `plan --domain --problem`), planned by `plan_files` with each configuration
in the same run: the project's `default` (for user files: the two-core portfolio)
against Fast Downward's own `seq-sat-fdss-2023` and `lama` aliases. Each problem is
planned once per configuration with the largest checkpoint as time limit; the cost
at checkpoint t is the best validated plan found by t in that run, the first-plan
time is when the first validated plan appeared. Per size and configuration the
median and the spread (min..max) over the problems, and the ratio of the cost at
each checkpoint to the best cost any configuration found for that problem in the
run, or a reference cost known from longer runs when that is lower: --reference-time S
plans every problem once more with each of --reference-configs for S seconds, and
the reference file (default `agent/bench/data/user_pddl_references.csv`, keyed by the
SHA-256 of the problem text, so a changed generator never meets stale numbers) holds
the best costs of earlier long runs; --write-references merges this run's best
costs into it; --rescore CSV rates an earlier run's rows against the file as it is
now, without planning. --first-run K starts the seeds at 1000 K + n (held-out problems).
Writes user_pddl.csv (one row per problem and configuration) and user_pddl_summary.csv.
"""

from __future__ import annotations

import csv
import hashlib
import statistics
from pathlib import Path
from typing import Any

from domains.errors import ConfigError

USER_CONFIGS = ("default", "seq-sat-fdss-2023", "lama")
CHECKPOINTS = (1.0, 3.0, 10.0)
REFERENCES = Path(__file__).parent / "data" / "user_pddl_references.csv"
REFERENCE_FIELDS = ("problem", "sha256", "objects", "seed", "cost", "source")


def problem_key(path: Path) -> str:
    """The reference key of a problem file: SHA-256 of its text (first 16 hex digits)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]


def load_references(path: Path) -> dict[str, dict[str, str]]:
    """Reference rows by problem key; a missing file means none. Lines starting
    with '#' are comments (how the numbers were made)."""
    if not Path(path).exists():
        return {}
    lines = [ln for ln in Path(path).read_text(encoding="utf-8").splitlines()
             if ln.strip() and not ln.startswith("#")]
    out = {}
    for lineno, row in enumerate(csv.DictReader(lines), start=2):
        if not row.get("sha256") or not (row.get("cost") or "").isdigit():
            raise ConfigError(f"{path}: reference row {lineno}: needs sha256 and an integer "
                             f"cost, got {row}")
        out[row["sha256"]] = row
    return out


def merge_references(path: Path, rows: list[dict[str, Any]], source: str) -> int:
    """Merge each problem's best known cost of `rows` into the reference file (the lower
    cost wins; comments are kept); returns how many entries were added or lowered."""
    path = Path(path)
    known = load_references(path)
    comments = [ln for ln in path.read_text(encoding="utf-8").splitlines()
                if ln.startswith("#")] if path.exists() else []
    changed = 0
    for row in rows:
        key, best = row["sha256"], row["best_known"]
        if best is None or (key in known and int(known[key]["cost"]) <= best):
            continue
        known[key] = {"problem": row["problem"], "sha256": key, "objects": row["objects"],
                      "seed": row["seed"], "cost": best, "source": source}
        changed += 1
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as handle:
        handle.writelines(c + "\n" for c in comments)
        writer = csv.DictWriter(handle, fieldnames=list(REFERENCE_FIELDS))
        writer.writeheader()
        writer.writerows(sorted(known.values(), key=lambda r: (int(r["objects"]),
                                                               int(r["seed"]))))
    return changed


def write_problems(sizes, runs, costs, places, out: Path, first_run: int = 0
                   ) -> list[tuple[int, int, Path]]:
    """The problem files: (objects, seed, path), seed 1000*k + n as in the 2016 sweep,
    k = first_run .. first_run + runs - 1."""
    from planning.problem import write_problem
    from planning.randomtask import random_world

    folder = out / "problems"
    folder.mkdir(parents=True, exist_ok=True)
    made = []
    for n in sizes:
        for k in range(first_run, first_run + runs):
            seed = 1000 * k + n
            path = folder / f"atwork-{n:02d}-{seed}.pddl"
            text = write_problem(random_world(n, seed=seed, places=places), costs,
                                 variant="main", name=f"atwork-{n}-{seed}").text
            path.write_text(text, encoding="utf-8")
            made.append((n, seed, path))
    return made


def _cost_at(anytime, t: float) -> int | None:
    costs = [c for when, c in anytime if when <= t]
    return min(costs) if costs else None


def measure(problems, configs, checkpoints, progress, reference_time: float | None = None,
            references: dict[str, dict[str, str]] | None = None,
            reference_configs=None) -> list[dict[str, Any]]:
    """One row per (problem, config): first-plan time and the cost at each checkpoint;
    `best_known` is the lowest of this run's costs, the --reference-time runs (of
    `reference_configs`, default `configs`) and the problem's entry in `references`."""
    from domains.paths import domain_dir
    from planning.pipeline import plan_files

    domain = domain_dir() / "domain.pddl"
    limit = max(checkpoints)
    rows = []
    for n, seed, path in problems:
        mine = []
        for name in configs:
            res = plan_files(domain, path, config=name, time_limit_s=limit)
            progress.update(1)
            row: dict[str, Any] = {"objects": n, "seed": seed, "problem": path.name,
                                   "sha256": problem_key(path), "config": name,
                                   "status": res.status.value, "valid": res.valid,
                                   "first_plan_s": res.anytime[0][0] if res.anytime else None}
            for t in checkpoints:
                row[f"cost_{t:g}s"] = _cost_at(res.anytime, t) if res.valid else None
            mine.append(row)
        known = [r[f"cost_{limit:g}s"] for r in mine if r[f"cost_{limit:g}s"] is not None]
        if reference_time:
            for name in reference_configs or configs:
                res = plan_files(domain, path, config=name, time_limit_s=reference_time)
                progress.update(1)
                if res.valid and res.cost is not None:
                    known.append(res.cost)
        rows += rate(mine, checkpoints, known, (references or {}).get(problem_key(path)))
    return rows


def rate(mine: list[dict[str, Any]], checkpoints, known: list[int],
         ref: dict[str, str] | None) -> list[dict[str, Any]]:
    """One problem's rows with `reference`, `best_known` (lowest of `known` and the
    reference) and the ratio of each checkpoint's cost to it."""
    if ref is not None:
        known = [*known, int(ref["cost"])]
    best = min(known) if known else None
    for row in mine:
        row["reference"] = int(ref["cost"]) if ref is not None else None
        row["best_known"] = best
        for t in checkpoints:
            c = row[f"cost_{t:g}s"]
            row[f"ratio_{t:g}s"] = round(c / best, 4) if c is not None and best else None
    return mine


def rescore(csv_path: Path, references: dict[str, dict[str, str]]
            ) -> tuple[list[dict[str, Any]], tuple[float, ...]]:
    """The rows of an earlier run's user_pddl.csv rated again with `references` (which
    may have improved since): no planning. Returns the rows and the checkpoints."""
    if not Path(csv_path).is_file():
        raise ConfigError(f"{csv_path}: no such file (a user_pddl.csv to rescore)")
    with open(csv_path, newline="", encoding="utf-8") as handle:
        raw = list(csv.DictReader(handle))
    if not raw or "sha256" not in raw[0]:
        raise ConfigError(f"{csv_path}: not a user_pddl.csv of bench planner --user-pddl")
    checkpoints = tuple(float(k[len("cost_"):-1]) for k in raw[0] if k.startswith("cost_"))
    rows = []
    for r in raw:
        row: dict[str, Any] = {k: r[k] for k in ("problem", "sha256", "config", "status")}
        row.update(objects=int(r["objects"]), seed=int(r["seed"]), valid=r["valid"] == "True",
                   first_plan_s=float(r["first_plan_s"]) if r["first_plan_s"] else None)
        for t in checkpoints:
            row[f"cost_{t:g}s"] = int(r[f"cost_{t:g}s"]) if r[f"cost_{t:g}s"] else None
        row["_known"] = int(r["best_known"]) if r["best_known"] else None
        rows.append(row)
    out = []
    for key in dict.fromkeys(r["sha256"] for r in rows):
        mine = [r for r in rows if r["sha256"] == key]
        known = [r.pop("_known") for r in mine]
        out += rate(mine, checkpoints, [k for k in known if k is not None],
                    references.get(key))
    return out, checkpoints


def _spread(values: list[float]) -> str:
    if not values:
        return "-"
    med = statistics.median(values)
    return f"{med:g} [{min(values):g}..{max(values):g}]"


def summarise(rows: list[dict[str, Any]], configs, checkpoints) -> list[dict[str, Any]]:
    """Per (objects, config): solved count, median [min..max] of first-plan time, cost, ratio."""
    out = []
    for n in sorted({r["objects"] for r in rows}):
        for name in configs:
            cell = [r for r in rows if r["objects"] == n and r["config"] == name]
            entry: dict[str, Any] = {"objects": n, "config": name, "problems": len(cell),
                                     "solved": sum(1 for r in cell if r["valid"])}
            entry["first_plan_s"] = _spread([round(r["first_plan_s"], 2) for r in cell
                                             if r["first_plan_s"] is not None])
            for t in checkpoints:
                entry[f"cost_{t:g}s"] = _spread([r[f"cost_{t:g}s"] for r in cell
                                                 if r[f"cost_{t:g}s"] is not None])
                entry[f"ratio_{t:g}s"] = _spread([r[f"ratio_{t:g}s"] for r in cell
                                                  if r[f"ratio_{t:g}s"] is not None])
                entry[f"unsolved_at_{t:g}s"] = sum(1 for r in cell if r[f"cost_{t:g}s"] is None)
            out.append(entry)
    return out


def write_csv(path: Path, rows: list[dict[str, Any]]) -> None:
    """Rows as CSV with the first row's keys as header."""
    with open(path, "w", newline="", encoding="utf-8") as handle:
        writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
