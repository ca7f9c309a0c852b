"""S-expressions of PDDL text: nodes that remember their source line.

`read_sexpr` turns one `(define ...)` form into `Node`s; every later error can
then say `file:line`. Comments (`;` to end of line) are dropped and tokens are
lower-cased (PDDL is case-insensitive). Nesting deeper than `MAX_DEPTH` is an error
at its line, so no later recursive walk can overflow.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from domains.errors import PlanningError


@dataclass
class Node:
    """An S-expression node: a token (str) or a list, with the source line."""

    value: str | list[Node]
    line: int

    @property
    def is_list(self) -> bool:
        return isinstance(self.value, list)

    def items(self) -> list[Node]:
        assert isinstance(self.value, list)
        return self.value

    def token(self) -> str:
        assert isinstance(self.value, str)
        return self.value

    def head(self) -> str | None:
        """The first token of a list node (`and`, `:action`, a predicate), else None."""
        if isinstance(self.value, list) and self.value and not self.value[0].is_list:
            return self.value[0].token()
        return None

    def text(self) -> str:
        """The node written back as PDDL (for messages)."""
        if isinstance(self.value, str):
            return self.value
        return "(" + " ".join(n.text() for n in self.value) + ")"


# A variable's '?' starts a token even without a space before it, as in Fast Downward's
# reader (which puts a space before every '?'): IPC domains write `(aircraft?a)`.
_TOKEN = re.compile(r"\(|\)|\?[^\s()?]*|[^\s()?]+")
MAX_DEPTH = 100  # list nesting (real domains: < 20); deeper would overflow the recursive walks


def read_sexpr(text: str, source: str) -> Node:
    """Parse one top-level S-expression; errors name `source:line`."""
    stack: list[list[Node]] = [[]]
    opened: list[int] = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        line = line.split(";", 1)[0]
        for match in _TOKEN.finditer(line):
            tok = match.group(0)
            if tok == "(":
                if len(stack) > MAX_DEPTH:
                    raise PlanningError(f"{source}:{lineno}: nested more than {MAX_DEPTH} "
                                        f"levels deep (the reader stops there)")
                stack.append([])
                opened.append(lineno)
            elif tok == ")":
                if len(stack) == 1:
                    raise PlanningError(f"{source}:{lineno}: unbalanced ')'")
                items = stack.pop()
                stack[-1].append(Node(items, opened.pop()))
            else:
                stack[-1].append(Node(tok.lower(), lineno))
    if len(stack) > 1:
        raise PlanningError(f"{source}:{opened[-1]}: '(' opened here is never closed")
    top = stack[0]
    if len(top) != 1 or not top[0].is_list:
        raise PlanningError(f"{source}:1: expected exactly one (define ...) form")
    return top[0]
