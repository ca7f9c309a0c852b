"""The youBot model matches shared/reference/youbot.md: dimensions, joint limits, masses, speeds."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

import numpy as np
import pybullet as p
import pytest

from sim import ik
from sim import model as m
from sim.robot import Robot
from sim.urdf import youbot_urdf

# The reference numbers, typed in from youbot.md (not imported from sim.model).
REF_LIMITS = {"arm_joint_1": (0.0, 5.8992), "arm_joint_2": (0.0, 2.7053),
              "arm_joint_3": (-5.1836, 0.0), "arm_joint_4": (0.0, 3.5779),
              "arm_joint_5": (0.0, 5.8469)}
REF_EFFORT = {"arm_joint_1": 9.5, "arm_joint_2": 9.5, "arm_joint_3": 6.0, "arm_joint_4": 2.0,
              "arm_joint_5": 1.0}
REF_ORIGINS = {"arm_joint_1": (0.024, 0, 0.096), "arm_joint_2": (0.033, 0, 0.019),
               "arm_joint_3": (0, 0, 0.155), "arm_joint_4": (0, 0, 0.135),
               "arm_joint_5": (-0.002, 0, 0.130)}
REF_MASSES = (0.961, 1.390, 1.318, 0.821, 0.769, 0.687)


@pytest.fixture(scope="module")
def urdf() -> ET.Element:
    return ET.fromstring(youbot_urdf())


@pytest.fixture(scope="module")
def robot():
    client = p.connect(p.DIRECT)
    yield Robot(client)
    p.disconnect(client)


def _joint(root: ET.Element, name: str) -> ET.Element:
    return next(j for j in root.iter("joint") if j.get("name") == name)


def _floats(text: str) -> tuple[float, ...]:
    return tuple(float(v) for v in text.split())


def test_base_box_and_collision(urdf):
    base = next(link for link in urdf.iter("link") if link.get("name") == "base_link")
    visual_sizes = [_floats(b.get("size")) for b in base.iter("box")]
    assert (0.58, 0.38, 0.10) in visual_sizes
    # the body's visual top stays under the rear plate's top (else it hides the platform)
    assert m.slot_height() > m.BASE_LINK_Z + m.BASE_VISUAL_HEIGHT / 2
    collision = [_floats(c.find("geometry/box").get("size")) for c in base.iter("collision")]
    assert collision == [(0.570, 0.360, 0.100)]
    yaw = _joint(urdf, "base_yaw_joint")
    assert _floats(yaw.find("origin").get("xyz"))[2] == pytest.approx(0.084)
    assert yaw.get("type") == "continuous"
    assert _joint(urdf, "base_x_joint").get("type") == "prismatic"
    assert _joint(urdf, "base_y_joint").get("type") == "prismatic"
    wheels = list(base.iter("cylinder"))
    assert len(wheels) == 4  # visual only:
    assert not any(list(c.iter("cylinder")) for c in base.iter("collision"))


def test_mounts_platform_and_lasers(urdf):
    assert _floats(_joint(urdf, "arm_joint_0").find("origin").get("xyz")) == (0.143, 0, 0.046)
    assert _floats(_joint(urdf, "platform_joint").find("origin").get("xyz")) == (-0.159, 0, 0.046)
    assert _floats(_joint(urdf, "laser_front_joint").find("origin").get("xyz")) == (0.3, 0, -0.03)
    assert len(m.SLOT_XY) == 3 and set(m.SLOT_XY) == {
        "platform-left", "platform-middle", "platform-right"}


def test_arm_joint_limits_efforts_origins_speed(urdf):
    for name, (lo, hi) in REF_LIMITS.items():
        j = _joint(urdf, name)
        lim = j.find("limit")
        assert j.get("type") == "revolute"
        assert float(lim.get("lower")) == pytest.approx(lo)
        assert float(lim.get("upper")) == pytest.approx(hi)
        assert float(lim.get("effort")) == pytest.approx(REF_EFFORT[name])
        assert float(lim.get("velocity")) == pytest.approx(math.pi / 2, abs=1e-5)
        assert _floats(j.find("origin").get("xyz")) == pytest.approx(REF_ORIGINS[name])


def test_arm_masses(urdf):
    masses = {link.get("name"): float(link.find("inertial/mass").get("value"))
              for link in urdf.iter("link")}
    assert tuple(masses[f"arm_link_{k}"] for k in range(6)) == pytest.approx(REF_MASSES)
    assert 20.0 <= masses["base_link"] <= 22.0


def test_fingers_stock_and_wide():
    stock = ET.fromstring(youbot_urdf(finger_travel=m.STOCK_FINGER_TRAVEL))
    for side in ("l", "r"):
        lim = _joint(stock, f"gripper_finger_joint_{side}").find("limit")
        assert (float(lim.get("lower")), float(lim.get("upper"))) == (0.0, 0.0115)
    assert pytest.approx(0.023) == 2 * m.STOCK_FINGER_TRAVEL
    palm = next(link for link in stock.iter("link") if link.get("name") == "gripper_palm_link")
    assert _floats(palm.find("collision/geometry/box").get("size")) == (0.05, 0.094, 0.054)
    # The default (wide custom fingers) opens wide enough for every catalogue object.
    from domains.catalogue import load_catalogue

    cat = load_catalogue()
    widest = max(min(t.size[0], t.size[1]) for n, t in cat.items() if not t.container)
    assert widest < m.FINGER_GAP_CLOSED + 2 * m.FINGER_TRAVEL


def test_loaded_model_and_forward_kinematics_agree(robot):
    info = {p.getJointInfo(robot.body, j, physicsClientId=robot.client)[1].decode():
            p.getJointInfo(robot.body, j, physicsClientId=robot.client)
            for j in range(p.getNumJoints(robot.body, physicsClientId=robot.client))}
    for name, (lo, hi) in REF_LIMITS.items():
        assert info[name][8:10] == pytest.approx((lo, hi))
        assert info[name][11] == pytest.approx(math.pi / 2, abs=1e-5)
    # Base link 0.084 above the floor; the shoulder about 0.245 above it.
    pos, _ = robot.link_pose("base_link")
    assert pos[2] == pytest.approx(0.084)
    assert pytest.approx(0.245, abs=0.002) == m.SHOULDER_Z
    rng = np.random.default_rng(0)
    for _ in range(10):
        q = [rng.uniform(lo, hi) for lo, hi in REF_LIMITS.values()]
        robot.set_arm_q(q)
        tcp_pb = robot.link_pose("gripper_palm_link")
        rot = np.array(p.getMatrixFromQuaternion(tcp_pb[1])).reshape(3, 3)
        expected = tcp_pb[0] + rot[:, 2] * m.TCP_Z
        got, got_rot = ik.forward(q)
        assert got == pytest.approx(expected, abs=1e-6)
        assert got_rot == pytest.approx(rot, abs=1e-6)
