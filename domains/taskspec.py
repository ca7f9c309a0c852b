"""Parser for RoboCup@Work referee-box task strings (BTT, BMT, BNT, PPT; 2014-2016 format).

A hand-written recursive-descent scanner over the grammar below (whitespace never
appears inside a string; leading and trailing whitespace is stripped, columns still
count from the first character given):

    spec      := TEST '<' body '>'                     TEST = BTT | BMT | BNT | PPT
    BTT body  := 'initialsituation' '(' entries ')' ';' 'goalsituation' '(' entries ')'
    entries   := entry ( ','? entry )*                 entry := '<' PLACE ',' objects '>'
    BMT body  := PLACE ',' PLACE ',' PLACE ',' objects ',' PLACE
                 (INITIAL, SOURCE, DEST, CONFIG(objects), FINAL)
    BNT body  := stop ( ','? stop )*                   stop := '(' PLACE ',' ORIENT ',' PAUSE ')'
    PPT body  := PLACE ',' objects ',' PLACE  |  PLACE ',' PLACE
    objects   := CONFIG? '(' TYPE ( ',' TYPE )* ')'  |  TYPE       CONFIG = line | zigzag
    ORIENT    := N | E | S | W                         PAUSE := 1 | 2 | 3

Checks: every PLACE exists in the arena (`load_arena()` unless one is given), every
TYPE is known to the object catalogue, and in a BTT the goal situation wants no more
objects of a type than the initial situation has (more in the initial situation are
extra instances, as referee strings list them: any instance serves a goal, the planner
chooses which; BMT and PPT move the objects from SOURCE to DEST, so they balance by
construction). `PPT<SOURCE,DEST>` names no objects: the
task then has an empty object list (whatever is found at SOURCE goes into DEST).

Object types: catalogue names (case-insensitive, canonicalised to upper case) and
their aliases (`V20` -> `R20`). The reference examples also use symbolic tokens
`o1`, `o2`, ...: any token matching the catalogue's generic pattern `o<digits>` is a
generic object type of its own name (so `o1` and `o2` are two different types, as
the examples intend); anything else that is not in the catalogue (`X20`, `R21`) is an
error naming the token and its column.

Tasks the arena makes impossible are rejected at the column of the offending token:
objects picked from or placed on a place without a table (START, EXIT: BTT entries,
BMT SOURCE and DEST, PPT SOURCE and DEST), a container or cavity plate given as
cargo (they are insertion targets, never carried), a trailing ',' after the last
BNT stop. Documented limits keep the work bounded: at most `MAX_WAYPOINTS` BNT stops
and `MAX_OBJECTS` objects per task (RoboCup@Work tasks have about 10 and 3-7); a
quoted token is cut to 80 characters.

Every failure raises `TaskSpecError` whose message names the 1-based column and what
was expected there, e.g. `expected ',' or ')' at column 31 (found ';')`; nothing else
escapes (a property test feeds arbitrary strings).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable

from domains.arena import Arena, load_arena
from domains.catalogue import Catalogue, load_catalogue
from domains.errors import TaskSpecError
from domains.task import CONFIGS, ORIENTATIONS, PAUSES, TESTS, Placement, Task, Waypoint
from domains.task_world import task_world

__all__ = ["Placement", "Task", "TaskSpecError", "Waypoint", "parse_task", "task_world"]

_IDENT = frozenset("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_")
MAX_WAYPOINTS = 2000  # BNT stops per task (the rules are linear in them: navigation.clp)
MAX_OBJECTS = 30  # objects per task (the 2016 scalability experiments go to 25)


def _short(token: str) -> str:
    return token if len(token) <= 80 else token[:77] + "..."


def _quote(choices: tuple[str, ...]) -> str:
    quoted = [f"'{c}'" for c in choices]
    return quoted[0] if len(quoted) == 1 else ", ".join(quoted[:-1]) + " or " + quoted[-1]


class _Scanner:
    """Position-tracking reader over one task string; all errors go through `fail`."""

    def __init__(self, text: str, offset: int, arena: Arena, catalogue: Catalogue) -> None:
        self.s = text
        self.i = 0
        self.offset = offset  # characters stripped in front, so columns match the input
        self.arena = arena
        self.catalogue = catalogue
        self.n_objects = 0  # object types read so far (both situations of a BTT)

    # --- primitives -------------------------------------------------------------------
    def column(self, i: int | None = None) -> int:
        return (self.i if i is None else i) + 1 + self.offset

    def peek(self) -> str:
        return self.s[self.i] if self.i < len(self.s) else ""

    def fail(self, message: str, at: int | None = None, suffix: str = "") -> TaskSpecError:
        col = self.column(at)
        err = TaskSpecError(f"{message} at column {col}{suffix}", None, self.s)
        err.column = col
        return err

    def expected(self, what: str) -> TaskSpecError:
        ch = self.peek()
        found = "end of string" if ch == "" else repr(ch)
        return self.fail(f"expected {what}", suffix=f" (found {found})")

    def expect(self, *chars: str) -> str:
        ch = self.peek()
        if ch == "" or ch not in chars:
            raise self.expected(_quote(chars))
        self.i += 1
        return ch

    def accept(self, ch: str) -> bool:
        if self.peek() == ch:
            self.i += 1
            return True
        return False

    def word(self, what: str) -> tuple[str, int]:
        """A maximal run of letters, digits and '_' (at least one), with its start."""
        start = self.i
        while self.peek() != "" and self.peek() in _IDENT:
            self.i += 1
        if self.i == start:
            raise self.expected(what)
        return self.s[start:self.i], start

    def keyword(self, kw: str) -> None:
        start = self.i
        text = self.word(f"'{kw}'")[0]
        if text != kw:
            raise self.fail(f"expected '{kw}'", at=start, suffix=f" (found '{text}')")

    # --- grammar pieces ---------------------------------------------------------------
    def place(self, table_for: str = "") -> str:
        """A place name; with `table_for` ('pick from', 'place on') it must have a table."""
        name, start = self.word("a place name")
        if name not in self.arena.places:
            known = ", ".join(self.arena.places)
            raise self.fail(f"unknown place '{_short(name)}'", at=start,
                            suffix=f" (arena {self.arena.name} has: {known})")
        if table_for and self.arena.places[name].table is None:
            tables = ", ".join(self.arena.tables())
            raise self.fail(f"place '{name}' has no table to {table_for}", at=start,
                            suffix=f" (places with a table: {tables})")
        return name

    def object_type(self) -> str:
        token, start = self.word("an object type")
        name = self.catalogue.resolve(token)
        if name is None:
            known = ", ".join([*self.catalogue, *self.catalogue.aliases])
            raise self.fail(f"unknown object type '{_short(token)}'", at=start,
                            suffix=f" (known: {known}, or generic o1, o2, ...)")
        if name in self.catalogue and self.catalogue[name].container:
            raise self.fail(f"'{name}' is a container: an insertion target, not cargo the "
                            f"robot can carry", at=start)
        self.n_objects += 1
        if self.n_objects > MAX_OBJECTS:
            raise self.fail(f"more than {MAX_OBJECTS} objects in one task (the limit)",
                            at=start)
        return name

    def type_list(self) -> tuple[str, ...]:
        self.expect("(")
        types = [self.object_type()]
        while self.expect(",", ")") == ",":
            types.append(self.object_type())
        return tuple(types)

    def objects(self) -> tuple[str | None, tuple[str, ...]]:
        """`(A,B)`, `line(A,B)`, `zigzag(A,B)` or a single bare `A`."""
        if self.peek() == "(":
            return None, self.type_list()
        start = self.i
        token, _ = self.word(f"'(', {_quote(CONFIGS)} or an object type")
        if self.peek() == "(":
            if token not in CONFIGS:
                raise self.fail(f"expected {_quote(CONFIGS)} before '('", at=start,
                                suffix=f" (found '{token}')")
            return token, self.type_list()
        self.i = start
        return None, (self.object_type(),)

    def entries(self, table_for: str) -> tuple[Placement, ...]:
        out = [self.entry(table_for)]
        while True:
            if self.accept(",") or self.peek() == "<":
                out.append(self.entry(table_for))
            elif self.accept(")"):
                return tuple(out)
            else:
                raise self.expected("'<', ',' or ')'")

    def entry(self, table_for: str) -> Placement:
        self.expect("<")
        place = self.place(table_for)
        self.expect(",")
        config, types = self.objects()
        self.expect(">")
        return Placement(place, config, types)

    def end(self) -> None:
        self.expect(">")
        if self.i != len(self.s):
            raise self.expected("end of string")


# --- one body parser per test (a registry, keyed by the test code) -----------------------

def _btt(sc: _Scanner) -> Task:
    sc.keyword("initialsituation")
    sc.expect("(")
    initial = sc.entries("pick from")
    sc.expect(";")
    goal_col = sc.column()
    sc.keyword("goalsituation")
    sc.expect("(")
    sc.n_objects = 0  # the goal names the same objects again
    goal = sc.entries("place on")
    sc.end()
    _check_balance(initial, goal, goal_col, sc.s)
    return Task(test="BTT", spec=sc.s, initial=initial, goal=goal)


def _bmt(sc: _Scanner) -> Task:
    start = sc.place()
    sc.expect(",")
    source = sc.place("pick from")
    sc.expect(",")
    dest = sc.place("place on")
    sc.expect(",")
    config, types = sc.objects()
    sc.expect(",")
    final = sc.place()
    sc.end()
    return Task(test="BMT", spec=sc.s, initial=(Placement(source, None, types),),
                goal=(Placement(dest, config, types),), start=start, final=final)


def _bnt(sc: _Scanner) -> Task:
    stops: list[Waypoint] = []
    while True:
        sc.expect("(")
        place = sc.place()
        sc.expect(",")
        orient, at = sc.word(f"an orientation {_quote(ORIENTATIONS)}")
        if orient not in ORIENTATIONS:
            raise sc.fail(f"expected an orientation {_quote(ORIENTATIONS)}", at=at,
                          suffix=f" (found '{orient}')")
        sc.expect(",")
        pause, at = sc.word(f"a pause {_quote(tuple(map(str, PAUSES)))}")
        if pause not in {str(p) for p in PAUSES}:
            raise sc.fail(f"expected a pause {_quote(tuple(map(str, PAUSES)))}", at=at,
                          suffix=f" (found '{pause}')")
        sc.expect(")")
        stops.append(Waypoint(place, orient, int(pause)))
        if len(stops) > MAX_WAYPOINTS:
            raise sc.fail(f"more than {MAX_WAYPOINTS} waypoints in one BNT (the limit)",
                          at=sc.i - 1)
        if sc.accept(","):
            if sc.peek() != "(":
                raise sc.expected("'(' after ',' (a ',' needs a next stop)")
            continue
        if sc.peek() != "(":
            if sc.peek() != ">":
                raise sc.expected("'(' or '>'")
            break
    sc.end()
    return Task(test="BNT", spec=sc.s, waypoints=tuple(stops))


def _ppt(sc: _Scanner) -> Task:
    source = sc.place("pick from")
    sc.expect(",")
    start = sc.i
    config: str | None = None
    types: tuple[str, ...] = ()
    if sc.peek() == "(":
        config, types = sc.objects()
        sc.expect(",")
    else:
        sc.word("'(', an object type or a place name")
        if sc.peek() in ("(", ","):  # an object list, then ',' DEST
            sc.i = start
            config, types = sc.objects()
            sc.expect(",")
        else:  # PPT<SOURCE,DEST>
            sc.i = start
    dest = sc.place("place on")
    sc.end()
    return Task(test="PPT", spec=sc.s, initial=(Placement(source, None, types),),
                goal=(Placement(dest, config, types),))


_BODIES: dict[str, Callable[[_Scanner], Task]] = {
    "BTT": _btt, "BMT": _bmt, "BNT": _bnt, "PPT": _ppt}
assert set(_BODIES) == set(TESTS)


def _check_balance(initial: tuple[Placement, ...], goal: tuple[Placement, ...],
                   goal_col: int, spec: str) -> None:
    have = Counter(t for p in initial for t in p.object_types)
    want = Counter(t for p in goal for t in p.object_types)
    for t in list(dict.fromkeys([*want, *have])):
        if want[t] > have[t]:
            raise TaskSpecError(f"goal wants {want[t]} {t} but the initial situation has "
                                f"{have[t]}", None, spec)

def parse_task(spec: str, arena: Arena | None = None,
               catalogue: Catalogue | None = None) -> Task:
    """Parse one referee-box string into a `Task`; raises only `TaskSpecError`."""
    if not isinstance(spec, str):
        raise TaskSpecError(f"a task string must be text, got {type(spec).__name__}")
    stripped = spec.strip()
    offset = len(spec) - len(spec.lstrip())
    sc = _Scanner(stripped, offset, arena or load_arena(), catalogue or load_catalogue())
    if stripped == "":
        raise sc.expected(_quote(TESTS))
    code, _ = sc.word(_quote(TESTS)) if sc.peek() in _IDENT else ("", 0)
    if code not in _BODIES:
        raise sc.fail(f"expected {_quote(TESTS)}", at=0,
                      suffix=f" (found {code!r})" if code else
                      f" (found {stripped[0]!r})")
    sc.expect("<")
    return _BODIES[code](sc)
