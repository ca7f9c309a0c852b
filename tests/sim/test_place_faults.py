"""Place-dependent fault rates (faults.yaml `places:`): parsing, errors, the sampler's rates."""

from __future__ import annotations

from pathlib import Path

import pytest

from domains.errors import ConfigError
from sim.faults import FaultSampler, load_profile


def test_blocked_s2_blocks_only_drives_to_s2() -> None:
    profile = load_profile("blocked-s2")
    assert profile.rate("blocked_path", "S2") == 0.4
    assert profile.rate("blocked_path", "s2") == 0.4
    assert profile.rate("blocked_path", "S3") == 0.0
    sampler = FaultSampler(profile, seed=3)
    to_s2 = [sampler.blocked_path("S2")[0] for _ in range(400)]
    assert 0.33 < sum(to_s2) / 400 < 0.47
    assert not any(sampler.blocked_path("S3")[0] for _ in range(200))


def test_grasp_s2_slips_only_at_s2() -> None:
    sampler = FaultSampler(load_profile("grasp-s2"), seed=1)
    at_s2 = [sampler.grasp_slip(f"o{k}", "S2") is not None for k in range(400)]
    assert 0.33 < sum(at_s2) / 400 < 0.47
    assert all(sampler.grasp_slip(f"o{k}", "S1") is None for k in range(200))


@pytest.mark.parametrize("places, message", [
    ("[1, 2]", "places: expected a mapping"),
    ("{S2: {grasp_slip: 1.5}}", r"places\.S2\.grasp_slip: expected a probability"),
    ("{S2: {object_moved: 0.1}}", r"places\.S2\.object_moved: not a place-dependent fault"),
])
def test_bad_place_rates_name_the_entry(tmp_path: Path, places: str, message: str) -> None:
    path = tmp_path / "faults.yaml"
    path.write_text(f"profiles:\n  p:\n    places: {places}\n")
    with pytest.raises(ConfigError, match=message):
        load_profile("p", path)
