"""agent.kb.clips_calls: the lean `python-function` passes what clipspy's passes."""

from __future__ import annotations

import clips
import pytest

from agent.kb import clips_calls
from agent.kb.gateway import Gateway

CALLS = [
    "(probe goal 12 ACTIVE RUNNING 0 \"a message\" 1.5 -7 (create$ a b 3 \"s\" 2.25))",
    "(probe)",
    "(probe (create$))",
    "(probe [an-instance] nil TRUE FALSE 0.0 -0.0 1e300)",
    "(probe (assert (thing (n 1))))",
    "(probe (create$ (create$ x y) z))",
]
RETURNS = [None, 3, 2.5, "text", clips.Symbol("sym"), [1, clips.Symbol("b"), "c"], (), True]


def _record(call: str, returned) -> tuple[list, object]:
    env = clips.Environment()
    env.build("(deftemplate thing (slot n))")
    seen: list = []

    def probe(*args):
        seen.append(args)
        return returned

    env.define_function(probe, name="probe")
    result = env.eval(call)
    args = [(type(a).__name__, str(a) if type(a).__name__ == "TemplateFact" else a)
            for a in seen[0]]
    return args, (type(result).__name__, result if not isinstance(result, tuple) else
                  tuple(result))


@pytest.mark.parametrize("returned", RETURNS)
@pytest.mark.parametrize("call", CALLS)
def test_the_lean_function_passes_and_returns_what_clipspys_does(call: str, returned) -> None:
    clips_calls.install()
    lean = _record(call, returned)
    clips_calls.uninstall()
    try:
        reference = _record(call, returned)
    finally:
        clips_calls.install()
    assert lean == reference


def test_a_raising_function_reports_like_clipspys() -> None:
    def failing() -> str:
        env = clips.Environment()

        def boom(*_args):
            raise ValueError("no")

        env.define_function(boom, name="boom")
        try:
            env.eval("(boom 1)")
        except clips.CLIPSError as exc:
            text = str(exc)  # the traceback's file and line differ, nothing else
            return text[:text.index("Traceback")] + text[text.rindex("ValueError"):]
        return "no error"

    clips_calls.install()
    lean = failing()
    clips_calls.uninstall()
    try:
        reference = failing()
    finally:
        clips_calls.install()
    assert lean == reference
    assert "[PYCODEFUN1] ValueError('no')" in lean


def test_the_gateway_installs_it() -> None:
    Gateway()
    assert clips_calls._installed
