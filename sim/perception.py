"""Perception: objects' types and poses from the arm camera's pixels (RGB, depth, segmentation).

One frame: render the arm camera (only where objects can show: the renderer
culls to their projected bounding boxes, `sim.camera.render_bodies`, with the
same pixels there as the whole frame; perception reads no other pixel); take
the camera's pose from the arm's
forward kinematics (`sim.camera.camera_in_base` on the measured joint angles,
on the base pose from odometry), not from the simulator's link pose; for every
object mask of at least `MIN_PIXELS` pixels, back-project its depth pixels
and the background pixels around it into the world through the camera's
intrinsics; measure support height, footprint, height and colour
(`sim.footprint`); classify against the catalogue (`sim.classify`; UNKNOWN
when no type is clearly nearest). With a type, the catalogue sharpens the
estimate: the centre height is the support plus half the type's height, a
footprint shorter than the type's (its far side or a cut-off end unseen) moves
its centre away from the camera (or towards the image border that cut it), and
rotationally symmetric types (nuts) report no yaw. Each report carries a
covariance of x, y and a yaw spread for what the camera could not pin down,
and a confidence (the visible share of the type's footprint).

The segmentation mask tells which pixels belong to one object (what a
segmenter would); the true pose is never read. The fault profile's misses,
misclassifications and pose noise come on top; profile `none` is the camera
alone. `truth` (the sim instance name) is kept for traces and tests only.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from typing import Protocol

import numpy as np

from sim import camera as cam
from sim.angles import wrap
from sim.classify import UNKNOWN, Verdict, classify
from sim.footprint import Footprint, measure, median, support_height
from sim.robot import Pose

MIN_PIXELS = 12
WIDTH, HEIGHT = 128, 96
RING_PX = 3  # background pixels this far around an object's mask give its support height
SYMMETRIC_YAW_SIGMA = math.pi  # yaw spread reported for rotationally symmetric objects
ROUND_ELONGATION = 1.3  # an unknown footprint rounder than this has no yaw
CUT_CONFIDENCE = 0.5  # confidence factor of a mask cut by the image border or an occluder
MIN_CUT_SHARE = 0.5  # a cut mask showing less of its type's footprint is "unknown"
OCCLUDER_M = 0.005  # a pixel beside a mask this far above the support may hide part of it


def _ring(mask: np.ndarray) -> np.ndarray:
    """The pixels next to a mask (4-neighbours), not in it."""
    grown = mask.copy()
    grown[1:, :] |= mask[:-1, :]
    grown[:-1, :] |= mask[1:, :]
    grown[:, 1:] |= mask[:, :-1]
    grown[:, :-1] |= mask[:, 1:]
    return grown & ~mask


class Report(Protocol):
    """Anything that carries a report's type, confidence and pixel count."""

    type: str
    confidence: float
    pixels: int


def preference(r: Report) -> tuple[bool, float, int]:
    """Sort key of reports of one object from several views (largest = best): a named type
    over "unknown", then confidence (a view that cut it off is worth less), then pixels."""
    return (r.type != UNKNOWN, r.confidence, r.pixels)


@dataclass(frozen=True)
class Recognised:
    """One recognised object: reported type (or "unknown") and pose, pixel count, sim name
    (truth: traces and tests only); covariance (xx, xy, yy, m^2) of the position, yaw
    spread (rad; pi: rotationally symmetric, any yaw), confidence 0..1, and the measured
    footprint length, width and height (m: what the camera saw of it)."""

    type: str
    pose: Pose
    pixels: int
    truth: str
    cov_xy: tuple[float, float, float] = (0.0, 0.0, 0.0)
    yaw_sigma: float = 0.0
    confidence: float = 1.0
    size: tuple[float, float, float] = (0.0, 0.0, 0.0)

    @property
    def symmetric(self) -> bool:
        """Whether the yaw is meaningless (a nut seen from above)."""
        return self.yaw_sigma >= SYMMETRIC_YAW_SIGMA


@dataclass(frozen=True)
class Measurement:
    """What the camera alone makes of one object: footprint, verdict, whether it was cut off."""

    footprint: Footprint
    verdict: Verdict
    cut: bool
    report: Recognised


