"""SIGINT and SIGTERM as one exception, `Interrupted`, raised where Python can clean up.

`install()` (called once by the CLI) makes both signals raise `Interrupted(signum)`,
a `KeyboardInterrupt`, so code that already handles Ctrl-C handles SIGTERM too and
the CLI exits 128 + signum (130, 143).

C code that calls back into Python (CLIPS rules calling Python functions, the CLIPS
output router) swallows an exception raised in the wrong place: clipspy's glue and
CFFI print it and go on. So the CLIPS gateway runs the engine inside `deferred()`:
a signal that arrives there is only recorded, and raised as soon as control is back
in plain Python (the end of `deferred()`), or earlier inside `allowed()` (the
gateway's wrapper around a Python function the rules call, e.g. planning, so Ctrl-C
reaches a planner that is waiting for its child process). `shielded()` records
signals without ever raising them (writing the summary of an interrupted run).

Python itself drops an exception raised in some places (a weakref callback, a
`__del__`, an import lock callback: "Exception ignored in ..."), so an episode runs
entirely inside `deferred()` and its loop calls `raise_pending()` once per tick, a
safe point; signals raise asynchronously only inside `allowed()` (waiting for the
planner). Every signal is also recorded until `consume()`, so one whose exception
was lost is raised at the next safe point.
`install(hold=True)` (the console script's first line, `agent.cli.entry`) starts
with signals held: recorded only, raised nowhere until the CLI opens the command with
`unshielded()`; after the command, they are held again, so a signal during start-up
(imports, argument parsing) is honoured once the command can record it, and one
after the command (printing, interpreter shutdown) changes nothing.
A fork (subprocess, multiprocessing) never raises: inside the fork hooks an
exception is dropped by Python ("Exception ignored in ...") and can leave the
`logging` lock held, so a signal there is recorded and raised at the next safe point.
Without `install()` the contexts do nothing special: default Python signal handling.
"""

from __future__ import annotations

import os
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

SIGNALS: tuple[int, ...] = (signal.SIGINT, signal.SIGTERM)


class Interrupted(KeyboardInterrupt):
    """The process received SIGINT or SIGTERM; `exit_code` is 128 + the signal number."""

    def __init__(self, signum: int = signal.SIGINT) -> None:
        self.signum = int(signum)
        super().__init__(f"interrupted by {signal.Signals(self.signum).name}")

    @property
    def exit_code(self) -> int:
        """The shell's convention: 130 for SIGINT, 143 for SIGTERM."""
        return 128 + self.signum


class _State(threading.local):
    def __init__(self) -> None:
        self.deferred = False
        self.shielded = False
        self.forking = False


_state = _State()
_pending: list[int] = []  # signals received and not consumed yet
_fork_hooks = False


def _handler(signum: int, _frame: FrameType | None) -> None:
    _pending.append(signum)
    if _state.deferred or _state.shielded or _state.forking or \
            threading.current_thread() is not threading.main_thread():
        return
    raise Interrupted(signum)


def _fork_before() -> None:
    _state.forking = True


def _fork_after_parent() -> None:
    _state.forking = False


def _fork_after_child() -> None:
    _state.forking = False
    _pending.clear()  # the parent's signals are not the child's


def install(hold: bool = False) -> None:
    """Make SIGINT and SIGTERM raise `Interrupted` (main thread only; idempotent).

    `hold`: start shielded (signals only recorded) until `unshielded()`; the console
    script does this before importing anything else."""
    global _fork_hooks
    if threading.current_thread() is not threading.main_thread():
        return
    if hold:
        _state.shielded = True
    for signum in SIGNALS:
        signal.signal(signum, _handler)
    if not _fork_hooks:
        import logging  # noqa: F401  (its fork hooks first: ours then run around them)

        # `before` hooks run in reverse order of registration, `after` hooks in order,
        # so the flag is set before logging takes its lock and cleared after it lets go.
        os.register_at_fork(before=_fork_before, after_in_parent=_fork_after_parent,
                            after_in_child=_fork_after_child)
        _fork_hooks = True


def settle() -> None:
    """The command has returned and its outcome stands: from here on SIGINT and SIGTERM
    are ignored (main thread only). SIG_IGN is what Python's shutdown leaves in place; a
    Python handler it replaces by the default action, so a signal while the interpreter
    shuts down would end the process by the signal instead of with the command's code."""
    if threading.current_thread() is not threading.main_thread():
        return
    for signum in SIGNALS:
        signal.signal(signum, signal.SIG_IGN)


def pending() -> int | None:
    """The first signal recorded but not raised yet, or None."""
    return _pending[0] if _pending else None


def raise_pending() -> None:
    """A safe point: raise `Interrupted` for a recorded signal (and forget it), unless
    shielded. Loops that run inside `deferred()` call this once per iteration."""
    if _pending and not _state.shielded:
        signum = _pending[0]
        _pending.clear()
        raise Interrupted(signum)


def consume() -> None:
    """The interrupt was handled: forget the recorded signals."""
    _pending.clear()


@contextmanager
def deferred() -> Iterator[None]:
    """Record signals instead of raising them; raise the first one on leaving."""
    before = _state.deferred
    _state.deferred = True
    try:
        yield
    finally:
        _state.deferred = before
        raise_pending()


@contextmanager
def allowed() -> Iterator[None]:
    """Inside `deferred()`: let signals raise again (a recorded one raises at once)."""
    before = _state.deferred
    _state.deferred = False
    try:
        raise_pending()
        yield
    finally:
        _state.deferred = before


@contextmanager
def unshielded() -> Iterator[None]:
    """Undo an enclosing `shielded()` (or `install(hold=True)`) inside: the CLI runs
    the chosen command in here; a recorded signal raises at once."""
    before = _state.shielded
    _state.shielded = False
    try:
        raise_pending()
        yield
    finally:
        _state.shielded = before


@contextmanager
def shielded() -> Iterator[None]:
    """Record signals and never raise them here (finishing an interrupted run)."""
    before = _state.shielded
    _state.shielded = True
    try:
        yield
    finally:
        _state.shielded = before
