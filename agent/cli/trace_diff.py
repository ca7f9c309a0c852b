"""Compare two episode traces, ignoring wall-clock fields and the changes you name.

OLD is the trace before a change, NEW after it. Renames apply to OLD (whole words,
in keys and values); --ignore-rule drops the firings of rules the change added;
--rule-by-name compares a rule's firings by name only (its conditions changed);
--ignore-slot TEMPLATE.SLOT cuts a slot the change added from fact texts and drops
modifications that changed only that slot; --unordered TEMPLATE compares each run of
consecutive asserts of TEMPLATE in sorted order. Exit status 1 if the traces differ.

examples:
  youbot-agent trace-diff before/trace.jsonl after/trace.jsonl
  youbot-agent trace-diff before/trace.jsonl after/trace.jsonl --rename parent=replans \\
      --ignore-slot pa-precondition.holds --ignore-rule pa-precondition-satisfied
"""

from __future__ import annotations

import argparse
import json

from agent.cli import args as types
from agent.trace_diff import TraceRules, diff_traces
from domains.errors import ConfigError


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """OLD, NEW and what the comparison forgives."""
    parser.add_argument("old", type=types.path, help="the trace before the change")
    parser.add_argument("new", type=types.path, help="the trace after the change")
    parser.add_argument("--rename", action="append", default=[], metavar="OLD=NEW",
                        help="a word renamed by the change (slot, template, rule, key)")
    parser.add_argument("--ignore-rule", action="append", default=[], metavar="RULE",
                        help="drop firings of RULE (added by the change)")
    parser.add_argument("--rule-by-name", action="append", default=[], metavar="RULE",
                        help="compare firings of RULE by name, not by the facts matched")
    parser.add_argument("--ignore-slot", action="append", default=[], metavar="TEMPLATE.SLOT",
                        help="a slot added by the change: cut it, drop changes of it alone")
    parser.add_argument("--unordered", action="append", default=[], metavar="TEMPLATE",
                        help="compare runs of consecutive asserts of TEMPLATE in sorted order")
    parser.add_argument("--limit", type=types.positive_int, default=10, help="differences to print")


def _rules(args: argparse.Namespace) -> TraceRules:
    renames = {}
    for spec in args.rename:
        old, eq, new = spec.partition("=")
        if not eq or not old or not new:
            raise ConfigError(f"--rename {spec!r}: expected OLD=NEW")
        renames[old] = new
    try:
        slots = tuple(TraceRules.slot(s) for s in args.ignore_slot)
    except ValueError as exc:
        raise ConfigError(f"--ignore-slot: {exc}") from None
    return TraceRules(renames, frozenset(args.ignore_rule), frozenset(args.rule_by_name), slots,
                      frozenset(args.unordered))


def run(args: argparse.Namespace) -> int:
    """Print the counts and the first differences; 1 if any."""
    result = diff_traces(args.old, args.new, _rules(args), limit=args.limit)
    (na, nb), (da, db) = result.compared, result.dropped
    print(f"old: {na} events compared ({da} dropped); new: {nb} compared ({db} dropped)")
    for index, x, y in result.differences:
        print(f"event {index}:\n  old {json.dumps(x)}\n  new {json.dumps(y)}")
    print("identical" if result.identical else
          f"{len(result.differences)}{'+' if len(result.differences) >= args.limit else ''} "
          "difference(s)")
    return 0 if result.identical else 1
