"""The config registry: aliases match the driver's, every search string runs in this FD."""

from __future__ import annotations

import importlib.util
import sys

import pytest

from planning.configs import CONFIGS, get_config
from planning.fd import PlanStatus, locate_planner, run_planner
from planning.validate import validate_files


def _driver_aliases() -> dict[str, list[str]]:
    root = locate_planner().driver.parent
    sys.path.insert(0, str(root))
    try:
        spec = importlib.util.find_spec("driver.aliases")
        assert spec is not None
        module = importlib.import_module("driver.aliases")
        return module.ALIASES
    finally:
        sys.path.remove(str(root))


def test_single_search_aliases_match_the_driver():
    aliases = _driver_aliases()
    for name in ("lama", "lama-first", "seq-sat-lama-2011", "seq-opt-lmcut", "seq-opt-bjolp"):
        expected = [x.replace(" ", "").replace("\n", "") for x in aliases[name]]
        assert list(CONFIGS[name].search) == expected, name


def test_ten_2016_parameter_sets():
    names = [f"2016-c{c}-w{w}" for c in (1, 2) for w in range(1, 6)]
    assert all(n in CONFIGS for n in names)
    assert "cost_type=plusone" in CONFIGS["2016-c2-w3"].search[1]
    assert "w=3" in CONFIGS["2016-c2-w3"].search[1]


@pytest.mark.parametrize("name", [n for n, c in CONFIGS.items()
                                  if c.alias is None and not c.members])
def test_every_search_config_solves_the_reference(ref_files, name):
    config = get_config(name)
    if config.variant != "main":
        config = CONFIGS["anytime" if config.anytime else "lama-first"]
    result = run_planner(*ref_files, config, time_limit_s=3)
    assert result.status is PlanStatus.SOLVED, (name, result.reason)
    best = result.best
    assert best is not None and validate_files(*ref_files, best.actions, best.reported_cost)


def test_a_portfolio_runs_through_the_driver(ref_files):
    result = run_planner(*ref_files, CONFIGS["seq-sat-fdss-2023"], time_limit_s=4)
    assert result.mode == "driver" and result.status is PlanStatus.SOLVED, result.reason
    best = result.best
    assert best is not None and validate_files(*ref_files, best.actions, best.reported_cost)
