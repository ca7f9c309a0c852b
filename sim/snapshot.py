"""`python -m sim.snapshot --out docs/arena.png`: a PNG of the arena with the robot at START.

Options choose the view (overview, robot, arm), the size, the arena and objects
from a task-like initial situation (`--objects S1=R20,M20 S2=F20_20_B`).
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

from domains.errors import AgentError


def _parse_objects(items: Sequence[str]) -> dict[str, list[str]]:
    out: dict[str, list[str]] = {}
    for item in items:
        place, sep, types = item.partition("=")
        if not sep or not types:
            raise AgentError(f"--objects: expected PLACE=TYPE,TYPE..., got {item!r}")
        out[place] = types.split(",")
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Render the snapshot; returns an exit code."""
    parser = argparse.ArgumentParser(prog="python -m sim.snapshot", description=__doc__)
    parser.add_argument("--out", type=Path, default=Path("docs/arena.png"))
    parser.add_argument("--view", choices=("overview", "robot", "arm"), default="overview")
    parser.add_argument("--width", type=int, default=1000)
    parser.add_argument("--height", type=int, default=640)
    parser.add_argument("--arena", default="2015")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--objects", nargs="*", default=["S1=R20,M20,F20_20_B",
                                                          "S2=S40_40_G,M30", "S4=M20_100"])
    args = parser.parse_args(argv)
    from domains.arena import load_arena
    from sim.world import World

    try:
        with World(arena=load_arena(args.arena), mode="kinematic", seed=args.seed) as w:
            w.populate(_parse_objects(args.objects))
            path = w.snapshot(args.out, view=args.view, width=args.width, height=args.height)
    except AgentError as exc:
        print(f"sim.snapshot: error: {exc}")
        return 1
    print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