class Perception:
    """Turns an arm-camera frame into recognised objects."""

    def __init__(self, world) -> None:
        self.world = world
        self.last: list[Recognised] = []
        self.last_measurements: list[Measurement] = []
        self.render_ms = 0.0  # wall ms of the last frame's render (benchmarks)
        self._looks: tuple = (None, [], {})  # (catalogue, its appearances, them by name)

    # --- the camera's pose and the frame -------------------------------------------------
    def camera_pose(self) -> np.ndarray:
        """4x4 world pose of the arm camera from odometry and the arm's forward kinematics."""
        return (cam.base_in_world(*self.world.odometry.pose())
                @ cam.camera_in_base(self.world.robot.arm_q()))

    def _appearances(self) -> list:
        """The catalogue's `appearances` (what classify compares with), listed once per
        catalogue (a catalogue does not change); `_type` finds one by name."""
        cat = self.world.catalogue
        if self._looks[0] is not cat:
            types = cat.appearances()
            self._looks = (cat, types, {t.name: t for t in types})
        return self._looks[1]

    def _type(self, name: str):
        """The appearance (catalogue type) `name` of the listed ones (`catalogue[name]`)."""
        return self._looks[2][name]

    def _masks(self, seg: np.ndarray) -> list[tuple[str, int, int]]:
        """(name, body, pixels) of the objects in view (not the held one), by name."""
        counts = np.bincount(seg[seg >= 0]).tolist()  # pixels per body id (-1: no body)
        held = self.world.gripper.holding
        out = []
        for n, o in self.world.objects.items():
            b = o.body
            if b < len(counts) and counts[b] >= MIN_PIXELS and n != held:
                out.append((n, b, counts[b]))
        return sorted(out)

    def _bodies(self) -> list[int]:
        """The bodies whose pixels perception looks at: the objects but the held one (the
        renderer draws only where they can show, `ArmCamera.render_bodies`)."""
        held = self.world.gripper.holding
        return [o.body for n, o in sorted(self.world.objects.items()) if n != held]

    def visible(self, width: int = WIDTH, height: int = HEIGHT) -> dict[str, int]:
        """Sim object name -> pixel count in the current arm-camera view."""
        frame = self.world.camera.render_bodies(width, height, self._bodies())
        return {name: count for name, _, count in self._masks(frame.seg)}

    def observe(self, width: int = WIDTH, height: int = HEIGHT,
                support_z: float | None = None) -> list[Measurement]:
        """The camera alone: one frame, every object in view measured and classified.

        `support_z`: the height of the surface the objects stand on when the caller knows it
        (a table's height from the arena map, the platform plate's from the robot model);
        None measures it around each object."""
        t0 = time.perf_counter()
        frame = self.world.camera.render_bodies(width, height, self._bodies())
        self.render_ms = (time.perf_counter() - t0) * 1000
        k = cam.Intrinsics.from_fov(width, height)
        pose = self.camera_pose()
        types = self._appearances()
        out = []
        for name, body, count in self._masks(frame.seg):
            out.append(self._measure(frame, k, pose, types, name, body, count, support_z))
        self.last_measurements = out
        return out

    def perceive(self, width: int = WIDTH, height: int = HEIGHT,
                 support_z: float | None = None) -> list[Recognised]:
        """What the arm camera recognises now, with the fault profile applied on top
        (`support_z`: see `observe`)."""
        faults = self.world.faults
        types = sorted(self.world.catalogue.standard_types())
        out = []
        for meas in self.observe(width, height, support_z):
            r = meas.report
            name = r.truth
            # keyed by (object, where it stands, n-th sighting there): common random numbers;
            # the key is the only use of the truth here, never what is reported
            missed, reported, (dx, dy, dyaw) = faults.perception(
                name, self.world.object_place(name), r.type, types)
            if missed:
                self.world.fault_event("perception_miss", name, obj=name)
                continue
            if r.type == UNKNOWN:
                reported = UNKNOWN  # nothing to mistake
            elif reported != r.type:
                self.world.fault_event("misclassification", f"{name} as {reported}", obj=name)
            p = r.pose
            noisy = Pose(p.x + dx, p.y + dy, p.z, wrap(p.yaw + dyaw))
            out.append(replace(r, type=reported, pose=noisy))
        self.last = out
        return out

    # --- one object ----------------------------------------------------------------------
    def _measure(self, frame: cam.Frame, k: cam.Intrinsics, pose: np.ndarray,
                 types: list, name: str, body: int, count: int,
                 known_support: float | None) -> Measurement:
        seg, depth = frame.seg, frame.depth
        rows, cols = np.nonzero(seg == body)
        top, bottom = int(rows.min()), int(rows.max())
        left, right = int(cols.min()), int(cols.max())
        r0, r1 = max(top - RING_PX, 0), min(bottom + RING_PX, k.height - 1)
        c0, c1 = max(left - RING_PX, 0), min(right + RING_PX, k.width - 1)
        crop = seg[r0:r1 + 1, c0:c1 + 1]
        mask = crop == body
        back = ~mask & (crop >= 0)  # a peg on a plate stands on another object
        br, bc = np.nonzero(back)
        border = top == 0 or left == 0 or bottom == k.height - 1 or right == k.width - 1
        # The mask's pixels and the background's around it, back-projected at once.
        both = cam.back_project(depth, np.concatenate((rows, br + r0)),
                                np.concatenate((cols, bc + c0)), k, pose)
        points, background = both[:len(rows)], both[len(rows):]
        support = (support_height(points[:, 2], background[:, 2]) if known_support is None
                   else known_support)
        # Hidden in part: something standing up from the support (another object, a finger,
        # a platform rim) right beside the mask (the ring is background).
        beside = background[_ring(mask)[back]]
        occluded = bool((beside[:, 2] > support + OCCLUDER_M).any())
        pixel_m = median(depth[rows, cols]) / k.fx
        fp = measure(points, frame.rgb[rows, cols].astype(float), support, pixel_m)
        cut = bool(border or occluded)
        verdict = classify(fp, types, cut)
        if cut and verdict.type != UNKNOWN:
            size = self._type(verdict.type).size
            if fp.length * fp.width < MIN_CUT_SHARE * size[0] * size[1]:
                # Too little of it in view to place it: its type is a guess from a part.
                verdict = replace(verdict, type=UNKNOWN)
        border_xy = None
        if border:
            edge = ((rows == 0) | (cols == 0) | (rows == k.height - 1) | (cols == k.width - 1))
            border_xy = points[edge, :2].mean(axis=0)
        report = self._report(fp, verdict, name, count, pose[:2, 3], border_xy, cut)
        return Measurement(fp, verdict, cut, report)

    def _report(self, fp: Footprint, verdict: Verdict, name: str, count: int,
                eye_xy: np.ndarray, border_xy: np.ndarray | None, cut: bool) -> Recognised:
        """The pose report: the footprint sharpened by the classified type's catalogue entry."""
        x, y, yaw = fp.x, fp.y, fp.yaw
        quant = fp.pixel_m / 2
        var_along, var_across = quant ** 2, quant ** 2
        yaw_sigma = math.atan2(fp.pixel_m, max(fp.length, 1e-3))
        if verdict.type == UNKNOWN:
            z = fp.support_z + fp.height / 2
            confidence = 0.0
            if fp.elongation < ROUND_ELONGATION:
                yaw_sigma = SYMMETRIC_YAW_SIGMA
        else:
            otype = self._type(verdict.type)
            sx, sy, sz = otype.size
            z = fp.support_z + sz / 2
            c, s = math.cos(yaw), math.sin(yaw)
            for axis, seen, full in (((c, s), fp.length, sx), ((-s, c), fp.width, sy)):
                deficit = max(full - seen, 0.0)
                if deficit <= 0.0:
                    continue
                # The unseen part lies towards the border that cut the mask, else on the
                # far side from the camera.
                towards = (border_xy if border_xy is not None else
                           np.array([fp.x, fp.y]) * 2 - eye_xy) - np.array([fp.x, fp.y])
                sign = 1.0 if float(np.dot(towards, axis)) >= 0 else -1.0
                x += sign * axis[0] * deficit / 2
                y += sign * axis[1] * deficit / 2
                if axis == (c, s):
                    var_along += (deficit / 2) ** 2
                else:
                    var_across += (deficit / 2) ** 2
            confidence = min(1.0, (fp.length * fp.width) / (sx * sy))
            if cut:
                confidence *= CUT_CONFIDENCE
            if otype.shape == "cylinder" and otype.axis == "z":
                yaw, yaw_sigma = 0.0, SYMMETRIC_YAW_SIGMA
        c, s = math.cos(yaw), math.sin(yaw)
        cov = (c * c * var_along + s * s * var_across, c * s * (var_along - var_across),
               s * s * var_along + c * c * var_across)
        return Recognised(verdict.type, Pose(x, y, z, yaw), count, name, cov, yaw_sigma,
                          confidence, (fp.length, fp.width, fp.height))

