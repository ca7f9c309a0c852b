"""A leaner `python-function` for clipspy: the same Python values, a third less time a call.

Every call from the rules into Python (`trace-event` ~230-510 times an episode,
`next-id`, `plan-goal`, ...) goes through clipspy 1.0.6's `python_function` extern:
it converts each argument with `clips.values.python_value`, a lookup of the CLIPS
type enum and a lambda per value. `install()` (idempotent, done by `agent.kb.gateway`
on import) puts in its place a function doing the same steps with the common types
(symbol, integer, float, string, multifield) converted inline and every other type by
clipspy's own `python_value`; the handler lookup, the return value conversion and the
error report are clipspy's, unchanged. A call with six arguments: ~30 -> ~20 us.
`uninstall()` gives clipspy's function back (the tests' reference).
"""

from __future__ import annotations

import traceback
from typing import Any

import clips.functions as clips_functions
import clips.values as clips_values
from clips._clips import ffi, lib
from clips.common import CLIPSType, environment_data

_Symbol = clips_values.Symbol
_string = ffi.string
_SYMBOL = int(CLIPSType.SYMBOL)
_INTEGER = int(CLIPSType.INTEGER)
_FLOAT = int(CLIPSType.FLOAT)
_STRING = int(CLIPSType.STRING)
_MULTIFIELD = int(CLIPSType.MULTIFIELD)
_ANY_TYPE = clips_values.ANY_TYPE_BITS
_installed: list[bool] = []


def python_value(env: Any, value: Any) -> Any:
    """`clips.values.python_value(env, value)` with the common types inline."""
    kind = value.header.type
    if kind == _SYMBOL:
        return _Symbol(_string(value.lexemeValue.contents).decode())
    if kind == _INTEGER:
        return int(value.integerValue.contents)
    if kind == _STRING:
        return _string(value.lexemeValue.contents).decode()
    if kind == _FLOAT:
        return float(value.floatValue.contents)
    if kind == _MULTIFIELD:
        multifield = value.multifieldValue
        return tuple(python_value(env, multifield.contents + i)
                     for i in range(multifield.length))
    return clips_values.python_value(env, value)


def python_function(env: Any, context: Any, output: Any) -> None:
    """clipspy's `python_function` (clips/functions.py), step for step."""
    value = ffi.new("UDFValue *")
    if lib.UDFFirstArgument(context, lib.SYMBOL_BIT, value):
        funcname = python_value(env, value)
    else:
        lib.UDFThrowError(context)
        return
    arguments = []
    while lib.UDFHasNextArgument(context):
        if lib.UDFNextArgument(context, _ANY_TYPE, value):
            arguments.append(python_value(env, value))
        else:
            lib.UDFThrowError(context)
            return
    try:
        ret = environment_data(env, "user_functions").functions[funcname](*arguments)
    except Exception as error:
        message = "[PYCODEFUN1] %r" % error  # noqa: UP031 -- clipspy's text
        string = "\n".join((message, traceback.format_exc()))
        lib.WriteString(env, b"stderr", string.encode())
        clips_values.clips_udf_value(env, message, value)
        lib.SetErrorValue(env, value.header)
        lib.UDFThrowError(context)
    else:
        clips_values.clips_udf_value(env, ret, output)


def install() -> None:
    """Route CLIPS's `python-function` calls to `python_function` here."""
    if not _installed:
        ffi.def_extern(name="python_function")(python_function)
        _installed.append(True)


def uninstall() -> None:
    """Give clipspy's own `python_function` back (tests compare the two)."""
    if _installed:
        ffi.def_extern(name="python_function")(clips_functions.python_function)
        _installed.clear()
