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

from dataclasses import dataclass

import numpy as np

from grader.world import robot_model as m
from grader.world.bullet import pb
from grader.world.robot_urdf import urdf_path

POSITION_GAIN = 10.0 * 0.004
VELOCITY_GAIN = 1.0
#: The motors' limits as Webots reports them (0, 0 = unlimited), in target order.
MOTOR_LIMITS: tuple[tuple[float, float], ...] = tuple(
    [(-m.BODY_JOINT_LIMIT, m.BODY_JOINT_LIMIT)] * len(m.BODY_MOTORS)
    + [(0.0, 0.0)] * len(m.LEG_MOTORS)
)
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


    def drive(self, targets: np.ndarray) -> None:
        """Command the 10 motors toward ``targets`` (already clamped) for the next step."""
        pb.setJointMotorControlArray(
            self.id, self.motor_joints, pb.POSITION_CONTROL,
            targetPositions=targets.tolist(), targetVelocities=self._zeros,
            forces=self._max_force, positionGains=self._kp, velocityGains=self._kd,
            physicsClientId=self.client,
        )

    def joint_angles(self) -> np.ndarray:
        states = pb.getJointStates(self.id, self.motor_joints, physicsClientId=self.client)
        return np.array([s[0] for s in states])

    def base_state(self) -> RobotState:
        pos, quat = self.head_frame()
        lin, ang = pb.getBaseVelocity(self.id, physicsClientId=self.client)
        return RobotState(np.array(pos), np.array(quat), np.array(lin), np.array(ang),
                          self.joint_angles())
