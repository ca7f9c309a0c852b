"""Facts Python has held are freed once retracted (clipspy 1.0.6 never released them), and
a fact wrapper that outlives its Environment object keeps the environment until it goes."""

from __future__ import annotations

import gc

import clips

import agent.kb.clips_release as release
from agent.kb.gateway import Gateway


def _requests(env: clips.Environment) -> int:
    return int(env.eval("(mem-requests)"))


def test_retracted_facts_that_python_held_are_freed() -> None:
    gw = Gateway()
    gw.env.build("(deftemplate item (slot n))")
    rounds = []
    for _ in range(4):
        before = _requests(gw.env)
        kept = [gw.assert_fact("item", n=k) for k in range(200)]
        assert [int(f["n"]) for f in gw.facts("item")] == list(range(200))
        del kept
        gw.reset()
        rounds.append(_requests(gw.env) - before)
    # unpatched clipspy keeps one request per fact held: about 200 more every round
    assert max(rounds[1:]) < 20, rounds


def test_a_fact_outliving_its_environment_keeps_it_until_the_fact_goes() -> None:
    env = clips.Environment()
    env.build("(deftemplate item (slot n))")
    fact = env.find_template("item").assert_fact(n=7)
    pointer = env._env
    assert release.live_wrappers(pointer) == 1
    del env
    gc.collect()
    assert release._key(pointer) in release._orphans  # not destroyed: a fact still lives
    assert fact.index == 1 and "(item (n 7))" in str(fact)
    del fact
    gc.collect()
    assert release._key(pointer) not in release._orphans
    assert release.live_wrappers(pointer) == 0
