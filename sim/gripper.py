"""Gripper: force-limited fingers; a grasp is confirmed by contacts of both fingers, then held.

`close()` drives both fingers towards 0 with the force limit. When they stop, if
both touch the same object, the object is held by a fixed constraint between the
palm and the object (dynamic mode) or follows the palm (kinematic mode); while
held, its collisions with the robot are off. `release()` opens the fingers and
lets go. `break_grasp()` is the grasp-slip fault.
"""

from __future__ import annotations

import numpy as np
import pybullet as p

from sim import model as m
from sim.control import DONE, IDLE, RUNNING, Control

CONTACT_DIST = 0.0015  # m: kinematic mode counts a finger as touching within this
STALL_STEPS = 24  # steps over which the fingers must not move for a move to count as finished
STALL_MOTION = 5e-4  # m: "not moving" over STALL_STEPS
HOLD_FORCE = 300.0  # N of the grasp constraint
HELD_JAW_TOL = 0.002  # m: a held object still sits between the fingers


class Gripper:
    """Two prismatic fingers and the grasp constraint; ticked by the World once per step."""

    def __init__(self, world) -> None:
        self.world = world
        self.robot = world.robot
        self.status = Control(IDLE)
        self.holding: str | None = None
        self._target = 0.0
        self._closing = False
        self._still = 0
        self._last = (0.0, 0.0)
        self._constraint: int | None = None
        self.rel: tuple[tuple[float, ...], tuple[float, ...]] | None = None
        self.lost = False
        self._held_body = -1
        self._held_q = (0.0, 0.0)

    # --- commands ----------------------------------------------------------------------
    def open(self, width: float | None = None) -> Control:
        """Open fully, or to a jaw `width` (m); does not release a held object (`release`)."""
        travel = self.robot.finger_travel
        if width is None:
            return self._move(travel, closing=False)
        q = min(travel, max(0.0, (width - m.FINGER_GAP_CLOSED) / 2))
        return self._move(q, closing=False)

    def close(self) -> Control:
        """Close with the force limit; grasp whatever both fingers end up touching."""
        return self._move(0.0, closing=True)

    def release(self, width: float | None = None) -> Control:
        """Let go of the held object and open (fully or to `width`)."""
        self._detach()
        return self.open(width)

    def width(self) -> float:
        """Jaw opening between the finger faces (m)."""
        ql, qr = self.robot.finger_q()
        return m.FINGER_GAP_CLOSED + ql + qr

    def finger_contacts(self, body: int | None = None) -> tuple[set[int], set[int]]:
        """Bodies touching the left and the right finger (optionally only `body`).

        While an object is held, Bullet ignores collisions between it and the robot
        (the grasp constraint links them), so contact is then read from the jaw: both
        fingers still stand where they closed on the object.
        """
        if self.holding is not None and (body is None or body == self._held_body):
            ql, qr = self.robot.finger_q()
            ok = max(abs(ql - self._held_q[0]), abs(qr - self._held_q[1])) < HELD_JAW_TOL
            return ({self._held_body}, {self._held_body}) if ok else (set(), set())
        bodies = self._candidates(body)
        return self._hits("gripper_finger_link_l", bodies), self._hits("gripper_finger_link_r",
                                                                       bodies)

    def _hits(self, finger: str, bodies: list[int]) -> set[int]:
        """Those of `bodies` within CONTACT_DIST of a finger link."""
        link = self.robot.link[finger]
        return {b for b in bodies
                if p.getClosestPoints(self.robot.body, b, CONTACT_DIST, link, -1,
                                      physicsClientId=self.world.client)}

    def break_grasp(self) -> None:
        """Drop the held object (fault): the constraint goes, the fingers stay."""
        if self.holding is not None:
            self._detach()
            self.lost = True

    # --- tick ---------------------------------------------------------------------------
    def update(self, dt: float) -> Control:
        """Advance the finger motion; on a finished close, try to grasp. Kinematic mode may
        advance several steps at once (dt a multiple of the world's step)."""
        if self.status.state != RUNNING:
            return self.status
        if self.world.mode == "kinematic":
            return self._kinematic_update(max(1, round(dt / self.world.dt)))
        q = self.robot.finger_q()
        # Stalled: less than STALL_MOTION over the last STALL_STEPS steps (fingers jitter a
        # little against an object in dynamic mode).
        self._still += 1
        if self._still >= STALL_STEPS:
            moved = max(abs(q[0] - self._last[0]), abs(q[1] - self._last[1]))
            if moved >= STALL_MOTION:
                self._still = 0
                self._last = q
        at_target = max(abs(q[0] - self._target), abs(q[1] - self._target)) < 2e-4
        if at_target or self._still >= STALL_STEPS:
            if self._closing:
                self._try_grasp()
            self.status = Control(DONE, progress=1.0)
        return self.status

    def steps_left(self) -> int | None:
        """Kinematic mode: steps until the running move ends (at its target, or STALL_STEPS
        after the fingers stopped on an object); 1 in dynamic mode; None when idle."""
        if self.status.state != RUNNING:
            return None
        if self.world.mode != "kinematic":
            return 1
        q = self.robot.finger_q()
        to_target = self._steps_to_target(q)
        stop = self._contact_step(q, to_target)
        if stop is None:
            return max(1, to_target)
        return max(1, stop + STALL_STEPS - self._still)

    # --- internals ----------------------------------------------------------------------
    def _steps_to_target(self, q: tuple[float, float]) -> int:
        per = m.FINGER_VELOCITY * self.world.dt
        d = max(abs(q[0] - self._target), abs(q[1] - self._target))
        return int((d - 2e-4) // per) + 1 if d >= 2e-4 else 0

    def _after(self, q: tuple[float, float], steps: int) -> float:
        """Finger position after `steps` kinematic steps from q towards the target."""
        step = m.FINGER_VELOCITY * self.world.dt * steps
        return q[0] + min(max(self._target - q[0], -step), step)  # np.clip's arithmetic

    def _contact_step(self, q: tuple[float, float], steps: int) -> int | None:
        """While closing on nothing: the first of the next `steps` steps whose finger
        position has both fingers on one object (the fingers stop there), or None. Contact
        only grows as the fingers close, so a bisection finds it."""
        if not self._closing or self.holding is not None:
            return None
        key = (self.world.steps, q, steps)
        if getattr(self, "_contact_cache", (None,))[0] == key:
            return self._contact_cache[1]

        # The candidates near the TCP do not move with the fingers: found once. Both fingers
        # touch one of them if the right finger touches one the left finger touches.
        bodies = self._candidates(None)

        def touching(k: int) -> bool:
            self.robot.set_finger_q(self._after(q, k))
            left = self._hits("gripper_finger_link_l", bodies)
            return bool(left) and bool(self._hits("gripper_finger_link_r", sorted(left)))

        found: int | None = None
        if touching(0):
            found = 0
        elif steps > 0 and touching(steps):
            lo, hi = 0, steps  # touching(lo) false, touching(hi) true
            while hi - lo > 1:
                mid = (lo + hi) // 2
                if touching(mid):
                    hi = mid
                else:
                    lo = mid
            found = hi
        self.robot.set_finger_q(q[0])
        self._contact_cache = (key, found)
        return found

    def _kinematic_update(self, n: int) -> Control:
        q = self.robot.finger_q()
        stop = self._contact_step(q, n)
        moved = n if stop is None else stop
        new = self._after(q, moved)
        if new != q[0]:
            self.robot.set_finger_q(new)
        self._still = self._still + n - moved if stop is not None else 0
        at_target = abs(new - self._target) < 2e-4
        if at_target or self._still >= STALL_STEPS:
            if self._closing:
                self._try_grasp()
            self.status = Control(DONE, progress=1.0)
        return self.status

    def follow(self) -> None:
        """Kinematic mode: put the held object where the palm carries it."""
        if self.holding is None or self.rel is None or self._constraint is not None:
            return
        pos, orn = self.robot.link_pose("gripper_palm_link")
        wp, wo = p.multiplyTransforms(pos, orn, *self.rel)
        body = self.world.objects[self.holding].body
        p.resetBasePositionAndOrientation(body, wp, wo, physicsClientId=self.world.client)

    def _move(self, target: float, closing: bool) -> Control:
        self._target = target
        self._closing = closing
        self._still = 0
        self._last = self.robot.finger_q()
        if self.world.mode == "dynamic":
            for j in self.robot.finger_joints:
                p.setJointMotorControl2(self.robot.body, j, p.POSITION_CONTROL,
                                        targetPosition=target, force=m.FINGER_EFFORT,
                                        maxVelocity=m.FINGER_VELOCITY,
                                        physicsClientId=self.world.client)
        self.status = Control(RUNNING)
        return self.status

    def _candidates(self, body: int | None) -> list[int]:
        if body is not None:
            return [body]
        tcp = self.world.arm.tcp_world()
        out = []
        for obj in self.world.objects.values():
            pos = self.world.body_position(obj.body)
            if np.linalg.norm(pos - tcp) < 0.2:
                out.append(obj.body)
        return out

    def _try_grasp(self) -> None:
        if self.holding is not None:
            return
        left, right = self.finger_contacts()
        both = sorted(left & right)
        if not both:
            return
        body = both[0]
        name = self.world.name_of(body)
        self._attach(name, body)

    def _attach(self, name: str, body: int) -> None:
        client = self.world.client
        self.world.handled.add(name)
        ppos, porn = self.robot.link_pose("gripper_palm_link")
        opos, oorn = p.getBasePositionAndOrientation(body, physicsClientId=client)
        inv = p.invertTransform(ppos, porn)
        self.rel = p.multiplyTransforms(*inv, opos, oorn)
        fingers = set(self.robot.finger_joints)
        for link in range(-1, p.getNumJoints(self.robot.body, physicsClientId=client)):
            if link not in fingers:  # the fingers keep touching it (the grasp monitor's contacts)
                p.setCollisionFilterPair(self.robot.body, body, link, -1, 0,
                                         physicsClientId=client)
        if self.world.mode == "dynamic":
            # A constraint's parent frame is given in the link's centre-of-mass frame, not
            # its URDF frame (the palm's inertial origin sits PALM_BOX[2] / 2 up the tool
            # axis): computed in the URDF frame, the object was held that far too low.
            cpos, corn = self.robot.link_com_pose("gripper_palm_link")
            rel_com = p.multiplyTransforms(*p.invertTransform(cpos, corn), opos, oorn)
            self._constraint = p.createConstraint(
                self.robot.body, self.robot.link["gripper_palm_link"], body, -1, p.JOINT_FIXED,
                (0, 0, 0), rel_com[0], (0, 0, 0), rel_com[1], physicsClientId=client)
            p.changeConstraint(self._constraint, maxForce=HOLD_FORCE, physicsClientId=client)
            p.changeDynamics(body, -1, activationState=p.ACTIVATION_STATE_WAKE_UP,
                             physicsClientId=client)
        self._held_body = body
        self._held_q = self.robot.finger_q()
        if self.world.mode == "dynamic":  # hold the fingers where they closed on the object
            for j, qj in zip(self.robot.finger_joints, self._held_q, strict=True):
                p.setJointMotorControl2(self.robot.body, j, p.POSITION_CONTROL,
                                        targetPosition=qj, force=m.FINGER_EFFORT,
                                        maxVelocity=m.FINGER_VELOCITY, physicsClientId=client)
        self.holding = name
        self.lost = False
        self.world.on_grasp(name)

    def _detach(self) -> None:
        if self.holding is None:
            return
        client = self.world.client
        body = self.world.objects[self.holding].body
        if self._constraint is not None:
            p.removeConstraint(self._constraint, physicsClientId=client)
            self._constraint = None
        for link in range(-1, p.getNumJoints(self.robot.body, physicsClientId=client)):
            p.setCollisionFilterPair(self.robot.body, body, link, -1, 1, physicsClientId=client)
        name = self.holding
        self.holding = None
        self.rel = None
        self.world.on_release(name)
