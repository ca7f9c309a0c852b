"""Fault profiles (sim/faults.yaml) and the keyed sampler every fault draws from.

Common random numbers: every draw is keyed by what it is for, never by how many
draws came before. `FaultSampler.rng(kind, *key)` is a numpy Generator seeded from
a hash of (seed, kind, key...), e.g. ("grasp_slip", "r20-1", 0) for the first grasp
of r20-1, so two strategies on the same seed meet the same fault on the same logical
event (the 2nd grasp of r20-1, the 1st drive to S3) whatever they did before.
Occurrence numbers count logical events per key (`occurrence`); tests check the rates
directly. `FaultInjector` applies what the sampler decides to a `sim.world.World`: a
grasp that slips after some travel, an object falling off the platform while driving,
an obstacle on the path, an object someone moves to another table (perception faults
are drawn by `sim.perception` when it reports). The world calls it after every step or
kinematic jump, from its grasp hooks and from the base controller's new-path hook, and
asks it where a kinematic jump must stop (`slip_pending`, `next_drop_distance`); fired
faults go to `World.fault_event`.
"""

from __future__ import annotations

import hashlib
import itertools
import math
from dataclasses import dataclass, fields
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from domains.errors import ConfigError, SimError
from domains.yaml_files import load_yaml, user_file
from sim import model as m

# FaultInjector imports pybullet, sim.scene and sim.placement where it uses them: the
# profiles and the sampler load without pybullet (whose import prints a banner the
# command line must not show before it has checked its arguments).

KINDS = ("perception_miss", "misclassification", "pose_noise", "grasp_slip",
         "platform_drop", "blocked_path", "object_moved")
SLIP_TRAVEL = (0.03, 0.40)  # m of TCP travel after the grasp at which a slip happens
CHECK_PERIOD = 24  # steps between platform checks (10 Hz)


@dataclass(frozen=True)
class FaultProfile:
    """Rates of every fault (see faults.yaml for the meaning of each)."""

    name: str = "none"
    description: str = ""
    perception_miss: float = 0.0
    misclassification: float = 0.0
    pose_noise_m: float = 0.0
    pose_noise_yaw: float = 0.0
    grasp_slip: float = 0.0
    platform_drop_per_m: float = 0.0
    platform_drop_per_extra_m: float = 0.0
    blocked_path: float = 0.0
    blocked_duration_s: float = 30.0
    object_moved: float = 0.0
    # place-dependent rates: ((PLACE, ((fault, rate), ...)), ...), overriding the rates
    # above at that place (faults.yaml `places:`; PLACE_FAULTS lists which faults may vary)
    places: tuple[tuple[str, tuple[tuple[str, float], ...]], ...] = ()

    def rate(self, fault: str, place: str | None) -> float:
        """The rate of `fault` at `place` (the profile's own rate unless `places` sets one)."""
        if place is not None:
            for name, rates in self.places:
                if name == place.upper():
                    for key, value in rates:
                        if key == fault:
                            return value
        return float(getattr(self, fault))


# Faults whose rate may depend on the place (faults.yaml `places:`): where the object
# is grasped, where it is perceived, the base goal a path leads to.
PLACE_FAULTS = ("grasp_slip", "perception_miss", "blocked_path")


def _faults_file() -> Path:
    return user_file("faults.yaml", Path(str(resources.files("sim"))) / "faults.yaml")


@cache
def _profiles(path: Path) -> dict[str, FaultProfile]:
    data = load_yaml(path, "fault profiles")
    if not isinstance(data, dict) or not isinstance(data.get("profiles"), dict):
        raise ConfigError(f"{path}: expected a mapping with 'profiles'")
    known = {f.name for f in fields(FaultProfile)} - {"name", "description", "places"}
    out = {}
    for name, spec in data["profiles"].items():
        if not isinstance(spec, dict):
            raise ConfigError(f"{path}: profiles.{name}: expected a mapping")
        values: dict[str, object] = {}
        description = spec.get("description", "")
        if not isinstance(description, str):
            raise ConfigError(f"{path}: profiles.{name}.description: expected text, "
                              f"got {description!r}")
        spec = dict(spec)
        if "places" in spec:
            values["places"] = _place_rates(spec.pop("places"), f"{path}: profiles.{name}")
        for key, value in spec.items():
            if key == "description":
                continue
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
        out[str(name)] = FaultProfile(name=str(name), description=description, **values)
    return out


