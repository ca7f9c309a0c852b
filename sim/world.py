"""The simulated world: one PyBullet client with the arena, the youBot, objects, controllers,
sensors and fault injection, stepped at 240 Hz in `dynamic` or `kinematic` fidelity.

`dynamic` steps full physics (objects sleep when resting). `kinematic` has the
same geometry, sensors and faults but no dynamics: the base follows the
collision-checked path by resetting its joints, arm joints move at their velocity
limits in sim time, a held object follows the palm, a released one drops onto
whatever is below it and rides along when that is the robot's platform.
`World.step()` ticks every controller once, then physics (or the kinematic
update), then the faults (`sim.faults.FaultInjector` applies them). Kinematic
episodes use `World.advance()` instead: it jumps to the next moment anything can
happen (a controller ends its motion, a platform drop is due by the injector's
`next_drop_distance`, an obstacle goes), moving every controller in one update
(the base along a track its control law computed ahead at 20 Hz); time stays a
whole number of 1/240 s steps. The arena is a `domains.arena.Arena` the caller
loaded (the episode loads it once for the fact base, the planner and the world).
Same inputs and seed give the same states
(`state_hash`); `rebuild()` resets the simulation and builds everything again.
"""

from __future__ import annotations

import hashlib
import math
import struct
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet as p

from domains.arena import Arena, load_arena
from domains.catalogue import load_catalogue
from domains.errors import SimError
from sim import camera as cam
from sim import model as m
from sim import scene
from sim.arm import FOLDED, ArmController
from sim.base_controller import BaseController
from sim.control import IDLE, Control
from sim.faults import CHECK_PERIOD, FaultInjector, FaultProfile, FaultSampler, load_profile
from sim.gripper import Gripper
from sim.monitors import GraspMonitor, Laser, Odometry, PlatformMonitor
from sim.perception import Perception
from sim.placement import footprint, table_poses
from sim.robot import Pose, Robot, yaw_of

DT = 1.0 / 240.0
MODES = ("dynamic", "kinematic")
SLIP_STEPS = 12  # kinematic jumps while a grasp slip is pending (20 Hz palm-travel samples)


# Headless clients of closed kinematic worlds, empty, for the next one (`World.close`):
# `_build` starts every world with resetSimulation and sets every engine parameter it uses.
_IDLE_CLIENTS: list[int] = []
CLIENTS_KEPT = 2


@dataclass
class SimObject:
    """One object in the world: instance name, catalogue type, body id."""

    name: str
    type: str
    body: int


LOSS_CHECK_S = 1.0  # sim s after a fault until its object is judged lost (on the floor) or not
LOSS_KINDS = ("grasp_slip", "platform_drop")  # faults that can put their object on the floor


@dataclass
class FaultEvent:
    """A fault that fired: sim time, kind, detail, the object it hit (or ""), the base goal
    it hit (blocked path: the place driven to, or ""), and whether it made a goal
    unachievable (its object on the floor or gone, judged LOSS_CHECK_S later; None until
    then)."""

    time: float
    kind: str
    detail: str
    obj: str = ""
    goal: str = ""
    unachievable: bool | None = None


