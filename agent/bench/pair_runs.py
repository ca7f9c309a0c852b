"""Paired differences between two `bench strategies` runs (e.g. one strategy trained and untrained).

`bench strategies` pairs the strategies of one sweep; a strategy run twice, once with an
`--experience` file and once without, sits in two sweeps. This pairs rows of two
`results.csv` on (task index, seed, faults) and reports, with the bench's own statistics
(`agent.bench.stats`: paired bootstrap 95 % CI with 10,000 resamples, p = the larger of
the bootstrap and the Wilcoxon signed-rank p; success by exact McNemar):

- sim time to complete over the pairs both COMPLETED (s, and % of B's mean);
- sim time over all pairs;
- lost goals per episode (goals_total - goals_achieved; ERROR rows count every goal lost);
- score (2024 rules);
- success.

    python -m agent.bench.pair_runs A/results.csv:learned-costs B/results.csv:replan-on-failure
"""

from __future__ import annotations

import argparse
import csv
import math
from pathlib import Path

from agent.bench.stats import mcnemar_exact, paired_bootstrap

Row = dict[str, str]


def _rows(spec: str) -> tuple[str, dict[tuple[str, str, str], Row]]:
    """`PATH[:STRATEGY]` -> (label, rows keyed by (task, seed, faults))."""
    path, _, strategy = spec.partition(":")
    file = Path(path)
    if file.is_dir():
        file = file / "results.csv"
    try:
        with file.open(encoding="utf-8", newline="") as fh:
            rows = [r for r in csv.DictReader(fh) if not strategy or r["strategy"] == strategy]
    except OSError as exc:
        raise SystemExit(f"{file}: {exc.strerror}") from None
    if not rows:
        raise SystemExit(f"{spec}: no rows")
    names = sorted({r["strategy"] for r in rows})
    if len(names) > 1:
        raise SystemExit(f"{spec}: several strategies ({', '.join(names)}): name one after ':'")
    return f"{names[0]} ({file.parent.name})", {
        (r["task_index"], r["seed"], r["faults"]): r for r in rows}


def _lost(row: Row) -> float:
    return float(row["goals_total"]) - float(row["goals_achieved"] or 0)


def _line(name: str, diffs: list[float], key: str, base: float | None = None) -> str:
    res = paired_bootstrap(diffs, key)
    p = max(res.p, res.check_p) if not math.isnan(res.check_p) else res.p
    share = f", {100 * res.diff / base:+.1f} % of B's mean {base:.1f}" if base else ""
    return (f"- {name}: {res.diff:+.2f} [{res.low:+.2f}, {res.high:+.2f}], p = {p:.4f} "
            f"(n = {res.n}{share})")


def report(a_spec: str, b_spec: str) -> str:
    """The paired differences A - B as text lines."""
    a_name, a = _rows(a_spec)
    b_name, b = _rows(b_spec)
    keys = sorted(set(a) & set(b), key=lambda k: (int(k[0]), int(k[1]), k[2]))
    both = [k for k in keys if a[k]["status"] == b[k]["status"] == "COMPLETED"]
    base = math.fsum(float(b[k]["sim_time_s"]) for k in both) / len(both) if both else None
    a_only = sum(1 for k in keys if a[k]["status"] == "COMPLETED" != b[k]["status"])
    b_only = sum(1 for k in keys if b[k]["status"] == "COMPLETED" != a[k]["status"])
    lost_a = math.fsum(_lost(a[k]) for k in keys)
    lost_b = math.fsum(_lost(b[k]) for k in keys)
    out = [f"A = {a_name}, B = {b_name}: {len(keys)} pairs, {len(both)} both completed",
           _line("sim time to complete, s", [float(a[k]["sim_time_s"]) - float(b[k]["sim_time_s"])
                                            for k in both], "pair-time", base),
           _line("sim time, all pairs, s", [float(a[k]["sim_time_s"]) - float(b[k]["sim_time_s"])
                                           for k in keys], "pair-time-all"),
           _line("lost goals per episode", [_lost(a[k]) - _lost(b[k]) for k in keys],
                 "pair-lost") + f"; {lost_a:g} against {lost_b:g} in all",
           _line("score (2024)", [float(a[k]["score"]) - float(b[k]["score"]) for k in keys],
                 "pair-score"),
           f"- success: {sum(a[k]['status'] == 'COMPLETED' for k in keys)} against "
           f"{sum(b[k]['status'] == 'COMPLETED' for k in keys)} of {len(keys)}, exact McNemar "
           f"p = {mcnemar_exact(a_only, b_only):.4f} (discordant {a_only}:{b_only})"]
    return "\n".join(out)


def main(argv: list[str] | None = None) -> int:
    """Print the paired differences of two runs."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("a", help="A: results.csv or its folder, optionally :STRATEGY")
    parser.add_argument("b", help="B: results.csv or its folder, optionally :STRATEGY")
    args = parser.parse_args(argv)
    print(report(args.a, args.b))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