def _place_rates(spec: object, where: str) -> tuple[tuple[str, tuple[tuple[str, float], ...]],
                                                    ...]:
    """`places: {S3: {grasp_slip: 0.4}}` -> the FaultProfile.places tuple (validated)."""
    if not isinstance(spec, dict):
        raise ConfigError(f"{where}.places: expected a mapping PLACE -> {{fault: rate}}")
    out = []
    for place, rates in spec.items():
        if not isinstance(rates, dict) or not rates:
            raise ConfigError(f"{where}.places.{place}: expected a mapping fault -> rate")
        items = []
        for key, value in rates.items():
            if key not in PLACE_FAULTS:
                raise ConfigError(f"{where}.places.{place}.{key}: not a place-dependent fault "
                                  f"(those are: {', '.join(PLACE_FAULTS)})")
            if isinstance(value, bool) or not isinstance(value, int | float) or not 0 <= value <= 1:
                raise ConfigError(f"{where}.places.{place}.{key}: expected a probability in "
                                  f"0..1, got {value!r}")
            items.append((str(key), float(value)))
        out.append((str(place).upper(), tuple(items)))
    return tuple(out)


def profile_names(path: Path | None = None) -> list[str]:
    """Names of the profiles in faults.yaml."""
    return list(_profiles(path or _faults_file()))


FAMILIES = ("perception", "grasp", "transport", "navigation", "world-change")
LEVELS = ("low", "moderate", "high")


def family_profile(family: str, level: str = "moderate") -> str:
    """The name of a family profile, e.g. `grasp-moderate`."""
    return f"{family}-{level}"


def profile_rates(profile: FaultProfile) -> str:
    """The profile's non-zero settings as `key value, ...` (`blocked_duration_s` only
    with a blocked path)."""
    parts = []
    for f in fields(FaultProfile):
        value = getattr(profile, f.name)
        if f.name in ("name", "description") or not value:
            continue
        if f.name == "blocked_duration_s" and not (
                profile.blocked_path or any(k == "blocked_path" for _p, rates in profile.places
                                            for k, _v in rates)):
            continue
        if f.name == "places":
            parts += [f"{k} {v:g} at {place}" for place, rates in value for k, v in rates]
            continue
        parts.append(f"{f.name} {value:g}")
    return ", ".join(parts) or "no faults"


def describe_profiles(path: Path | None = None) -> str:
    """One line per profile: name, description, its non-zero rates."""
    profiles = _profiles(path or _faults_file())
    width = max(len(n) for n in profiles)
    return "\n".join(f"{name:<{width}}  {prof.description or '(no description)'}  "
                     f"[{profile_rates(prof)}]" for name, prof in profiles.items())


def load_profile(name: str, path: Path | None = None) -> FaultProfile:
    """The named profile (`none`, `light`, `moderate`, `harsh`); ConfigError if unknown."""
    profiles = _profiles(path or _faults_file())
    if name not in profiles:
        raise ConfigError(f"unknown fault profile {name!r}; known: {', '.join(profiles)}")
    return profiles[name]


def keyed_rng(seed: int, kind: str, *key: object) -> np.random.Generator:
    """A Generator seeded from sha256 of (seed, kind, key...): one stream per purpose."""
    text = "\x1f".join(str(part) for part in (int(seed), kind, *key))
    digest = hashlib.sha256(text.encode("utf-8")).digest()
    words = [int.from_bytes(digest[i:i + 4], "little") for i in range(0, 32, 4)]
    return np.random.default_rng(np.random.SeedSequence(words))


