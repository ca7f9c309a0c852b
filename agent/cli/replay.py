"""Reconstruct the beliefs at any step of a trace and print what changed.

A step is an event number (`seq` in trace.jsonl). Without --step, the end of the
trace. A trace cut short by a killed run is read up to its last complete event.

examples:
  youbot-agent replay out/default/trace.jsonl
  youbot-agent replay out/default/trace.jsonl --step 120
  youbot-agent replay out/default/trace.jsonl --step 120 --json
"""

from __future__ import annotations

import argparse
import json

from agent.cli import args as types
from agent.replay import format_replay, replay
from agent.trace import TraceError, read_trace


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `youbot-agent replay`."""
    parser.add_argument("trace", type=types.path,
                        help="a trace.jsonl written by `youbot-agent run`")
    parser.add_argument("--step", type=types.step, default=None,
                        help="event number >= 0 to stop at (default: the last event)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run(args: argparse.Namespace) -> int:
    """Replay the trace and print the beliefs."""
    state = replay(read_trace(args.trace), args.step)
    if state.last_seq < 0:
        raise TraceError(f"{args.trace}: the trace has no events")
    if args.step is not None and args.step > state.last_seq:
        raise TraceError(f"--step {args.step} is past the end of {args.trace} "
                         f"(last step {state.last_seq})")
    if args.json:
        print(json.dumps({"step": state.seq, "last_step": state.last_seq,
                          "sim_time_s": state.sim_time_s, "facts": state.facts,
                          "changes": [list(c) for c in state.changes]}))
    else:
        print(format_replay(state))
    return 0
