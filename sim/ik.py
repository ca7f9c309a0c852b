"""Analytic inverse kinematics of the youBot's 5-DOF arm, with an approach-pitch search.

Frame: the robot's base frame (floor under the base centre, x forward, z up).
J1 turns the arm's vertical plane; J2, J3, J4 form a planar 3-link chain in it;
J5 rolls the gripper about the tool axis. "Math" angles are zero in the candle
pose: theta1 = CANDLE1 - q1, theta2 = q2 - CANDLE2, theta3 = q3 - CANDLE3,
theta4 = q4 - CANDLE4, theta5 = CANDLE5 - q5. The approach pitch is the tool
axis' angle from straight up (pi = top-down, pi/2 = horizontal forward; negative
when reaching backwards over the robot). A 5-DOF arm cannot take every
orientation, so `solve` searches the pitch from top-down to horizontal and checks
every joint limit (Bullet's own IK ignores them). A candidate's height above the
support is checked in closed form with plain floats (`_lowest`); only the answer's
roll, and heights too near the support to decide in floats, take the numpy chain,
so the answers are those of the all-numpy search to the bit.
"""

from __future__ import annotations

import math
import struct
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from math import atan2, cos, sin

import numpy as np

from sim import model as m
from sim.angles import wrap

LIMITS = tuple((j.lower, j.upper) for j in m.ARM_JOINTS)
TIP_MARGIN = 0.003  # m the fingertips keep above `min_z`
_TIP_Z = m.TCP_Z + m.FINGERTIP_BEYOND_TCP
JAW_MAX = m.FINGER_GAP_CLOSED + 2 * m.FINGER_TRAVEL


def tips(jaw: float = JAW_MAX) -> np.ndarray:
    """Fingertip corners in the wrist frame for a jaw opening, as homogeneous columns."""
    inner = jaw / 2
    return np.array([[sx * m.FINGER_BOX[0] / 2, sy * y, _TIP_Z, 1.0]
                     for sx in (-1, 1) for sy in (-1, 1)
                     for y in (inner, inner + m.FINGER_BOX[1])]).T


_TIPS = tips()
_EPS = 1e-6
PITCH_STEP = math.radians(5.0)


@dataclass(frozen=True)
class IKResult:
    """An IK answer: `q` (URDF joint angles) and the pitch used, or `ok=False` and why."""

    ok: bool
    q: tuple[float, ...] = ()
    pitch: float = 0.0
    reason: str = ""


def _rot(axis: str, a: float) -> np.ndarray:
    c, s = math.cos(a), math.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


_BOTTOM = np.array([0.0, 0.0, 0.0, 1.0])


def _tf(rot: np.ndarray, xyz) -> np.ndarray:
    t = np.empty((4, 4))
    t[:3, :3] = rot
    t[:3, 3] = xyz
    t[3] = _BOTTOM
    return t


@cache
def _joint_static(spec: m.JointSpec) -> tuple[np.ndarray, str, float]:
    """A joint's fixed part, computed once: origin rotation, axis name, axis sign."""
    r, p, y = spec.rpy
    ax = np.asarray(spec.axis, dtype=float)
    k = int(np.argmax(np.abs(ax)))
    return _rot("z", y) @ _rot("y", p) @ _rot("x", r), "xyz"[k], float(ax[k])


def _joint_tf(spec: m.JointSpec, q: float) -> np.ndarray:
    rot, axis_name, sign = _joint_static(spec)
    return _tf(rot @ _rot(axis_name, q * sign), spec.origin)


@cache
def _mount_and_tool() -> tuple[np.ndarray, np.ndarray]:
    return (_tf(np.eye(3), (m.ARM_MOUNT[0], m.ARM_MOUNT[1], m.BASE_LINK_Z + m.ARM_MOUNT[2])),
            _tf(np.eye(3), (0.0, 0.0, m.TCP_Z)))


