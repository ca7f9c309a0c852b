"""`youbot-agent bench kb [--json]`: knowledge-base throughput and replan latency.

- fact_changes_per_s: asserts + retracts of wm-facts through `Gateway.assert_fact`
  / `retract`, in an environment holding every rule of a strategy (median of runs);
  raw_clipspy_fact_changes_per_s is the same with `Template.assert_fact` directly.
- rule_firings_per_s: a one-pattern rule retracting 10,000 facts, through
  `Gateway.run`; episode_rule_firings_per_s: the rules-only agent on the 5-object
  task with scripted (instant) skills, firings / time inside `step()`.
- replan_latency_ms_median: replan-on-failure on the 5-object task, the first pick
  fails: from `report(failure)` to `step()` returning the new plan's first request
  (includes the Fast Downward call, config `fast` = lama-first on the compact
  domain, the Executive's default for replans), median over --runs.
Costs: the 2016 integer cost table (planning/reference), so runs are comparable.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from typing import Any

from agent.cli import args as types

TASK_2016 = "BTT<initialsituation(<S1,o1><S4,o2><S2,o3>);goalsituation(<S5,line(o1,o2,o3)>)>"
TASK_5 = ("BTT<initialsituation(<S1,(o1,o2)><S2,o3><S3,o4><S4,o5>);"
          "goalsituation(<S5,line(o1,o2,o3)><S6,line(o4,o5)>)>")


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """--json, --runs, --facts."""
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--runs", type=types.positive_int, default=5,
                        help="repetitions per figure (median)")
    parser.add_argument("--facts", type=types.positive_int, default=20_000,
                        help="facts asserted and retracted per fact-change run")


def _fact_changes(n: int, raw: bool) -> float:
    import clips

    from agent.kb.gateway import Gateway
    from agent.kb.strategies import get_strategy

    gw = Gateway()
    gw.load(get_strategy("replan-on-failure").rule_files())
    gw.reset()
    names = [f"obj-{k}" for k in range(n)]
    start = time.perf_counter()
    if raw:
        tpl = gw.env.find_template("wm-fact")
        on, loc = clips.Symbol("on"), clips.Symbol("s1")
        facts = [tpl.assert_fact(predicate=on, args=[clips.Symbol(o), loc]) for o in names]
    else:
        facts = [gw.assert_fact("wm-fact", predicate="on", args=[o, "s1"]) for o in names]
    for fact in facts:
        gw.retract(fact)
    return 2 * n / (time.perf_counter() - start)


def _rule_firings(n: int) -> float:
    from agent.kb.gateway import Gateway

    gw = Gateway()
    gw.env.build("(deftemplate bench-item (slot n (type INTEGER)))")
    gw.env.build("(defrule bench-consume ?f <- (bench-item (n ?n)) => (retract ?f))")
    gw.reset()
    for k in range(n):
        gw.assert_fact("bench-item", n=k)
    start = time.perf_counter()
    fired = gw.run()
    return fired / (time.perf_counter() - start)


def _episode(strategy: str, scripts: list[Any], costs: dict) -> tuple[Any, float, int, list]:
    """Run the 5-object task; return (executive, time in step(), firings, latencies)."""
    from agent.kb.executive import Executive
    from domains.taskspec import parse_task

    ex = Executive(strategy, costs=costs, planner_config="fast", replan_config="fast")
    ex.start(parse_task(TASK_5))
    failures: dict[str, int] = {}
    step_time, firings, latencies = 0.0, 0, []
    gw = ex.gateway
    original_run = gw.run

    def counted(limit: int | None = None) -> int:
        nonlocal firings
        fired = original_run(limit)
        firings += fired
        return fired

    gw.run = counted  # type: ignore[method-assign]
    pending_failure: float | None = None
    for _ in range(1000):
        t0 = time.perf_counter()
        requests = ex.step()
        t1 = time.perf_counter()
        step_time += t1 - t0
        if requests and pending_failure is not None:
            latencies.append((t1 - pending_failure) * 1000)
            pending_failure = None
        if not requests and ex.status().done:
            break
        for request in requests:
            from domains.skill_contract import SkillResult

            code = next((s for a, s in scripts if a(request, failures)), None)
            if code is None:
                ex.report(SkillResult.success(request))
            else:
                pending_failure = time.perf_counter()
                ex.report(SkillResult.failure(request, code))
    return ex, step_time, firings, latencies


def _first_pick_fails(request: Any, failures: dict[str, int]) -> bool:
    if request.action == "pick" and not failures.get("pick"):
        failures["pick"] = 1
        return True
    return False


def _rules_vs_planner(costs: dict) -> dict[str, dict[str, float]]:
    """Actions and path cost of the planner and of the rules-only agent, 2016 task."""
    from agent.kb.executive import Executive
    from domains.taskspec import parse_task

    out = {}
    for strategy in ("replan-on-failure", "rules-only"):
        ex = Executive(strategy, costs=costs)
        ex.start(parse_task(TASK_2016))
        _drive_all_success(ex)
        out[strategy] = {"actions": len(ex.executed_actions()), "cost": ex.executed_cost(),
                         "state": ex.status().state}
    return out


def _drive_all_success(ex: Any) -> None:
    from domains.skill_contract import SkillResult

    for _ in range(1000):
        requests = ex.step()
        if not requests and ex.status().done:
            return
        for request in requests:
            ex.report(SkillResult.success(request))


def measure(runs: int = 5, facts: int = 20_000) -> dict[str, Any]:
    """All figures as a dict (medians over `runs`)."""
    from planning.reference import load_cost_table

    costs = load_cost_table()
    out: dict[str, Any] = {
        "fact_changes_per_s": statistics.median(_fact_changes(facts, False)
                                                for _ in range(runs)),
        "raw_clipspy_fact_changes_per_s": statistics.median(_fact_changes(facts, True)
                                                            for _ in range(runs)),
        "rule_firings_per_s": statistics.median(_rule_firings(10_000) for _ in range(runs)),
    }
    rates = []
    for _ in range(runs):
        _, step_time, firings, _ = _episode("rules-only", [], costs)
        rates.append(firings / step_time)
    out["episode_rule_firings_per_s"] = statistics.median(rates)
    latencies = []
    for _ in range(runs):
        _ex, _, _, lat = _episode("replan-on-failure", [(_first_pick_fails, "GRASP_FAILED")],
                                 costs)
        latencies += lat[:1]
    out["replan_latency_ms_median"] = statistics.median(latencies) if latencies else None
    out["replan_latency_ms_all"] = [round(x, 1) for x in latencies]
    out["rules_vs_planner_2016"] = _rules_vs_planner(costs)
    out["runs"] = runs
    out["task"] = TASK_5
    return out


def run(args: argparse.Namespace) -> int:
    """Measure and print."""
    result = measure(args.runs, args.facts)
    if args.json:
        print(json.dumps(result, sort_keys=True))
        return 0
    print(f"fact changes/s through the gateway : {result['fact_changes_per_s']:,.0f} "
          f"(raw clipspy {result['raw_clipspy_fact_changes_per_s']:,.0f}; target >= 50,000)")
    print(f"rule firings/s (1-pattern rule)    : {result['rule_firings_per_s']:,.0f}")
    print(f"rule firings/s (rules-only episode): {result['episode_rule_firings_per_s']:,.0f}")
    lat = result["replan_latency_ms_median"]
    print(f"replan latency, 5 objects (median) : "
          f"{'n/a' if lat is None else f'{lat:.1f} ms'} "
          f"(runs: {result['replan_latency_ms_all']}; target < 150 ms)")
    for name, row in result["rules_vs_planner_2016"].items():
        print(f"2016 task, {name:<18}: {row['actions']} actions, path cost {row['cost']:g} "
              f"({row['state']})")
    return 0