class FaultSampler:
    """Seeded decisions for every fault, each keyed by the logical event it belongs to."""

    def __init__(self, profile: FaultProfile, seed: int) -> None:
        self.profile = profile
        self.seed = int(seed)
        self._counts: dict[tuple[str, ...], int] = {}
        # every decision taken: (kind, event key incl. occurrence, what was decided)
        self.decisions: list[tuple[str, tuple[str, ...], object]] = []

    def _decided(self, kind: str, key: tuple[object, ...], value: object) -> None:
        self.decisions.append((kind, tuple(str(k) for k in key), value))

    def occurrence(self, event: str, *key: object) -> int:
        """0, 1, 2, ... for successive calls with the same event and key."""
        k = (event, *(str(part) for part in key))
        n = self._counts.get(k, 0)
        self._counts[k] = n + 1
        return n

    def rng(self, kind: str, *key: object) -> np.random.Generator:
        """The Generator of one purpose: same seed, kind and key give the same draws."""
        return keyed_rng(self.seed, kind, *key)

    def perception(self, obj: str, place: str | None, true_type: str,
                   types: list[str]) -> tuple[bool, str, tuple[float, float, float]]:
        """For the next sighting of `obj` on `place`: (missed, reported type, pose noise)."""
        n = self.occurrence("perceive", obj, place)
        prof = self.profile
        # A zero rate decides without its stream (a draw in [0, 1) is never below 0, and
        # the streams are keyed, so no other draw moves); zero noise is (0, 0, 0).
        miss_rate = prof.rate("perception_miss", place)
        missed = miss_rate > 0.0 and bool(
            self.rng("perception_miss", obj, place, n).random() < miss_rate)
        reported = true_type
        if prof.misclassification > 0.0:
            g = self.rng("misclassification", obj, place, n)
            others = [t for t in types if t != true_type]
            wrong = g.random() < prof.misclassification
            reported = others[int(g.integers(len(others)))] if wrong and others else true_type
        noise = (0.0, 0.0, 0.0)
        if prof.pose_noise_m or prof.pose_noise_yaw:
            g = self.rng("pose_noise", obj, place, n)
            dx, dy = g.normal(0.0, 1.0, 2) * prof.pose_noise_m
            noise = (float(dx), float(dy), float(g.normal() * prof.pose_noise_yaw))
        self._decided("perception", (obj, place, n), (missed, reported, noise))
        return missed, reported, noise

    def grasp_slip(self, obj: str, place: str | None = None) -> float | None:
        """For the next grasp of `obj` (at `place`): the TCP travel (m) after which it
        slips, or None."""
        n = self.occurrence("grasp", obj)
        rate = self.profile.rate("grasp_slip", place)
        travel = None
        if rate > 0.0:
            g = self.rng("grasp_slip", obj, n)
            travel = float(g.uniform(*SLIP_TRAVEL)) if g.random() < rate else None
        self._decided("grasp_slip", (obj, n), travel)
        return travel

    def platform_drop_budget(self, obj: str) -> float:
        """For the next staging of `obj`: its hazard budget -ln(u) (Exp(1)); it falls off
        once the hazard accumulated while driving (`drop_hazard` per metre) exceeds it."""
        n = self.occurrence("stage", obj)
        budget = -math.log(max(float(self.rng("platform_drop", obj, n).random()), 1e-300))
        self._decided("platform_drop", (obj, n), budget)
        return budget

    def drop_hazard(self, on_platform: int) -> float:
        """Hazard per metre driven of one staged object with `on_platform` objects aboard:
        -ln(1 - rate), rate = platform_drop_per_m + platform_drop_per_extra_m x (others)."""
        prof = self.profile
        rate = prof.platform_drop_per_m + prof.platform_drop_per_extra_m * max(on_platform - 1, 0)
        if rate <= 0.0:
            return 0.0
        if rate >= 1.0:
            return math.inf
        return -math.log(1.0 - rate)

    def platform_drop_distance(self, obj: str, on_platform: int = 1) -> float:
        """Metres driven until the next staging of `obj` falls off with a constant load
        (inf if never): the budget over the hazard rate."""
        budget = self.platform_drop_budget(obj)
        hazard = self.drop_hazard(on_platform)
        if hazard <= 0.0:
            return math.inf
        return 0.0 if math.isinf(hazard) else budget / hazard

    def blocked_path(self, goal: str) -> tuple[bool, float]:
        """For the next base goal to `goal`: whether an obstacle appears, where (0..1)."""
        n = self.occurrence("base_goal", goal)
        g = self.rng("blocked_path", goal, n)
        hit = bool(g.random() < self.profile.rate("blocked_path", goal))
        where = float(g.uniform(0.35, 0.65))
        self._decided("blocked_path", (goal, n), (hit, where))
        return hit, where

    def object_moved(self, goal: str, candidates: list[str]) -> str | None:
        """For the next base goal to `goal`: the object someone moves, or None. The object
        is the candidate with the lowest keyed priority, so the same one is chosen
        whenever it is a candidate, whatever the others are."""
        n = self.occurrence("moved_goal", goal)
        hit = self.rng("object_moved", goal, n).random() < self.profile.object_moved
        self._decided("object_moved", (goal, n), bool(hit))
        if not hit or not candidates:
            return None
        return min(candidates,
                   key=lambda c: (self.rng("object_moved_pick", goal, n, c).random(), c))