def _prefix(q4) -> list[np.ndarray]:
    """arm_link_0..arm_link_4 of the first four joints (what a roll search keeps fixed)."""
    t = _mount_and_tool()[0]
    out = [t]
    for spec, qi in zip(m.ARM_JOINTS[:4], q4, strict=True):
        t = t @ _joint_tf(spec, qi)
        out.append(t)
    return out


def _wrist(link4: np.ndarray, q5: float) -> list[np.ndarray]:
    """arm_link_5 and the tool centre point after arm_link_4."""
    t = link4 @ _joint_tf(m.ARM_JOINTS[4], q5)
    return [t, t @ _mount_and_tool()[1]]


def chain(q) -> list[np.ndarray]:
    """Transforms (base frame) of arm_link_0..arm_link_5 and the tool centre point."""
    prefix = _prefix(q[:4])
    return [*prefix, *_wrist(prefix[-1], q[4])]


def forward(q) -> tuple[np.ndarray, np.ndarray]:
    """Tool centre point position and gripper rotation (columns: x, jaw y, tool z)."""
    tcp = chain(q)[-1]
    return tcp[:3, 3].copy(), tcp[:3, :3].copy()


def within_limits(q, tol: float = 1e-4) -> str:
    """'' if every joint is within its limits, else the first offending joint's name."""
    for spec, qi in zip(m.ARM_JOINTS, q, strict=True):
        if qi < spec.lower - tol or qi > spec.upper + tol:
            return spec.name
    return ""


def _planar(r: float, z: float, pitch: float, sin_p: float, cos_p: float,
            elbows: tuple[int, int]) -> list[tuple[float, float, float]] | None:
    """theta2..theta4 putting the TCP at (r, z) of the arm plane with the given pitch (its
    sine and cosine given), one per elbow sign in `elbows`; None out of reach."""
    # Offset of the TCP from J4 in the arm plane: tool frame (WRIST_X, TOOL_LEN) rotated by pitch.
    wr = r - (m.WRIST_X * cos_p + m.TOOL_LEN * sin_p)
    wz = z - (-m.WRIST_X * sin_p + m.TOOL_LEN * cos_p)
    dr, dz = wr - m.SHOULDER_R, wz - m.SHOULDER_Z
    d2 = dr * dr + dz * dz
    l2, l3 = m.UPPER_ARM, m.FOREARM
    cos3 = (d2 - l2 * l2 - l3 * l3) / (2 * l2 * l3)
    if cos3 > 1 + _EPS or cos3 < -1 - _EPS:
        return None
    bend = math.acos(max(-1.0, min(1.0, cos3)))
    toward = math.atan2(dr, dz)
    out = []
    for elbow in elbows:
        t3 = elbow * bend
        t2 = toward - math.atan2(l3 * math.sin(t3), l2 + l3 * math.cos(t3))
        out.append((t2, t3, pitch - t2 - t3))
    return out


def _roll(q4: tuple[float, ...], jaw_dir: np.ndarray,
          prefix: list[np.ndarray] | None = None) -> float | None:
    """q5 that turns the jaw axis closest to `jaw_dir`, within limits (the jaw is symmetric);
    `prefix` is `_prefix(q4)` when the caller has it."""
    prefix = _prefix(q4) if prefix is None else prefix
    base = _wrist(prefix[-1], m.CANDLE[4])[0][:3, :3]
    d = base.T @ jaw_dir
    t5 = math.atan2(-d[0], d[1])
    lo, hi = LIMITS[4]
    mid = (lo + hi) / 2
    candidates = [m.CANDLE[4] - t5 + k * math.pi for k in range(-3, 4)]
    ok = [c for c in candidates if lo - 1e-9 <= c <= hi + 1e-9]
    return min(ok, key=lambda c: abs(c - mid)) if ok else None


def _pitches(pitch: float | None, backwards: bool) -> list[float]:
    if pitch is not None:
        return [pitch]
    n = round((math.pi / 2) / PITCH_STEP)
    forward_pitches = [math.pi - k * PITCH_STEP for k in range(n + 1)]
    return [-p for p in forward_pitches] if backwards else forward_pitches


