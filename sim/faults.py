"""Fault profiles (sim/faults.yaml) and the seeded sampler every fault draws from.

`FaultSampler` keeps one numpy Generator per fault kind (spawned from one
SeedSequence), so the draws of one kind never shift another's: the same seed
gives the same faults whatever else happens. The World applies what the sampler
decides (sim/world.py); tests check the sampler's rates directly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from functools import cache
from importlib import resources
from pathlib import Path

import numpy as np

from domains.errors import ConfigError
from domains.yaml_files import load_yaml, user_file

KINDS = ("perception_miss", "misclassification", "pose_noise", "grasp_slip",
         "platform_drop", "blocked_path", "object_moved")
SLIP_TRAVEL = (0.03, 0.40)  # m of TCP travel after the grasp at which a slip happens


@dataclass(frozen=True)
class FaultProfile:
    """Rates of every fault (see faults.yaml for the meaning of each)."""

    name: str = "none"
    perception_miss: float = 0.0
    misclassification: float = 0.0
    pose_noise_m: float = 0.0
    pose_noise_yaw: float = 0.0
    grasp_slip: float = 0.0
    platform_drop_per_m: float = 0.0
    blocked_path: float = 0.0
    blocked_duration_s: float = 30.0
    object_moved: float = 0.0


def _faults_file() -> Path:
    return user_file("faults.yaml", Path(str(resources.files("sim"))) / "faults.yaml")


@cache
def _profiles(path: Path) -> dict[str, FaultProfile]:
    data = load_yaml(path, "fault profiles")
    if not isinstance(data, dict) or not isinstance(data.get("profiles"), dict):
        raise ConfigError(f"{path}: expected a mapping with 'profiles'")
    known = {f.name for f in fields(FaultProfile)} - {"name"}
    out = {}
    for name, spec in data["profiles"].items():
        if not isinstance(spec, dict):
            raise ConfigError(f"{path}: profiles.{name}: expected a mapping")
        values = {}
        for key, value in spec.items():
            if key not in known:
                raise ConfigError(f"{path}: profiles.{name}.{key}: unknown fault "
                                  f"(known: {', '.join(sorted(known))})")
            if isinstance(value, bool) or not isinstance(value, int | float) or value < 0:
                raise ConfigError(f"{path}: profiles.{name}.{key}: expected a number >= 0, "
                                  f"got {value!r}")
            if key not in ("pose_noise_m", "pose_noise_yaw", "blocked_duration_s") and value > 1:
                raise ConfigError(f"{path}: profiles.{name}.{key}: a probability must be <= 1, "
                                  f"got {value!r}")
            values[key] = float(value)
        out[str(name)] = FaultProfile(name=str(name), **values)
    return out


def profile_names(path: Path | None = None) -> list[str]:
    """Names of the profiles in faults.yaml."""
    return list(_profiles(path or _faults_file()))


def load_profile(name: str, path: Path | None = None) -> FaultProfile:
    """The named profile (`none`, `light`, `moderate`, `harsh`); ConfigError if unknown."""
    profiles = _profiles(path or _faults_file())
    if name not in profiles:
        raise ConfigError(f"unknown fault profile {name!r}; known: {', '.join(profiles)}")
    return profiles[name]


class FaultSampler:
    """Seeded decisions for every fault kind, one independent stream per kind."""

    def __init__(self, profile: FaultProfile, seed: int) -> None:
        self.profile = profile
        streams = np.random.SeedSequence(seed).spawn(len(KINDS))
        self.rng = {k: np.random.default_rng(s) for k, s in zip(KINDS, streams, strict=True)}

    def _hit(self, kind: str, rate: float) -> bool:
        return bool(self.rng[kind].random() < rate)

    def perception_miss(self) -> bool:
        """Whether a visible object goes unreported."""
        return self._hit("perception_miss", self.profile.perception_miss)

    def misclassify(self, true_type: str, types: list[str]) -> str:
        """The type reported for an object of true_type (another one at the configured rate)."""
        others = [t for t in types if t != true_type]
        if not self._hit("misclassification", self.profile.misclassification) or not others:
            return true_type
        return others[int(self.rng["misclassification"].integers(len(others)))]

    def pose_noise(self) -> tuple[float, float, float]:
        """(dx, dy, dyaw) added to a reported pose."""
        g = self.rng["pose_noise"]
        dx, dy = g.normal(0.0, 1.0, 2) * self.profile.pose_noise_m
        return float(dx), float(dy), float(g.normal() * self.profile.pose_noise_yaw)

    def grasp_slip(self) -> float | None:
        """For a new grasp: the TCP travel (m) after which it slips, or None if it holds."""
        g = self.rng["grasp_slip"]
        slip = g.random() < self.profile.grasp_slip
        travel = float(g.uniform(*SLIP_TRAVEL))
        return travel if slip else None

    def platform_drop_distance(self) -> float:
        """For a newly staged object: metres driven until it falls off (inf if never)."""
        rate = self.profile.platform_drop_per_m
        u = float(self.rng["platform_drop"].random())
        if rate <= 0.0:
            return math.inf
        if rate >= 1.0:
            return 0.0
        # P(survive d metres) = (1 - rate) ** d  ->  d = ln(u) / ln(1 - rate)
        return math.log(max(u, 1e-300)) / math.log(1.0 - rate)

    def blocked_path(self) -> tuple[bool, float]:
        """For a base goal: whether an obstacle appears, and where along the path (0..1)."""
        g = self.rng["blocked_path"]
        hit = g.random() < self.profile.blocked_path
        return bool(hit), float(g.uniform(0.35, 0.65))

    def object_moved(self, n_candidates: int) -> int | None:
        """For a base goal: the index of the object someone moves, or None."""
        g = self.rng["object_moved"]
        hit = g.random() < self.profile.object_moved
        pick = int(g.integers(max(n_candidates, 1)))
        return pick if hit and n_candidates > 0 else None

    def generator(self, kind: str) -> np.random.Generator:
        """The stream of one fault kind (for the World's follow-up draws, e.g. new poses)."""
        return self.rng[kind]
