"""Let CLIPS free the facts Python has held: clipspy 1.0.6's `Fact.__del__` never releases.

clipspy wraps every fact it hands to Python (an assert's result, each fact of an
iteration) in a `Fact` that retains it (`RetainFact`), and its `__del__` calls
`ReleaseFact(env, fact)`. CLIPS 6.4's `ReleaseFact` takes the fact alone: the call
raises TypeError, which `__del__` swallows, so no fact Python ever held is freed once
retracted. They pile up in the environment's garbage list, which CLIPS walks again
and again: a gateway reused for 50 scripted episodes ran its rules 1.6x slower
(tests/agent/test_kb_clips_release.py measures the memory, not the time).

`install()` (idempotent, done by `agent.kb.gateway` on import) makes `__del__` release
the fact. A wrapper may outlive its `Environment` object (clipspy destroys the CLIPS
environment in `Environment.__del__`), and releasing a fact of a destroyed
environment would write into freed memory; so each environment counts its live
wrappers, and one whose `Environment` object went away while wrappers lived is
destroyed when the last of them goes.
"""

from __future__ import annotations

from typing import Any

import clips.environment as clips_environment
import clips.facts as clips_facts
from clips._clips import ffi, lib
from clips.common import delete_environment_data

_wrappers: dict[int, int] = {}  # environment address -> live fact wrappers
_orphans: set[int] = set()  # environments whose Environment object is gone, wrappers alive
_installed: list[bool] = []


def _key(env: Any) -> int:
    return int(ffi.cast("uintptr_t", env))


def _fact_init(self: Any, env: Any, fact: Any) -> None:
    self._env = env
    self._fact = fact
    lib.RetainFact(fact)
    key = _key(env)
    _wrappers[key] = _wrappers.get(key, 0) + 1


def _fact_del(self: Any) -> None:
    try:
        key = _key(self._env)
        lib.ReleaseFact(self._fact)
        left = _wrappers.get(key, 1) - 1
        if left > 0:
            _wrappers[key] = left
            return
        _wrappers.pop(key, None)
        if key in _orphans:
            _orphans.discard(key)
            _destroy(self._env)
    except Exception:
        pass


def _destroy(env: Any) -> None:
    delete_environment_data(env)
    lib.DestroyEnvironment(env)


def _environment_del(self: Any) -> None:
    try:
        key = _key(self._env)
        if _wrappers.get(key, 0) > 0:
            _orphans.add(key)  # destroyed with its last fact wrapper
            return
        _destroy(self._env)
    except Exception:
        pass


def install() -> None:
    """Patch clipspy's `Fact` and `Environment` (once per process)."""
    if _installed:
        return
    clips_facts.Fact.__init__ = _fact_init  # type: ignore[method-assign]
    clips_facts.Fact.__del__ = _fact_del  # type: ignore[method-assign,attr-defined]
    clips_environment.Environment.__del__ = _environment_del  # type: ignore[method-assign]
    _installed.append(True)


def live_wrappers(env: Any) -> int:
    """How many fact wrappers of the CLIPS environment `env` (a cffi pointer) are alive."""
    return _wrappers.get(_key(env), 0)