@cache
def _searched(backwards: bool) -> tuple[tuple[float, float, float], ...]:
    """(pitch, sine, cosine) of `_pitches(None, backwards)`, computed once."""
    return tuple((p, math.sin(p), math.cos(p)) for p in _pitches(None, backwards))


_TOL = 1e-4  # `within_limits`' default tolerance
_J2, _J3, _J4 = m.ARM_JOINTS[1:4]


def _outside_234(q2: float, q3: float, q4: float) -> str:
    """`within_limits((q1, q2, q3, q4, CANDLE[4]))` for a q1 inside J1's limits (J5's candle
    angle is inside its own): J2..J4 checked in turn, spelled out."""
    if q2 < _J2.lower - _TOL or q2 > _J2.upper + _TOL:
        return _J2.name
    if q3 < _J3.lower - _TOL or q3 > _J3.upper + _TOL:
        return _J3.name
    if q4 < _J4.lower - _TOL or q4 > _J4.upper + _TOL:
        return _J4.name
    return ""


SOLVE_MEMO = 4096  # answers of `solve` kept per process


_PACK = struct.Struct("<7d").pack


def _bits(x: float, y: float, z: float, yaw: float, pitch: float | None, min_z: float,
          jaw: float | None) -> tuple[bytes, bool, bool]:
    """The arguments' exact values (-0.0 told from 0.0: atan2 tells them apart), a None
    pitch or jaw told from any number."""
    return (_PACK(x, y, z, yaw, 0.0 if pitch is None else pitch, min_z,
                  0.0 if jaw is None else jaw), pitch is None, jaw is None)


def solve(x: float, y: float, z: float, yaw: float = 0.0, pitch: float | None = None,
          min_z: float = 0.0, jaw: float | None = None) -> IKResult:
    """Joint angles putting the TCP at (x, y, z) (base frame), jaw closing along yaw + pi/2.

    `pitch` None searches from top-down to horizontal (both forwards and, for
    targets the arm must reach over its back, backwards). `min_z` is the support
    surface (the floor or a table top): no joint may go below it and the open
    fingertips (opened to `jaw` m, default fully) stay TIP_MARGIN above it.

    The answer is a pure function of the arguments: the last SOLVE_MEMO are kept per
    process, keyed by the arguments' exact bits (an unstage raises the same grasp
    points in the same 1 mm steps on every episode that staged the object alike).
    """
    key = _bits(x, y, z, yaw, pitch, min_z, jaw)
    if key in _SOLVED:
        _SOLVED.move_to_end(key)
        return _SOLVED[key]
    _SOLVED[key] = answer = _solve(x, y, z, yaw, pitch, min_z, jaw)
    if len(_SOLVED) > SOLVE_MEMO:
        _SOLVED.popitem(last=False)
    return answer


_SOLVED: OrderedDict[tuple, IKResult] = OrderedDict()


