"""`ik._solve` (plain-float heights, both elbows from one reach test) gives exactly the answers
of the all-numpy solver it replaced, kept here as the reference: same joint angles, pitch and
failure reason, to the bit, over random targets reachable and not, both branches, with and
without a pitch, `min_z` and `jaw`, and on the cases its shortcuts hand back to the numpy chain."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from sim import ik
from sim import model as m
from sim.angles import wrap


def _planar_reference(r: float, z: float, pitch: float, elbow: int):
    """theta2..theta4 as first called: one elbow per call, the pitch's sine taken there."""
    sols = ik._planar(r, z, pitch, math.sin(pitch), math.cos(pitch), (elbow,))
    return None if sols is None else sols[0]


def _solve_reference(x, y, z, yaw, pitch, min_z, jaw) -> ik.IKResult:
    """`ik._solve` as first written: the numpy forward chain for every candidate pose (the
    reach test and the branches around it, `ik._branch_search`, are unchanged)."""
    jaw_dir = np.array([math.cos(yaw + math.pi / 2), math.sin(yaw + math.pi / 2), 0.0])
    tip_pts = ik.tips() if jaw is None else ik.tips(jaw)

    def branch(theta1: float, q1: float, r: float, backwards: bool) -> ik.IKResult | str:
        first_fail = ""
        pitches = [pitch] if pitch is not None else [
            s * (math.pi - k * ik.PITCH_STEP) for s in ((-1,) if backwards else (1,))
            for k in range(round((math.pi / 2) / ik.PITCH_STEP) + 1)]
        for p in pitches:
            for elbow in ((1, -1) if not backwards else (-1, 1)):
                sol = _planar_reference(r, z, p, elbow)
                if sol is None:
                    first_fail = first_fail or f"out of reach at pitch {math.degrees(p):.0f} deg"
                    continue
                t2, t3, t4 = sol
                q4 = (q1, t2 + m.CANDLE[1], wrap(t3) + m.CANDLE[2], wrap(t4) + m.CANDLE[3])
                bad = ik.within_limits((*q4, m.CANDLE[4]))
                if bad:
                    first_fail = first_fail or f"{bad} limit at pitch {math.degrees(p):.0f} deg"
                    continue
                prefix = ik._prefix(q4)
                q5 = ik._roll(q4, jaw_dir, prefix)
                if q5 is None:
                    first_fail = first_fail or "arm_joint_5 limit"
                    continue
                q = (*q4, q5)
                frames = [*prefix, *ik._wrist(prefix[-1], q5)]
                low = min(min(float(f[2, 3]) for f in frames[2:]),
                          float((frames[5] @ tip_pts)[2].min()) - ik.TIP_MARGIN)
                if low < min_z - 1e-6:
                    first_fail = first_fail or (f"arm below {min_z:.3f} m at pitch "
                                                f"{math.degrees(p):.0f} deg")
                    continue
                return ik.IKResult(True, tuple(float(v) for v in q), p)
        return first_fail

    return ik._branch_search(x, y, z, pitch, branch)


def _random_targets(n: int, seed: int) -> list[tuple]:
    rng = random.Random(seed)
    out = []
    for _ in range(n):
        pitch = rng.choice([None, None, None, rng.uniform(-math.pi, math.pi), math.pi, -math.pi,
                            math.pi / 2, -math.pi / 2])
        out.append((rng.uniform(-0.6, 0.7), rng.uniform(-0.6, 0.6), rng.uniform(-0.1, 0.7),
                    rng.uniform(-4.0, 4.0), pitch, rng.choice([0.0, rng.uniform(0.0, 0.3)]),
                    rng.choice([None, rng.uniform(0.0, 0.06)])))
    return out


