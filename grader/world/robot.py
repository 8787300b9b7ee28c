"""The salamander in a PyBullet client: loading, motors, and reading its state.

Motor model: Webots' servo. Every physics step Webots' position-controlled
RotationalMotor asks the joint for the velocity ``v = P (target - position)``
(``controlPID`` 10, 0, 0), capped by the motor's velocity (``maxVelocity``, or less if
the controller set one with ``setVelocity``), and ODE's joint motor reaches it with at
most ``maxTorque`` (``WbMotor::computeCurrentDynamicVelocity``, ``WbHingeJoint::
prePhysicsStep``: ``dParamVel`` and ``dParamFMax``). The same here, with PyBullet's
POSITION_CONTROL, whose motor row asks for ``kp * error / dt + v + kd * (v_target - v)``
(v the current velocity), clamped to ``maxVelocity``, within ``force``:

- ``velocityGain`` = :data:`VELOCITY_GAIN` = 1 with ``targetVelocity`` 0: the row then
  asks for exactly ``kp / dt * error``, a P servo on velocity as in Webots.
- ``positionGain`` = :data:`POSITION_GAIN` = 10 * 0.004 s: Webots' P of 10 per second
  at our 4 ms step.
- the cap: each motor's own, set on its motor row (``maxVelocity`` of
  ``setJointMotorControl2``, which the row keeps); body 10 rad/s (Webots' default),
  legs 20 (the proto's). (PyBullet's ``maxJointVelocity`` is one value for the whole
  body, the last one set: it is left at its default, 100 rad/s, out of the way.)
  :meth:`SalamanderBody.set_velocity_caps` takes one cap per motor.
- ``force`` = the proto's ``maxTorque`` (100 N m).
- solved exactly, as Webots solves it: Webots steps ODE with ``dWorldStep``
  (``WbSimulationCluster::step``), ODE's exact big-matrix LCP solver, not the iterative
  ``dWorldQuickStep``. Here PyBullet's exact MLCP solver (:data:`SOLVER`, Dantzig's
  algorithm), with WorldInfo's default ``CFM`` of 1e-5 (:data:`SOLVER_CFM`): the joints
  follow the ideal servo to within rounding, in water and on land alike (0.0000 rad rms
  on flat land, legs only, the handout's walk and the sample's walk). PyBullet's
  iterative solver, its default, converges slowly where a 7 g leg presses a 1.85 kg
  body against the ground (a mass ratio of 250): with 50 iterations the legs on land are
  0.24-0.49 rad rms off the servo, with 800 still 0.01-0.02, at several times the exact
  solver's cost (``benchmarks/measure_physics_facts.py``). :data:`MOTOR_INNER_ITERATIONS`
  is what the iterative solver would sweep the motor rows (kept for the fallback PyBullet
  uses when a problem has no exact solution).
"""

from __future__ import annotations

import contextlib
import math
import os
import sys
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from grader.world import contacts
from grader.world import robot_model as m
from grader.world.bullet import pb
from grader.world.robot_urdf import urdf_path

#: Webots' default controlPID P of a motor (1/s)
WEBOTS_P = 10.0
POSITION_GAIN = WEBOTS_P * 0.004
VELOCITY_GAIN = 1.0
#: Sweeps over the motor rows per solver iteration (see the module docstring).
MOTOR_INNER_ITERATIONS = 3
#: PyBullet's constraint solver for the robot's world: the exact MLCP one, as Webots'
#: ``dWorldStep`` (see the module docstring); ``globalCFM``: WorldInfo's default ``CFM``
#: (``resources/nodes/WorldInfo.wrl``), which also keeps the problem well-posed when
#: contacts are redundant.
SOLVER = pb.CONSTRAINT_SOLVER_LCP_DANTZIG
SOLVER_CFM = 1e-5
#: Each motor's own velocity cap (rad/s), in target order: Webots' ``maxVelocity``.
MAX_VELOCITY = np.array([m.BODY_MAX_VELOCITY] * len(m.BODY_MOTORS)
                        + [m.LEG_MAX_VELOCITY] * len(m.LEG_MOTORS))