def _solve(x: float, y: float, z: float, yaw: float, pitch: float | None, min_z: float,
           jaw: float | None) -> IKResult:
    """`solve` without the memo."""
    # The jaw direction and the fingertips as numpy arrays only for the numpy chain (below).
    jaw_dir = None
    tip_y = _tip_reach(JAW_MAX if jaw is None else jaw)
    floor = min_z - 1e-6

    def branch(theta1: float, q1: float, r: float, backwards: bool) -> IKResult | str:
        nonlocal jaw_dir
        first_fail = ""
        jaw_in_plane = yaw + math.pi / 2 - theta1
        elbows = (1, -1) if not backwards else (-1, 1)
        for p, sin_p, cos_p in (_searched(backwards) if pitch is None
                                else ((pitch, math.sin(pitch), math.cos(pitch)),)):
            sols = _planar(r, z, p, sin_p, cos_p, elbows)
            if sols is None:
                first_fail = first_fail or f"out of reach at pitch {math.degrees(p):.0f} deg"
                continue
            for t2, t3, t4 in sols:
                t3, t4 = atan2(sin(t3), cos(t3)), atan2(sin(t4), cos(t4))  # wrap()
                q4 = (q1, t2 + m.CANDLE[1], t3 + m.CANDLE[2], t4 + m.CANDLE[3])
                bad = _outside_234(q4[1], q4[2], q4[3])
                if bad:
                    first_fail = first_fail or f"{bad} limit at pitch {math.degrees(p):.0f} deg"
                    continue
                # (`_roll` always finds a roll, see _ROLL_ALWAYS: the plain-float height needs
                # none; where it is too near the floor to decide, the numpy chain decides.)
                low, q5 = _lowest(t2, t3, t4, jaw_in_plane, tip_y), None
                if low is None or abs(low - floor) <= _LOW_SLACK:
                    prefix = _prefix(q4)
                    jaw_dir = _jaw_dir(yaw) if jaw_dir is None else jaw_dir
                    q5 = _roll(q4, jaw_dir, prefix)
                    if q5 is None:
                        first_fail = first_fail or "arm_joint_5 limit"
                        continue
                    low = _lowest_of_chain([*prefix, *_wrist(prefix[-1], q5)],
                                           _TIPS if jaw is None else tips(jaw))
                if low < floor:
                    first_fail = first_fail or (f"arm below {min_z:.3f} m at pitch "
                                                f"{math.degrees(p):.0f} deg")
                    continue
                q5 = _roll(q4, _jaw_dir(yaw)) if q5 is None else q5
                if q5 is None:
                    first_fail = first_fail or "arm_joint_5 limit"
                    continue
                return IKResult(True, tuple(float(v) for v in (*q4, q5)), p)
        return first_fail

    return _branch_search(x, y, z, pitch, branch)


Branch = Callable[[float, float, float, bool], "IKResult | str"]


def _jaw_dir(yaw: float) -> np.ndarray:
    """The direction the jaw closes along for a grasp yaw (base frame)."""
    return np.array([math.cos(yaw + math.pi / 2), math.sin(yaw + math.pi / 2), 0.0])


def _branch_search(x: float, y: float, z: float, pitch: float | None, branch: Branch) -> IKResult:
    """The reach test, then `branch(theta1, q1, r, backwards)` on each branch of the arm plane
    J1 can turn to: the answer it finds, or the first failure (a string) it met.

    Branch 1 faces the target (r > 0), branch 2 faces away and reaches backwards (r < 0).
    """
    j1x, j1y = m.ARM_J1[0], m.ARM_J1[1]
    heading = math.atan2(y - j1y, x - j1x)
    dist = math.hypot(x - j1x, y - j1y)
    reach = m.SHOULDER_R + m.UPPER_ARM + m.FOREARM + m.TOOL_LEN
    dz = z - m.SHOULDER_Z
    if math.hypot(max(dist - m.SHOULDER_R, 0.0), dz) > reach + 1e-9:
        return IKResult(False, reason=f"out of reach: {math.hypot(dist, dz):.3f} m from the "
                        f"shoulder, at most {reach:.3f} m")
    reasons: list[str] = []
    for theta1, r, backwards in ((heading, dist, False), (wrap(heading + math.pi), -dist, True)):
        q1 = m.CANDLE[0] - theta1
        if not LIMITS[0][0] - 1e-9 <= q1 <= LIMITS[0][1] + 1e-9:
            reasons.append(f"arm_joint_1 limit: heading {math.degrees(theta1):.1f} deg")
            continue
        found = branch(theta1, q1, r, backwards)
        if isinstance(found, IKResult):
            return found
        span = "the given pitch" if pitch is not None else "any pitch from top-down to horizontal"
        reasons.append(f"no solution at {span}; first: {found}")
    # The facing branch's reason is the informative one unless J1 ruled it out.
    first = reasons[0]
    return IKResult(False, reason=reasons[1] if first.startswith("arm_joint_1") else first)


def _lowest_of_chain(frames: list[np.ndarray], tip_pts: np.ndarray) -> float:
    """The lowest point of arm_link_2 onwards and the open fingertips (less TIP_MARGIN), from
    the transforms of `chain`: what `min_z` is checked against."""
    return min(min(float(f[2, 3]) for f in frames[2:]),
               float((frames[5] @ tip_pts)[2].min()) - TIP_MARGIN)


