"""The one owner of the `clips.Environment`: loading, Python functions, fact changes, runs.

Everything that touches CLIPS goes through `Gateway`:

- `load(paths)` loads `.clp` files in the given order. Before CLIPS sees a file,
  `agent.kb.clp_source` reads it: an unbalanced construct (at the line it starts),
  a call of a forbidden function (`system`, `open`, `save`, `eval`, ...) or a rule,
  template or function already defined by an earlier file (both places named)
  refuses it. A syntax error or a call of an unknown function raises
  `RulesError("file:line: message")` (captured from CLIPS' own error output by a
  router that also forwards to `logging`).
- The Python functions rules may call are declared in ONE list,
  `PYTHON_FUNCTIONS`; every name is registered before any rule file loads, so a
  rule calling anything else fails at load time. Handlers are supplied by name.
- `run(limit)` runs at most `limit` rule firings and returns the number fired;
  afterwards it checks the CLIPS error state and any exception a callback
  raised (callbacks catch, halt the engine after the current rule, and the
  gateway re-raises when the run returns: an `Exception` as `RulesError`, a
  `BaseException` such as Ctrl-C as itself). A rule whose actions fail (`(/ ?k 0)`)
  raises `RuleRuntimeError` naming the rule and its `file:line`. The engine runs
  inside `domains.interrupts.deferred()`, so a signal is never lost in C code; the
  Python functions run inside `allowed()`, so Ctrl-C still reaches the planner.
- `assert_fact(template, **slots)` / `retract(fact)` / `modify(...)` are the
  fast path: cached templates, `clips.Symbol` conversion, no `assert_string`.
"""

from __future__ import annotations

import logging
import re
import time
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import clips

from agent.kb import clips_assert, clips_calls, clips_release
from agent.kb.clp_source import ConstructIndex, quote, read_clp
from domains import interrupts
from domains.errors import RulesError
from domains.files import MAX_BYTES, read_capped

log = logging.getLogger("agent.clips")
clips_release.install()  # clipspy 1.0.6 never releases a fact Python held
clips_calls.install()  # a leaner python-function: same values, a third less time

# name in CLIPS -> what it does. The only functions rules may call from Python.
PYTHON_FUNCTIONS: dict[str, str] = {
    "next-id": "a fresh integer id (plan actions, skill requests, goals, mismatches)",
    "plan-goal": "expand goal ?id with the planner; returns (EXPANDED|FAILED|REJECTED message)",
    "log-info": "log a message from the rules (logger agent.rules)",
    "now": "seconds since the gateway was created (float)",
    "trace-event": "record a lifecycle change (goal, plan-action, task) for the trace",
    "suffix-check": "simulate plan ?p's remaining actions with edits from the beliefs over the "
                    "domain-* facts; \"\" if valid, else why not (agent/kb/suffix.py)",
}

# name -> what it reads: CLIPS deffunctions the Python side defines itself (each from the
# module that reads its answer, on first use, once the templates are loaded; `Gateway.query`).
# Reserved like PYTHON_FUNCTIONS, so no rule file may define them.
QUERY_FUNCTIONS: dict[str, str] = {
    "kb-belief-rows": "agent/kb/snapshot.py: the facts planning_world reads, as one string",
}

