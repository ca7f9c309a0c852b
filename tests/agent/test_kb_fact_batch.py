"""Batched assertion (agent.kb.fact_batch) gives the fact base one-by-one assertion gives."""

from __future__ import annotations

import pytest

from agent.kb import fact_batch
from agent.kb.executive import Executive
from agent.kb.gateway import Gateway, clips_string
from domains.arena import load_arena
from domains.errors import RulesError
from domains.task_files import read_task_file
from domains.taskspec import parse_task


def _state(gw: Gateway) -> tuple[list[tuple[int, str]], list[str]]:
    """Every fact with its index, and the agenda: what the rules see next."""
    return ([(f.index, str(f)) for f in gw.env.facts()],
            [str(a) for a in gw.env.activations()])


def _started(strategy: str, task, plain: bool) -> tuple[list[tuple[int, str]], list[str]]:
    ex = Executive(strategy)
    ex.plain_start = plain
    ex.start(task)
    try:
        return _state(ex.gateway)
    finally:
        ex.close()


BENCH = [line.spec for line in read_task_file("bench-5")]


@pytest.mark.parametrize("strategy", ["rules-only", "replan-on-failure", "revalidate-suffix"])
@pytest.mark.parametrize("spec", BENCH[:3])
def test_start_batched_equals_start_fact_by_fact(strategy: str, spec: str) -> None:
    task = parse_task(spec, load_arena("2015"))
    batched = _started(strategy, task, plain=False)
    assert batched == _started(strategy, task, plain=True)
    assert len(batched[0]) > 300  # the action model, the world and the path lengths


def test_the_bench_start_takes_the_batched_path() -> None:
    """The shortcut is used (not only its fallback) for a shipped task."""
    from agent.kb.snapshot import domain_rows, world_rows
    from domains.task_world import task_world

    task = parse_task(BENCH[0], load_arena("2015"))
    ex = Executive("replan-on-failure")
    ex.start(task)
    rows = domain_rows(ex.model) + world_rows(task_world(task, None), ex.costs)
    assert fact_batch.fact_text(ex.gateway, rows) is not None
    ex.close()


def _gateway() -> Gateway:
    gw = Gateway()
    gw.env.build("(deftemplate item (slot name) (slot value) (multislot tags)"
                 " (slot note (default-dynamic (gensym*))))")
    return gw


@pytest.mark.parametrize("value", [
    "plain-symbol_1", 7, -3, 2.5, -0.125, None, True, False, clips_string("a text"),
    "has space", "1starts-with-digit", 1e-05, 1e300, float("inf"), clips_string('say "x"'),
    clips_string("back\\slash"), "a(b", "?var"])
def test_any_value_reads_back_as_assert_fact_stores_it(value) -> None:
    rows = [("item", {"name": "a", "value": value, "tags": ["x", 3, 0.5]}),
            ("item", {"name": "b", "value": value, "tags": []})]
    plain, batched = _gateway(), _gateway()
    fact_batch.assert_rows(plain, rows, plain=True)
    fact_batch.assert_rows(batched, rows)
    assert _state(batched) == _state(plain)


def test_values_without_an_exact_text_are_not_batched() -> None:
    gw = _gateway()
    for value in ("has space", 1e-05, float("nan"), clips_string('q"'), 2 ** 70):
        assert fact_batch.fact_text(gw, [("item", {"value": value})]) is None
    assert fact_batch.fact_text(gw, [("item", {"unknown_slot": 1})]) is None
    assert fact_batch.fact_text(gw, [("item", {"value": [1, 2]})]) is None  # single slot
    assert fact_batch.fact_text(gw, [("item", {"tags": "x"})]) is None  # multislot
    assert fact_batch.fact_text(gw, [("item", {"value": 2.5, "tags": ["a", 1]})]) == \
        "(item (value 2.5) (tags a 1))\n"


def test_a_watched_gateway_asserts_fact_by_fact() -> None:
    """Watch lines go through the router the batch switches off: none may be lost."""
    lines: list[str] = []
    gw = _gateway()
    gw.watch(lines.append)
    assert not gw.load_fact_text("(item (name a))\n")
    fact_batch.assert_rows(gw, [("item", {"name": "a"}), ("item", {"name": "b"})])
    gw.run()
    assert sum(line.startswith("==> f-") for line in lines) == 2


def _constrained() -> Gateway:
    gw = Gateway()
    gw.env.build("(deftemplate item (slot id (type INTEGER)) (slot outcome (type SYMBOL)"
                 " (allowed-symbols OK BAD)) (slot n (type INTEGER) (range 0 9))"
                 " (multislot few (cardinality 0 2)))")
    return gw


@pytest.mark.parametrize("bad", [{"id": "x"}, {"outcome": "MAYBE"}, {"n": 12},
                                 {"id": 2.5}, {"outcome": clips_string("OK")}])
def test_a_value_a_constraint_rejects_raises_as_fact_by_fact(bad) -> None:
    """load-facts would stop at such a fact without an error: the batch is not used."""
    rows = [("item", {"id": 1, "outcome": "OK"}), ("item", bad), ("item", {"id": 3})]
    for plain in (True, False):
        gw = _constrained()
        with pytest.raises(RulesError):
            fact_batch.assert_rows(gw, rows, plain=plain)
        assert [str(f) for f in gw.env.facts()] == ["(item (id 1) (outcome OK) (n 0) (few))"]


def test_values_the_constraints_allow_are_batched() -> None:
    gw = _constrained()
    assert fact_batch.fact_text(gw, [("item", {"id": 1, "outcome": "BAD"})]) is not None
    assert fact_batch.fact_text(gw, [("item", {"n": 3})]) is None  # a range: not checked here
    assert fact_batch.fact_text(gw, [("item", {"few": [1]})]) is None  # nor a cardinality
