"""One simulation loop: a world advanced one control step at a time.

A small Gymnasium-like interface: ``reset()`` builds everything from scratch in a
fresh PyBullet client (so two runs with the same inputs are bitwise identical) and
returns the first sensor readings; ``step(targets, physics_steps, velocities)`` drives
the 10 motors for one control step of any number of 4 ms physics steps (Webots'
``basicTimeStep``; 8 for the template's 32 ms, water forces before each), then reads the
sensors and writes one row of the :class:`Recording`, stamped with the time at the end of
that step. A controller that steps 16 ms, or mixes 32 and 64 ms, gets a row per step it
took, at the times it took them.

On the bench (the robot on its stand, touching nothing, every reading the controller gets
scripted: GPS position and speed, eyes) nothing the controller sees or the grading reads
depends on the physics: the recording's targets are the controller's, its readings the
script's. Such a run is not stepped: each joint follows Webots' ideal servo (the formula
the motors are built to, see :mod:`grader.world.robot`) and the robot's pose is set from
it, so the recording still shows the legs and spine moving as Webots moves them. The
moment a controller asks for what only the physics answers (velocity control, or a
target so far away that the servo is driven as velocity control), the run is rebuilt and
replayed with stepping from its start, exactly as a stepped run would have gone, and
stepped on from there: every grade and finding is the same either way.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Sequence

import numpy as np

from grader.world import arena as arena_mod
from grader.world import contacts
from grader.world import robot_model as m
from grader.world.arena import Plane
from grader.world.body_state import BodyState, read_body_state
from grader.world.bullet import pb
from grader.world.gait_mode import HOLD_BODY_CHOICES, GaitModeRule
from grader.world.recording import MODE_NAMES, N_MOTORS, WALK, Recording
from grader.world.replay import GifRecorder, ReplayOptions, Scene
from grader.world.robot import (
    FAR_TARGET,
    MAX_VELOCITIES,
    MOTOR_LIMITS,
    WEBOTS_P,
    SalamanderBody,
    clamp_to_limits,
)
from grader.world.sensors import ROBOT_GROUP, Eyes, SensorReadings, SensorScript
from grader.world.water import UPDATE_EVERY, Water
from grader.world.worlds import WorldSpec, get_world

PHYSICS_STEP_MS = 4
PHYSICS_STEP = PHYSICS_STEP_MS / 1000.0
#: the template's control step (the default; a controller may step any multiple of 4 ms)
CONTROL_STEP = 0.032
SUBSTEPS = round(CONTROL_STEP / PHYSICS_STEP)
#: PyBullet's solver iterations: the robot's world is solved exactly (``robot.SOLVER``);
#: these are what PyBullet falls back to for a problem with no exact solution.
SOLVER_ITERATIONS = 10
#: The controller's WATER_LEVEL: the GPS rule's reference, whatever the world.
CONTROLLER_WATER_LEVEL = 0.0
#: Bench runs with every reading scripted follow the ideal servo instead of stepping
#: (see the module docstring); False steps them as any other world.
BENCH_WITHOUT_STEPPING = True

#: (process id, client, whether it renders) of the PyBullet DIRECT clients that no run
#: holds. Connecting one costs 20-25 ms, a tenth of a bench run; ``resetSimulation``
#: (0.3 ms) deletes the dynamics world and makes a new one, so that a run on a client
#: used before is a run on a fresh one (``tests/world/test_physics_facts.py``: identical
#: recordings). A client made before a fork belongs to the parent: the child makes its own.
_FREE_CLIENTS: list[tuple[int, int, bool]] = []
#: PyBullet's built-in software renderer, which a DIRECT client loads with it: it makes
#: a mesh of every shape a body is built with (convex hulls, for camera images), two
#: thirds of building a world. A client for a run that takes no pictures goes without.
RENDERER_PLUGIN = "tinyRendererPlugin"


def _direct_client(render: bool) -> int:
    """A PyBullet DIRECT client for a run: one no run holds, or a new one; ``render``:
    with PyBullet's renderer (for a replay's camera images), else without it."""
    pid = os.getpid()
    for k in range(len(_FREE_CLIENTS) - 1, -1, -1):
        owner, client, renders = _FREE_CLIENTS[k]
        if owner != pid or not pb.isConnected(physicsClientId=client):
            del _FREE_CLIENTS[k]
        elif renders == render:
            del _FREE_CLIENTS[k]
            return client
    client = pb.connect(pb.DIRECT)
    if not render:
        plugin = pb.loadPlugin(RENDERER_PLUGIN, physicsClientId=client)  # (its id)
        if plugin >= 0:
            pb.unloadPlugin(plugin, physicsClientId=client)
    return client


class Simulation:
    """A world with the salamander in it. See the module docstring."""

    def __init__(self, world: str | WorldSpec, *, duration_s: float, seed: int = 0,
                 sensor_script: SensorScript | None = None,
                 replay: ReplayOptions | None = None, gui: bool = False,
                 hold_body: str = "never") -> None:
        """``hold_body``: "walking" or "always" drive the six body joints to 0 (straight)
        while the GPS rule says walk, or all the time, whatever the controller sends;
        the recording keeps what it sent in ``commanded`` and what was driven in
        ``applied``. The handout's walking body (the same bend on all six joints)
        curls the robot into a C, and on land that makes the motion sensitive: 1e-12
        to 1e-6 rad of difference in a command moves the walking speed between 0.16
        and 0.22 BL/s. A
        world run that is to judge the legs, or the walk from land into the water,
        holds the body straight so that equal controllers get equal results.
        """
        if hold_body not in HOLD_BODY_CHOICES:
            raise ValueError(f"hold_body must be one of {HOLD_BODY_CHOICES}, not {hold_body!r}")
        self.hold_body = hold_body
        self.spec = get_world(world) if isinstance(world, str) else world
        self.duration_s = float(duration_s)
        #: The physics is deterministic; the seed is recorded for the reports and kept
        #: for anything random added later (noise, start jitter).
        self.seed = int(seed)
        self.sensor_script = sensor_script
        self.replay_options = replay
        self.gui = gui
        #: control steps of the template's 32 ms in the run
        self.n_steps = math.floor(self.duration_s / CONTROL_STEP + 1e-9)
        #: 4 ms physics steps in the run (the most rows a recording can need)
        self.n_physics_steps = math.floor(self.duration_s / PHYSICS_STEP + 1e-9)
        self.client = -1
        self.recording = Recording(capacity=0)
        self.motor_limits = list(MOTOR_LIMITS)
        self.max_velocities = list(MAX_VELOCITIES)
        self._k = 0
        self._physics_k = 0
        #: the robot's state as last read (after the last step, or at reset)
        self._state: BodyState | None = None
        #: whether a stepSimulation call takes a whole hold of the water's forces
        self._hold_steps = False
        self.gif: GifRecorder | None = None
        self.replay_path = None
        #: True while the run follows the ideal servo instead of stepping (bench runs)
        self.kinematic = False
        #: set once a kinematic run needed the physics: stepped from then on
        self._must_step = False
        #: (commanded, physics steps, velocities, sample offsets) of each step taken
        #: while kinematic: what a replay with stepping drives
        self._history: list[tuple[np.ndarray, int, Sequence[float] | None,
                                  Sequence[int]]] = []

    # -- life cycle ---------------------------------------------------------------------
    def reset(self) -> SensorReadings:
        self.close()
        if self.gui:
            if not os.environ.get("DISPLAY"):
                raise RuntimeError("--gui needs a display (DISPLAY is not set)")
            self.client = pb.connect(pb.GUI)
            self._gui_started = time.perf_counter()
        else:
            self.client = _direct_client(render=self.replay_options is not None)
        c = self.client
        pb.resetSimulation(physicsClientId=c)
        pb.setGravity(0, 0, -9.81, physicsClientId=c)
        pb.setPhysicsEngineParameter(fixedTimeStep=PHYSICS_STEP, numSubSteps=0,
                                     numSolverIterations=SOLVER_ITERATIONS,
                                     deterministicOverlappingPairs=1, physicsClientId=c)
        self._hold_steps = False
        contacts.set_world_parameters(c)
        self.obstacles = set(arena_mod.build(c, self.spec.arena, step_s=PHYSICS_STEP))
        x, y, z, yaw = self.spec.start
        self.robot = SalamanderBody(c, (x, y, z), yaw, pitch=self.spec.start_pitch,
                                    fixed_base=self.spec.fixed_base,
                                    visuals=self.gui or self.replay_options is not None,
                                    step_s=PHYSICS_STEP, solver_iterations=SOLVER_ITERATIONS)
        rid = self.robot.id
        for link in self.robot.all_links:
            pb.setCollisionFilterGroupMask(rid, link, ROBOT_GROUP, 0xFFFF, physicsClientId=c)
        self.eyes = Eyes(c, robot=rid)
        self.water = (Water(c, rid, self.robot.link_index, self.robot.base_inertial,
                            self.spec.fluid)
                      if self.spec.fluid is not None else None)
        self.mode_rule = GaitModeRule(CONTROLLER_WATER_LEVEL)
        children = self.robot.all_links[1:]
        self._children = children
        self._to_head = pb.invertTransform(*self.robot.base_inertial)
        #: rows of the spine bodies (after the head) in a getLinkStates(children) answer
        self._spine_rows = [children.index(i) for i in self.robot.spine_links if i >= 0]
        self._masses = np.array([pb.getDynamicsInfo(rid, i, physicsClientId=c)[0]
                                 for i in self.robot.all_links])
        self._mass_shares = (self._masses / self._masses.sum()).tolist()
        rec = Recording(capacity=self.n_steps)  # a row per 32 ms step; grows if need be
        rec.control_step_s = CONTROL_STEP
        rec.world = self.spec.name
        rec.seed = self.seed
        rec.water_level = self.spec.fluid.level if self.spec.fluid else -math.inf
        rec.body_length_m = m.body_length()
        self.recording = rec
        self._k = 0
        self._physics_k = 0
        self._targets = np.zeros(N_MOTORS)
        self.gif = (GifRecorder(self.replay_options, c,
                                Scene.of(self.spec.arena, self.robot.id))
                    if self.replay_options else None)
        self.time = 0.0
        self.kinematic = self._needs_no_stepping()
        self._history = []
        #: the joints' angles and velocities by the ideal servo, while kinematic
        self._servo_q = [0.0] * N_MOTORS  # the joints start at 0
        self._servo_caps = list(MAX_VELOCITIES)
        self._servo_velocities: tuple[float, ...] | None = None
        readings = self._read_sensors()
        self.mode_rule.update(readings.gps[2])
        self._last_readings = readings
        return readings

    def _needs_no_stepping(self) -> bool:
        """A run on the stand that touches nothing, whose every reading is scripted."""
        script, spec = self.sensor_script, self.spec
        return (BENCH_WITHOUT_STEPPING and not self._must_step and spec.fixed_base
                and spec.fluid is None
                and not self.gui and self.replay_options is None
                and script is not None and script.gps is not None and script.eyes is not None
                and all(isinstance(p, Plane) and not p.solid for p in spec.arena.parts))

    def close(self) -> None:
        if self.client >= 0:
            if self.gif is not None:
                self.replay_path = self.gif.write()
                self.gif = None
            if self.gui:
                pb.disconnect(self.client)
            else:  # emptied now (its memory), and kept for the next run
                pb.resetSimulation(physicsClientId=self.client)
                _FREE_CLIENTS.append((os.getpid(), self.client, self.replay_options is not None))
            self.client = -1

    def __enter__(self) -> Simulation:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def done(self) -> bool:
        return self._physics_k >= self.n_physics_steps

    @property
    def physics_steps_left(self) -> int:
        """4 ms steps left in the run (a control step longer than that is not taken)."""
        return self.n_physics_steps - self._physics_k

    # -- stepping -----------------------------------------------------------------------
    def step(self, targets: np.ndarray, physics_steps: int = SUBSTEPS,
             velocities: Sequence[float] | None = None,
             sample_offsets: Sequence[int] = (0, 0, 0)) -> SensorReadings:
        """Apply ``targets`` for one control step of ``physics_steps`` 4 ms steps.

        ``targets``: 10 floats, target_angle order, never NaN; +-inf is velocity control
        (Webots' ``setPosition(INFINITY)``). ``velocities``: the velocities set with
        ``setVelocity`` (rad/s; None: each motor's maximum), capped at the motor's
        maximum as Webots caps them. A step longer than what is left of the run is not
        taken: the run is over (``done``) and the last readings come back.
        ``sample_offsets``: for ds_left, ds_right and the GPS, how many physics steps
        before the end their values are read (Webots' ``WbSensor`` samples at the basic
        step of a refresh; 0: at the end). The recording keeps the end of the step.
        """
        if self.done:
            raise RuntimeError("the run is over")
        n = int(physics_steps)
        if n < 1:
            raise ValueError(f"a control step needs at least one physics step, not {n}")
        if n > self.physics_steps_left:
            # the run ends within this step: it is not taken, and the run is over (at
            # 32 ms the recording has always ended with the last whole control step)
            self._physics_k = self.n_physics_steps
            return self._last_readings
        commanded = np.asarray(targets, dtype=float)
        applied = clamp_to_limits(commanded)
        values = commanded.tolist()  # (10 plain floats: cheaper than numpy's any())
        spinning = None
        if math.inf in values or -math.inf in values:
            # velocity control is not clamped (WbMotor::setTargetPosition)
            spinning = np.isinf(commanded)
            applied[spinning] = commanded[spinning]
        if self.hold_body == "always" or (self.hold_body == "walking"
                                          and self.mode_rule.mode == WALK):
            applied[:6] = 0.0
        if self.kinematic:
            if spinning is None and max(values) <= FAR_TARGET and min(values) >= -FAR_TARGET:
                return self._step_kinematic(commanded, applied, n, velocities, sample_offsets)
            self._replay_with_stepping()  # from here on the physics answers
        robot = self.robot
        robot.drive(applied, velocities)
        servo = robot.needs_servo_steps  # a body joint in velocity control
        state = self._state  # as the last step (or reset) left it: driving moves nothing
        samples: dict[int, SensorReadings] = {}
        done = 0
        if any(sample_offsets):  # a sensor sampled inside the step (rare): stop there too
            for at in sorted({n - k for k in sample_offsets if k}):
                self._advance(at - done, servo, state)
                state, done = None, at
                samples[at] = self._sample_at(self._physics_k + at)
        self._advance(n - done, servo, state)
        return self._end_step(commanded, applied, spinning, n, sample_offsets, samples)

    def _end_step(self, commanded: np.ndarray, applied: np.ndarray,
                  spinning: np.ndarray | None, n: int, sample_offsets: Sequence[int],
                  samples: dict[int, SensorReadings]) -> SensorReadings:
        """After the ``n`` physics steps of a control step: the clock, the sensors, the
        recording's row; the readings to send (``samples``: those taken inside it)."""
        self._physics_k += n
        self.time = self._physics_k * PHYSICS_STEP_MS / 1000.0
        if self.gui:  # a window is for watching: no faster than real time
            ahead = self.time - (time.perf_counter() - self._gui_started)
            if ahead > 0:
                time.sleep(ahead)
        head, quat = self._head_frame()
        readings = self._read_sensors(head, quat)
        self._record(commanded, applied, spinning, readings, head, quat)
        self._k += 1
        if samples:
            left, right, gps = (samples.get(n - k, readings) for k in sample_offsets)
            readings = SensorReadings(readings.time, left.ds_left, right.ds_right, gps.gps,
                                      gps.gps_velocity)
        self._last_readings = readings
        return readings

    def _step_kinematic(self, commanded: np.ndarray, applied: np.ndarray, n: int,
                        velocities: Sequence[float] | None,
                        sample_offsets: Sequence[int]) -> SensorReadings:
        """One control step by the ideal servo: per 4 ms, ``v = clamp(P (target - q),
        -cap, cap)`` and ``q += v dt``, as Webots' motor asks ODE's joint for ``v`` and
        ODE reaches it (``WbMotor::computeCurrentDynamicVelocity``); the pose is then set
        in PyBullet, kinematically, for the recording."""
        self._history.append((commanded.copy(), n,
                              None if velocities is None else tuple(velocities),
                              tuple(sample_offsets)))
        if velocities is not None and tuple(velocities) != self._servo_velocities:
            # as SalamanderBody.set_velocities: |v| capped at maxVelocity, 0 holds
            self._servo_velocities = tuple(velocities)
            self._servo_caps = [max(min(abs(v), c), 1e-9)
                                for v, c in zip(velocities, MAX_VELOCITIES, strict=True)]
        targets, caps, q = applied.tolist(), self._servo_caps, self._servo_q
        rate = [0.0] * N_MOTORS
        gain, dt = WEBOTS_P, PHYSICS_STEP
        samples: dict[int, SensorReadings] = {}
        inside = {n - k for k in sample_offsets if k}
        for step in range(1, n + 1):
            for i in range(N_MOTORS):
                v = gain * (targets[i] - q[i])
                v = caps[i] if v > caps[i] else -caps[i] if v < -caps[i] else v
                rate[i] = v
                q[i] += v * dt
            if step in inside:  # scripted readings: only the time matters
                samples[step] = self._sample_at(self._physics_k + step)
        robot = self.robot
        pb.resetJointStatesMultiDof(robot.id, robot.motor_joints, [[a] for a in q],
                                    [[v] for v in rate], physicsClientId=self.client)
        return self._end_step(commanded, applied, None, n, sample_offsets, samples)

    def _replay_with_stepping(self) -> None:
        """Rebuild the world and drive it, stepped, through every step taken so far: the
        state (and the recording) a run stepped from its start has at this point."""
        history = self._history
        self._must_step = True
        self.reset()
        for commanded, n, velocities, offsets in history:
            self.step(commanded, n, velocities, offsets)

    def _advance(self, k: int, servo: bool, state: BodyState | None) -> None:
        """``k`` physics steps: the servo's and the water's forces, then the step.

        In water, each whole hold of the water's forces is one ``stepSimulation`` of
        ``UPDATE_EVERY`` substeps, its forces applied once (``Water.apply_hold``): the
        same physics steps, with one call into PyBullet and one application of the
        forces instead of one per step. The servo (velocity control) and a step that
        is not a whole hold are taken one 4 ms step at a time."""
        water = self.water
        if water is None or servo:
            self._single_steps(k, servo, state)
            return
        lead = min(water.steps_to_hold(), k)  # the rest of a hold a split step began
        if lead:
            self._single_steps(lead, False, state)
            state, k = None, k - lead
        holds, k = divmod(k, UPDATE_EVERY)
        if holds:
            c = self.client
            self._step_holds(True)
            for _ in range(holds):
                water.apply_hold(state)
                state = None
                pb.stepSimulation(c)
        if k:
            self._single_steps(k, False, state)

    def _step_holds(self, hold: bool) -> None:
        """A ``stepSimulation`` call from now on takes a whole hold of the water's forces
        (``UPDATE_EVERY`` substeps of 4 ms), or one 4 ms step."""
        if hold != self._hold_steps:
            pb.setPhysicsEngineParameter(
                fixedTimeStep=PHYSICS_STEP * (UPDATE_EVERY if hold else 1),
                numSubSteps=UPDATE_EVERY if hold else 0, physicsClientId=self.client)
            self._hold_steps = hold

    def _single_steps(self, k: int, servo: bool, state: BodyState | None) -> None:
        """``k`` physics steps of 4 ms, one ``stepSimulation`` each."""
        robot, water, c = self.robot, self.water, self.client
        self._step_holds(False)
        for _ in range(k):
            if servo:
                robot.servo_step()
            if water is not None:
                water.apply(state)
                state = None
            pb.stepSimulation(c)

    def _sample_at(self, physics_k: int) -> SensorReadings:
        """The sensors as they read after physics step ``physics_k`` (within a step)."""
        end_time, self.time = self.time, physics_k * PHYSICS_STEP_MS / 1000.0
        try:
            return self._read_sensors()
        finally:
            self.time = end_time

    def _head_frame(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """The head's pose, from the robot's state read now (kept for the recording and
        the water's next computation)."""
        self._state = state = read_body_state(self.client, self.robot.id, self._to_head,
                                             self._children)
        return state.head_pos, state.head_quat

    def _read_sensors(self, head: tuple[float, ...] | None = None,
                      quat: tuple[float, ...] | None = None) -> SensorReadings:
        if head is None or quat is None:
            head, quat = self._head_frame()
        script = self.sensor_script
        if script is not None and script.eyes is not None:
            left, right = script.eyes(self.time)
        else:
            left, right = self.eyes.read_pose(head, quat)
        if script is not None and script.gps is not None:
            gps = tuple(float(v) for v in script.gps(self.time))
            # the scripted path's velocity over the last basic time step
            before = script.gps(max(self.time - PHYSICS_STEP, 0.0))
            gps_velocity = tuple((a - float(b)) / PHYSICS_STEP for a, b in zip(gps, before,
                                                                                strict=True))
        else:
            gps = head
            gps_velocity = self._head_velocity(head)
        return SensorReadings(self.time, float(left), float(right), gps,  # type: ignore[arg-type]
                              gps_velocity)  # type: ignore[arg-type]

    def _head_velocity(self, head: tuple[float, ...]) -> tuple[float, float, float]:
        """World velocity of the head's frame origin, where the GPS is: what Webots'
        ``WbGps`` reports as the speed vector (``dBodyGetPointVel`` of the head body)."""
        state = self._state  # read with the head's frame, after the step
        lin, ang, com = state.base_lin, state.base_ang, state.base_pos
        r = (head[0] - com[0], head[1] - com[1], head[2] - com[2])
        return (lin[0] + ang[1] * r[2] - ang[2] * r[1],
                lin[1] + ang[2] * r[0] - ang[0] * r[2],
                lin[2] + ang[0] * r[1] - ang[1] * r[0])

    def _record(self, commanded: np.ndarray, applied: np.ndarray, spinning: np.ndarray | None,
                readings: SensorReadings, head: tuple[float, ...],
                quat: tuple[float, ...]) -> None:
        """One row of the recording; ``spinning``: the motors in velocity control, if any."""
        rec, k, c, rid = self.recording, self._k, self.client, self.robot.id
        if k >= rec.capacity:
            rec.grow(min(2 * rec.capacity + 16, self.n_physics_steps))
        state = self._state
        lin, ang = state.base_lin, state.base_ang
        all_states = state.states
        states = [all_states[i] for i in self._spine_rows]
        rec.t[k] = self.time
        rec.commanded[k] = commanded
        rec.applied[k] = applied
        rec.measured[k] = self.robot.joint_angles()
        if spinning is not None:
            # velocity control has no target: record the angle the motor was driven to,
            # so that the analysis sees the motion it made (and the mode, to tell)
            rec.velocity_control[k] = spinning
            rec.commanded[k, spinning] = rec.measured[k, spinning]
            rec.applied[k, spinning] = rec.measured[k, spinning]
        rec.base_pos[k] = head
        rec.base_quat[k] = quat
        rec.base_lin_vel[k] = lin
        rec.base_ang_vel[k] = ang
        # the robot's centre of mass: its bodies' mass-weighted mean (in plain floats, 13
        # bodies: cheaper than making them an array)
        x = y = z = 0.0
        for share, p in zip(self._mass_shares, (state.base_pos, *[s[0] for s in all_states]),
                            strict=True):
            x += share * p[0]
            y += share * p[1]
            z += share * p[2]
        rec.com_pos[k] = (x, y, z)
        spine = rec.spine[k].reshape(-1)  # (a view of the row)
        spine[:3] = head
        spine[3:] = [v for s in states for v in s[4]]
        # z of each body's up axis: the (2, 2) entry of its rotation matrix (nine
        # numbers: plain floats, the same operations as numpy's square and sums)
        rec.spine_up_z[k] = [1.0 - 2.0 * (q[0] * q[0] + q[1] * q[1])
                             for q in (state.head_quat, *[s[5] for s in states])]
        rec.eyes[k] = (readings.ds_left, readings.ds_right)
        rec.gps[k] = readings.gps
        rec.mode[k] = self.mode_rule.update(readings.gps[2])
        contacts = 0
        for ob in self.obstacles:
            contacts += len(pb.getContactPoints(rid, ob, physicsClientId=c))
        rec.wall_contacts[k] = contacts
        rec.n = k + 1
        if self.gif is not None:
            yaw = math.atan2(*(head[:2] - rec.spine[k, 5, :2])[::-1])
            self.gif.maybe_capture(self.time, rec.com_pos[k], yaw,
                                   MODE_NAMES.get(int(rec.mode[k])))

    # -- for plots ----------------------------------------------------------------------
    def arena_outline(self) -> list[dict]:
        return arena_mod.outline(self.spec.arena)