# CLIPS functions whose effect outlives a `(reset)`: settings, counters, breakpoints and
# constructs. An environment whose rule files call none of them is, after `(reset)`, as
# good as a new one with the same files loaded, so `Gateway.release` keeps it for the
# next `Gateway.with_files` of the same files (same paths, same bytes). A file calling
# any of these (eval, build and funcall are refused anyway) gets a new environment.
POOL_UNSAFE_CALLS: frozenset[str] = frozenset({
    "set-strategy", "set-salience-evaluation", "set-fact-duplication", "set-reset-globals",
    "set-sequence-operator-recognition", "set-dynamic-constraint-checking",
    "set-static-constraint-checking", "set-auto-float-dividend", "set-incremental-reset",
    "set-class-defaults-mode", "set-current-module", "set-break", "remove-break",
    "set-locale", "setgen", "gensym", "gensym*", "seed", "random", "watch", "unwatch",
    "undefrule", "undeftemplate", "undeffunction", "undefglobal", "undefgeneric",
    "undefmethod", "undefclass", "undefinstances", "undeffacts", "undefmessage-handler",
    "undefmodule", "clear", "reset", "halt", "conserve-mem", "release-mem", "profile",
    "profile-reset", "set-profile-percent-threshold", "set-error-action",
})
POOL_KEPT = 16  # released environments kept per process (a sweep cycles through strategies)
_POOL: list[Gateway] = []

_ERROR_RE = re.compile(r"\[(?P<code>[A-Z]+\d*)\]\s+(?P<file>.+?), Line (?P<line>\d+): (?P<msg>.*)")
_CAPTURED = ("stdout", "stderr", "stdwrn")
_WATCH_PREFIXES = ("==> f-", "<== f-", "FIRE ")
_HALTED_RE = re.compile(r"Execution halted during the actions of (?P<kind>defrule|deffunction) "
                        r"'?(?P<name>[^'\s]+)'?")


class RuleRuntimeError(RulesError):
    """A rule's actions failed while the engine ran (CLIPS printed an error and went on).

    `rule` is the rule's name, `where` its `file:line` (empty if unknown), `detail` what
    CLIPS said.
    """

    def __init__(self, rule: str, where: str, detail: str) -> None:
        self.rule, self.where, self.detail = rule, where, detail
        at = f" ({where})" if where else ""
        super().__init__(f"rule {rule}{at} failed: {detail}")


@dataclass(frozen=True)
class LoadProblem:
    """One error CLIPS reported while loading a file."""

    file: str
    line: int | None
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line is not None else self.file
        return f"{where}: {self.message}"


class _CaptureRouter(clips.Router):
    """Forwards CLIPS output to `logging` line by line and keeps recent error lines."""

    def __init__(self) -> None:
        super().__init__("youbot-agent-router", 40)
        self._partial: dict[str, str] = {}
        self.errors: list[str] = []
        self.loading = False  # load errors are raised as RulesError: log them at debug
        self.watcher: Callable[[str], None] | None = None  # gets `(watch ...)` lines
        self.failure: BaseException | None = None  # what the watcher raised, if anything

    def query(self, name: str) -> bool:
        return name in _CAPTURED

    def write(self, name: str, message: str) -> None:
        text = self._partial.get(name, "") + message
        *lines, rest = text.split("\n")
        self._partial[name] = rest
        for line in lines:
            if not line.strip():
                continue
            if name == "stderr":
                self.errors.append(line[:2000])
                (log.debug if self.loading else log.error)(line)
            elif name == "stdwrn":
                log.warning(line)
            elif self.watcher is not None and line.startswith(_WATCH_PREFIXES):
                try:
                    self.watcher(line)
                except BaseException as exc:  # clipspy would print it and go on
                    if self.failure is None:
                        self.failure = exc
            else:
                log.info(line)

    def flush(self) -> None:
        for name, rest in list(self._partial.items()):
            if rest.strip():
                self.write(name, "\n")

    def take_errors(self) -> list[str]:
        self.flush()
        out, self.errors = self.errors, []
        return out


class _String(str):
    """Marks a value for a STRING slot (plain `str` values become symbols)."""


ClipsString = _String  # the type of `clips_string()`'s values (agent.kb.fact_batch)


_Symbol = clips.Symbol
_PASS = frozenset((clips.Symbol, int, float))


