"""The 2016 reference problem and its integer cost table (`domains/atwork/costs-2016.yaml`).

Robot at START, o1 on S1, o2 on S4, o3 on S2, all three to S5; with the 2016
costs the optimal plan costs 31. Used by tests, `youbot-agent plan --reference`
and the benchmark as a fixed, published input.
"""

from __future__ import annotations

from pathlib import Path

import yaml

from domains.errors import PlanningError
from domains.paths import domain_dir
from domains.world import GoalSpec, WorldState

COSTS_2016 = "costs-2016.yaml"


def load_cost_table(path: Path | None = None) -> dict[tuple[str, str], int]:
    """Every ordered pair of the table's locations -> integer cost (self pairs included)."""
    path = path or domain_dir() / COSTS_2016
    try:
        data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
        locations = [str(x) for x in data["locations"]]
        costs = {(a, a): int(data["self_cost"]) for a in locations}
        for a, row in data["symmetric"].items():
            for b, value in row.items():
                costs[(a, b)] = costs[(b, a)] = int(value)
        for a, b, value in data.get("overrides", []):
            costs[(a, b)] = int(value)
    except (OSError, yaml.YAMLError, KeyError, TypeError, ValueError) as exc:
        raise PlanningError(f"cost table {path}: {exc}") from None
    missing = [(a, b) for a in locations for b in locations if (a, b) not in costs]
    if missing:
        raise PlanningError(f"cost table {path}: no entry for {missing[0][0]}->{missing[0][1]}")
    return costs


def reference_world(path: Path | None = None) -> WorldState:
    """The 2016 reference problem as a world state (objects o1..o3 of type `o`)."""
    path = path or domain_dir() / COSTS_2016
    data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))["reference_problem"]
    on = {o: p.lower() for o, p in data["objects_on"].items()}
    goals = tuple(GoalSpec("o", data["goal_place"].lower(), obj=o) for o in sorted(on))
    return WorldState(robot_at=data["robot_at"].lower(), objects={o: "o" for o in on}, on=on,
                      goals=goals)


def reference_optimal_cost(path: Path | None = None) -> int:
    """The published optimal cost of the reference problem (31)."""
    path = path or domain_dir() / COSTS_2016
    return int(yaml.safe_load(Path(path).read_text(encoding="utf-8"))
               ["reference_problem"]["optimal_cost"])
