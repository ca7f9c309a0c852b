"""Analytic inverse kinematics of the youBot's 5-DOF arm, with an approach-pitch search.

Frame: the robot's base frame (floor under the base centre, x forward, z up).
J1 turns the arm's vertical plane; J2, J3, J4 form a planar 3-link chain in it;
J5 rolls the gripper about the tool axis. "Math" angles are zero in the candle
pose: theta1 = CANDLE1 - q1, theta2 = q2 - CANDLE2, theta3 = q3 - CANDLE3,
theta4 = q4 - CANDLE4, theta5 = CANDLE5 - q5. The approach pitch is the tool
axis' angle from straight up (pi = top-down, pi/2 = horizontal forward; negative
when reaching backwards over the robot). A 5-DOF arm cannot take every
orientation, so `solve` searches the pitch from top-down to horizontal and checks
every joint limit (Bullet's own IK ignores them).
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass
from functools import cache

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


def _planar(r: float, z: float, pitch: float, elbow: int) -> tuple[float, float, float] | None:
    """theta2..theta4 putting the TCP at (r, z) of the arm plane with the given pitch."""
    s, c = math.sin(pitch), math.cos(pitch)
    # Offset of the TCP from J4 in the arm plane: tool frame (WRIST_X, TOOL_LEN) rotated by pitch.
    wr = r - (m.WRIST_X * c + m.TOOL_LEN * s)
    wz = z - (-m.WRIST_X * s + m.TOOL_LEN * c)
    dr, dz = wr - m.SHOULDER_R, wz - m.SHOULDER_Z
    d2 = dr * dr + dz * dz
    l2, l3 = m.UPPER_ARM, m.FOREARM
    cos3 = (d2 - l2 * l2 - l3 * l3) / (2 * l2 * l3)
    if cos3 > 1 + _EPS or cos3 < -1 - _EPS:
        return None
    t3 = elbow * math.acos(max(-1.0, min(1.0, cos3)))
    t2 = math.atan2(dr, dz) - math.atan2(l3 * math.sin(t3), l2 + l3 * math.cos(t3))
    t4 = pitch - t2 - t3
    return t2, t3, t4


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


SOLVE_MEMO = 4096  # answers of `solve` kept per process


def _bits(v: float | None) -> str | None:
    """A float's exact value, -0.0 told from 0.0 (atan2 tells them apart)."""
    return None if v is None else float(v).hex()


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
    key = tuple(map(_bits, (x, y, z, yaw, pitch, min_z, jaw)))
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
    j1x, j1y = m.ARM_J1[0], m.ARM_J1[1]
    heading = math.atan2(y - j1y, x - j1x)
    dist = math.hypot(x - j1x, y - j1y)
    jaw_dir = np.array([math.cos(yaw + math.pi / 2), math.sin(yaw + math.pi / 2), 0.0])
    reach = m.SHOULDER_R + m.UPPER_ARM + m.FOREARM + m.TOOL_LEN
    dz = z - m.SHOULDER_Z
    if math.hypot(max(dist - m.SHOULDER_R, 0.0), dz) > reach + 1e-9:
        return IKResult(False, reason=f"out of reach: {math.hypot(dist, dz):.3f} m from the "
                        f"shoulder, at most {reach:.3f} m")
    reasons: list[str] = []
    tip_pts = _TIPS if jaw is None else tips(jaw)
    # Branch 1: face the target (r > 0); branch 2: face away and reach backwards (r < 0).
    for theta1, r, backwards in ((heading, dist, False), (wrap(heading + math.pi), -dist, True)):
        q1 = m.CANDLE[0] - theta1
        first_fail = ""
        if not LIMITS[0][0] - 1e-9 <= q1 <= LIMITS[0][1] + 1e-9:
            reasons.append(f"arm_joint_1 limit: heading {math.degrees(theta1):.1f} deg")
            continue
        for p in _pitches(pitch, backwards):
            for elbow in ((1, -1) if not backwards else (-1, 1)):
                sol = _planar(r, z, p, elbow)
                if sol is None:
                    first_fail = first_fail or f"out of reach at pitch {math.degrees(p):.0f} deg"
                    continue
                t2, t3, t4 = sol
                q4 = (q1, t2 + m.CANDLE[1], wrap(t3) + m.CANDLE[2], wrap(t4) + m.CANDLE[3])
                bad = within_limits((*q4, m.CANDLE[4]))
                if bad:
                    first_fail = first_fail or f"{bad} limit at pitch {math.degrees(p):.0f} deg"
                    continue
                prefix = _prefix(q4)
                q5 = _roll(q4, jaw_dir, prefix)
                if q5 is None:
                    first_fail = first_fail or "arm_joint_5 limit"
                    continue
                q = (*q4, q5)
                frames = [*prefix, *_wrist(prefix[-1], q5)]
                low = min(min(float(f[2, 3]) for f in frames[2:]),
                          float((frames[5] @ tip_pts)[2].min()) - TIP_MARGIN)
                if low < min_z - 1e-6:
                    first_fail = first_fail or (f"arm below {min_z:.3f} m at pitch "
                                                f"{math.degrees(p):.0f} deg")
                    continue
                return IKResult(True, tuple(float(v) for v in q), p)
        span = "the given pitch" if pitch is not None else "any pitch from top-down to horizontal"
        reasons.append(f"no solution at {span}; first: {first_fail}")
    # The facing branch's reason is the informative one unless J1 ruled it out.
    first = reasons[0]
    return IKResult(False, reason=reasons[1] if first.startswith("arm_joint_1") else first)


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
