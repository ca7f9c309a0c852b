"""The rule files in the CLIPS Executive's style, and rules/README.md against the code.

- every defrule, deftemplate and deffunction carries a one-line comment string;
- saliences are named globals of core/saliences.clp, never literal numbers;
- no `test` CE decides whether a precondition holds (pa-precondition facts do);
- the README's load order is the strategy registry's, its function list the gateway's.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from agent.kb.gateway import PYTHON_FUNCTIONS
from agent.kb.strategies import CORE_FILES, EXPANSIONS, VOCABULARY_FILES, load_strategies
from domains.paths import rules_dir

RULES = rules_dir()
CLP_FILES = sorted(RULES.rglob("*.clp"))
CONSTRUCT = re.compile(r"\((defrule|deftemplate|deffunction)\s+([^\s()]+)\s*")
README = (RULES / "README.md").read_text(encoding="utf-8")


_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"|;[^\n]*', re.S)


def _code(path: Path) -> str:
    """The file without `;` comments (strings, which may hold a `;`, are kept)."""
    return _TOKEN.sub(lambda m: "" if m.group(0).startswith(";") else m.group(0),
                      path.read_text(encoding="utf-8"))


def _section(title: str) -> str:
    match = re.search(rf"^## {re.escape(title)}\n(.*?)(?=^## |\Z)", README, re.S | re.M)
    assert match, f"rules/README.md has no section '## {title}'"
    return match.group(1)


def test_there_are_rule_files() -> None:
    assert len(CLP_FILES) >= 15 and (RULES / "core" / "saliences.clp") in CLP_FILES


@pytest.mark.parametrize("path", CLP_FILES, ids=lambda p: str(p.relative_to(RULES)))
def test_every_construct_has_a_one_line_comment_string(path: Path) -> None:
    code = _code(path)
    missing, multiline = [], []
    for match in CONSTRUCT.finditer(code):
        rest = code[match.end():]
        if not rest.startswith('"'):
            missing.append(match.group(2))
        elif "\n" in rest[1:rest.index('"', 1)]:
            multiline.append(match.group(2))
    assert not missing, f"{path.name}: no comment string: {missing}"
    assert not multiline, f"{path.name}: comment string over several lines: {multiline}"


@pytest.mark.parametrize("path", CLP_FILES, ids=lambda p: str(p.relative_to(RULES)))
def test_saliences_are_named_globals_of_the_register(path: Path) -> None:
    code = _code(path)
    assert not re.findall(r"\(salience\s+[-+]?\d", code), f"{path.name}: literal salience"
    register = set(re.findall(r"\?\*(SALIENCE-[A-Z-]+)\*\s*=", _code(RULES / "core" /
                                                                   "saliences.clp")))
    used = set(re.findall(r"\(salience\s+\?\*([A-Z-]+)\*\)", code))
    assert used <= register, f"{path.name}: saliences not in the register: {used - register}"


def test_every_register_entry_is_used() -> None:
    used = set()
    for path in CLP_FILES:
        used |= set(re.findall(r"\(salience\s+\?\*([A-Z-]+)\*\)", _code(path)))
    register = set(re.findall(r"\?\*(SALIENCE-[A-Z-]+)\*\s*=", _code(RULES / "core" /
                                                                   "saliences.clp")))
    assert register == used, f"unused: {register - used}; undefined: {used - register}"


@pytest.mark.parametrize("path", CLP_FILES, ids=lambda p: str(p.relative_to(RULES)))
def test_no_precondition_is_decided_in_a_test_ce(path: Path) -> None:
    assert not re.search(r"\(test\s+\([^()]*\([^\s()]*precondition", _code(path)), path.name


def test_the_register_loads_first_and_the_check_command_loads_it() -> None:
    assert CORE_FILES[:len(VOCABULARY_FILES)] == VOCABULARY_FILES
    assert VOCABULARY_FILES[0] == "core/saliences.clp"
    for strategy in load_strategies().values():
        assert strategy.rule_files()[0] == RULES / "core" / "saliences.clp"


def test_readme_load_order_is_the_registry_s() -> None:
    section = _section("Load order")
    numbered = re.findall(r"^\d+\. `([^`]+)`", section, re.M)
    assert tuple(numbered) == CORE_FILES
    listed = dict(re.findall(r"^- `(\w+)`: (.*)$", section, re.M))
    assert set(listed) == set(EXPANSIONS)
    for expansion, files in EXPANSIONS.items():
        assert re.findall(r"`(core/[^`]+\.clp)`", listed[expansion]) == list(files), expansion


def test_readme_functions_are_the_gateway_s() -> None:
    section = _section("Python functions rules may call")
    names = re.findall(r"^\| `([^`]+)` \|", section, re.M)
    assert names == list(PYTHON_FUNCTIONS)