def _near_targets(n: int, seed: int) -> list[tuple]:
    """Targets where the arm works: over the platform slots and in front, low over a support."""
    rng = random.Random(seed)
    plate = m.slot_height()
    out = []
    for _ in range(n):
        sx, sy = rng.choice(list(m.SLOT_XY.values()))
        bx, by = rng.choice([(sx, sy), (rng.uniform(0.3, 0.5), rng.uniform(-0.15, 0.15))])
        support = plate if (bx, by) == (sx, sy) else rng.choice([0.0, 0.05, 0.10, 0.15])
        out.append((bx + rng.uniform(-0.04, 0.04), by + rng.uniform(-0.04, 0.04),
                    support + rng.uniform(0.0, 0.05), rng.uniform(-math.pi, math.pi), None,
                    support, rng.choice([None, rng.uniform(0.01, 0.06)])))
    return out


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_solve_equals_the_numpy_reference(seed: int) -> None:
    targets = _random_targets(1500, seed) + _near_targets(1500, seed)
    answers = [ik._solve(*t) for t in targets]
    for t, got in zip(targets, answers, strict=True):
        assert got == _solve_reference(*t), t
    # The targets cover successes of both branches and every kind of failure.
    assert {a.pitch > 0 for a in answers if a.ok} == {True, False}
    reasons = " ".join(a.reason for a in answers)
    for kind in ("out of reach:", "out of reach at pitch", "limit at pitch", "arm below"):
        assert kind in reasons, kind
    assert sum(a.ok for a in answers) > 500


def test_heights_near_the_floor_and_an_ill_posed_roll_go_to_the_numpy_chain(monkeypatch) -> None:
    """`min_z` right at an answer's lowest point (the plain-float height is too near to decide)
    and a horizontal tool with the jaw along the arm plane (no roll turns the jaw there):
    both decided by the numpy chain, as the reference does."""
    chained = []
    monkeypatch.setattr(ik, "_lowest_of_chain",
                        lambda *a, f=ik._lowest_of_chain: chained.append(1) or f(*a))
    rng = random.Random(5)
    for t in _near_targets(300, 5):
        res = ik._solve(*t)
        if not res.ok:
            continue
        frames = ik.chain(res.q)
        low = min(min(float(f[2, 3]) for f in frames[2:]),
                  float((frames[5] @ (ik._TIPS if t[6] is None else ik.tips(t[6])))[2].min())
                  - ik.TIP_MARGIN)
        for min_z in (low + 1e-6, math.nextafter(low + 1e-6, 1.0), low + 1e-6 - 1e-12,
                      low + 1e-6 + rng.uniform(-1e-9, 1e-9)):
            at = (*t[:5], min_z, t[6])
            assert ik._solve(*at) == _solve_reference(*at), at
    assert chained
    chained.clear()
    for x, z in ((0.3, 0.2), (0.35, 0.2), (0.45, 0.35)):
        heading = math.atan2(0.05, x - m.ARM_J1[0])
        at = (x, 0.05, z, heading - math.pi / 2, math.pi / 2, 0.0, None)
        assert ik._solve(*at) == _solve_reference(*at), at
        assert ik._solve(*at).ok
    assert chained


def test_closed_form_heights_equal_the_chain() -> None:
    """`_lowest` against `_lowest_of_chain` for random joint angles in the limits."""
    rng = np.random.default_rng(3)
    compared = 0
    for _ in range(3000):
        q4 = tuple(float(rng.uniform(lo, hi)) for lo, hi in ik.LIMITS[:4])
        yaw = float(rng.uniform(-math.pi, math.pi))
        jaw = float(rng.uniform(0.0, ik.JAW_MAX))
        jaw_dir = np.array([math.cos(yaw + math.pi / 2), math.sin(yaw + math.pi / 2), 0.0])
        prefix = ik._prefix(q4)
        q5 = ik._roll(q4, jaw_dir, prefix)
        want = ik._lowest_of_chain([*prefix, *ik._wrist(prefix[-1], q5)], ik.tips(jaw))
        t2, t3, t4 = q4[1] - m.CANDLE[1], q4[2] - m.CANDLE[2], q4[3] - m.CANDLE[3]
        got = ik._lowest(t2, t3, t4, yaw + math.pi / 2 - (m.CANDLE[0] - q4[0]),
                         ik._tip_reach(jaw))
        if got is not None:
            assert got == pytest.approx(want, abs=1e-12)
            compared += 1
    assert compared > 2900