def _to_clips(value: Any) -> Any:
    """A Python value for a CLIPS slot: str -> SYMBOL, None -> nil, bool -> TRUE/FALSE."""
    kind = type(value)
    if kind is str:
        return _Symbol(value)
    if kind in _PASS:
        return value
    if kind is list or kind is tuple:
        return [_Symbol(v) if type(v) is str else _to_clips(v) for v in value]
    if kind is _String:
        return str(value)
    if value is None:
        return _Symbol("nil")
    if kind is bool:
        return _Symbol("TRUE" if value else "FALSE")
    if isinstance(value, str):
        return _Symbol(value)
    raise TypeError(f"cannot pass {value!r} to CLIPS")


class Gateway:
    """A CLIPS environment with the project's loading, callback and error rules."""

    def __init__(self, handlers: Mapping[str, Callable[..., Any]] | None = None) -> None:
        handlers = dict(handlers or {})
        unknown = sorted(set(handlers) - set(PYTHON_FUNCTIONS))
        if unknown:
            raise RulesError(f"handlers for undeclared functions {unknown}; "
                             f"declared: {sorted(PYTHON_FUNCTIONS)}")
        self.env = clips.Environment()
        self._router = _CaptureRouter()
        self.env.add_router(self._router)
        self._callback_error: tuple[str, BaseException] | None = None
        self._templates: dict[str, clips.Template] = {}
        self._next_id = 0
        self._t0 = time.monotonic()
        self.loaded: list[Path] = []
        self._sources: list[tuple[str, bytes, bool]] = []  # (path, bytes, pool-safe) loaded
        self._poolable = True  # False once anything could have left the environment unlike new
        self.constructs = ConstructIndex()
        self._queries: dict[str, clips.Function] = {}
        for name in PYTHON_FUNCTIONS:
            self.constructs.add_reserved("deffunction", name, "agent/kb/gateway.py "
                                         "(a Python function)")
        for name in QUERY_FUNCTIONS:
            self.constructs.add_reserved("deffunction", name, "agent/kb/gateway.py "
                                         "(a query the Python side defines)")
        self._handlers = self._with_defaults(handlers)
        for name in PYTHON_FUNCTIONS:
            self.env.define_function(self._wrap(name), name=name)

    def _with_defaults(self, handlers: Mapping[str, Callable[..., Any]]
                       ) -> dict[str, Callable[..., Any]]:
        defaults: dict[str, Callable[..., Any]] = {
            "next-id": self.next_id,
            "log-info": lambda *parts: logging.getLogger("agent.rules").info(
                "".join(str(p) for p in parts)),
            "now": lambda: time.monotonic() - self._t0,
            "trace-event": lambda *_event: None,
        }
        return {**defaults, **handlers}

    # ---- reuse ----
    @classmethod
    def with_files(cls, paths: Iterable[str | Path],
                   handlers: Mapping[str, Callable[..., Any]] | None = None) -> Gateway:
        """A gateway with `paths` loaded (in order) and reset, as `Gateway(handlers)` then
        `load(paths)` then `reset()` would give: a released one (`release`) whose files
        were the same paths with the same bytes, else a new one. Loading the rules again
        for every episode cost a sweep worker ~12 ms per episode."""
        paths = [Path(p) for p in paths]
        handlers = dict(handlers or {})
        key = _files_key(paths)
        for k, pooled in enumerate(_POOL):
            if key is not None and pooled._pool_key() == key:
                gw = _POOL.pop(k)
                gw._adopt(handlers)
                return gw
        gw = cls(handlers)
        gw.load(paths)
        gw.reset()
        return gw

    def _pool_key(self) -> tuple[tuple[str, bytes], ...]:
        return tuple((path, raw) for path, raw, _safe in self._sources)

    def _adopt(self, handlers: Mapping[str, Callable[..., Any]]) -> None:
        """Start over as a new gateway would after load and reset (facts were reset by
        `release`): new handlers, ids from 1, the clock from 0."""
        unknown = sorted(set(handlers) - set(PYTHON_FUNCTIONS))
        if unknown:
            raise RulesError(f"handlers for undeclared functions {unknown}; "
                             f"declared: {sorted(PYTHON_FUNCTIONS)}")
        self._handlers = self._with_defaults(handlers)
        self._callback_error = None
        self._next_id = 0
        self._t0 = time.monotonic()

    def release(self) -> None:
        """Done with this gateway: reset, it serves the next `with_files` of the same files,
        if nothing can have made its environment differ from a new one (its files call no
        `POOL_UNSAFE_CALLS`, nothing failed or was watched, nothing loaded since). Its
        handlers are dropped either way; it must not be used after this."""
        self._handlers = self._with_defaults({})
        if not (self._poolable and self._sources and all(s for _p, _r, s in self._sources)):
            return
        self._poolable = False  # until the reset below succeeds
        try:
            self.reset()
        except BaseException:
            return
        if self.env.error_state is not None or self._router.take_errors():
            return
        self._poolable = True
        if any(gw is self for gw in _POOL):
            return
        if len(_POOL) >= POOL_KEPT:
            _POOL.pop(0)
        _POOL.append(self)

    # ---- callbacks ----
    def _wrap(self, name: str) -> Callable[..., Any]:
        def call(*args: Any) -> Any:
            handler = self._handlers.get(name)
            try:
                with interrupts.allowed():
                    if handler is None:
                        raise RulesError(f"no Python handler installed for ({name})")
                    result = handler(*args)
                    return _to_clips(result) if result is not None else clips.Symbol("nil")
            except BaseException as exc:  # Ctrl-C included: clipspy would swallow it
                if self._callback_error is None:
                    self._callback_error = (name, exc)
                self.env.eval("(halt)")  # no further rule fires; run() then raises
                return clips.Symbol("FALSE")

        call.__name__ = name.replace("-", "_")
        return call

    def set_handler(self, name: str, handler: Callable[..., Any]) -> None:
        """Install the Python side of a declared function (e.g. `plan-goal`)."""
        if name not in PYTHON_FUNCTIONS:
            raise RulesError(f"({name}) is not a declared function; declared: "
                             f"{sorted(PYTHON_FUNCTIONS)}")
        self._handlers[name] = handler

    def next_id(self) -> int:
        """A fresh integer id, shared by rules and Python."""
        self._next_id += 1
        return self._next_id

    @property
    def id_counter(self) -> int:
        """The last id handed out (saved with snapshots)."""
        return self._next_id

    @id_counter.setter
    def id_counter(self, value: int) -> None:
        self._next_id = int(value)

    # ---- loading ----
    def load(self, paths: Iterable[str | Path]) -> None:
        """Load `.clp` files in order; raise `RulesError` naming file and line on failure.

        Each file is read first (`agent.kb.clp_source`): unbalanced, forbidden calls or a
        construct defined twice refuse it before CLIPS runs any of it."""
        for path in paths:
            path = Path(path)
            if not path.is_file():
                raise RulesError(f"{path}: rule file not found")
            source = read_clp(path)
            refused = source.problems + source.forbidden() + self.constructs.clashes(source)
            if refused:
                raise RulesError("; ".join(refused))
            self._poolable = False  # until this file has loaded without a problem
            self._router.take_errors()
            self._router.loading = True
            try:
                with interrupts.deferred():
                    self.env.load(str(path))
            except clips.CLIPSError as exc:
                problems = parse_load_errors(self._router.take_errors(), str(path))
                text = "; ".join(str(p) for p in problems) or f"{path}: {exc}"
                raise RulesError(text) from None
            finally:
                self._router.loading = False
            leftover = parse_load_errors(self._router.take_errors(), str(path))
            if leftover:
                raise RulesError("; ".join(str(p) for p in leftover))
            self.constructs.add(source)
            self.loaded.append(path)
            self._sources.append((str(path), source.raw, not any(
                name.lower() in POOL_UNSAFE_CALLS for name, _line in source.calls)))
            self._poolable = True
        self._templates.clear()

    def watch(self, listener: Callable[[str], None]) -> None:
        """Send every fact change and rule firing to `listener`, one CLIPS watch line each
        (`==> f-12 (fact)`, `<== f-12 (fact)`, `FIRE 3 rule: f-1,f-2`), for the trace."""
        self._poolable = False  # watching stays on in the environment
        self._router.watcher = listener
        self.env.eval("(watch facts)")
        self.env.eval("(watch rules)")

    def reset(self) -> None:
        """`(reset)`: remove all facts (rules and templates stay)."""
        try:
            with interrupts.deferred():
                self.env.reset()
            self._check("reset")
        except BaseException:
            self._poolable = False
            raise

    # ---- facts ----
    def template(self, name: str) -> clips.Template:
        """A cached template; `RulesError` if no loaded file defines it."""
        tpl = self._templates.get(name)
        if tpl is None:
            try:
                tpl = self.env.find_template(name)
            except LookupError:
                raise RulesError(f"unknown template {name!r}") from None
            self._templates[name] = tpl
        return tpl

    def assert_fact(self, template: str, **slots: Any) -> clips.TemplateFact:
        """Assert a fact; str values become symbols (pass `clips_string()` for STRING slots).
        Through `clips_assert.assert_fact`: clipspy's `Template.assert_fact` step for
        step, the values converted once (`assert_fact_plain` is the reference)."""
        try:
            return clips_assert.assert_fact(self.env, self.template(template), slots, _to_clips)
        except (TypeError, ValueError, clips.CLIPSError) as exc:
            self._poolable = False
            conv = {k.replace("_", "-"): _to_clips(v) for k, v in slots.items()}
            raise RulesError(f"cannot assert ({template} {conv}): {exc}") from None

    def assert_fact_plain(self, template: str, **slots: Any) -> clips.TemplateFact:
        """`assert_fact` through clipspy's `Template.assert_fact` (the tests' reference)."""
        conv = {k.replace("_", "-"): _to_clips(v) for k, v in slots.items()}
        try:
            return self.template(template).assert_fact(**conv)
        except (TypeError, ValueError, clips.CLIPSError) as exc:
            self._poolable = False
            raise RulesError(f"cannot assert ({template} {conv}): {exc}") from None

    def load_fact_text(self, text: str) -> bool:
        """Assert the facts of `text` (`LoadFactsFromString`, in order) with the Python
        routers switched off: CLIPS asks every router about every character it reads
        (400 facts: ~50 ms with them, ~1 ms without). False, nothing asserted, when the
        gateway is watched (the watch lines go through the router). The caller makes
        sure the text reads without errors (agent.kb.fact_batch)."""
        if self._router.watcher is not None:
            return False
        routers = list(clips.common.environment_data(self.env._env, "routers").values())
        try:
            with interrupts.deferred():
                for router in routers:
                    router.deactivate()
                try:
                    self.env.load_facts(text)
                finally:
                    for router in routers:
                        router.activate()
        except (clips.CLIPSError, RuntimeError) as exc:
            self._poolable = False
            raise RulesError(f"cannot assert facts at once: {exc}") from None
        return True

    def modify(self, fact: clips.TemplateFact, **slots: Any) -> None:
        """Modify slots of a template fact."""
        conv = {k.replace("_", "-"): _to_clips(v) for k, v in slots.items()}
        fact.modify_slots(**conv)

    @staticmethod
    def retract(fact: clips.TemplateFact) -> None:
        """Retract a fact."""
        fact.retract()

    def facts(self, template: str | None = None) -> Iterator[clips.TemplateFact]:
        """All facts, or those of one template, in fact-index order."""
        if template is None:
            yield from self.env.facts()
            return
        yield from self.template(template).facts()

    def find(self, template: str, **slots: Any) -> list[clips.TemplateFact]:
        """Facts of `template` whose slots equal the given values."""
        want = {k.replace("_", "-"): _to_clips(v) for k, v in slots.items()}
        want = {k: tuple(v) if isinstance(v, list) else v for k, v in want.items()}
        return [f for f in self.facts(template) if all(f[k] == v for k, v in want.items())]

    def query(self, name: str, source: str) -> Any:
        """Call the query deffunction `name` (declared in `QUERY_FUNCTIONS`) without
        arguments and return its value; `source` is its `(deffunction ...)` text, built
        the first time. One call crosses into CLIPS once, however many facts it reads
        (a slot read through clipspy costs a crossing and a Python object each)."""
        function = self._queries.get(name)
        if function is None:
            if name not in QUERY_FUNCTIONS:
                raise RulesError(f"({name}) is not a declared query; declared: "
                                 f"{sorted(QUERY_FUNCTIONS)}")
            self._router.take_errors()
            try:
                self.env.build(source)
            except clips.CLIPSError as exc:
                detail = " ".join(e.strip() for e in self._router.take_errors()) or str(exc)
                raise RulesError(f"cannot define query {name}: {detail}") from None
            function = self._queries[name] = self.env.find_function(name)
        try:
            return function()
        except clips.CLIPSError as exc:
            self._poolable = False
            raise RulesError(f"query {name} failed: {exc}") from None

    # ---- running ----
    def run(self, limit: int | None = None) -> int:
        """Fire at most `limit` rules (None: to quiescence); return the number fired."""
        try:
            try:
                with interrupts.deferred():
                    fired = self.env.run(limit) if limit is not None else self.env.run()
            finally:
                self._check("run")
        except BaseException:
            self._poolable = False
            raise
        return fired

    def _check(self, what: str) -> None:
        pending, self._callback_error = self._callback_error, None
        watcher_failure, self._router.failure = self._router.failure, None
        state = self.env.error_state
        errors = self._router.take_errors()
        if state is not None:
            self.env.clear_error_state()
        for failure in (pending[1] if pending else None, watcher_failure):
            if failure is not None and not isinstance(failure, Exception):
                raise failure  # Ctrl-C, SIGTERM (domains.interrupts), SystemExit
        if pending is not None:
            name, exc = pending
            raise RulesError(f"({name}) raised {type(exc).__name__}: {exc}") from exc
        if watcher_failure is not None:
            raise RulesError(f"the trace listener raised {type(watcher_failure).__name__}: "
                             f"{watcher_failure}") from watcher_failure
        halted = next((m for m in map(_HALTED_RE.search, errors) if m), None)
        if halted is not None:
            rule = halted["name"]
            construct = self.constructs.rule(rule) if halted["kind"] == "defrule" else None
            detail = " ".join(e.strip() for e in errors if not _HALTED_RE.search(e))
            raise RuleRuntimeError(rule, construct.where if construct else "",
                                   quote(detail or halted.group(0), 200)[1:-1])
        if state is not None:
            detail = "; ".join(errors) if errors else str(state)
            raise RulesError(f"CLIPS error during {what}: {detail}")


def clips_string(text: str) -> _String:
    """Wrap `text` so `Gateway.assert_fact` stores it as a CLIPS string, not a symbol."""
    return _String(text)


def parse_load_errors(lines: list[str], default_file: str) -> list[LoadProblem]:
    """Turn CLIPS error output into `file:line: message` problems."""
    problems = []
    for line in lines:
        match = _ERROR_RE.search(line)
        if match:
            problems.append(LoadProblem(match["file"], int(match["line"]),
                                        match["msg"].strip()))
    if not problems and lines:
        text = " ".join(line.strip() for line in lines if line.strip() != "ERROR:")
        problems.append(LoadProblem(default_file, None, text))
    return problems


def _files_key(paths: list[Path]) -> tuple[tuple[str, bytes], ...] | None:
    """(path, bytes) of each rule file, as `Gateway.load` records them; None if one cannot
    be read (a new gateway's load then reports it)."""
    try:
        return tuple((str(p), read_capped(p, MAX_BYTES)) for p in paths)
    except OSError:
        return None
