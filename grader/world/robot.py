"""The salamander in a PyBullet client: loading, motors, and reading its state.

Motor model. Webots drives a position-controlled RotationalMotor with a P controller
on velocity (``controlPID`` 10, 0, 0: velocity = 10 * error), capped at
``maxVelocity`` and ``maxTorque``. PyBullet's POSITION_CONTROL asks its motor
constraint for the velocity ``kp * error / dt + v + kd * (v_target - v)`` (v the
current velocity), limited by ``force``. So:

- ``velocityGain`` = :data:`VELOCITY_GAIN` = 1 with ``targetVelocity`` 0: the motor
  then asks for exactly ``kp / dt * error``, a P servo on velocity as in Webots.
  (With a gain of 0 the current velocity is never resisted and the joints ring.)
- ``positionGain`` = :data:`POSITION_GAIN` = 10 * 0.004 s: Webots' P of 10 per second
  at our 4 ms step (PyBullet's default 0.1 would be 2.5 times stiffer). A 1.4 Hz wave
  is then followed at 0.76 of its amplitude, 34 deg behind, as the sample's servo
  does (0.75 and 41 deg by the first-order formula). Walking on land with the
  handout's C-shaped body wave is sensitive to this gain: P 8 or 11 to 15 turn its
  forward walk into a sideways or backward one, so keep it at Webots' value.
- ``force`` = the proto's ``maxTorque`` (100 N m) and ``maxJointVelocity`` 10 rad/s
  (body, Webots' default) or 20 rad/s (legs, the proto's).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from grader.world import robot_model as m
from grader.world.bullet import pb
from grader.world.robot_urdf import urdf_path

#: Webots' default controlPID P of a motor (1/s)
WEBOTS_P = 10.0
POSITION_GAIN = WEBOTS_P * 0.004
VELOCITY_GAIN = 1.0
#: The motors' limits as Webots reports them (0, 0 = unlimited), in target order.
MOTOR_LIMITS: tuple[tuple[float, float], ...] = tuple(
    [(-m.BODY_JOINT_LIMIT, m.BODY_JOINT_LIMIT)] * len(m.BODY_MOTORS)
    + [(0.0, 0.0)] * len(m.LEG_MOTORS)
)
#: Each motor's maxVelocity (rad/s), in target order: body Webots' default, legs the proto's.
MAX_VELOCITIES: tuple[float, ...] = tuple(
    [m.BODY_MAX_VELOCITY] * len(m.BODY_MOTORS) + [m.LEG_MAX_VELOCITY] * len(m.LEG_MOTORS)
)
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
                 fixed_base: bool = False, visuals: bool = True) -> None:
        """``visuals=False`` leaves out the shapes that only a camera sees: nothing in the
        physics changes, and loading takes half the time (a fixed cost of every run)."""
        self.client = client
        orientation = pb.getQuaternionFromEuler((0.0, 0.0, yaw))
        flags = pb.URDF_USE_INERTIA_FROM_FILE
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
        self._max_velocity = [m.BODY_MAX_VELOCITY] * len(m.BODY_MOTORS) + [
            m.LEG_MAX_VELOCITY
        ] * len(m.LEG_MOTORS)
        for link in self.all_links:
            friction = m.LEG_FRICTION if link in self.leg_links else m.BODY_FRICTION
            pb.changeDynamics(self.id, link, lateralFriction=friction, restitution=0.0,
                              linearDamping=0.0, angularDamping=0.0,
                              physicsClientId=client)
        for j, vmax in zip(self.motor_joints, self._max_velocity, strict=True):
            pb.changeDynamics(self.id, j, maxJointVelocity=vmax, physicsClientId=client)
        self._velocities: tuple[float, ...] = tuple(self._max_velocity)
        self._signed_velocities = list(self._max_velocity)
        self._caps = list(self._max_velocity)
        #: True once a motor's set velocity is below its maximum (drive() then caps it)
        self._capped = False
        #: (index, joint, target) of the motors servoed by servo_step()
        self._servoed: list[tuple[int, int, float]] = []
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


    def drive(self, targets: np.ndarray, velocities: Sequence[float] | None = None) -> None:
        """Command the 10 motors toward ``targets`` (already clamped) for the next step.

        ``velocities`` (rad/s; None: each motor's maximum) is what the controller set with
        ``setVelocity``. As in Webots' ``WbMotor::computeCurrentDynamicVelocity``: in
        position control the servo's speed is capped at ``|v|`` (at most maxVelocity); an
        infinite target is velocity control at ``v`` (signed, whatever the infinity's
        sign). A motor whose velocity was never lowered is driven exactly as before.
        """
        if velocities is not None and velocities != self._velocities:
            self._set_velocities(tuple(velocities))
        values = targets.tolist()
        if (not self._capped and max(values) <= FAR_TARGET
                and min(values) >= -FAR_TARGET):  # the common case: one call
            pb.setJointMotorControlArray(
                self.id, self.motor_joints, pb.POSITION_CONTROL,
                targetPositions=values, targetVelocities=self._zeros,
                forces=self._max_force, positionGains=self._kp, velocityGains=self._kd,
                physicsClientId=self.client,
            )
            self._servoed = []
            return
        c = self.client
        self._servoed = []
        for i, (joint, x) in enumerate(zip(self.motor_joints, values, strict=True)):
            if math.isinf(x) and MOTOR_LIMITS[i][0] != MOTOR_LIMITS[i][1]:
                self._servoed.append((i, joint, x))  # turns up to its limit: servo_step()
            elif abs(x) > FAR_TARGET:
                # velocity control (inf), or saturated toward a far target, which turns
                # the motor at |v| toward it for the next 14 hours
                v = (self._signed_velocities[i] if math.isinf(x)
                     else math.copysign(self._caps[i], x))
                pb.setJointMotorControl2(self.id, joint, pb.VELOCITY_CONTROL,
                                         targetVelocity=v, force=m.MAX_TORQUE,
                                         physicsClientId=c)
            elif self._caps[i] < self._max_velocity[i]:
                self._servoed.append((i, joint, x))  # see servo_step()
            else:
                pb.setJointMotorControl2(self.id, joint, pb.POSITION_CONTROL,
                                         targetPosition=x, targetVelocity=0.0,
                                         force=m.MAX_TORQUE, positionGain=POSITION_GAIN,
                                         velocityGain=VELOCITY_GAIN, physicsClientId=c)

    @property
    def needs_servo_steps(self) -> bool:
        """True when :meth:`servo_step` must run before each physics step."""
        return bool(self._servoed)

    def servo_step(self) -> None:
        """Webots' capped P servo for the motors whose velocity was lowered, once per
        physics step as ``WbMotor::computeCurrentDynamicVelocity`` runs it: velocity
        ``P * error`` (P = 10/s) clamped to ``|v|``, driven at maxTorque. (PyBullet's own
        ``maxVelocity`` clamp is not that: its solver lets the joint reach about 0.6 of
        the cap.) A body joint in velocity control turns at ``v`` until it reaches its
        limit and is held there, as the joint's stops hold it in Webots (PyBullet does
        not enforce the URDF's limits)."""
        c = self.client
        joints = [joint for _, joint, _ in self._servoed]
        states = pb.getJointStates(self.id, joints, physicsClientId=c)
        for (i, joint, x), state in zip(self._servoed, states, strict=True):
            position = state[0]
            if math.isinf(x):
                v = self._signed_velocities[i]
                lo, hi = MOTOR_LIMITS[i]
                if v > 0.0 and position >= hi:
                    v = WEBOTS_P * (hi - position)
                elif v < 0.0 and position <= lo:
                    v = WEBOTS_P * (lo - position)
            else:
                cap = self._caps[i]
                v = min(max(WEBOTS_P * (x - position), -cap), cap)
            pb.setJointMotorControl2(self.id, joint, pb.VELOCITY_CONTROL, targetVelocity=v,
                                     force=m.MAX_TORQUE, physicsClientId=c)

    def _set_velocities(self, velocities: tuple[float, ...]) -> None:
        """The velocities set with ``setVelocity``, capped at maxVelocity as WbMotor caps
        them. (Not PyBullet's ``maxJointVelocity``: that is one value per body.)"""
        self._velocities = velocities
        vmax = self._max_velocity
        self._signed_velocities = [min(max(v, -c), c)
                                   for v, c in zip(velocities, vmax, strict=True)]
        self._caps = [abs(v) for v in self._signed_velocities]
        self._capped = self._caps != list(vmax)

    def joint_angles(self) -> np.ndarray:
        states = pb.getJointStates(self.id, self.motor_joints, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def base_state(self) -> RobotState:
        pos, quat = self.head_frame()
        lin, ang = pb.getBaseVelocity(self.id, physicsClientId=self.client)
        return RobotState(np.array(pos), np.array(quat), np.array(lin), np.array(ang),
                          self.joint_angles())