# J5's range is wider than pi, so `_roll` always finds a roll within limits (its candidates
# step by pi): the plain-float check below need not look for one.
_ROLL_ALWAYS = LIMITS[4][1] - LIMITS[4][0] > math.pi + 1e-6
if not _ROLL_ALWAYS:
    raise RuntimeError(f"arm_joint_5's range {LIMITS[4]} no longer exceeds pi: sim/ik.py's "
                       f"_solve must look for a roll before its plain-float height check")
_LOW_SLACK = 1e-9  # m: nearer than this to the floor, `_lowest` defers to the numpy chain
_ROLL_DEGENERATE = 1e-6  # the jaw direction this near the tool axis leaves the roll ill-posed


def _tip_reach(jaw: float) -> float:
    """How far the fingertip corners of `tips(jaw)` reach out along the jaw axis."""
    return max(abs(jaw / 2), abs(jaw / 2 + m.FINGER_BOX[1]))


def _lowest(t2: float, t3: float, t4: float, jaw_in_plane: float, tip_y: float) -> float | None:
    """`_lowest_of_chain` in closed form for the planar chain (math angles t2..t4, jaw
    direction `jaw_in_plane` from the arm plane's heading, fingertip half-span `tip_y`),
    equal to it up to rounding (~1e-15 m), or None where the roll is ill-posed.

    The arm's frames only turn about z before J2, so heights follow the planar angles:
    shoulder, elbow (+ UPPER_ARM cos t2), wrist (+ FOREARM cos(t2 + t3)), arm_link_5 and
    the TCP (tool axis at a = t2 + t3 + t4 from up). `_roll`'s angle t5 = atan2(-d0, d1) of
    the jaw direction in the wrist frame; the fingertip box is symmetric under a half turn
    about the tool axis, so which of t5's pi-spaced rolls `_roll` picks does not matter.
    """
    a = t2 + t3 + t4
    sa, ca = math.sin(a), math.cos(a)
    z3 = m.SHOULDER_Z + m.UPPER_ARM * math.cos(t2)
    z4 = z3 + m.FOREARM * math.cos(t2 + t3)
    z5 = z4 - m.WRIST_X * sa + m.WRIST_LEN * ca
    d0, d1 = math.cos(jaw_in_plane) * ca, math.sin(jaw_in_plane)
    if math.hypot(d0, d1) < _ROLL_DEGENERATE:
        return None
    t5 = math.atan2(-d0, d1)
    tip = (z5 + _TIP_Z * ca - abs(sa * math.cos(t5)) * m.FINGER_BOX[0] / 2
           - abs(sa * math.sin(t5)) * tip_y)
    return min(m.SHOULDER_Z, z3, z4, z5, z5 + m.TCP_Z * ca, tip - TIP_MARGIN)


def solve_approach(x: float, y: float, z: float, yaw: float = 0.0, back: float = 0.08,
                   min_z: float = 0.0, jaw: float | None = None) -> tuple[IKResult, IKResult]:
    """(pre, at): the grasp pose and a pre-pose `back` metres up the same approach axis.

    The pitch is searched (top-down first) for one at which both poses are
    reachable, so the last motion is a straight approach along the tool axis;
    failing that, the pre-pose is straight above the grasp pose at any pitch.
    """
    first = solve(x, y, z, yaw, None, min_z, jaw)
    if not first.ok:
        return first, first
    backwards = first.pitch < 0
    for pitch in _pitches(None, backwards):
        at = solve(x, y, z, yaw, pitch, min_z, jaw)
        if not at.ok:
            continue
        pos, rot = forward(at.q)
        px, py, pz = pos - rot[:, 2] * back
        pre = solve(px, py, pz, yaw, pitch, min_z, jaw)
        if pre.ok:
            return pre, at
    return solve(x, y, z + back, yaw, None, min_z, jaw), first