class FaultInjector:
    """Applies the sampler's decisions to one world (`sim.world.World`, passed in): it
    draws from the world's `faults` sampler at each use, so a caller may swap that."""

    def __init__(self, world: Any) -> None:
        self.world = world
        self._slip: tuple[str, float, np.ndarray, float] | None = None
        # staged object -> odometer reading (m) at which it falls off at the current load,
        # and the hazard budget it had left at the last platform check
        self._drops: dict[str, float] = {}
        self._drop_left: dict[str, float] = {}
        self._drop_odometer = 0.0
        self._drop_hazard = 0.0  # per metre, at the load of the last check

    @property
    def sampler(self) -> FaultSampler:
        """The world's fault sampler (`World.faults`)."""
        return self.world.faults

    @property
    def slip_pending(self) -> bool:
        """Whether a grasp slip is drawn and has not happened yet."""
        return self._slip is not None

    def drop_budget(self, name: str) -> float | None:
        """The hazard budget a staged object had left at the last platform check (None
        when it is not staged, or when the profile drops nothing)."""
        return self._drop_left.get(name)

    def on_grasp(self, name: str) -> None:
        """A grasp was made: draw whether (and after how much travel) it slips."""
        self._drops.pop(name, None)
        self._drop_left.pop(name, None)
        # The gripper already holds it: the place is the table under it (None: a slot).
        travel = self.sampler.grasp_slip(name, self.world.table_of(name))
        self._slip = None
        if travel is not None:
            self._slip = (name, travel, self.world.arm.tcp_world(), 0.0)

    def on_release(self) -> None:
        """The held object was let go: no slip is pending any more."""
        self._slip = None

    def tick(self, before: int) -> None:
        """After a step or a kinematic jump from step `before` to `world.steps`: slip
        progress, obstacle removal, then platform drops and loss checks when the update
        crossed a check (10 Hz) or, in kinematic mode, reached a drop distance."""
        w = self.world
        if self._slip is not None:
            name, travel, last, acc = self._slip
            tcp = w.arm.tcp_world()
            acc += float(np.linalg.norm(tcp - last))
            if acc >= travel and w.gripper.holding == name:
                w.gripper.break_grasp()
                w.fault_event("grasp_slip", name, obj=name)
                if w.mode == "kinematic":
                    w.settle(name)
                self._slip = None
            else:
                self._slip = (name, travel, tcp, acc)
        if w.obstacles and w.obstacles[0][1] <= w.time:
            import pybullet as p

            body, _ = w.obstacles.pop(0)
            p.removeBody(body, physicsClientId=w.client)
        crossed = w.steps // CHECK_PERIOD > before // CHECK_PERIOD
        if w.mode == "kinematic" and not crossed:
            drop_at = self.next_drop_distance()
            crossed = drop_at is not None and w.base.distance_m >= drop_at
        if crossed and w.objects:
            self._platform_faults()
            w.judge_fault_losses()

    def next_drop_distance(self) -> float | None:
        """The odometer reading at which the first staged object falls off at the current
        load (`_drops`; kinematic jumps stop there), or None."""
        first = min(self._drops.values(), default=math.inf)
        return None if math.isinf(first) else first

    def _platform_faults(self) -> None:
        """Each staged object spends its hazard budget (drawn per staging) at the rate per
        metre of the load it rides with (sim.faults.FaultSampler.drop_hazard) and falls
        off once it is spent: `_drops` holds the odometer reading where that happens at
        the current load, recomputed at every check (the load changes only at stops)."""
        w = self.world
        prof = self.sampler.profile
        if prof.platform_drop_per_m <= 0.0 and prof.platform_drop_per_extra_m <= 0.0:
            return  # no hazard at any load: nothing can fall, no budget is ever spent
        contents = {n for n in w.platform.contents().values() if n is not None}
        odometer = w.base.distance_m
        driven = odometer - self._drop_odometer
        self._drop_odometer = odometer
        for name in list(self._drops):
            if name not in contents:
                del self._drops[name]
                del self._drop_left[name]
        for name in sorted(contents):
            if name in self._drops and odometer >= self._drops[name]:
                self._drop_off_platform(name)
            elif name in self._drop_left:
                if driven > 0.0 and self._drop_hazard > 0.0:
                    self._drop_left[name] -= driven * self._drop_hazard
            else:
                self._drop_left[name] = self.sampler.platform_drop_budget(name)
        self._drop_hazard = self.sampler.drop_hazard(len(self._drop_left))
        for name, left in self._drop_left.items():
            self._drops[name] = (odometer + max(left, 0.0) / self._drop_hazard
                                 if self._drop_hazard > 0.0 else math.inf)

    def _drop_off_platform(self, name: str) -> None:
        import pybullet as p

        from sim import scene

        w = self.world
        del self._drops[name]
        del self._drop_left[name]
        w.stop_riding(name)
        obj = w.objects[name]
        otype = w.catalogue[obj.type]
        slot = w.platform.slot_of(name) or "platform-middle"
        sx, sy = m.SLOT_XY[slot]
        x, y, _ = w.robot.base_to_world(sx - 0.30, sy)
        yaw = w.robot.base_pose()[2]
        orn = scene.rest_orientation(otype, yaw)
        p.resetBasePositionAndOrientation(obj.body, (x, y, otype.size[2] / 2), orn,
                                          physicsClientId=w.client)
        w.fault_event("platform_drop", f"{name} from {slot}", obj=name)

    def on_path(self, path: list[tuple[float, float]]) -> None:
        """The base starts a new path: maybe an obstacle on it, maybe an object moved."""
        from sim import scene

        w = self.world
        goal = place_near(w.arena, path[-1]) or f"({path[-1][0]:.2f}, {path[-1][1]:.2f})"
        hit, where = self.sampler.blocked_path(goal)
        length = sum(math.dist(a, b) for a, b in itertools.pairwise(path))
        if hit and length > 1.2:
            x, y = point_along(path, where * length)
            body = scene.spawn_obstacle(w.client, x, y)
            w.obstacles.append((body, w.time + w.profile.blocked_duration_s))
            w.fault_event("blocked_path", f"obstacle at ({x:.2f}, {y:.2f}) on the way to "
                          f"{goal}", goal=goal)
        self._object_moved(path, goal)

    def _object_moved(self, path: list[tuple[float, float]], goal_key: str) -> None:
        import pybullet as p

        from sim import scene
        from sim.placement import table_poses

        w = self.world
        here = place_near(w.arena, path[0])
        goal = place_near(w.arena, path[-1])
        # someone rearranges tables the robot has not cleared yet: objects the robot has
        # handled (delivered ones among them) are left alone
        candidates = [n for n in sorted(w.objects)
                      if n not in w.handled and w.object_place(n) in w.arena.tables()
                      and w.object_place(n) not in (here, goal)]
        name = self.sampler.object_moved(goal_key, candidates)
        if name is None:
            return
        src = w.object_place(name)
        rng = self.sampler.rng("object_moved_to", name, self.sampler.occurrence("moved", name))
        options = sorted(t for t in w.arena.tables() if t not in (src, here, goal))
        dest = options[int(rng.integers(len(options)))]
        otype = w.catalogue[w.objects[name].type]
        taken = [w.footprint(o) for o in w.objects.values()
                 if o.name != name and w.object_place(o.name) == dest]
        try:
            (x, y, z, yaw), = table_poses(w.arena.places[dest], [otype], rng, taken)
        except SimError:
            return
        orn = scene.rest_orientation(otype, yaw)
        p.resetBasePositionAndOrientation(w.objects[name].body, (x, y, z), orn,
                                          physicsClientId=w.client)
        w.fault_event("object_moved", f"{name} from {src} to {dest}", obj=name)


def place_near(arena: Any, xy: tuple[float, float]) -> str | None:
    """The arena place within 0.3 m of xy (None if none)."""
    for name, place in arena.places.items():
        if math.dist(xy, (place.x, place.y)) < 0.3:
            return name
    return None


def point_along(path: list[tuple[float, float]], distance: float) -> tuple[float, float]:
    """The point `distance` metres along a polyline (its end if the path is shorter)."""
    for a, b in itertools.pairwise(path):
        seg = math.dist(a, b)
        if distance <= seg and seg > 0:
            t = distance / seg
            return (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
        distance -= seg
    return path[-1]