#: The motors' limits as Webots reports them (0, 0 = unlimited), in target order.
MOTOR_LIMITS: tuple[tuple[float, float], ...] = tuple(
    [(-m.BODY_JOINT_LIMIT, m.BODY_JOINT_LIMIT)] * len(m.BODY_MOTORS)
    + [(0.0, 0.0)] * len(m.LEG_MOTORS)
)
#: The same, as plain floats (what the controller's API reports as getMaxVelocity()).
MAX_VELOCITIES: tuple[float, ...] = tuple(float(v) for v in MAX_VELOCITY)
#: A finite target this far away is driven as velocity control at the set velocity: Webots'
#: P servo saturates (v = clamp(P * error, -|v|, |v|)) until it comes within |v| / P = 2 rad,
#: which a leg at 20 rad/s reaches after 14 hours; PyBullet's own servo would overflow.
FAR_TARGET = 1.0e6
_LOWER = np.array([lo if lo != hi else -np.inf for lo, hi in MOTOR_LIMITS])
_UPPER = np.array([hi if lo != hi else np.inf for lo, hi in MOTOR_LIMITS])


def clamp_to_limits(targets: np.ndarray) -> np.ndarray:
    """Clamp as Webots' ``wb_motor_set_position`` does: to the limits, none for the legs."""
    return np.minimum(np.maximum(targets, _LOWER), _UPPER)  # np.clip, without its wrapper


@dataclass
class RobotState:
    base_pos: np.ndarray
    base_quat: np.ndarray
    base_lin_vel: np.ndarray
    base_ang_vel: np.ndarray
    joint_angles: np.ndarray


