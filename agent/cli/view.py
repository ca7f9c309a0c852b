"""Serve a local, read-only web page for a run folder, a trace.jsonl or a bench folder.

The page shows the task goals, the CX goals and their modes, the current plan with
each action's grounded preconditions, the plans around each replan, the fact base
(filterable, last step's changes highlighted), beliefs next to ground truth, a
top-down arena map, the latest arm-camera frame, the event log and a timeline.
A step slider and play/pause replay the trace: the facts at step K are those of
`youbot-agent replay TRACE --step K`. A bench folder (from `bench strategies
--traces`) adds the results table, the plots and two traces side by side. A trace
still being written is followed live. Binds 127.0.0.1 unless --host says otherwise.

examples:
  youbot-agent view out/default                # then open http://127.0.0.1:8765/
  youbot-agent view out/default/trace.jsonl --port 9000
  youbot-agent view out/bench-strategies
"""

from __future__ import annotations

import argparse

from agent.cli import args as types

DEFAULT_PORT = 8765


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `youbot-agent view`."""
    parser.add_argument("path", type=types.path,
                        help="a run folder, a trace.jsonl or a `bench strategies` folder")
    parser.add_argument("--port", type=types.any_port, default=DEFAULT_PORT,
                        help=f"TCP port (default {DEFAULT_PORT}; 0 picks a free one)")
    parser.add_argument("--host", default="127.0.0.1",
                        help="address to bind (default 127.0.0.1: this machine only)")
    # `run --serve` starts the viewer with this: it ends when its parent's pipe closes.
    parser.add_argument("--until-stdin-closes", action="store_true", help=argparse.SUPPRESS)


def run(args: argparse.Namespace) -> int:
    """Serve until interrupted."""
    from agent.view.server import ViewServer, warn_public
    from agent.view.sources import open_site

    site = open_site(args.path)
    warn_public(args.host)
    server = ViewServer(site, args.host, args.port)
    url = server.start()
    if args.until_stdin_closes:
        import os
        import sys
        import threading

        os.nice(10)  # beside a running episode: the episode goes first

        def watch() -> None:
            sys.stdin.read()  # returns at EOF: the parent is gone
            server.server.should_exit = True

        threading.Thread(target=watch, daemon=True).start()
    print(f"serving {site.kind} {site.root} at {url} (Ctrl-C to stop)", flush=True)
    try:
        server.wait()
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
    return 0
