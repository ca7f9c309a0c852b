"""The episode map (map.png): a labelled top-down picture of what happened in one episode.

Drawn from the trace (via `agent.trace_story`): walls, tables with their station names,
the robot's path (start and end marked), every object at its true start (hollow) and
end (filled) with an arrow between them in the object's own colour, and numbered red
markers where a skill failed or a fault fired. Beside the map, two lists a newcomer can
read without the trace: each object's start -> end against its task goal, and each
numbered failure with its time, action and reason.
"""

from __future__ import annotations

import textwrap
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from agent.trace_story import Story, failure_lines, object_moves

OBJECT_COLOURS = ("#1f77b4", "#ff7f0e", "#2ca02c", "#9467bd", "#8c564b", "#e377c2",
                  "#17becf", "#bcbd22", "#7f7f7f")  # red is for failures
MAX_FAILURES_LISTED = 14
PATH_COLOUR = "#455a64"


def _numbers(numbers: list[int]) -> str:
    """1,2,3,4 -> "1-4"; 2,5 -> "2,5"."""
    if len(numbers) > 2 and numbers == list(range(numbers[0], numbers[-1] + 1)):
        return f"{numbers[0]}-{numbers[-1]}"
    return ",".join(map(str, numbers))


def story_of(events: Iterable[dict[str, Any]]) -> Story:
    """The whole episode's story."""
    story = Story()
    for event in events:
        story.apply(event)
    return story


def _goal_of(story: Story) -> dict[str, dict[str, Any]]:
    """Object name -> its task goal row (by the goal's assigned instance)."""
    return {str(g["assigned"]): g for g in story.task_goals if g.get("assigned") not in
            (None, "nil")}


def _where(entry: dict[str, Any]) -> str:
    place = entry.get("place")
    return str(place) if place else "off the tables"


def _lines_moves(story: Story) -> list[tuple[str, str]]:
    goals = _goal_of(story)
    out = []
    for k, move in enumerate(object_moves(story)):
        goal = goals.get(move["name"])
        start, end = _where(move["start"]), _where(move["end"])
        text = f"{move['name']}: {start} -> {end}"
        if goal is not None:
            ok = str(move["end"].get("place", "")).lower() == str(goal["place"]).lower()
            text += f"   goal {goal['place'].upper()}: {'reached' if ok else 'NOT reached'}"
            if goal.get("state") not in ("ACHIEVED", "OPEN") or goal.get("reason"):
                text += f" ({goal['state']}{': ' + goal['reason'] if goal.get('reason') else ''})"
        elif start == end:
            text += "   (not part of the task)"
        out.append((OBJECT_COLOURS[k % len(OBJECT_COLOURS)], text))
    for goal in story.task_goals:  # goals no instance was assigned to
        if goal.get("assigned") in (None, "nil"):
            out.append(("#d62728", f"{goal['object_type']} to {goal['place'].upper()}: no "
                                   f"object assigned ({goal['state']})"))
    return out


