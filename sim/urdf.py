"""Generate the youBot URDF text from the constants in `sim.model` (one source of numbers).

The base is a box on three virtual joints (prismatic x, prismatic y, continuous
yaw) driven by velocity control; the wheels are visual only. The arm is the
5-DOF chain of the real robot with its limits, efforts, masses and pi/2 rad/s
velocity limit; the gripper has two prismatic fingers; the rear plate carries
three slots; the arm camera and the two laser scanners are fixed frames.
"""

from __future__ import annotations

from pathlib import Path

from sim import model as m

GREY = "0.55 0.55 0.58 1"
ORANGE = "0.95 0.55 0.1 1"
DARK = "0.15 0.15 0.15 1"


def _v(values: tuple[float, ...] | list[float]) -> str:
    return " ".join(f"{float(v):.6g}" for v in values)


def _mat(rgba: str) -> str:
    return "rgba_" + rgba.replace(" ", "_").replace(".", "")


def _box_inertia(mass: float, size: tuple[float, float, float]) -> tuple[float, float, float]:
    x, y, z = size
    return (mass * (y * y + z * z) / 12, mass * (x * x + z * z) / 12, mass * (x * x + y * y) / 12)


def _inertial(mass: float, size: tuple[float, float, float], xyz=(0.0, 0.0, 0.0)) -> str:
    ixx, iyy, izz = _box_inertia(mass, size)
    return (f'<inertial><origin xyz="{_v(xyz)}"/><mass value="{mass:.6g}"/>'
            f'<inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>'
            f"</inertial>")


def _box(size, xyz=(0.0, 0.0, 0.0), rgba: str | None = GREY, collide: bool = True) -> str:
    geom = f'<geometry><box size="{_v(size)}"/></geometry>'
    out = ""
    if rgba:
        out += (f'<visual><origin xyz="{_v(xyz)}"/>{geom}'
                f'<material name="{_mat(rgba)}"><color rgba="{rgba}"/></material></visual>')
    if collide:
        out += f'<collision><origin xyz="{_v(xyz)}"/>{geom}</collision>'
    return out


def _cylinder(radius: float, length: float, xyz, rpy=(0.0, 0.0, 0.0), rgba: str = ORANGE,
              collide: bool = True) -> str:
    geom = f'<geometry><cylinder radius="{radius:.6g}" length="{length:.6g}"/></geometry>'
    origin = f'<origin xyz="{_v(xyz)}" rpy="{_v(rpy)}"/>'
    out = (f"<visual>{origin}{geom}"
           f'<material name="{_mat(rgba)}"><color rgba="{rgba}"/></material></visual>')
    if collide:
        out += f"<collision>{origin}{geom}</collision>"
    return out


def _link(name: str, body: str = "", inertial: str = "") -> str:
    return f'<link name="{name}">{inertial}{body}</link>'


def _joint(name: str, kind: str, parent: str, child: str, xyz=(0.0, 0.0, 0.0),
           rpy=(0.0, 0.0, 0.0), axis=None, limit: str = "") -> str:
    ax = f'<axis xyz="{_v(axis)}"/>' if axis is not None else ""
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="{_v(xyz)}" rpy="{_v(rpy)}"/>{ax}{limit}</joint>')


def _slot_rims() -> str:
    """Low rims beside each platform slot (in the platform link's frame)."""
    t, h = m.SLOT_LIP
    hx, hy = m.SLOT_HALF
    z = m.PLATFORM_SIZE[2] / 2 + h / 2
    out = ""
    for sx, sy in m.SLOT_XY.values():
        cx = sx - m.PLATFORM_PLATE[0]
        # Rims along x on both sides: a rod lying along x cannot roll off sideways.
        for dx, dy, size in ((0.0, hy + t / 2, (2 * hx, t, h)),
                             (0.0, -hy - t / 2, (2 * hx, t, h))):
            out += _box(size, (cx + dx, sy + dy, z), rgba=GREY)
    return out


