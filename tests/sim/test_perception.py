"""Perception from pixels: the camera pose from forward kinematics, no true pose read, types
from measured features ("unknown" when unlike every type), generic objects told apart; the
mask counts are np.unique's."""

from __future__ import annotations

import copy
import math

import numpy as np
import pybullet as p
import pytest

from sim.arm import configurations
from sim.classify import UNKNOWN
from sim.perception import MIN_PIXELS, Perception
from sim.world import World


@pytest.mark.parametrize("mode", ["kinematic", "dynamic"])
def test_camera_pose_from_forward_kinematics_is_the_rendered_camera(mode):
    with World(mode=mode, seed=1) as w:
        for place, config in (("S1", "look_at_workspace"), ("S3", "look_at_workspace_left"),
                              ("S5", "pre_platform_right"), ("START", "hold")):
            w.robot.set_base_pose(*w.arena.places[place].pose)
            w.robot.set_arm_q(configurations()[config])
            fk = w.perception.camera_pose()
            pos, orn = w.robot.link_pose("camera_link")
            rot = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3)
            assert np.allclose(fk[:3, 3], pos, atol=1e-6), (place, config)
            assert np.allclose(fk[:3, :3], rot, atol=1e-6), (place, config)


def test_rendering_only_where_objects_show_gives_their_pixels_as_the_whole_frame():
    """The renderer culls to the objects' projected bounding boxes (perception's frame):
    every object pixel, and the ring around it, is the whole frame's; the frame costs less."""
    from scipy.ndimage import binary_dilation

    from sim.camera import body_boxes

    with World(mode="kinematic", seed=0) as w:
        w.populate({"S1": ["R20", "M20", "F20_20_B"], "S2": ["M30", "S40_40_G"]})
        bodies = [o.body for o in w.objects.values()]
        shown = 0
        for place in ("S1", "S2"):
            w.robot.set_base_pose(*w.arena.places[place].pose)
            for view in ("look_at_workspace", "look_at_workspace_left",
                         "look_at_workspace_right"):
                w.robot.set_arm_q(configurations()[view])
                full = w.camera.render(128, 96)
                eye, forward, up = w.camera.pose()
                boxes = body_boxes(w.client, eye, forward, up, 128, 96, bodies)
                assert boxes, (place, view)  # a few boxes, not the whole frame
                assert sum((u1 - u0) * (v1 - v0) for u0, v0, u1, v1 in boxes) < 128 * 96 / 2
                part = w.camera.render_bodies(128, 96, bodies)
                mask = np.isin(full.seg, bodies)
                ring = binary_dilation(mask, np.ones((3, 3), dtype=bool), iterations=3)
                assert (part.seg[ring] == full.seg[ring]).all(), (place, view)
                assert (part.rgb[ring] == full.rgb[ring]).all(), (place, view)
                assert np.allclose(part.depth[ring], full.depth[ring], atol=1e-5)
                assert np.isin(part.seg, bodies).sum() == mask.sum()
                shown += int(mask.sum())
                assert (w.camera.last.seg == full.seg).all()  # the picture is the whole view
        assert shown > 1000


