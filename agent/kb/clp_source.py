"""A static reading of a `.clp` file, before CLIPS sees it: constructs, calls, balance.

`scan_clp(text, path)` walks the text once (strings and `;` comments skipped) and
returns the top-level constructs with the line each starts on, every function call
(the symbol right after an opening parenthesis) with its line, and the problems a
reader can prove without running anything:

- an unbalanced construct, reported at the line where it starts;
- a `)` with nothing open, or a string that never ends;
- a call of a function that runs programs, touches files or builds code at run time
  (`FORBIDDEN_CALLS`: `system`, `open`, `save`, `batch`, `load`, `eval`, ...).

The gateway refuses a file with any of these before loading it, and uses the
construct index to name `file:line` of a rule that fails at run time and to reject
a rule, template or function defined twice (naming both places).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from domains.errors import RulesError
from domains.files import MAX_BYTES, read_capped

# Functions a rule file may not call: they run programs, write, read or remove files,
# load more code, or build and call code from strings (which would hide the others).
FORBIDDEN_CALLS: frozenset[str] = frozenset({
    "system", "open", "close", "remove", "rename", "chdir", "dribble-on", "dribble-off",
    "save", "bsave", "save-facts", "bsave-facts", "save-instances", "bsave-instances",
    "batch", "batch*", "load", "load*", "bload", "load-facts", "bload-facts",
    "load-instances", "bload-instances", "restore-instances", "exit",
    "eval", "build", "funcall", "fprintout", "format-file",
    "read", "readline", "read-number", "get-char",  # would wait for a terminal: a hang
})
# Construct kinds whose names must be unique across everything loaded into one
# environment (methods and message handlers overload by design).
UNIQUE_KINDS: frozenset[str] = frozenset({
    "defrule", "deftemplate", "deffunction", "defglobal", "deffacts", "defgeneric",
    "defclass", "definstances", "defmodule"})
QUOTE_MAX = 80


def quote(text: str, limit: int = QUOTE_MAX) -> str:
    """`text` in quotes, cut to `limit` characters (with an ellipsis when cut)."""
    text = text if len(text) <= limit else text[: limit - 3] + "..."
    return repr(text)


@dataclass(frozen=True)
class Construct:
    """One top-level construct: its kind (`defrule`), name, file and the line it starts on."""

    kind: str
    name: str
    path: str
    line: int

    @property
    def where(self) -> str:
        return f"{self.path}:{self.line}"


@dataclass
class ClpSource:
    """What `scan_clp` found in one file."""

    path: str
    constructs: list[Construct] = field(default_factory=list)
    calls: list[tuple[str, int]] = field(default_factory=list)  # (function, line)
    problems: list[str] = field(default_factory=list)  # "file:line: message"
    raw: bytes = b""  # the file's bytes as read (`read_clp`)

    def forbidden(self) -> list[str]:
        """`file:line: ...` for every forbidden call."""
        return [f"{self.path}:{line}: ({name} ...) is not allowed in a rule file (it runs "
                f"programs, touches files or builds code); refused before loading"
                for name, line in self.calls if name.lower() in FORBIDDEN_CALLS]


_DELIMS = frozenset("()\";&|<~ \t\r\n\f\v")


def _token(text: str, i: int) -> tuple[str, int]:
    """The symbol starting at `i` (may be empty) and the index after it."""
    j = i
    while j < len(text) and text[j] not in _DELIMS:
        j += 1
    return text[i:j], j


def scan_clp(text: str, path: str | Path) -> ClpSource:
    """Constructs, calls and structural problems of the `.clp` `text` read from `path`."""
    src = ClpSource(str(path))
    line = 1
    depth = 0
    i, n = 0, len(text)
    top: tuple[int, str] | None = None  # (line, kind) of the open top-level construct
    top_tokens: list[str] = []  # the first words of the open construct (kind, name, ...)
    while i < n:
        ch = text[i]
        if ch == "\n":
            line += 1
            i += 1
        elif ch == ";":
            while i < n and text[i] != "\n":
                i += 1
        elif ch == '"':
            start_line = line
            i += 1
            while i < n and text[i] != '"':
                if text[i] == "\\":
                    i += 1
                if i < n and text[i] == "\n":
                    line += 1
                i += 1
            if i >= n:
                src.problems.append(f"{src.path}:{start_line}: a string starts here and "
                                    f"never ends (missing '\"')")
                return src
            i += 1
        elif ch == "(":
            depth += 1
            i += 1
            # CLIPS takes the next word as the function whatever comes between: blanks,
            # line breaks, comments (`(\n system ...)` is a call of system).
            while i < n and (text[i].isspace() or text[i] == ";"):
                if text[i] == ";":
                    while i < n and text[i] != "\n":
                        i += 1
                    continue
                if text[i] == "\n":
                    line += 1
                i += 1
            word, i = _token(text, i)
            if depth == 1:
                top = (line, word)
                top_tokens = [word]
            elif word and not word.startswith(("?", "$")):
                src.calls.append((word, line))
        elif ch == ")":
            if depth == 0:
                src.problems.append(f"{src.path}:{line}: ')' closes nothing (an extra "
                                    f"parenthesis)")
                return src
            depth -= 1
            i += 1
            if depth == 0 and top is not None:
                _record(src, top, top_tokens)
                top = None
        elif ch.isspace():
            i += 1
        else:
            word, j = _token(text, i)
            i = j if j > i else i + 1
            if depth == 1 and top is not None and len(top_tokens) < 64:
                top_tokens.append(word)
    if depth > 0 and top is not None:
        head = " ".join(top_tokens[:2])
        src.problems.append(f"{src.path}:{top[0]}: unbalanced parentheses: the construct "
                            f"{quote('(' + head)} that starts here is never closed "
                            f"({depth} ')' missing)")
    return src


def _record(src: ClpSource, top: tuple[int, str], tokens: list[str]) -> None:
    line, kind = top
    kind = kind.lower()
    if kind == "defglobal":
        names = [t for k, t in enumerate(tokens) if t.startswith("?*")
                 and k + 1 < len(tokens) and tokens[k + 1] == "="]
        src.constructs += [Construct(kind, name, src.path, line) for name in names]
    elif kind.startswith("def") and len(tokens) > 1:
        src.constructs.append(Construct(kind, tokens[1], src.path, line))


_SCANNED: dict[tuple[str, bytes], ClpSource] = {}
SCANS_KEPT = 128  # scans kept per process, by path and content (every episode loads the same)


def read_clp(path: Path) -> ClpSource:
    """Scan the file at `path`; RulesError if it cannot be read as UTF-8 text. A file read
    before with the same content gives the same (shared, not to be changed) scan."""
    try:
        raw = read_capped(path, MAX_BYTES)
        key = (str(path), raw)
        if key in _SCANNED:
            return _SCANNED[key]
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise RulesError(f"{path}:{line}: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise RulesError(f"{path}: cannot read rule file ({exc.strerror})") from None
    source = scan_clp(text, path)
    source.raw = raw
    if len(_SCANNED) >= SCANS_KEPT:
        _SCANNED.pop(next(iter(_SCANNED)))
    _SCANNED[key] = source
    return source


class ConstructIndex:
    """Every construct loaded into one environment, by (kind, name): no name twice."""

    def __init__(self) -> None:
        self.by_key: dict[tuple[str, str], Construct] = {}

    def add_reserved(self, kind: str, name: str, where: str) -> None:
        """A name taken by something that is not in a file (a Python function)."""
        self.by_key[(kind, name)] = Construct(kind, name, where, 0)

    def clashes(self, src: ClpSource) -> list[str]:
        """`file:line: ...` for each construct of `src` already defined (both places)."""
        out = []
        seen: dict[tuple[str, str], Construct] = {}
        for c in src.constructs:
            if c.kind not in UNIQUE_KINDS:
                continue
            key = (c.kind, c.name)
            if key == ("defmodule", "MAIN"):
                continue
            before = self.by_key.get(key) or seen.get(key)
            if before is not None:
                there = before.where if before.line else before.path
                out.append(f"{c.where}: {c.kind} {c.name} is already defined at {there}; "
                           f"a second definition would silently replace the first")
            seen[key] = c
        return out

    def add(self, src: ClpSource) -> None:
        """Record the constructs of a file that loaded."""
        for c in src.constructs:
            self.by_key.setdefault((c.kind, c.name), c)

    def rule(self, name: str) -> Construct | None:
        """Where rule `name` is defined (None if unknown)."""
        return self.by_key.get(("defrule", name))
