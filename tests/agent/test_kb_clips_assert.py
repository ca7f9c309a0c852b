"""agent.kb.clips_assert: Gateway.assert_fact stores what clipspy's Template.assert_fact stores."""

from __future__ import annotations

import clips
import pytest

from agent.kb.gateway import Gateway, clips_string
from domains.errors import RulesError

TEMPLATES = ("(deftemplate item (slot name) (slot value) (multislot tags)"
             " (slot note (default-dynamic (gensym*))) (slot object-type))",
             "(deftemplate typed (slot id (type INTEGER)) (slot outcome (type SYMBOL)"
             " (allowed-symbols OK BAD)) (slot text (type STRING)))")
VALUES = ["sym-1", clips.Symbol("S"), 7, -3, 2 ** 40, 2.5, -0.0, 1e300, None, True, False,
          clips_string("a text"), clips_string(""), "", ["x", 3, 0.5, clips_string("s")], [],
          ("t", "u")]


def _gateway() -> Gateway:
    gw = Gateway()
    for source in TEMPLATES:
        gw.env.build(source)
    return gw


def _facts(gw: Gateway) -> list[tuple[int, str, tuple]]:
    return [(f.index, str(f), tuple((k, type(v).__name__) for k, v in f)) for f in gw.env.facts()]


def test_every_value_type_is_stored_as_clipspy_stores_it() -> None:
    lean, plain = _gateway(), _gateway()
    for value in VALUES:
        for how in (lean.assert_fact, plain.assert_fact_plain):
            fact = how("item", name="n", value=value if not isinstance(value, list | tuple)
                       else None, tags=value if isinstance(value, list | tuple) else [value],
                       object_type="box")
            assert fact.template.name == "item"
    how_many = len(_facts(lean))
    assert how_many == len(VALUES) and _facts(lean) == _facts(plain)


@pytest.mark.parametrize("bad", [{"id": "x"}, {"outcome": "MAYBE"}, {"unknown": 1},
                                 {"text": clips.Symbol("s")}, {"id": [1]}, {"id": object()},
                                 {"id": [[1]]}])
def test_a_bad_slot_raises_the_same_error(bad) -> None:
    """The same exception (RulesError for what CLIPS rejects, clipspy's KeyError for an
    unknown slot, IndexError for a list in a single slot, TypeError for a foreign value)."""
    errors = []
    for plain in (False, True):
        gw = _gateway()
        how = gw.assert_fact_plain if plain else gw.assert_fact
        with pytest.raises(Exception) as caught:  # compared below
            how("typed", **bad)
        errors.append((type(caught.value), str(caught.value).replace(" at 0x", "@")))
        assert list(gw.env.facts()) == []
    assert errors[0][0] == errors[1][0]
    assert errors[0][1].split("@")[0] == errors[1][1].split("@")[0]
    assert errors[0][0] in (RulesError, KeyError, IndexError, TypeError)
