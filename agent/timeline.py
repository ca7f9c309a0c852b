"""A PNG timeline of one episode: executed skills as bars, plans and replans as marked lines.

Reads the trace events (via `agent.trace_story`): one row per skill that ran (in the
order of ROWS, others after), each bar labelled with its object or destination;
failed skills are red and numbered, a `faults` row marks fired faults, and the list
under the plot gives each number's time and reason (the same numbers as map.png).
Each plan is a vertical line: the first plan, then every replan named with the
failure that caused it. A legend explains colours and lines.
"""

from __future__ import annotations

import textwrap
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from agent.trace_story import Story, failure_lines

ROWS: tuple[str, ...] = ("move_base_safe", "align_base", "perceive_location", "pick", "stage",
                         "unstage", "place", "insert")
COLOURS: dict[str, str] = {
    "move_base_safe": "#4c72b0", "perceive_location": "#55a868", "pick": "#8c6d31",
    "stage": "#8172b2", "unstage": "#937860", "place": "#da8bc3", "insert": "#8c8c8c",
    "align_base": "#64b5cd",
}
FAILED = "#d62728"
MAX_LISTED = 12


def bar_label(action: str, args: list[str]) -> str:
    """What a bar says: the destination of a drive, else the first argument (object/place)."""
    if action in ("move_base_safe",) and len(args) > 1:
        return f"-> {args[1]}"
    return args[0] if args else ""


def _plan_notes(story: Story, numbers: dict[int, int]) -> list[tuple[float, str, str, bool]]:
    """(time, short tag, explanation, is_replan) per plan event."""
    out = []
    failed = [(float(s.get("end_s", 0.0)), k) for k, s in enumerate(story.skills)
              if s.get("outcome") != "SUCCEEDED"]
    for k, plan in enumerate(story.plans, start=1):
        t = float(plan.get("sim_time_s", 0.0))
        goal = story.goals.get(int(plan.get("goal", -1)), {})
        length = plan.get("length", "?")
        status = "" if plan.get("status") == "solved" else f", {plan.get('status')}"
        if _replanned(goal) is None and k == 1:
            out.append((t, f"P{k}", f"P{k} t={t:6.1f} s  first plan: {length} actions{status}",
                        False))
            continue
        cause = _cause(story, goal, t, failed, numbers)
        out.append((t, f"R{k}", f"R{k} t={t:6.1f} s  replan, {cause}: {length} actions"
                                f"{status}", True))
    return out


def _replanned(goal: dict[str, Any]) -> Any:
    """The goal a goal replans (`replans`; traces before the rename: `parent`), or None."""
    return goal.get("replans", goal.get("parent"))


def _cause(story: Story, goal: dict[str, Any], t: float, failed: list[tuple[float, int]],
           numbers: dict[int, int]) -> str:
    """Why a replan happened: the replanned goal's failed action, else the last failed skill."""
    parent = _replanned(goal)
    if parent is not None and str(parent).isdigit():
        bad = [a for a in story.actions.values()
               if int(a.get("goal", -1)) == int(parent) and a.get("state") == "FAILED"]
        if bad:
            a = bad[-1]
            return f"goal {parent}'s {a['action']} failed ({a.get('reason') or '?'})"
        return f"a follow-up of goal {parent} (nothing of it failed)"
    before = [i for end, i in failed if end <= t + 1e-6]
    return f"after failure {numbers[before[-1]]}" if before else "after a change"


