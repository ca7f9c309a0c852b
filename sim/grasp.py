"""Where the tool centre point goes to grasp or set down an object (shared by placement and skills).

A top-down grasp closes the jaw across the object's narrow horizontal axis: the
gripper yaw equals the object's yaw (the jaw closes along yaw + pi/2). The TCP
goes to the object's centre height, but never so low that the fingertips touch
the supporting surface.
"""

from __future__ import annotations

from sim import model as m

JAW_CLEARANCE = 0.008  # m of jaw opening beyond the object on each side before a grasp
TIP_CLEARANCE = 0.006  # fingertips stay this far above the support surface
MIN_OVERLAP = 0.004  # the TCP stays at least this far below the object's top


def grasp_tcp_z(centre_z: float, height: float, support_z: float) -> float:
    """TCP height for a top-down grasp of an object of `height` whose centre is at centre_z."""
    lowest = support_z + m.FINGERTIP_BEYOND_TCP + TIP_CLEARANCE
    return max(centre_z, min(lowest, centre_z + height / 2 - MIN_OVERLAP))


def grasp_yaw(object_yaw: float) -> float:
    """Gripper yaw for a top-down grasp (the jaw closes across the object's y axis)."""
    return object_yaw


def release_tcp_z(support_z: float, height: float, held_offset_z: float = 0.0) -> float:
    """TCP height to set an object of `height` down on a surface at support_z (+ 5 mm)."""
    return support_z + height / 2 + 0.005 + held_offset_z


def open_width(object_width: float) -> float:
    """Jaw opening before grasping an object `object_width` wide (capped at the full jaw)."""
    return min(m.FINGER_GAP_CLOSED + 2 * m.FINGER_TRAVEL, object_width + 2 * JAW_CLEARANCE)


def jaw_envelope(object_width: float) -> float:
    """Width the open fingers take around an object (outer faces of both fingers)."""
    return open_width(object_width) + 2 * m.FINGER_BOX[1]