class SalamanderBody:
    """One salamander loaded in a client. Link index -1 is the head (the root)."""

    def __init__(self, client: int, position: tuple[float, float, float], yaw: float,
                 fixed_base: bool = False, visuals: bool = True, *, pitch: float = 0.0,
                 step_s: float = 0.004, solver_iterations: int = 10) -> None:
        """``visuals=False`` leaves out the shapes that only a camera sees: nothing in the
        physics changes, and loading takes half the time (a fixed cost of every run).
        ``pitch``: about the robot's left axis, nose down positive (after it, ``yaw``).
        ``step_s``: the physics step, which Webots' soft contacts depend on;
        ``solver_iterations``: the client's (the exact solver's fallback)."""
        self.client = client
        orientation = pb.getQuaternionFromEuler((0.0, pitch, yaw))  # pitch, then yaw
        # the proto's Cylinder bounding objects are ODE cylinders (dCreateCylinder), not
        # the convex hulls PyBullet makes of a URDF cylinder by default (and dearer to
        # collide)
        flags = pb.URDF_USE_INERTIA_FROM_FILE | pb.URDF_USE_IMPLICIT_CYLINDER
        if not visuals:
            flags |= pb.URDF_IGNORE_VISUAL_SHAPES
        self.id = pb.loadURDF(
            str(urdf_path()), position, orientation, useFixedBase=fixed_base,
            flags=flags, physicsClientId=client,
        )
        names: dict[str, int] = {}
        links: dict[str, int] = {m.SPINE[0].name: -1}
        for j in range(pb.getNumJoints(self.id, physicsClientId=client)):
            info = pb.getJointInfo(self.id, j, physicsClientId=client)
            names[info[1].decode()] = j
            links[info[12].decode()] = j
        self.link_index = links
        self.motor_joints = [names[n] for n in m.MOTORS]
        self.leg_links = [names[n] for n in m.LEG_MOTORS]
        #: link indices of the 9 spine bodies, head first (-1 is the root)
        self.spine_links = [links[b.name] for b in m.SPINE]
        self.all_links = [-1, *range(pb.getNumJoints(self.id, physicsClientId=client))]
        self._max_force = [m.MAX_TORQUE] * len(self.motor_joints)
        for link in self.all_links:
            contacts.robot_link(client, self.id, link, leg=link in self.leg_links,
                                step_s=step_s)
            pb.changeDynamics(self.id, link, linearDamping=0.0, angularDamping=0.0,
                              physicsClientId=client)
        self._max_velocity = list(MAX_VELOCITIES)
        self._velocities: tuple[float, ...] = MAX_VELOCITIES
        self._signed_velocities = list(self._max_velocity)
        #: (index, joint) of the body motors in velocity control, held at their limits by
        #: servo_step()
        self._servoed: list[tuple[int, int]] = []
        #: the velocity cap of each motor's row now (rad/s), target order
        self.velocity_caps = np.full(len(self.motor_joints), np.inf)
        self._targets = [0.0] * len(self.motor_joints)  # the joints start at 0
        self.set_velocity_caps(MAX_VELOCITY)
        pb.setPhysicsEngineParameter(numNonContactInnerIterations=MOTOR_INNER_ITERATIONS,
                                     physicsClientId=client)
        with quiet_stdout():  # PyBullet prints the solver's name when it changes
            pb.setPhysicsEngineParameter(constraintSolverType=SOLVER, globalCFM=SOLVER_CFM,
                                         physicsClientId=client)
        n = len(self.motor_joints)
        self._zeros, self._kp, self._kd = [0.0] * n, [POSITION_GAIN] * n, [VELOCITY_GAIN] * n
        # PyBullet puts the base at its principal axes of inertia (the proto's inertia
        # has an xz term), so the pose it reports for the root is not the head's frame:
        # keep the inverse of that offset to recover the head frame.
        info = pb.getDynamicsInfo(self.id, -1, physicsClientId=client)
        self.base_inertial = (tuple(info[3]), tuple(info[4]))
        self._to_head = pb.invertTransform(*self.base_inertial)

    def head_frame(self) -> tuple[tuple[float, ...], tuple[float, ...]]:
        """World position and orientation (x, y, z, w) of the head's own frame."""
        pos, quat = pb.getBasePositionAndOrientation(self.id, physicsClientId=self.client)
        return pb.multiplyTransforms(pos, quat, *self._to_head)


    def set_velocity_caps(self, caps: np.ndarray) -> None:
        """Cap each motor's servo velocity (rad/s, target order), as Webots caps ``v``.

        Only the motors whose cap changes are touched (one ``setJointMotorControl2`` each,
        whose ``maxVelocity`` the motor row keeps for the ``drive`` calls that follow; it
        repeats the last target driven). For ``setVelocity``, pass
        ``min(|requested|, MAX_VELOCITY)`` per motor. Caps must be positive (PyBullet
        ignores a ``maxVelocity`` of 0: hold a joint with a tiny cap such as 1e-9).
        """
        caps = np.asarray(caps, dtype=float)
        if caps.shape != self.velocity_caps.shape or not np.all(caps > 0):
            raise ValueError(f"velocity caps must be {len(self.velocity_caps)} positive values "
                             f"(rad/s), got {caps.tolist()}")
        for i in np.nonzero(caps != self.velocity_caps)[0]:
            pb.setJointMotorControl2(
                self.id, self.motor_joints[i], pb.POSITION_CONTROL,
                targetPosition=self._targets[i], targetVelocity=0.0,
                force=m.MAX_TORQUE, positionGain=POSITION_GAIN, velocityGain=VELOCITY_GAIN,
                maxVelocity=float(caps[i]), physicsClientId=self.client)
        self.velocity_caps = caps.copy()

    def drive(self, targets: np.ndarray, velocities: Sequence[float] | None = None) -> None:
        """Command the 10 motors toward ``targets`` (already clamped) for the next step.

        ``velocities`` (rad/s; None: each motor's maximum) is what the controller set with
        ``setVelocity``. As in Webots' ``WbMotor::computeCurrentDynamicVelocity``: in
        position control the servo's speed is capped at ``|v|`` (at most maxVelocity: the
        motor row's cap, :meth:`set_velocity_caps`); an infinite target is velocity
        control at ``v`` (signed, whatever the infinity's sign).
        """
        if velocities is not None and velocities != self._velocities:
            self._set_velocities(tuple(velocities))
        values = targets.tolist()
        self._targets = values
        self._servoed = []
        if max(values) <= FAR_TARGET and min(values) >= -FAR_TARGET:  # the common case
            pb.setJointMotorControlArray(
                self.id, self.motor_joints, pb.POSITION_CONTROL,
                targetPositions=values, targetVelocities=self._zeros,
                forces=self._max_force, positionGains=self._kp, velocityGains=self._kd,
                physicsClientId=self.client,
            )
            return
        c = self.client
        for i, (joint, x) in enumerate(zip(self.motor_joints, values, strict=True)):
            if math.isinf(x) and MOTOR_LIMITS[i][0] != MOTOR_LIMITS[i][1]:
                self._servoed.append((i, joint))  # turns up to its limit: servo_step()
            elif abs(x) > FAR_TARGET:
                # velocity control (inf), or saturated toward a far target, which turns
                # the motor at |v| toward it for the next 14 hours
                v = (self._signed_velocities[i] if math.isinf(x)
                     else math.copysign(float(self.velocity_caps[i]), x))
                pb.setJointMotorControl2(self.id, joint, pb.VELOCITY_CONTROL,
                                         targetVelocity=v, force=m.MAX_TORQUE,
                                         physicsClientId=c)
            else:
                pb.setJointMotorControl2(self.id, joint, pb.POSITION_CONTROL,
                                         targetPosition=x, targetVelocity=0.0,
                                         force=m.MAX_TORQUE, positionGain=POSITION_GAIN,
                                         velocityGain=VELOCITY_GAIN,
                                         maxVelocity=float(self.velocity_caps[i]),
                                         physicsClientId=c)

    @property
    def needs_servo_steps(self) -> bool:
        """True when :meth:`servo_step` must run before each physics step."""
        return bool(self._servoed)

    def servo_step(self) -> None:
        """A body joint in velocity control turns at ``v`` until it reaches its limit and
        is held there, as the joint's stops hold it in Webots (PyBullet does not enforce
        the URDF's limits): once per physics step, Webots' P servo toward the limit."""
        c = self.client
        joints = [joint for _, joint in self._servoed]
        states = pb.getJointStates(self.id, joints, physicsClientId=c)
        for (i, joint), state in zip(self._servoed, states, strict=True):
            position = state[0]
            v = self._signed_velocities[i]
            lo, hi = MOTOR_LIMITS[i]
            if v > 0.0 and position >= hi:
                v = WEBOTS_P * (hi - position)
            elif v < 0.0 and position <= lo:
                v = WEBOTS_P * (lo - position)
            pb.setJointMotorControl2(self.id, joint, pb.VELOCITY_CONTROL, targetVelocity=v,
                                     force=m.MAX_TORQUE, physicsClientId=c)

    def _set_velocities(self, velocities: tuple[float, ...]) -> None:
        """The velocities set with ``setVelocity``, capped at maxVelocity as WbMotor caps
        them, and each motor row's cap set to ``|v|`` (a velocity of 0 holds the joint:
        a tiny positive cap, PyBullet ignores 0)."""
        self._velocities = velocities
        vmax = self._max_velocity
        self._signed_velocities = [min(max(v, -c), c)
                                   for v, c in zip(velocities, vmax, strict=True)]
        self.set_velocity_caps(np.maximum(np.abs(self._signed_velocities), 1e-9))

    def joint_angles(self) -> np.ndarray:
        states = pb.getJointStates(self.id, self.motor_joints, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def base_state(self) -> RobotState:
        pos, quat = self.head_frame()
        lin, ang = pb.getBaseVelocity(self.id, physicsClientId=self.client)
        return RobotState(np.array(pos), np.array(quat), np.array(lin), np.array(ang),
                          self.joint_angles())


@contextlib.contextmanager
def quiet_stdout() -> Iterator[None]:
    """Standard output (file descriptor 1) sent to /dev/null meanwhile: PyBullet's C++
    side prints there, and the grader's output is the student's report."""
    sys.stdout.flush()
    saved = os.dup(1)
    null = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(null, 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(null)
