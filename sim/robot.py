"""The youBot body in one PyBullet client: joint and link indices, base pose, slot poses.

`Robot` loads the generated URDF (`sim.urdf`) with a fixed root (the virtual x / y /
yaw joints move the base) and offers read/write access the controllers and
sensors share. It holds no control logic.
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as p

from sim import model as m
from sim.urdf import write_urdf

SLOTS: tuple[str, ...] = tuple(m.SLOT_XY)
BASE_JOINTS = ("base_x_joint", "base_y_joint", "base_yaw_joint")
ARM_JOINT_NAMES = tuple(j.name for j in m.ARM_JOINTS)
FINGER_JOINTS = ("gripper_finger_joint_l", "gripper_finger_joint_r")
_ZERO_VEL = [[0.0]] * 8  # targetVelocities rows for resetJointStatesMultiDof


_URDF_DIR: tempfile.TemporaryDirectory | None = None  # this process's, removed at exit
_URDFS: dict[float, Path] = {}


def _urdf_file(finger_travel: float) -> Path:
    """The generated URDF for `finger_travel`, written once per process (every world of a
    sweep loads the same text)."""
    global _URDF_DIR
    path = _URDFS.get(finger_travel)
    if path is None or not path.is_file():
        if _URDF_DIR is None or not Path(_URDF_DIR.name).is_dir():
            _URDF_DIR = tempfile.TemporaryDirectory(prefix="youbot-urdf-")
        path = write_urdf(Path(_URDF_DIR.name) / f"youbot-{len(_URDFS)}.urdf", finger_travel)
        _URDFS[finger_travel] = path
    return path


@dataclass(frozen=True)
class Pose:
    """Position of a centre in the world and its yaw (rad)."""

    x: float
    y: float
    z: float
    yaw: float = 0.0


def yaw_of(quat) -> float:
    """Yaw (about world z) of the body x axis of a quaternion."""
    x, y, z, w = quat
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


class Robot:
    """The loaded youBot: indices by name, base pose, arm and finger joint access."""

    def __init__(self, client: int, finger_travel: float = m.FINGER_TRAVEL) -> None:
        self.client = client
        self.finger_travel = finger_travel
        self.body = p.loadURDF(str(_urdf_file(finger_travel)), useFixedBase=True,
                               physicsClientId=client)
        self.joint: dict[str, int] = {}
        self.link: dict[str, int] = {"odom": -1}
        for j in range(p.getNumJoints(self.body, physicsClientId=client)):
            info = p.getJointInfo(self.body, j, physicsClientId=client)
            self.joint[info[1].decode()] = j
            self.link[info[12].decode()] = j
        self.base_joints = [self.joint[n] for n in BASE_JOINTS]
        self.arm_joints = [self.joint[n] for n in ARM_JOINT_NAMES]
        self.finger_joints = [self.joint[n] for n in FINGER_JOINTS]
        for j in range(p.getNumJoints(self.body, physicsClientId=client)):
            # Disable the default velocity motors; controllers set their own.
            p.setJointMotorControl2(self.body, j, p.VELOCITY_CONTROL, force=0.0,
                                    physicsClientId=client)
            p.changeDynamics(self.body, j, linearDamping=0.0, angularDamping=0.0,
                             jointDamping=0.0, physicsClientId=client)
        for name in ("gripper_finger_link_l", "gripper_finger_link_r"):
            p.changeDynamics(self.body, self.link[name], lateralFriction=1.5,
                             physicsClientId=client)
        # What PyBullet returned for the joint states and link frames since the last write:
        # every joint write goes through this class, and physics steps call `forget()`, so
        # a read between two writes returns the same values without asking PyBullet again.
        self._states: dict[str, tuple] = {}
        self._links: dict[str, tuple] = {}
        # Links whose frame only the base joints move (their ancestors): an arm or a finger
        # write leaves them where they are.
        parent = {j: p.getJointInfo(self.body, j, physicsClientId=client)[16]
                  for j in range(p.getNumJoints(self.body, physicsClientId=client))}
        base = set(self.base_joints)

        def base_only(j: int) -> bool:
            while j >= 0:
                if j not in base:
                    return False
                j = parent[j]
            return True

        self._base_links = frozenset(n for n, j in self.link.items() if base_only(j))

    def forget(self) -> None:
        """Drop the remembered joint states and link frames (after a physics step, which
        moves the joints outside this class)."""
        self._states.clear()
        self._links.clear()

    def _moved(self, group: str) -> None:
        """The joints of `group` (arm or fingers) were written: their states and every link
        frame below them are stale; the base's states and frames are not."""
        self._states.pop(group, None)
        self._links = {n: st for n, st in self._links.items() if n in self._base_links}

    def _joint_states(self, group: str, joints: list[int]) -> tuple:
        states = self._states.get(group)
        if states is None:
            states = tuple(p.getJointStates(self.body, joints, physicsClientId=self.client))
            self._states[group] = states
        return states

    # --- base -----------------------------------------------------------------------
    def base_pose(self) -> tuple[float, float, float]:
        """(x, y, theta) of the base centre in the world."""
        states = self._joint_states("base", self.base_joints)
        return (states[0][0], states[1][0], math.atan2(math.sin(states[2][0]),
                                                       math.cos(states[2][0])))

    def base_velocity(self) -> tuple[float, float, float]:
        """(vx, vy, wz) in the world frame."""
        states = self._joint_states("base", self.base_joints)
        return (states[0][1], states[1][1], states[2][1])

    def set_base_pose(self, x: float, y: float, theta: float) -> None:
        """Teleport the base (set-up, kinematic mode); velocities are zeroed."""
        # One batched call (3x fewer pybullet round trips; same joint states as
        # resetJointState per joint).
        self.forget()
        p.resetJointStatesMultiDof(self.body, self.base_joints,
                                   targetValues=[[float(x)], [float(y)], [float(theta)]],
                                   targetVelocities=_ZERO_VEL[:3], physicsClientId=self.client)

    def base_to_world(self, bx: float, by: float, bz: float = 0.0) -> tuple[float, float, float]:
        """A point in the base frame (floor under the base centre) in world coordinates."""
        x, y, th = self.base_pose()
        c, s = math.cos(th), math.sin(th)
        return (x + c * bx - s * by, y + s * bx + c * by, bz)

    def world_to_base(self, wx: float, wy: float, wz: float = 0.0,
                      pose: tuple[float, float, float] | None = None) -> tuple[float, float, float]:
        """A world point in the base frame (`pose`: the base pose, when the caller has it)."""
        x, y, th = self.base_pose() if pose is None else pose
        c, s = math.cos(th), math.sin(th)
        dx, dy = wx - x, wy - y
        return (c * dx + s * dy, -s * dx + c * dy, wz)

    def slot_pose(self, slot: str) -> Pose:
        """World pose of a platform slot's centre on the plate's top surface."""
        if slot not in m.SLOT_XY:
            raise KeyError(f"unknown platform slot {slot!r}; known: {', '.join(SLOTS)}")
        sx, sy = m.SLOT_XY[slot]
        x, y, z = self.base_to_world(sx, sy, m.slot_height())
        return Pose(x, y, z, self.base_pose()[2])

    # --- arm and fingers ------------------------------------------------------------
    def arm_q(self) -> tuple[float, ...]:
        """The five arm joint angles (URDF convention)."""
        return tuple(s[0] for s in self._joint_states("arm", self.arm_joints))

    def set_arm_q(self, q) -> None:
        """Set the arm joints directly (set-up, kinematic mode)."""
        values = [[float(v)] for v in q]
        if len(values) != len(self.arm_joints):
            raise ValueError(f"set_arm_q: {len(values)} values for {len(self.arm_joints)} joints")
        self._moved("arm")
        p.resetJointStatesMultiDof(self.body, self.arm_joints, targetValues=values,
                                   targetVelocities=_ZERO_VEL[:len(values)],
                                   physicsClientId=self.client)

    def finger_q(self) -> tuple[float, float]:
        """Left and right finger positions (0 closed .. travel open)."""
        states = self._joint_states("fingers", self.finger_joints)
        return (states[0][0], states[1][0])

    def set_finger_q(self, q: float) -> None:
        """Set both fingers directly (one batched call: the same joint states as
        resetJointState per finger)."""
        self._moved("fingers")
        q = float(q)
        p.resetJointStatesMultiDof(self.body, self.finger_joints, targetValues=[[q], [q]],
                                   targetVelocities=_ZERO_VEL[:2], physicsClientId=self.client)

    def link_pose(self, name: str) -> tuple[np.ndarray, tuple[float, ...]]:
        """World position and orientation (quaternion) of a link frame."""
        st = self._link_state(name)
        return np.array(st[4]), st[5]

    def link_com_pose(self, name: str) -> tuple[np.ndarray, tuple[float, ...]]:
        """World position and orientation of a link's centre-of-mass (inertial) frame: the
        frame PyBullet's constraints and dynamics refer to (`link_pose` is the URDF frame)."""
        st = self._link_state(name)
        return np.array(st[0]), st[1]

    def _link_state(self, name: str) -> tuple:
        st = self._links.get(name)
        if st is None:
            st = p.getLinkState(self.body, self.link[name], computeForwardKinematics=True,
                                physicsClientId=self.client)
            self._links[name] = st
        return st

    def joint_values(self) -> list[float]:
        """Every non-fixed joint's position (for state hashes)."""
        out = []
        for j in (*self.base_joints, *self.arm_joints, *self.finger_joints):
            out.append(p.getJointState(self.body, j, physicsClientId=self.client)[0])
        return out