class World:
    """Arena + youBot + objects in one PyBullet client (never a module global)."""

    def __init__(self, arena: Arena | None = None, mode: str = "dynamic", seed: int = 0,
                 faults: str | FaultProfile = "none", gui: bool = False,
                 start: str = "START", finger_travel: float = m.FINGER_TRAVEL) -> None:
        """`arena`: a loaded `Arena` (None: the default arena, `load_arena()`)."""
        if mode not in MODES:
            raise SimError(f"unknown fidelity mode {mode!r}; known: {', '.join(MODES)}")
        if arena is not None and not isinstance(arena, Arena):
            raise SimError(f"World takes an Arena (domains.arena.load_arena), got {arena!r}")
        self.mode = mode
        self.seed = int(seed)
        self.profile = load_profile(faults) if isinstance(faults, str) else faults
        self.arena = arena if arena is not None else load_arena()
        self.catalogue = load_catalogue()
        if start not in self.arena.places:
            raise SimError(f"start place {start!r} is not in arena {self.arena.name}")
        self.start = start
        self._table_tops = [(name, t, math.cos(t.yaw), math.sin(t.yaw))
                            for name, t in self.arena.tables().items()]
        self.finger_travel = finger_travel
        self.dt = DT
        self._initial: list[tuple[str, list[str]]] = []
        self._pooled = mode == "kinematic" and not gui
        self.client = _IDLE_CLIENTS.pop() if self._pooled and _IDLE_CLIENTS else \
            p.connect(p.GUI if gui else p.DIRECT)
        if self.client < 0:
            raise SimError("cannot connect to PyBullet (no display for --gui?)")
        self._build()

    # --- building ---------------------------------------------------------------------
    def _build(self) -> None:
        c = self.client
        p.resetSimulation(physicsClientId=c)
        p.setPhysicsEngineParameter(fixedTimeStep=DT, deterministicOverlappingPairs=1,
                                    physicsClientId=c)
        p.setGravity(0, 0, -9.81, physicsClientId=c)
        self.time = 0.0
        self.steps = 0
        self.events: list[FaultEvent] = []
        self.faults = FaultSampler(self.profile, self.seed)
        self.injector = FaultInjector(self)
        self.placement_rng = np.random.default_rng(np.random.SeedSequence([self.seed, 7]))
        self.bodies = scene.build_arena(c, self.arena)
        self.obstacles: list[tuple[int, float]] = []  # (body, removal time)
        self.robot = Robot(c, self.finger_travel)
        self.objects: dict[str, SimObject] = {}
        self.handled: set[str] = set()  # objects the gripper has held (faults leave them be)
        self._by_body: dict[int, str] = {}
        self._riders: dict[str, tuple] = {}
        self._loss_checks: list[tuple[float, FaultEvent]] = []
        self.base = BaseController(self)
        self.base.on_path = self.injector.on_path
        self.arm = ArmController(self)
        self.gripper = Gripper(self)
        self.camera = cam.ArmCamera(self)
        self.perception = Perception(self)
        self.grasp_monitor = GraspMonitor(self)
        self.platform = PlatformMonitor(self)
        self.odometry = Odometry(self)
        self.laser = Laser(self)
        self.robot.set_base_pose(*self.arena.places[self.start].pose)
        self.robot.set_arm_q(FOLDED)
        self.robot.set_finger_q(self.finger_travel)
        self.arm.hold_current()
        self.gripper.open()
        self.gripper.status = Control(IDLE)
        placed = list(self._initial)
        self._initial = []
        for place, types in placed:
            self.populate({place: types})

    def rebuild(self) -> None:
        """resetSimulation and build the same world again (same inputs, same seed)."""
        self._build()

    def populate(self, initial: Mapping[str, Sequence[str]]) -> dict[str, SimObject]:
        """Put objects on tables: place name -> object types (task order). Returns new objects.

        Instances are named `<type lower>-<k>`, k counting per type over every call.
        """
        made: dict[str, SimObject] = {}
        for place_name, tokens in initial.items():
            if place_name not in self.arena.places:
                raise SimError(f"place {place_name!r} is not in arena {self.arena.name}")
            place = self.arena.places[place_name]
            types = []
            for token in tokens:
                name = self.catalogue.resolve(token)
                if name is None:
                    raise SimError(f"unknown object type {token!r} for place {place_name}")
                types.append(self.catalogue[name])
            taken = [self.footprint(o) for o in self.objects.values()
                     if self.object_place(o.name) == place_name]
            poses = table_poses(place, types, self.placement_rng, taken)
            for otype, (x, y, z, yaw) in zip(types, poses, strict=True):
                k = 1 + sum(1 for o in self.objects.values() if o.type == otype.name)
                name = f"{otype.name.lower()}-{k}"
                body = scene.spawn_object(self.client, otype, x, y, z, yaw)
                obj = SimObject(name, otype.name, body)
                self.objects[name] = obj
                self._by_body[body] = name
                made[name] = obj
            self._initial.append((place_name, [t.name for t in types]))
        return made

    def footprint(self, obj: SimObject) -> np.ndarray:
        """The area `obj` keeps clear where it stands now (`sim.placement.footprint`)."""
        pose = self.object_pose(obj.name)
        return footprint(pose.x, pose.y, pose.yaw, self.catalogue[obj.type])

    # --- stepping -----------------------------------------------------------------------
    def step(self, n: int = 1) -> None:
        """Advance n steps of 1/240 s: controllers, physics or kinematics, faults."""
        for _ in range(n):
            self.base.update(self.dt)
            self.arm.update(self.dt)
            self.gripper.update(self.dt)
            if self.mode == "dynamic":
                p.stepSimulation(physicsClientId=self.client)
                self.robot.forget()
                self.base.after_physics()
            else:
                self.gripper.follow()
                self._move_riders()
            self.steps += 1
            self.time = self.steps * self.dt
            self.injector.tick(self.steps - 1)

    def advance(self, max_steps: int = 1, idle_steps: int = 1) -> int:
        """Kinematic mode: jump to the next moment something can happen, at most
        `max_steps` steps; returns the steps taken. Dynamic mode: one `step()`.

        The jump ends where the first running controller may change its status (the
        arm arrives, the fingers stop or close on an object, the base's precomputed
        track ends: `steps_left`), where the base reaches a platform-drop distance, where
        an obstacle goes away; while a grasp slip is pending it is at most SLIP_STEPS
        (the slip measures the palm's travel). With nothing running it is `idle_steps`
        (what the skill waits for). Controllers move in one update over the jump (the
        same poses as step by step), then held and riding objects follow and the
        faults are checked once. Time stays a whole number of 1/240 s steps.
        """
        if self.mode != "kinematic":
            self.step()
            return 1
        stepped = self.base.stepped()
        lefts = [k for k in (None if stepped else self.base.steps_left(),
                             self.arm.steps_left(), self.gripper.steps_left()) if k is not None]
        n = min(lefts) if lefts else (1 << 30 if stepped else max(1, idle_steps))
        slipping = self.injector.slip_pending and self.gripper.holding is not None
        if slipping:
            n = min(n, 1 if stepped else SLIP_STEPS)
        if stepped and (self.arm.status.running or self.gripper.status.running):
            n = 1  # what the laser sees may move step by step: no running ahead
        if self.obstacles:
            n = min(n, max(1, math.ceil((self.obstacles[0][1] - self.time) / self.dt - 1e-9)))
        drop_at = self.injector.next_drop_distance()
        if drop_at is not None:
            k = self.base.steps_to_distance(drop_at)
            if k is not None:
                n = min(n, k)
        n = max(1, min(n, max_steps))
        if stepped:
            # The law stepped at 240 Hz runs ahead over the jump, one step at a time, up to
            # the next 10 Hz platform check, and stops where its status changes or a drop
            # is due: the same steps, the same world, as one advance() per step.
            n = self.base.run_ahead(min(n, CHECK_PERIOD - self.steps % CHECK_PERIOD), drop_at)
        dt = n * self.dt
        self.base.update(dt)
        self.arm.update(dt)
        self.gripper.update(dt)
        self.gripper.follow()
        self._move_riders()
        before = self.steps
        self.steps += n
        self.time = self.steps * self.dt
        self.injector.tick(before)
        return n

    def run_until_idle(self, max_s: float = 60.0) -> None:
        """Step until no controller is RUNNING (tests and scripts; skills tick instead)."""
        limit = self.steps + int(max_s / self.dt)
        while self.steps < limit and any(
                c.status.running for c in (self.base, self.arm, self.gripper)):
            self.step()

    # --- queries ------------------------------------------------------------------------
    def body_position(self, body: int) -> np.ndarray:
        """World position of a body's base."""
        return np.array(p.getBasePositionAndOrientation(body, physicsClientId=self.client)[0])

    def name_of(self, body: int) -> str:
        """Object name of a body id."""
        return self._by_body[body]

    def object_pose(self, name: str) -> Pose:
        """World pose (centre, yaw of the long axis) of an object."""
        obj = self.objects[name]
        pos, orn = p.getBasePositionAndOrientation(obj.body, physicsClientId=self.client)
        axis = np.array(p.getMatrixFromQuaternion(orn)).reshape(3, 3) @ scene.long_axis(
            self.catalogue[obj.type])
        yaw = math.atan2(axis[1], axis[0]) if math.hypot(axis[0], axis[1]) > 1e-6 else yaw_of(orn)
        return Pose(float(pos[0]), float(pos[1]), float(pos[2]), yaw)

    def object_place(self, name: str) -> str | None:
        """Where an object is: a place name (its table), a platform slot, gripper, floor, None."""
        return self._place_at(name, self._position(name), None)

    def object_places(self) -> dict[str, str | None]:
        """`object_place` of every object (in `objects` order), the base pose read once."""
        base = self.robot.base_pose()
        return {name: self._place_at(name, self._position(name), base) for name in self.objects}

    def table_of(self, name: str) -> str | None:
        """The place whose table an object stands on (by its pose alone), or None."""
        return self._table_at(self._position(name))

    def _position(self, name: str) -> tuple[float, float, float]:
        """An object's centre (exact floats of PyBullet's base position)."""
        return p.getBasePositionAndOrientation(self.objects[name].body,
                                               physicsClientId=self.client)[0]

    def _place_at(self, name: str, pos: tuple[float, float, float],
                  base: tuple[float, float, float] | None) -> str | None:
        """`object_place` of an object whose centre is `pos` (`base`: the base pose, or None
        to read it): gripper, a platform slot, a table, floor or None, in that order."""
        if name == self.gripper.holding:
            return "gripper"
        slot = self.platform.slot_at(pos, base)
        if slot is not None:
            return slot
        table = self._table_at(pos)
        if table is not None:
            return table
        return "floor" if pos[2] < 0.10 else None

    def _table_at(self, pos: tuple[float, float, float]) -> str | None:
        """The place whose table top `pos` stands on (`table_of`), or None."""
        x, y, z = pos
        for place_name, table, c, s in self._table_tops:
            if table.height - 0.01 <= z <= table.height + 0.15 \
                    and self._over_top(table, c, s, x, y):
                return place_name
        return None

    def base_in_collision(self) -> bool:
        """Whether the base footprint touches a wall, a table or an obstacle."""
        link = self.robot.link["base_link"]
        bodies = self.bodies.obstacles() + [b for b, _ in self.obstacles]
        return any(p.getClosestPoints(self.robot.body, b, 0.0, link, -1,
                                      physicsClientId=self.client) for b in bodies)

    def put_on_slot(self, name: str, slot: str) -> None:
        """Set-up: put an object straight onto a platform slot (it rides along)."""
        otype = self.catalogue[self.objects[name].type]
        pose = self.robot.slot_pose(slot)
        orn = scene.rest_orientation(otype, pose.yaw)
        p.resetBasePositionAndOrientation(self.objects[name].body,
                                          (pose.x, pose.y, pose.z + otype.size[2] / 2 + 0.001),
                                          orn, physicsClientId=self.client)
        if self.mode == "kinematic":
            self.settle(name)

    def move_object(self, name: str, x: float, y: float, z: float, yaw: float) -> None:
        """Set-up: put an object at rest with its centre at (x, y, z), long axis along yaw."""
        orn = scene.rest_orientation(self.catalogue[self.objects[name].type], yaw)
        p.resetBasePositionAndOrientation(self.objects[name].body, (x, y, z), orn,
                                          physicsClientId=self.client)

    def clear_object(self, name: str) -> None:
        """Take an object out of the arena (a referee removes it); it stays in `objects`."""
        if name == self.gripper.holding:
            self.gripper.break_grasp()
        self.stop_riding(name)
        body = self.objects[name].body
        k = sorted(self.objects).index(name)
        p.resetBasePositionAndOrientation(body, (50.0 + k, 50.0, 0.05), (0, 0, 0, 1),
                                          physicsClientId=self.client)

    def obstacle_bodies(self) -> list[int]:
        """Obstacles that appeared (blocked-path fault), not part of the arena."""
        return [b for b, _ in self.obstacles]

    def state_hash(self) -> str:
        """sha256 over every joint and every object pose (exact floats)."""
        h = hashlib.sha256()
        values = list(self.robot.joint_values())
        for name in sorted(self.objects):
            pos, orn = p.getBasePositionAndOrientation(self.objects[name].body,
                                                       physicsClientId=self.client)
            h.update(name.encode())
            values.extend(pos)
            values.extend(orn)
        for body, _ in self.obstacles:
            values.extend(self.body_position(body))
        h.update(struct.pack(f"<{len(values)}d", *values))
        h.update(struct.pack("<q", self.steps))
        return h.hexdigest()

    # --- pictures -----------------------------------------------------------------------
    def snapshot(self, path: Path, view: str = "overview", width: int = 640,
                 height: int = 480) -> Path:
        """Write a PNG from the overview camera, a robot close-up or the arm camera."""
        return cam.save_png(self.frame(view, width, height), path)

    def frame(self, view: str = "overview", width: int = 640, height: int = 480) -> cam.Frame:
        """Render the arm camera, the overview, a robot close-up or a straight-down view."""
        if view == "arm":
            return self.camera.render(width, height)
        up = (0.0, 0.0, 1.0)
        x0, y0, x1, y1 = self.arena.bounds
        cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
        if view == "overview":
            eye, target, fov = (cx, cy - 4.2, 8.5), (cx, cy - 0.3, 0.0), 48.0
        elif view == "top":  # fixed, straight down, north up: the arena fills the frame
            fov = 50.0
            half = max((y1 - y0) / 2, (x1 - x0) / 2 * height / width) * 1.04
            eye = (cx, cy, half / math.tan(math.radians(fov / 2)))
            target, up = (cx, cy, 0.0), (0.0, 1.0, 0.0)
        elif view == "robot":
            x, y, th = self.robot.base_pose()
            eye = (x - 1.3 * math.cos(th) + 0.6 * math.sin(th),
                   y - 1.3 * math.sin(th) - 0.6 * math.cos(th), 1.1)
            target, fov = (x + 0.2 * math.cos(th), y + 0.2 * math.sin(th), 0.2), 55.0
        else:
            raise SimError(f"unknown camera view {view!r} (overview, top, robot, arm)")
        return cam.render(self.client, eye, target, up, width, height, fov, far=20.0)

    def close(self) -> None:
        """Release the PyBullet client: a kinematic world's headless client is emptied
        (resetSimulation) and kept for the next kinematic world of this process (connecting
        costs more than a short episode's world building); any other is disconnected."""
        if self.client >= 0:
            if self._pooled and len(_IDLE_CLIENTS) < CLIENTS_KEPT \
                    and p.isConnected(physicsClientId=self.client):
                p.resetSimulation(physicsClientId=self.client)
                _IDLE_CLIENTS.append(self.client)
            else:
                p.disconnect(physicsClientId=self.client)
            self.client = -1

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # --- hooks from the gripper -------------------------------------------------------
    def on_grasp(self, name: str) -> None:
        """A grasp was made: forget riding, draw the slip fault."""
        self.stop_riding(name)
        self.injector.on_grasp(name)

    def on_release(self, name: str) -> None:
        """An object was let go: kinematic mode drops it onto what is below."""
        self.injector.on_release()
        if self.mode == "kinematic":
            self.settle(name)

    def fault_event(self, kind: str, detail: str, obj: str = "", goal: str = "") -> None:
        """Record a fault that fired; a slip or a drop is checked for a loss later."""
        can_lose = bool(obj) and kind in LOSS_KINDS
        event = FaultEvent(round(self.time, 6), kind, detail, obj, goal,
                           None if can_lose else False)
        self.events.append(event)
        if can_lose:
            self._loss_checks.append((self.time + LOSS_CHECK_S, event))

    def judge_fault_losses(self, now: bool = False) -> None:
        """Mark the fault events whose check is due (all of them with `now`): unachievable
        when their object lies on the floor or is gone from the arena."""
        due = [(t, e) for t, e in self._loss_checks if now or t <= self.time]
        if not due:
            return
        self._loss_checks = [(t, e) for t, e in self._loss_checks if not (now or t <= self.time)]
        for _, event in due:
            event.unachievable = self.object_place(event.obj) in ("floor", None)

    # --- kinematic helpers ------------------------------------------------------------
    def stop_riding(self, name: str) -> None:
        """The object no longer rides along on the platform (kinematic mode)."""
        self._riders.pop(name, None)

    def settle(self, name: str) -> None:
        """Kinematic mode: drop an object straight down onto what is below it, at rest."""
        obj = self.objects[name]
        otype = self.catalogue[obj.type]
        pose = self.object_pose(name)
        c = self.client
        p.resetBasePositionAndOrientation(obj.body, (0, 0, -10), (0, 0, 0, 1), physicsClientId=c)
        hit = p.rayTest((pose.x, pose.y, pose.z), (pose.x, pose.y, -0.05), physicsClientId=c)[0]
        support_z = hit[3][2] if hit[0] >= 0 else 0.0
        # A ray that starts inside a table top (the object was lowered onto it, its centre
        # a hair below the surface) does not hit that top: a table under the object whose
        # surface is within its height supports it all the same.
        bottom = pose.z - otype.size[2] / 2
        for table in self.arena.tables().values():
            if table.height > support_z and bottom - 0.02 <= table.height <= pose.z + 0.02 \
                    and self._over_table(table, pose.x, pose.y):
                support_z = table.height
        z = max(support_z, 0.0) + otype.size[2] / 2
        orn = scene.rest_orientation(otype, pose.yaw)
        p.resetBasePositionAndOrientation(obj.body, (pose.x, pose.y, z), orn, physicsClientId=c)
        if hit[0] == self.robot.body:
            bpos, born = self.robot.link_pose("base_link")
            inv = p.invertTransform(bpos, born)
            self._riders[name] = p.multiplyTransforms(*inv, (pose.x, pose.y, z), orn)

    @staticmethod
    def _over_table(table, x: float, y: float) -> bool:
        """Whether (x, y) lies over the table's top."""
        return World._over_top(table, math.cos(table.yaw), math.sin(table.yaw), x, y)

    @staticmethod
    def _over_top(table, c: float, s: float, x: float, y: float) -> bool:
        """`_over_table` with the cosine and sine of the table's yaw given."""
        u = c * (x - table.x) + s * (y - table.y)
        v = -s * (x - table.x) + c * (y - table.y)
        return abs(u) <= table.size_x / 2 and abs(v) <= table.size_y / 2

    def _move_riders(self) -> None:
        if not self._riders:
            return
        bpos, born = self.robot.link_pose("base_link")
        for name, rel in self._riders.items():
            wp, wo = p.multiplyTransforms(bpos, born, *rel)
            p.resetBasePositionAndOrientation(self.objects[name].body, wp, wo,
                                              physicsClientId=self.client)
