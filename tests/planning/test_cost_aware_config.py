"""`cost-aware` (learned-costs' configuration): it stops by itself, and its plans follow
the action costs, which a unit-cost search (`fast`) ignores."""

from __future__ import annotations

from domains.arena import load_arena
from domains.task_world import task_world
from domains.taskspec import parse_task
from planning.configs import get_config
from planning.pipeline import plan_world, world_costs
from planning.problem import expected_costs

# bench-5 task 2: three goals on S2, five objects, three platform slots
TASK = ("BTT<initialsituation(<S5,(M20,M20_100,R20)><S7,(F20_20_G,F20_20_B)>);"
        "goalsituation(<S1,(M20,F20_20_G)><S2,(R20,M20_100,F20_20_B)>)>")


def _visits(plan, place: str) -> int:
    return sum(1 for a in plan if a.name == "move_base_safe" and a.args[1] == place)


def test_cost_aware_stops_by_itself_and_visits_a_failing_place_once(monkeypatch) -> None:
    monkeypatch.setenv("YOUBOT_AGENT_NO_CACHE", "1")
    cfg = get_config("cost-aware")
    assert not cfg.anytime and not cfg.members and not cfg.alias
    arena = load_arena("2015")
    world = task_world(parse_task(TASK), arena)
    plain = world_costs(arena)
    # moves into S2 failed 14 of 29 times: a move into S2 costs about 1.7 x its path + 8
    learned = expected_costs(plain, {("move_base_safe", "s2", "-"): (29, 14)})
    assert learned[("s1", "s2")] > plain[("S1", "S2")]
    runs = {name: plan_world(world, arena=arena, costs=learned, config=name, time_limit_s=60)
            for name in ("cost-aware", "fast")}
    for result in runs.values():
        assert result.valid and result.exit_code == 0
    # the unit-cost plan drives to S2 twice; weighing the costs, one trip carries all three
    assert _visits(runs["fast"].plan, "s2") == 2
    assert _visits(runs["cost-aware"].plan, "s2") == 1
    assert runs["cost-aware"].cost < runs["fast"].cost
