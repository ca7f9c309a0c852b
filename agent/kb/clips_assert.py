"""`Gateway.assert_fact`'s crossing into CLIPS: clipspy's `Template.assert_fact` in fewer steps.

clipspy 1.0.6 asserts a fact by a fact builder: `FBSetDeftemplate`, one `FBPutSlot`
per slot with a freshly allocated `CLIPSValue` from `clips.values.clips_value`, then
`FBAssert`, and wraps the fact. The gateway first turned every `str` into a
`clips.Symbol` (`_to_clips`), which clipspy then encoded. `assert_fact` here makes
the same calls in the same order with the same CLIPS values, converting str, symbols,
int, float, None and bool once, straight into one reused `CLIPSValue` (`FBPutSlot`
copies it); any other value (a `clips_string`, a list) is converted as before,
`to_clips` then clipspy's `clips_value`. It raises clipspy's errors for a bad slot
or fact.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import clips
import clips.values as clips_values
from clips._clips import ffi, lib
from clips.common import PUT_SLOT_ERROR, CLIPSError, PutSlotError, environment_builder

_Symbol = clips.Symbol
_NO_ERROR = PutSlotError.PSE_NO_ERROR
_SLOT_NAMES: dict[str, bytes] = {}  # keyword (from_, object_type) -> slot name bytes


def _slot_name(key: str) -> bytes:
    name = _SLOT_NAMES.get(key)
    if name is None:
        name = _SLOT_NAMES[key] = key.replace("_", "-").encode()
    return name


def _value(env: Any, value: Any, to_clips: Callable[[Any], Any]) -> Any:
    """The CLIPS value (a TypeHeader pointer) clipspy makes of `to_clips(value)`."""
    kind = type(value)
    if kind is str or kind is _Symbol:
        return lib.CreateSymbol(env, value.encode())
    if kind is int:
        return lib.CreateInteger(env, value)
    if kind is float:
        return lib.CreateFloat(env, value)
    if value is None:
        return lib.CreateSymbol(env, b"nil")
    if kind is bool:
        return lib.CreateSymbol(env, b"TRUE" if value else b"FALSE")
    return clips_values.clips_value(env, to_clips(value)).value


def assert_fact(environment: clips.Environment, template: clips.Template,
                slots: Mapping[str, Any], to_clips: Callable[[Any], Any]) -> clips.TemplateFact:
    """Assert `template` with `slots` (keyword names; `_` for `-`) as clipspy's
    `template.assert_fact(**{name: to_clips(value)})` would (the gateway's
    `assert_fact_plain`); raises what clipspy raises."""
    env = environment._env
    builder = environment_builder(env, "fact")
    ret = lib.FBSetDeftemplate(builder, template._name)
    if ret != lib.FBE_NO_ERROR:
        raise CLIPSError(env, code=ret)
    holder = ffi.new("CLIPSValue *")
    for key, value in slots.items():
        holder.value = _value(env, value, to_clips)
        ret = lib.FBPutSlot(builder, _slot_name(key), holder)
        if ret != _NO_ERROR:
            raise PUT_SLOT_ERROR[ret](key.replace("_", "-"))
    fact = lib.FBAssert(builder)
    if fact == ffi.NULL:
        raise CLIPSError(env, code=lib.FBError(env))
    return clips.TemplateFact(env, fact)
