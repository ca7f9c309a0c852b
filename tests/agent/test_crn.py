"""Common random numbers in real episodes: two strategies whose actions diverge meet the
same fault decision on every logical event both reach (PyBullet kinematic, CLIPS, Fast
Downward)."""

from __future__ import annotations

from agent.episode import Episode, EpisodeConfig


def _play(strategy: str) -> tuple[list[str], dict, list]:
    episode = Episode(EpisodeConfig(strategy=strategy, faults="harsh", seed=1,
                                    mode="kinematic", pictures=False))
    actions: list[str] = []
    episode.progress = actions.append
    try:
        episode.run()
        decisions = {(kind, key): value for kind, key, value in episode.world.faults.decisions}
        return actions, decisions, list(episode.world.events)
    finally:
        episode.close()


def test_diverging_strategies_meet_the_same_faults_on_the_same_events() -> None:
    rules_actions, rules, rules_events = _play("rules-only")
    plan_actions, plan, plan_events = _play("replan-on-failure")
    assert rules_actions != plan_actions  # the strategies act differently...
    assert set(rules) != set(plan)  # ...and reach different events
    common = set(rules) & set(plan)
    assert len(common) >= 5
    # every event both reached got the same decision (a shared stream in call order
    # would give the n-th draw to different events)
    assert {k: rules[k] for k in common} == {k: plan[k] for k in common}
    # among them a fault that fired in both: the same obstacle on the same drive
    fired = [k for k in common if k[0] == "blocked_path" and rules[k][0]]
    assert fired
    goal = fired[0][1][0]
    both = [[(e.kind, e.detail) for e in events if e.goal == goal]
            for events in (rules_events, plan_events)]
    assert both[0] and both[0][0] == both[1][0]
