"""Tests of the object catalogue: standard types, aliases, generic tokens, graspability, errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from domains.catalogue import load_catalogue, resolve_type
from domains.errors import ConfigError

STANDARD = ["F20_20_B", "F20_20_G", "S40_40_B", "S40_40_G", "M20_100", "M20", "M30", "R20"]


def test_standard_types_and_containers() -> None:
    cat = load_catalogue()
    assert set(STANDARD) <= set(cat)
    assert set(cat.standard_types()) == set(STANDARD)
    assert {"CONTAINER_B", "CONTAINER_R", "CAVITY_PLATE"} <= set(cat.containers())
    assert cat.cavity_plate() == "CAVITY_PLATE"
    for name in ("F20_20_B", "F20_20_G", "S40_40_B", "S40_40_G", "R20", "M20_100"):
        assert cat[name].size[0] == pytest.approx(0.100)  # 100 mm long
    assert cat["S40_40_G"].size[1:] == pytest.approx((0.04, 0.04))
    for t in cat.values():
        assert t.shape in ("box", "cylinder") and t.mass_kg > 0 and len(t.rgba) == 4


def test_every_graspable_type_fits_the_simulated_jaw() -> None:
    cat = load_catalogue()
    for name in cat.standard_types():
        t = cat[name]
        assert t.graspable and t.grasp_width is not None
        assert t.grasp_width <= cat.jaw_m, name
        assert t.grasp_width <= min(t.size) + 1e-9 or t.axis == "z"
    stock = {n for n in cat.standard_types() if cat[n].grasp_width <= cat.stock_jaw_m}
    assert stock == {"F20_20_B", "F20_20_G", "M20_100", "M20", "R20"}
    assert not any(cat[c].graspable for c in cat.containers())


def test_aliases_case_and_generic_tokens() -> None:
    cat = load_catalogue()
    assert resolve_type("V20") == "R20"
    assert resolve_type("s40_40_g") == "S40_40_G"
    assert resolve_type("o1") == "o1" and resolve_type("O12") == "o12"
    assert cat["o3"].generic and cat["o3"].name == "o3"
    assert cat.resolve("X20") is None and "X20" not in cat and "R20" in cat
    with pytest.raises(ConfigError, match="unknown object type 'R21'"):
        resolve_type("R21")


def test_malformed_catalogue_names_file_and_key(tmp_path: Path) -> None:
    bad = tmp_path / "objects.yaml"
    bad.write_text("types:\n  R20: {shape: sphere, size: [0.1, 0.02, 0.02], mass_kg: 0.1,"
                   " rgba: [1, 1, 1, 1], grasp_width: 0.02}\n")
    with pytest.raises(ConfigError, match=r"objects\.yaml: types\.R20\.shape"):
        load_catalogue(bad)
    bad.write_text("types:\n  R20: {shape: box, size: [0.1, 0.02], mass_kg: 0.1,"
                   " rgba: [1, 1, 1, 1], grasp_width: 0.02}\n")
    with pytest.raises(ConfigError, match=r"types\.R20\.size: expected a list of 3 numbers"):
        load_catalogue(bad)
    with pytest.raises(ConfigError, match="cannot read object catalogue"):
        load_catalogue(tmp_path / "missing.yaml")