def plot_timeline(events: Iterable[dict[str, Any]], path: Path, title: str = "") -> Path:
    """Draw the timeline of `events` into the PNG `path` and return the path."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    story = Story()
    for event in events:
        story.apply(event)
    ran = {s["action"] for s in story.skills}
    names = [r for r in ROWS if r in ran] + sorted(ran - set(ROWS))
    failures = story.failures()
    has_faults = any(f["kind"] == "fault" for f in failures)
    rows = names + (["faults"] if has_faults else [])
    row = {name: i for i, name in enumerate(rows)}
    # Failure numbers shared with map.png: failed skills and faults in time order.
    number_of_skill: dict[int, int] = {}
    skill_failures = [k for k, s in enumerate(story.skills) if s.get("outcome") != "SUCCEEDED"]
    fault_numbers = []
    n_skill = 0
    for n, failure in enumerate(failures, start=1):
        if failure["kind"] == "skill":
            number_of_skill[skill_failures[n_skill]] = n
            n_skill += 1
        else:
            fault_numbers.append((n, failure))
    notes_text = _notes(story, failures, number_of_skill)
    notes_in = 0.16 * len(notes_text) + 0.1
    plot_in = 0.5 * max(len(rows), 1) + 0.6
    height = plot_in + 1.25 + notes_in  # + title, legend and axis labels
    fig = plt.figure(figsize=(12, height))
    ax = fig.add_axes((0.12, (notes_in + 0.6) / height, 0.86, plot_in / height))
    end_t = max([float(s.get("end_s", 0.0)) for s in story.skills] + [1.0])
    char_w = end_t / 165  # about one 7-pt character in data units at this width
    free_at: dict[tuple[int, int], float] = {}  # (row, slot) -> where the last label ended
    for k, s in enumerate(story.skills):
        start, end = float(s["start_s"]), float(s["end_s"])
        failed = s.get("outcome") != "SUCCEEDED"
        y = row[s["action"]]
        ax.barh(y, max(end - start, end_t / 400), left=start, height=0.62,
                color=FAILED if failed else COLOURS.get(s["action"], "#777777"),
                edgecolor="black" if failed else "none", linewidth=0.6)
        label = bar_label(s["action"], list(s.get("args", [])))
        if failed:
            label = f"{number_of_skill[k]}: {label}"
        width = char_w * (len(label) + 1)
        if end - start > width:
            ax.text(start + char_w / 2, y, label, fontsize=7, color="white", va="center",
                    fontweight="bold" if failed else "normal")
            continue
        # Too short for its label: above the bar, else below, else higher up.
        offsets = (-0.46, 0.46, -0.72)
        slot = next((i for i in range(len(offsets)) if free_at.get((y, i), -1e9) <= start),
                    len(offsets) - 1)
        dy = offsets[slot]
        free_at[(y, slot)] = start + width
        ax.text(start, y + dy, label, fontsize=6.5, va="center",
                color=FAILED if failed else "#333333",
                fontweight="bold" if failed else "normal")
    groups: list[list[Any]] = []  # faults close in time share one label: "1,3"
    for n, fault in fault_numbers:
        ax.plot(fault["t"], row["faults"], "X", color=FAILED, markersize=9)
        if groups and fault["t"] - groups[-1][0] < 6 * char_w:
            groups[-1][1].append(n)
        else:
            groups.append([fault["t"], [n]])
    for t, numbers in groups:
        ax.text(t, row["faults"] - 0.42, ",".join(map(str, numbers)), fontsize=8, color=FAILED,
                fontweight="bold", ha="center", va="center")
    notes = _plan_notes(story, number_of_skill)
    last_x, level = -1e9, 0
    for t, tag, _text, replan in notes:
        level = level + 1 if t - last_x < 3 * char_w else 0  # stagger tags that crowd
        last_x = t
        ax.axvline(t, color="#e65100" if replan else "black", linestyle="--", linewidth=1.0)
        ax.text(t, -0.62 - 0.3 * (level % 3), f" {tag}", fontsize=7, ha="left", va="center",
                color="#e65100" if replan else "black", fontweight="bold")
    ax.set_yticks(range(len(rows)), rows)
    ax.set_ylim(len(rows) - 0.5, -0.9)
    ax.set_xlim(0, end_t * 1.02)
    ax.set_xlabel("sim time [s]")
    ax.grid(axis="x", alpha=0.3)
    handles = [Patch(color=COLOURS.get(n, "#777777"), label=n) for n in names]
    handles.append(Patch(facecolor=FAILED, edgecolor="black", label="failed (numbered)"))
    handles.append(Line2D([], [], color="black", linestyle="--", label="plan (P)"))
    if any(n[3] for n in notes):
        handles.append(Line2D([], [], color="#e65100", linestyle="--", label="replan (R)"))
    if has_faults:
        handles.append(Line2D([], [], color=FAILED, marker="X", linestyle="none",
                              label="fault fired"))
    ax.legend(handles=handles, loc="lower left", bbox_to_anchor=(0, 1.0), ncol=len(handles),
              fontsize=7, frameon=False, handlelength=1.4, columnspacing=0.9)
    fig.suptitle(title or "plans and executed actions", fontsize=10, x=0.01, ha="left",
                 y=1 - 0.08 / height)
    fig.text(0.01, 0.08 / height, "\n".join(notes_text), fontsize=7.5, family="monospace",
             va="bottom", color="#333333")
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _notes(story: Story, failures: list[dict[str, Any]],
           numbers: dict[int, int]) -> list[str]:
    """The lines under the plot: plans and replans, then failures and faults."""
    lines = ["Plans (dashed lines):"]
    lines += [f"  {text}" for _, _, text, _ in _plan_notes(story, numbers)] or ["  none"]
    if failures:
        lines.append("Failures and faults (numbers as on the bars and on map.png):")
        listed = failure_lines(failures)
        for text in listed[:MAX_LISTED]:
            lines += textwrap.wrap(text, 150, initial_indent="  ", subsequent_indent="          ")
        if len(listed) > MAX_LISTED:
            lines.append(f"  ... and {len(listed) - MAX_LISTED} more (see the trace)")
    return lines
