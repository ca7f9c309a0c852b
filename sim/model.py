"""The youBot's numbers in one place (from shared/reference/youbot.md): URDF, IK and tests use them.

Units: metres, kilograms, radians. Arm joint angles use the URDF convention
(zero = folded rest pose); `ARM_OFFSETS` map them to "math" angles that are zero
in the upright candle pose (see `sim.ik`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

# --- base -------------------------------------------------------------------------
BASE_FOOTPRINT = (0.58, 0.38)  # visual box x, y
# The body's visual box ends under the rear plate's top (0.136 m): at 0.14 m tall it reached
# 0.154 m, and its top face hid everything on the platform lower than 1.8 cm from the arm
# camera (an M20 on any slot was never seen, a rod showed 2 mm of its top).
BASE_VISUAL_HEIGHT = 0.10
BASE_COLLISION = (0.570, 0.360, 0.100)  # centred on base_link
BASE_LINK_Z = 0.084  # base_link above the floor (box spans 0.034 .. 0.134)
BASE_MASS = 21.0
WHEEL_POSITIONS = ((0.228, 0.158), (0.228, -0.158), (-0.228, 0.158), (-0.228, -0.158))
WHEEL_Z = -0.034
WHEEL_RADIUS = 0.0475
WHEEL_WIDTH = 0.06
BASE_MAX_SPEED = 0.8  # m/s, hardware
BASE_NAV_SPEED = 0.4  # m/s, used by the controller
BASE_MAX_YAW_RATE = 1.0  # rad/s
BASE_FORCE = 400.0  # N, bound of the virtual x / y joints' motors
BASE_TORQUE = 150.0  # N*m, bound of the virtual yaw joint's motor

ARM_MOUNT = (0.143, 0.0, 0.046)  # arm_link_0 on base_link
PLATFORM_PLATE = (-0.159, 0.0, 0.046)  # rear plate on base_link
PLATFORM_SIZE = (0.20, 0.34, 0.012)  # plate box
# Slot centres on the plate (x, y in base_link; left = +y).
SLOT_XY: dict[str, tuple[float, float]] = {
    "platform-left": (-0.16, 0.105),
    "platform-middle": (-0.16, 0.0),
    "platform-right": (-0.16, -0.105),
}
SLOT_HALF = (0.07, 0.05)  # half extents of a slot region (x, y)
SLOT_LIP = (0.004, 0.012)  # thickness, height of the rims beside each slot (keep rods put)
LASER_FRONT = (0.30, 0.0, -0.03)  # on base_link
LASER_BACK = (-0.30, 0.0, -0.03)
LASER_RAYS = 181
LASER_RANGE = 5.6


# --- arm ----------------------------------------------------------------------------
@dataclass(frozen=True)
class JointSpec:
    """One revolute arm joint: origin from its parent, axis sign, limits, effort."""

    name: str
    origin: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    lower: float
    upper: float
    effort: float


CANDLE = (2.9496, 1.1345, -2.5482, 1.7890, 2.9234)
ARM_VELOCITY = math.pi / 2  # rad/s on every joint
ARM_JOINTS: tuple[JointSpec, ...] = (
    JointSpec("arm_joint_1", (0.024, 0.0, 0.096), (0.0, 0.0, CANDLE[0]), (0, 0, -1),
              0.0, 5.8992, 9.5),
    JointSpec("arm_joint_2", (0.033, 0.0, 0.019), (0.0, -CANDLE[1], 0.0), (0, 1, 0),
              0.0, 2.7053, 9.5),
    JointSpec("arm_joint_3", (0.0, 0.0, 0.155), (0.0, -CANDLE[2], 0.0), (0, 1, 0),
              -5.1836, 0.0, 6.0),
    JointSpec("arm_joint_4", (0.0, 0.0, 0.135), (0.0, -CANDLE[3], 0.0), (0, 1, 0),
              0.0, 3.5779, 2.0),
    JointSpec("arm_joint_5", (-0.002, 0.0, 0.130), (0.0, 0.0, CANDLE[4]), (0, 0, -1),
              0.0, 5.8469, 1.0),
)
ARM_MASSES = (0.961, 1.390, 1.318, 0.821, 0.769, 0.687)  # links 0..5
# Collision/visual cylinders of links 1..4 (radius, length along z from the joint).
ARM_LINK_SHAPES = ((0.045, 0.10), (0.035, 0.155), (0.032, 0.135), (0.030, 0.10))
ARM_LINK0_BOX = (0.16, 0.12, 0.10)  # arm_link_0 mount block (centred 0.05 above mount)

# --- gripper ------------------------------------------------------------------------
PALM_BOX = (0.050, 0.094, 0.054)  # x, y, z; spans z 0 .. 0.054 beyond the wrist frame
PALM_MASS = 0.199
FINGER_BOX = (0.020, 0.014, 0.046)  # width x, thickness y (jaw direction), length z
FINGER_MASS = 0.010
STOCK_FINGER_TRAVEL = 0.0115  # stock youBot: each finger 0 .. 0.0115 (23 mm jaw)
# The simulated robot carries the wider custom fingers RoboCup@Work teams fitted: the
# stock 23 mm jaw cannot take the 40 mm profiles or the 46 mm M30 nut (objects.yaml).
# `youbot_urdf(finger_travel=STOCK_FINGER_TRAVEL)` builds the stock gripper.
FINGER_TRAVEL = 0.030  # each finger 0 .. 0.030 (60 mm jaw: room for tilted approaches)
FINGER_EFFORT = 20.0  # N, force limit of each finger
FINGER_VELOCITY = 0.02  # m/s
# Inner gap between the fingers when closed (q = 0); open = closed + 2 * travel.
FINGER_GAP_CLOSED = 0.0
FINGERTIP_BEYOND_TCP = 0.006  # the fingertips reach this far past the tool centre point
TCP_Z = PALM_BOX[2] + FINGER_BOX[2] - FINGERTIP_BEYOND_TCP  # TCP beyond the wrist frame
CAMERA_MOUNT = (0.045, 0.0, 0.03)  # on the palm, looking along the tool axis
CAMERA_FOV_DEG = 60.0

# Kinematic chain numbers derived from the above (base frame = floor under base centre).
ARM_J1 = (ARM_MOUNT[0] + ARM_JOINTS[0].origin[0], 0.0,
          BASE_LINK_Z + ARM_MOUNT[2] + ARM_JOINTS[0].origin[2])
SHOULDER_R = ARM_JOINTS[1].origin[0]  # 0.033 out from the J1 axis
SHOULDER_Z = ARM_J1[2] + ARM_JOINTS[1].origin[2]  # about 0.245 above the floor
UPPER_ARM = ARM_JOINTS[2].origin[2]  # 0.155
FOREARM = ARM_JOINTS[3].origin[2]  # 0.135
WRIST_X = ARM_JOINTS[4].origin[0]  # -0.002
WRIST_LEN = ARM_JOINTS[4].origin[2]  # 0.130
TOOL_LEN = WRIST_LEN + TCP_Z  # J4 -> tool centre point


def slot_height() -> float:
    """Height of the platform plate's top surface above the floor."""
    return BASE_LINK_Z + PLATFORM_PLATE[2] + PLATFORM_SIZE[2] / 2
