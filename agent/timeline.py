"""A PNG timeline of one episode: plans as vertical marks, executed skills as bars.

Reads the trace events the episode loop writes: `skill-result` events (action,
outcome, reason, `start_s`, `end_s` in sim seconds) and `plan` events (a new plan
with its length, at `sim_time_s`). One row per PDDL action name; failed skills are
drawn red and labelled with their reason code.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

ROWS: tuple[str, ...] = ("move_base_safe", "perceive_location", "pick", "stage", "unstage",
                         "place", "insert")
COLOURS: dict[str, str] = {
    "move_base_safe": "#4c72b0", "perceive_location": "#55a868", "pick": "#c44e52",
    "stage": "#8172b2", "unstage": "#937860", "place": "#da8bc3", "insert": "#8c8c8c",
}


def plot_timeline(events: Iterable[dict[str, Any]], path: Path, title: str = "") -> Path:
    """Draw the timeline of `events` into the PNG `path` and return the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    skills = []
    plans = []
    for event in events:
        if event.get("kind") == "skill-result":
            skills.append(event)
        elif event.get("kind") == "plan":
            plans.append(event)
    names = list(ROWS) + sorted({s["action"] for s in skills} - set(ROWS))
    row = {name: i for i, name in enumerate(names)}
    fig, ax = plt.subplots(figsize=(11, 0.45 * len(names) + 1.6))
    for s in skills:
        start, end = float(s["start_s"]), float(s["end_s"])
        failed = s.get("outcome") != "SUCCEEDED"
        ax.barh(row[s["action"]], max(end - start, 0.05), left=start, height=0.6,
                color="#d62728" if failed else COLOURS.get(s["action"], "#777777"),
                edgecolor="black" if failed else "none", linewidth=0.6)
        if failed:
            ax.annotate(str(s.get("reason", "")), (end, row[s["action"]]), fontsize=7,
                        xytext=(2, 4), textcoords="offset points", color="#d62728")
    for k, p in enumerate(plans):
        t = float(p.get("sim_time_s", 0.0))
        ax.axvline(t, color="black", linestyle="--", linewidth=0.8)
        ax.annotate(f"plan {k + 1}: {p.get('length', '?')} actions", (t, len(names) - 0.4),
                    fontsize=7, rotation=90, va="top", ha="right")
    ax.set_yticks(range(len(names)), names)
    ax.invert_yaxis()
    ax.set_xlabel("sim time [s]")
    ax.set_title(title or "plans and executed actions")
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