def youbot_urdf(finger_travel: float = m.FINGER_TRAVEL) -> str:
    """The complete URDF document as text (`finger_travel` per finger, m)."""
    tiny = _inertial(0.01, (0.01, 0.01, 0.01))
    parts: list[str] = ['<?xml version="1.0"?>', '<robot name="youbot">']
    # Virtual base joints.
    parts.append(_link("odom", inertial=_inertial(0.0, (0.01, 0.01, 0.01))))
    parts.append(_link("base_x", inertial=_inertial(0.1, (0.01, 0.01, 0.01))))
    parts.append(_link("base_y", inertial=_inertial(0.1, (0.01, 0.01, 0.01))))
    lim = (f'<limit lower="-1000" upper="1000" effort="{m.BASE_FORCE}" '
           f'velocity="{m.BASE_MAX_SPEED}"/>')
    parts.append(_joint("base_x_joint", "prismatic", "odom", "base_x", axis=(1, 0, 0), limit=lim))
    parts.append(_joint("base_y_joint", "prismatic", "base_x", "base_y", axis=(0, 1, 0), limit=lim))
    body = _box((*m.BASE_FOOTPRINT, m.BASE_VISUAL_HEIGHT), rgba=GREY, collide=False)
    body += _box(m.BASE_COLLISION, rgba=None, collide=True)
    for wx, wy in m.WHEEL_POSITIONS:
        body += _cylinder(m.WHEEL_RADIUS, m.WHEEL_WIDTH, (wx, wy, m.WHEEL_Z), (1.5708, 0, 0),
                          rgba=DARK, collide=False)
    parts.append(_link("base_link", body, _inertial(m.BASE_MASS, m.BASE_COLLISION)))
    parts.append(_joint("base_yaw_joint", "continuous", "base_y", "base_link",
                        xyz=(0, 0, m.BASE_LINK_Z), axis=(0, 0, 1),
                        limit=(f'<limit effort="{m.BASE_TORQUE}" '
                               f'velocity="{m.BASE_MAX_YAW_RATE}"/>')))
    # Rear platform and sensor frames.
    parts.append(_link("platform", _box(m.PLATFORM_SIZE, rgba=DARK) + _slot_rims(),
                       _inertial(0.3, m.PLATFORM_SIZE)))
    parts.append(_joint("platform_joint", "fixed", "base_link", "platform", xyz=m.PLATFORM_PLATE))
    for name, xyz in (("laser_front", m.LASER_FRONT), ("laser_back", m.LASER_BACK)):
        yaw = 0.0 if name == "laser_front" else 3.14159265
        parts.append(_link(name, _box((0.05, 0.05, 0.04), rgba=DARK, collide=False), tiny))
        parts.append(_joint(f"{name}_joint", "fixed", "base_link", name, xyz=xyz, rpy=(0, 0, yaw)))
    # Arm.
    _lx, _ly, lz = m.ARM_LINK0_BOX
    parts.append(_link("arm_link_0", _box(m.ARM_LINK0_BOX, (0, 0, lz / 2), ORANGE),
                       _inertial(m.ARM_MASSES[0], m.ARM_LINK0_BOX, (0, 0, lz / 2))))
    parts.append(_joint("arm_joint_0", "fixed", "base_link", "arm_link_0", xyz=m.ARM_MOUNT))
    parent = "arm_link_0"
    for k, spec in enumerate(m.ARM_JOINTS, start=1):
        child = f"arm_link_{k}"
        if k <= 4:
            radius, length = m.ARM_LINK_SHAPES[k - 1]
            shape = _cylinder(radius, length, (0, 0, length / 2))
            inertial = _inertial(m.ARM_MASSES[k], (2 * radius, 2 * radius, length),
                                 (0, 0, length / 2))
        else:
            shape = _cylinder(0.028, 0.02, (0, 0, -0.01), rgba=DARK, collide=False)
            inertial = _inertial(m.ARM_MASSES[k], (0.05, 0.05, 0.02))
        parts.append(_link(child, shape, inertial))
        limit = (f'<limit lower="{spec.lower:.6g}" upper="{spec.upper:.6g}" '
                 f'effort="{spec.effort:.6g}" velocity="{m.ARM_VELOCITY:.6g}"/>')
        parts.append(_joint(spec.name, "revolute", parent, child, spec.origin, spec.rpy,
                            spec.axis, limit))
        parent = child
    # Gripper.
    parts.append(_link("gripper_palm_link", _box(m.PALM_BOX, (0, 0, m.PALM_BOX[2] / 2), DARK),
                       _inertial(m.PALM_MASS, m.PALM_BOX, (0, 0, m.PALM_BOX[2] / 2))))
    parts.append(_joint("gripper_palm_joint", "fixed", "arm_link_5", "gripper_palm_link"))
    _fx, fy, fz = m.FINGER_BOX
    finger_y = m.FINGER_GAP_CLOSED / 2 + fy / 2
    finger_z = m.PALM_BOX[2] + fz / 2
    flim = (f'<limit lower="0" upper="{finger_travel:.6g}" effort="{m.FINGER_EFFORT:.6g}" '
            f'velocity="{m.FINGER_VELOCITY:.6g}"/>')
    for side, sign in (("l", 1), ("r", -1)):
        name = f"gripper_finger_link_{side}"
        parts.append(_link(name, _box(m.FINGER_BOX, rgba=GREY),
                           _inertial(m.FINGER_MASS, m.FINGER_BOX)))
        parts.append(_joint(f"gripper_finger_joint_{side}", "prismatic", "gripper_palm_link",
                            name, (0, sign * finger_y, finger_z), axis=(0, sign, 0), limit=flim))
    parts.append(_link("camera_link", _box((0.02, 0.04, 0.02), rgba=DARK, collide=False), tiny))
    parts.append(_joint("camera_joint", "fixed", "gripper_palm_link", "camera_link",
                        xyz=m.CAMERA_MOUNT))
    parts.append("</robot>")
    return "\n".join(parts) + "\n"


def write_urdf(path: Path, finger_travel: float = m.FINGER_TRAVEL) -> Path:
    """Write the URDF to `path` and return it."""
    path = Path(path)
    path.write_text(youbot_urdf(finger_travel), encoding="utf-8")
    return path


if __name__ == "__main__":  # pragma: no cover - manual inspection helper
    print(youbot_urdf())
