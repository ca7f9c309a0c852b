"""Parse a referee-box task string and print it (`youbot-agent parse-task SPEC`).

SPEC is a task string (quote it for the shell), `default` for the built-in default
task, or `@FILE`: a task file (one string per line, `#` comments; a shipped name
such as `@reference` or `@formats`, or a path), every line parsed. `--json` prints
one JSON object per task (`test`, `goals` or `waypoints`, ...), one per line for a
file. A malformed string exits 1 with one line naming the column (and the file line).
"""

from __future__ import annotations

import argparse
import json
from typing import Any

from domains.arena import Arena, load_arena
from domains.errors import TaskSpecError
from domains.task_files import TaskLine, task_lines
from domains.taskspec import Task, parse_task, task_world


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of `parse-task`."""
    parser.add_argument("spec", metavar="SPEC",
                        help="a task string, 'default', or @FILE (a task file: one per line)")
    parser.add_argument("--arena", default="2015",
                        help="arena name or YAML path (default: 2015)")
    parser.add_argument("--json", action="store_true", help="print JSON (one object per task)")
    parser.add_argument("--world", action="store_true",
                        help="also print the planner's initial world state (objects, goals)")


def _world_json(task: Task, arena: Arena) -> dict[str, Any]:
    w = task_world(task, arena)
    return {"robot_at": w.robot_at, "objects": w.objects, "on": w.on,
            "containers": sorted(w.containers),
            "goals": [{"object_type": g.object_type, "place": g.place, "into": g.into}
                      for g in w.goals]}


def _parse(item: TaskLine, arena: Arena) -> Task:
    try:
        return parse_task(item.spec, arena)
    except TaskSpecError as exc:
        if item.path is None:
            raise
        located = TaskSpecError(f"{item.path}:{item.line}: {exc}", None, item.spec)
        located.column = exc.column
        raise located from None


def run(args: argparse.Namespace) -> int:
    """Parse and print; TaskSpecError propagates to the CLI (exit 1, one line)."""
    arena = load_arena(args.arena)
    lines = task_lines(args.spec)
    tasks = [_parse(item, arena) for item in lines]  # all or nothing: errors before output
    for task in tasks:
        if args.json:
            out = task.to_json()
            if args.world:
                out["world"] = _world_json(task, arena)
            print(json.dumps(out))
        else:
            print(task.summary())
            if args.world:
                print(json.dumps(_world_json(task, arena), indent=2))
    return 0