def plot_episode_map(events: Iterable[dict[str, Any]], path: Path, title: str = "") -> Path:
    """Draw the episode map of `events` into the PNG `path`; returns the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyArrowPatch, Polygon

    story = story_of(events)
    fig = plt.figure(figsize=(15, 8.2))
    ax = fig.add_axes((0.01, 0.04, 0.56, 0.86))
    side = fig.add_axes((0.58, 0.04, 0.41, 0.86))
    side.axis("off")
    arena = story.arena
    if arena is not None:
        for outline in arena["obstacles"]:
            ax.add_patch(Polygon(outline, closed=True, color="#555555", zorder=1))
        for place in arena["places"]:
            if place["table"]:
                ax.add_patch(Polygon(place["table"], closed=True, facecolor="#eadfc8",
                                     edgecolor="#9c8356", zorder=1))
            ax.plot(place["x"], place["y"], ".", color="#999999", zorder=2)
            ax.annotate(place["name"], (place["x"], place["y"]), xytext=(0, 5),
                        textcoords="offset points", ha="center", fontsize=10,
                        fontweight="bold", color="#333333", zorder=6)
        x0, y0, x1, y1 = arena["bounds"]
        ax.set_xlim(x0 - 0.1, x1 + 0.1)
        ax.set_ylim(y0 - 0.1, y1 + 0.1)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    if len(story.path) > 1:
        xs = [p[1] for p in story.path]
        ys = [p[2] for p in story.path]
        ax.plot(xs, ys, color=PATH_COLOUR, linewidth=1.4, alpha=0.8, zorder=3,
                linestyle=(0, (4, 2)), label="robot path")
        ax.plot(xs[0], ys[0], "^", color=PATH_COLOUR, markersize=10, zorder=4,
                linestyle="none", label="robot start")
        ax.plot(xs[-1], ys[-1], "s", color=PATH_COLOUR, markersize=8, zorder=4,
                linestyle="none", label="robot end")
    ax.plot([], [], "o", markerfacecolor="white", markeredgecolor="black", linestyle="none",
            label="object start")
    ax.plot([], [], "o", color="black", linestyle="none", label="object end")
    ax.plot([], [], "X", color="#d62728", markersize=10, linestyle="none",
            label="failure / fault (numbered)")
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.01), ncol=6, fontsize=8,
              frameon=False, handletextpad=0.3, columnspacing=1.0)
    moves = object_moves(story)
    anchors: list[list[float]] = []  # label stacks for objects that end close together
    for k, move in enumerate(moves):
        colour = OBJECT_COLOURS[k % len(OBJECT_COLOURS)]
        (sx, sy), (ex, ey) = (move["start"]["x"], move["start"]["y"]), (move["end"]["x"],
                                                                         move["end"]["y"])
        if abs(ex) > 40 or abs(ey) > 40:  # cleared by a fault: parked far outside
            ex, ey = sx, sy
        ax.plot(sx, sy, "o", markerfacecolor="white", markeredgecolor=colour, markersize=9,
                markeredgewidth=2, zorder=5)
        ax.plot(ex, ey, "o", color=colour, markersize=9, zorder=5)
        if (sx - ex) ** 2 + (sy - ey) ** 2 > 0.04:
            ax.add_patch(FancyArrowPatch((sx, sy), (ex, ey), arrowstyle="-|>", mutation_scale=14,
                                         color=colour, linewidth=1.8, zorder=4,
                                         connectionstyle="arc3,rad=0.15", alpha=0.9))
        anchor = next((a for a in anchors if (a[0] - ex) ** 2 + (a[1] - ey) ** 2 < 0.5), None)
        if anchor is None:
            anchor = [ex, ey, 0]
            anchors.append(anchor)
        name = move["name"]
        if str(move["end"].get("place", "")).startswith(("platform", "gripper")):
            name += " (on the robot)"
        ax.annotate(name, (ex, ey), xytext=(anchor[0] + 0.45, anchor[1] - 0.35 -
                                            0.24 * anchor[2]),
                    textcoords="data", fontsize=9, color=colour, fontweight="bold", zorder=10,
                    arrowprops={"arrowstyle": "-", "color": colour, "linewidth": 0.6},
                    bbox={"boxstyle": "round,pad=0.15", "fc": "white", "ec": "none",
                          "alpha": 0.8})
        anchor[2] += 1
    failures = story.failures()
    spots: list[list[Any]] = []  # failures close together share one marker: "1-4" or "2,5"
    for n, failure in enumerate(failures, start=1):
        if failure["xy"] is None:
            continue
        fx, fy = failure["xy"]
        spot = next((sp for sp in spots if (sp[0] - fx) ** 2 + (sp[1] - fy) ** 2 < 0.09), None)
        if spot is None:
            spots.append([fx, fy, [n]])
        else:
            spot[2].append(n)
    for fx, fy, numbers in spots:
        ax.plot(fx, fy, "X", color="#d62728", markersize=14, markeredgecolor="white",
                zorder=8)
        ax.annotate(_numbers(numbers), (fx, fy), xytext=(-10, 9), textcoords="offset points",
                    fontsize=10, color="#d62728", fontweight="bold", zorder=9,
                    bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none",
                          "alpha": 0.85})
    ax.set_title("Arena seen from above", fontsize=11)

    # ---- the side lists ----
    y = 0.99
    side.text(0, y, "Objects: where they started -> where they ended", fontsize=11,
              fontweight="bold", va="top")
    y -= 0.05
    side.text(0, y, "hollow circle = start, filled = end, arrow = carried", fontsize=8,
              color="#555555", va="top")
    y -= 0.045
    for colour, text in _lines_moves(story) or [("#555555", "(no objects in this trace)")]:
        side.text(0, y, text, fontsize=9.5, color=colour, va="top", family="monospace")
        y -= 0.045
    y -= 0.03
    side.text(0, y, f"Failures and faults ({len(failures)})", fontsize=11, fontweight="bold",
              va="top", color="#d62728" if failures else "black")
    y -= 0.05
    if not failures:
        side.text(0, y, "none: every skill succeeded, no fault fired", fontsize=9.5, va="top")
    lines = failure_lines(failures)
    for text in lines[:MAX_FAILURES_LISTED]:
        wrapped = textwrap.wrap(text, 64, subsequent_indent="         ")
        side.text(0, y, "\n".join(wrapped), fontsize=8.5, va="top", family="monospace",
                  color="#b71c1c", linespacing=1.15)
        y -= 0.0215 * len(wrapped) + 0.008
    if len(lines) > MAX_FAILURES_LISTED:
        side.text(0, y, f"... and {len(lines) - MAX_FAILURES_LISTED} more (see the trace)",
                  fontsize=8.5, va="top")
        y -= 0.03
    replans = [g for g in story.goals.values()
               if g.get("replans", g.get("parent")) is not None]
    if replans:
        y -= 0.04
        side.text(0, y, f"Replans: {len(replans)} (a new plan after a failure)", fontsize=10,
                  va="top")
    fig.suptitle(title or "episode map", fontsize=12, x=0.01, ha="left")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