def test_a_body_across_the_near_plane_is_rendered_in_its_part_beyond_it():
    """A box across the near plane is culled to its part beyond it (the renderer draws
    nothing nearer): no whole-frame render, and the same pixels as the whole frame."""
    from scipy.ndimage import binary_dilation

    from sim.camera import NEAR, body_boxes

    with World(mode="kinematic", seed=0) as w:
        names = list(w.populate({"S1": ["R20", "M20", "F20_20_B"]}))
        bodies = [o.body for o in w.objects.values()]
        near_body = w.objects[names[0]].body
        w.robot.set_base_pose(*w.arena.places["S1"].pose)
        w.robot.set_arm_q(configurations()["look_at_workspace"])
        eye, forward, up = w.camera.pose()
        right = np.cross(forward, up)
        shown = 0
        for along, side, lift in ((0.01, 0.0, 0.0), (0.015, 0.02, 0.0), (0.0, 0.0, 0.03),
                                  (0.02, 0.03, 0.02), (0.01, 0.1, 0.0)):
            c = eye + along * forward + side * right + lift * up
            w.move_object(names[0], float(c[0]), float(c[1]), float(c[2]), 0.0)
            lo, hi = p.getAABB(near_body, physicsClientId=w.client)
            depth = [(np.array((x, y, z)) - eye) @ forward for x in (lo[0], hi[0])
                     for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
            assert min(depth) < NEAR < max(depth)  # across the near plane
            assert body_boxes(w.client, eye, forward, up, 128, 96, bodies) is not None
            full = w.camera.render(128, 96)
            part = w.camera.render_bodies(128, 96, bodies)
            mask = np.isin(full.seg, bodies)
            ring = binary_dilation(mask, np.ones((3, 3), dtype=bool), iterations=3)
            assert (part.seg[ring] == full.seg[ring]).all(), (along, side, lift)
            assert (part.rgb[ring] == full.rgb[ring]).all(), (along, side, lift)
            assert np.allclose(part.depth[ring], full.depth[ring], atol=1e-5)
            assert np.isin(part.seg, bodies).sum() == mask.sum()
            shown += int((full.seg == near_body).sum())
        assert shown > 1000  # the body across the plane shows in some views


def test_perceive_reads_no_true_pose(monkeypatch):
    with World(mode="kinematic", seed=3) as w:
        w.populate({"S2": ["F20_20_B", "M30", "R20"]})
        w.robot.set_base_pose(*w.arena.places["S2"].pose)
        w.robot.set_arm_q(configurations()["look_at_workspace"])
        truth = {n: w.object_pose(n) for n in w.objects}

        def no_truth(*args, **kwargs):
            raise AssertionError("perception read a true object pose")

        monkeypatch.setattr(p, "getBasePositionAndOrientation", no_truth)
        monkeypatch.setattr(w, "object_pose", no_truth)
        camera = [m.report for m in w.perception.observe()]
        monkeypatch.undo()
        # perceive() = the camera's reports plus the fault profile's (keyed by where each
        # object stands: the only use of the truth); with profile none, the same reports
        seen = w.perception.perceive()
        assert seen == camera
        assert sorted(r.type for r in seen) == ["F20_20_B", "M30", "R20"]
        for r in seen:
            t = truth[r.truth]
            assert math.hypot(r.pose.x - t.x, r.pose.y - t.y) < 0.005, r
            assert abs(r.pose.z - t.z) < 0.003, r
            if r.type == "M30":
                assert r.symmetric  # a nut seen from above has no yaw
            else:
                d = abs(math.remainder(r.pose.yaw - t.yaw, math.pi))
                assert d < math.radians(3) and r.yaw_sigma < math.radians(10), r
            assert 0.0 < r.cov_xy[0] < 1e-4 and r.confidence > 0.5


def test_generic_objects_are_told_apart_by_their_palette_colour():
    with World(mode="kinematic", seed=2) as w:
        w.populate({"S1": ["o1", "o2", "o3"]})
        w.robot.set_base_pose(*w.arena.places["S1"].pose)
        found: dict[str, str] = {}
        for view in ("look_at_workspace", "look_at_workspace_left", "look_at_workspace_right"):
            w.robot.set_arm_q(configurations()[view])
            for r in w.perception.perceive():
                if r.type != UNKNOWN:
                    found[r.truth] = r.type
        assert found == {"o1-1": "o1", "o2-1": "o2", "o3-1": "o3"}


def test_an_object_unlike_every_type_is_unknown():
    with World(mode="kinematic", seed=3) as w:
        (name,) = w.populate({"S2": ["S40_40_G"]})
        w.robot.set_base_pose(*w.arena.places["S2"].pose)
        w.robot.set_arm_q(configurations()["look_at_workspace"])
        assert [r.type for r in w.perception.perceive()] == ["S40_40_G"]
        p.changeVisualShape(w.objects[name].body, -1, rgbaColor=(0.5, 1.0, 0.5, 1.0),
                            physicsClientId=w.client)  # a colour no catalogue type has
        (r,) = w.perception.perceive()
        assert r.type == UNKNOWN and r.confidence == 0.0


def test_fault_profile_misclassification_comes_on_top():
    from sim.faults import FaultProfile

    with World(mode="kinematic", seed=3, faults=FaultProfile("mis", misclassification=1.0)) as w:
        w.populate({"S2": ["S40_40_G"]})
        w.robot.set_base_pose(*w.arena.places["S2"].pose)
        w.robot.set_arm_q(configurations()["look_at_workspace"])
        (r,) = w.perception.perceive()
        assert r.type not in ("S40_40_G", UNKNOWN)
        assert [e.kind for e in w.events] == ["misclassification"]


@pytest.mark.parametrize("slot", ["platform-left", "platform-middle", "platform-right"])
def test_the_slot_views_see_what_lies_on_each_slot(slot):
    # The base body's visual box reached 1.8 cm above the rear plate: its top face hid an
    # M20 on any slot from the arm camera, and left 2 mm of a rod's top ("unknown").
    with World(mode="kinematic", seed=2) as w:
        names = w.populate({"S1": ["M20"], "S2": ["R20"]})
        w.robot.set_base_pose(*w.arena.places["S1"].pose)
        w.robot.set_arm_q(configurations()[f"look_at_platform_{slot.removeprefix('platform-')}"])
        for name in names:
            w.put_on_slot(name, slot)
            (r,) = [r for r in w.perception.perceive() if r.truth == name]
            assert r.type == w.objects[name].type, (name, r)
            true = w.object_pose(name)
            assert math.hypot(r.pose.x - true.x, r.pose.y - true.y) < 0.005
            w.move_object(name, 40.0, 40.0, 0.05, 0.0)


def test_perception_lists_the_catalogues_appearances_once_and_finds_them_by_name():
    """The listed appearances are the catalogue's (standard and generic types), each found
    by name as `catalogue[name]` finds it; a new catalogue is listed anew."""
    with World(mode="kinematic", seed=2) as w:
        w.populate({"S1": ["o1", "o2", "R20"]})
        cat = w.catalogue
        listed = w.perception._appearances()
        assert listed == cat.appearances() and w.perception._appearances() is listed
        for t in cat.appearances():
            assert w.perception._type(t.name) == cat[t.name]
        assert {"o1", "o2", "R20"} <= {t.name for t in listed}
        w.catalogue = copy.copy(cat)
        assert w.perception._appearances() is not listed
        assert w.perception._appearances() == listed


def _plain_masks(world, seg):
    """`Perception._masks` as it was: np.unique over the whole frame."""
    ids, counts = np.unique(seg, return_counts=True)
    by_body = {o.body: n for n, o in world.objects.items()}
    held = world.gripper.holding
    return sorted((by_body[b], b, c) for b, c in zip(ids.tolist(), counts.tolist(), strict=True)
                  if b in by_body and c >= MIN_PIXELS and by_body[b] != held)


def test_masks_count_each_objects_pixels_like_unique():
    from types import SimpleNamespace as NS

    rng = np.random.default_rng(23)
    for _ in range(200):
        bodies = rng.choice(40, size=int(rng.integers(1, 8)), replace=False).tolist()
        objects = {f"o{i}": NS(body=b) for i, b in enumerate(bodies)}
        held = rng.choice([None, *objects])
        world = NS(objects=objects, gripper=NS(holding=held))
        seg = rng.choice([-1, *bodies, 41, 60], size=(96, 128)).astype(np.int32)
        seg[rng.random((96, 128)) < rng.uniform(0.5, 0.999)] = -1
        perception = Perception.__new__(Perception)
        perception.world = world
        assert perception._masks(seg) == _plain_masks(world, seg)


def _plain_body_boxes(client, eye, forward, up, width, height, bodies):
    """`sim.camera.body_boxes` as it was written first (corners listed per body)."""
    from sim import camera as cam

    k = cam.Intrinsics.from_fov(width, height)
    f, u = np.asarray(forward, dtype=float), np.asarray(up, dtype=float)
    r = cam.cross(f, u)
    boxes = []
    for body in bodies:
        lo, hi = p.getAABB(body, physicsClientId=client)
        corners = np.array([(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1])
                            for z in (lo[2], hi[2])]) - np.asarray(eye, dtype=float)
        depth = corners @ f
        if (depth <= cam.NEAR).all():
            continue
        if (depth < cam.NEAR).any():
            corners = cam._in_front(corners, depth)
            depth = corners @ f
        cols = k.cx + k.fx * (corners @ r) / depth
        rows = k.cy - k.fy * (corners @ u) / depth - 1
        u0 = max(math.floor(cols.min()) - cam.REGION_MARGIN_PX, 0)
        u1 = min(math.ceil(cols.max()) + cam.REGION_MARGIN_PX + 1, width)
        v0 = max(math.floor(rows.min()) - cam.REGION_MARGIN_PX, 0)
        v1 = min(math.ceil(rows.max()) + cam.REGION_MARGIN_PX + 1, height)
        if u0 < u1 and v0 < v1:
            boxes.append([u0, v0, u1, v1])
    out = cam._merged(boxes)
    cost = sum((b[2] - b[0]) * (b[3] - b[1]) + cam.REGION_COST_PX for b in out)
    return None if cost >= width * height else out


def test_body_boxes_are_the_plain_computations():
    from sim.camera import body_boxes

    with World(mode="kinematic", seed=0) as w:
        names = w.populate({"S1": ["R20", "M20", "F20_20_B"], "S2": ["M30", "S40_40_G"]})
        w.put_on_slot(next(iter(names)), "platform-left")
        bodies = [o.body for o in w.objects.values()]
        seen = 0
        for place in ("S1", "S2"):
            w.robot.set_base_pose(*w.arena.places[place].pose)
            for q in configurations().values():
                w.robot.set_arm_q(q)
                eye, forward, up = w.camera.pose()
                want = _plain_body_boxes(w.client, eye, forward, up, 128, 96, bodies)
                assert body_boxes(w.client, eye, forward, up, 128, 96, bodies) == want, q
                seen += bool(want)
        assert seen >= 4
