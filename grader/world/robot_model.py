"""The salamander robot as named parameters: the one place its numbers live.

Every number is read off the Webots ``Salamander.proto`` (Cyberbotics, EPFL Biorob
"Salamandra robotica"), summarised in ``shared/reference/webots-salamander.md``.
:mod:`grader.world.robot_urdf` turns these parameters into a URDF; the water model
takes its drag coefficients and areas from here.

Frames: x forward, y left, z up. The head is the root; the body trails toward -x.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: The eyes' range (m): each DistanceSensor's ``lookupTable [0 0 0, 0.7 0.7 0]`` maps a
#: distance to itself up to 0.7 m and reads 0.7 beyond.
EYE_RANGE = 0.7
#: Body joints: +-65 deg (``minPosition``/``maxPosition`` of the proto).
BODY_JOINT_LIMIT = 1.13446
#: ``maxTorque`` of every motor in the proto.
MAX_TORQUE = 100.0
#: Webots' default ``maxVelocity`` of a RotationalMotor; the body motors keep it.
BODY_MAX_VELOCITY = 10.0
#: ``maxVelocity`` of the leg motors in the proto.
LEG_MAX_VELOCITY = 20.0


@dataclass(frozen=True)
class SegmentShape:
    """A spine body: a vertical cylinder (the joint housing) and a box trailing behind it."""

    cylinder_radius: float
    cylinder_height: float
    box_size: tuple[float, float, float]
    box_offset_x: float
    mass: float
    com: tuple[float, float, float]
    #: inertia about the centre of mass: (ixx, iyy, izz, ixy, ixz, iyz) as in the proto
    inertia: tuple[float, float, float, float, float, float]

    @property
    def volume(self) -> float:
        bx, by, bz = self.box_size
        return math.pi * self.cylinder_radius**2 * self.cylinder_height + bx * by * bz

    @property
    def height(self) -> float:
        return max(self.box_size[2], self.cylinder_height)


SMALL_SEGMENT = SegmentShape(
    cylinder_radius=0.019,
    cylinder_height=0.0561,
    box_size=(0.076, 0.038, 0.056),
    box_offset_x=-0.038,
    mass=0.180281,
    com=(-0.038, 0.0, -0.014),
    inertia=(0.000102659, 0.000222864, 0.000160531, 0.0, -2.70783e-5, 0.0),
)

GIRDLE_SEGMENT = SegmentShape(
    cylinder_radius=0.032,
    cylinder_height=0.0561,
    box_size=(0.047, 0.064, 0.056),
    box_offset_x=-0.0235,
    mass=0.279137,
    com=(-0.0235, 0.0, -0.014),
    inertia=(0.000210752, 0.000269294, 0.000224459, 0.0, -4.75005e-5, 0.0),
)


@dataclass(frozen=True)
class Hydro:
    """Webots ImmersionProperties of one body.

    ``drag``: ``dragForceCoefficients`` (x, y, z of the body). With ``referenceArea``
    "xyz-projection" (the spine) each applies to the immersed area projected on the
    plane normal to its axis; with the default "immersed area" (the legs, whose
    ImmersionProperties set no referenceArea) Webots uses ``drag[0]`` alone, on the
    whole immersed surface, in every direction.
    """

    drag: tuple[float, float, float]
    viscous_torque: float = 0.0
    projected: bool = True


HEAD_HYDRO = Hydro(drag=(1.0, 2.0, 1.0), viscous_torque=5.0)
SMALL_HYDRO = Hydro(drag=(0.0, 3.1, 1.3), viscous_torque=5.0)
GIRDLE_HYDRO = Hydro(drag=(0.75, 1.8, 0.95), viscous_torque=5.0)
FEMUR_HYDRO = Hydro(drag=(0.15, 0.0, 0.15), projected=False)
TIBIA_HYDRO = Hydro(drag=(0.15, 0.95, 0.15), projected=False)


@dataclass(frozen=True)
class SpineBody:
    name: str
    shape: SegmentShape
    hydro: Hydro
    #: joint to the previous body; ``None`` for a joint treated as fixed (the proto's
    #: +-0.0001 rad "backlash" hinges) and for the root
    motor: str | None
    #: x offset of this body's joint anchor from the previous body's frame
    offset_x: float


SPINE: tuple[SpineBody, ...] = (
    SpineBody("head", SMALL_SEGMENT, HEAD_HYDRO, None, 0.0),
    SpineBody("thorax", GIRDLE_SEGMENT, GIRDLE_HYDRO, None, -0.108),
    SpineBody("seg1", SMALL_SEGMENT, SMALL_HYDRO, "motor_1", -0.066),
    SpineBody("seg2", SMALL_SEGMENT, SMALL_HYDRO, "motor_2", -0.095),
    SpineBody("seg3", SMALL_SEGMENT, SMALL_HYDRO, "motor_3", -0.095),
    SpineBody("pelvis", GIRDLE_SEGMENT, GIRDLE_HYDRO, None, -0.108),
    SpineBody("seg4", SMALL_SEGMENT, SMALL_HYDRO, "motor_4", -0.066),
    SpineBody("seg5", SMALL_SEGMENT, SMALL_HYDRO, "motor_5", -0.095),
    SpineBody("seg6", SMALL_SEGMENT, SMALL_HYDRO, "motor_6", -0.095),
)


@dataclass(frozen=True)
class LegGeometry:
    """A wheel-leg: a femur along the hinge axis, a tibia bent 60 deg from it, a foot.

    Webots' leg frame: at joint angle 0 the tibia points down (and outwards), so the
    robot stands on its legs at t = 0. The hinge axis is (0, -1, 0): a growing angle
    swings the foot down -> forward -> up -> backward, so a *decreasing* angle sweeps
    the foot backward along the ground and walks forward. The handout's
    ``phase - fmod(phase, 2*pi)`` holds a leg at 0 mod 2*pi, pointing down; the sample's
    ``phase - fmod(phase, 2*pi) - pi/2`` holds it at -pi/2, pointing backward.
    """

    hinge_x: float = -0.02
    hinge_y: float = 0.032
    femur_length: float = 0.024
    femur_radius: float = 0.00575
    femur_mass: float = 0.00242371
    tibia_length: float = 0.045
    tibia_radius: float = 0.00575
    tibia_mass: float = 0.0045704
    tibia_bend: float = math.radians(60.0)
    #: The proto's ``physics`` of the two leg solids, in each solid's own frame, for the
    #: left legs (the right legs': the y of the centres of mass and the femur's iyz
    #: negated, the tibia's inertia the same). Inertia about
    #: the centre of mass, (ixx, iyy, izz, ixy, ixz, iyz) as ``inertiaMatrix``. Both
    #: centres of mass lie on the side of the hinge opposite the foot (the proto's
    #: numbers, ported as they are).
    femur_com: tuple[float, float, float] = (0.0, 0.012, 0.0)
    femur_inertia: tuple[float, float, float, float, float, float] = (
        1.99961e-7, 7.57828e-8, 1.99961e-7, 0.0, 0.0, 1.03066e-13)
    tibia_com: tuple[float, float, float] = (0.0, 0.03, 0.0)
    tibia_inertia: tuple[float, float, float, float, float, float] = (
        1.25007e-6, 2.59057e-7, 1.32103e-6, -1.64256e-7, 2.19008e-8, 2.73481e-8)
    #: The proto's leg solid frames at Webots' joint angle 0 (leg pointing down):
    #: ``SOLID_LEG_n`` rotation (axis, angle) for a left and a right leg, and the
    #: tibia solid ``translation`` (x, times -side) and ``rotation`` (about z).
    femur_rotation_left: tuple[float, float, float, float] = (
        -0.577352, 0.577348, 0.577352, -2.094405)
    femur_rotation_right: tuple[float, float, float, float] = (
        0.577347, -0.577355, 0.577349, -2.094391)
    tibia_offset: float = 0.024
    tibia_rotation_z: float = 1.0472
    #: the proto's foot: a disc at the tibia's tip, flat on the ground when the leg
    #: points down (its lowest point 0.043 m below the hinge, the proto's 0.044 stance)
    foot_radius: float = 0.013
    foot_thickness: float = 0.0075
    #: the proto's femur bounding object: a hip cylinder at 0.004 from the hinge and a
    #: capsule at 0.016, both along the femur; the tibia's: a capsule at 0.0225 from the
    #: knee, along the tibia (cylinder part lengths; the capsules' radius is the limbs')
    hip_radius: float = 0.00975
    hip_length: float = 0.008
    hip_at: float = 0.004
    femur_capsule_length: float = 0.016
    femur_capsule_at: float = 0.016
    tibia_capsule_length: float = 0.042
    tibia_capsule_at: float = 0.0225


LEG = LegGeometry()


@dataclass(frozen=True)
class LegMount:
    motor: str
    body: str
    side: int  # +1 left, -1 right


LEGS: tuple[LegMount, ...] = (
    LegMount("motor_leg_1", "thorax", +1),  # front left
    LegMount("motor_leg_2", "thorax", -1),  # front right
    LegMount("motor_leg_3", "pelvis", +1),  # hind left
    LegMount("motor_leg_4", "pelvis", -1),  # hind right
)

#: The leg angle (mod 2*pi) that points a leg backward in Webots' frame, where the
#: Webots sample parks its legs to swim (``phase - fmod(phase, 2*pi) - pi/2``).
LEG_BACKWARD = -math.pi / 2

#: Contact friction from ``salamander.wbt``: legs on the floor 5, body on the floor 0.2.
LEG_FRICTION = 5.0
BODY_FRICTION = 0.2

#: Height of the root above flat ground at rest (the proto's default translation).
REST_HEIGHT = 0.044

#: Motor order of the controller's ``target_angle[0..9]``.
BODY_MOTORS = tuple(b.motor for b in SPINE if b.motor is not None)
LEG_MOTORS = tuple(leg.motor for leg in LEGS)
MOTORS = BODY_MOTORS + LEG_MOTORS


def body_length() -> float:
    """Nose (front of the head's cylinder) to the tail tip (back of the last box)."""
    joints = -sum(b.offset_x for b in SPINE)
    last = SPINE[-1].shape
    return SPINE[0].shape.cylinder_radius + joints + abs(last.box_offset_x) + last.box_size[0] / 2


def total_mass() -> float:
    leg = LEG.femur_mass + LEG.tibia_mass
    return sum(b.shape.mass for b in SPINE) + leg * len(LEGS)
