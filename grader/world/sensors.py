"""The robot's sensors: two distance-sensor "eyes" and a GPS on the head.

Eyes, as in the proto: ``ds_left`` at (0, +0.02, 0.03) on the head turned +45 deg
about z, ``ds_right`` at (0, -0.02, 0.03) turned -45 deg; 6 rays over an aperture of
0.8 rad, range 0.7 m, lookup table distance -> same distance, no noise, Webots'
default type "generic".

The rays are laid out as today's Webots lays them out (``src/webots/nodes/
WbDistanceSensor.cpp``, ``setupRayDirs``/``polarTo3d``, in the Z-up frame that
``salamander.wbt`` uses): a predefined table of polar angles (alpha, theta) per number
of rays, alpha turned by pi/2 ("so that its initial angle looks upwards, that way we
obtain a left/right symmetry"), theta scaled by aperture / 2, then ``x = cos(theta)``,
``y = -sin(theta) cos(alpha)``, ``z = sin(theta) sin(alpha)``. For 6 rays: one central
ray and five on a cone 0.4 rad off the axis: one straight up, two 0.12 rad above the
horizontal and two 0.32 rad below it, the pattern symmetric left/right. The
reading of a "generic" sensor (``computeValue``) is the weighted mean of the rays'
distances, a ray that hits nothing counting the full range, with the weights of
``setupRayWeights``: ``exp(-(theta / (aperture * gaussianWidth))^2)``, normalised (0.204
for the central ray, 0.159 for each cone ray).

So on flat land the eyes see the floor: the two down rays hit it at about 0.235 m
from an eye 0.074 m up, and an eye in open space there reads 0.552 m, not 0.7; a
level head reads the same in both eyes. Afloat, with nothing in range, it reads 0.7.

All 12 rays are cast in one ``rayTestBatch``, with a collision mask that the robot's
links are not in: the robot never sees itself (in Webots a sensor's rays ignore its
own robot's bounding objects too).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from grader.world.bullet import pb
from grader.world.robot_model import EYE_RANGE

EYE_RAYS = 6
EYE_APERTURE = 0.8
EYE_GAUSSIAN_WIDTH = 1.0
#: (name, position on the head, yaw of the sensor axis)
EYES = (("ds_left", (0.0, 0.02, 0.03), 0.785205), ("ds_right", (0.0, -0.02, 0.03), -0.785795))

#: Collision groups: the environment is in group 1, the robot in group 2; rays only
#: test group 1.
ENVIRONMENT_GROUP = 1
ROBOT_GROUP = 2

_HALF, _THIRD, _QUARTER = math.pi, 2 * math.pi / 3, math.pi / 2
_FIFTH, _SIXTH, _SEVENTH = 2 * math.pi / 5, math.pi / 3, 2 * math.pi / 7
#: ``POLAR`` of WbDistanceSensor.cpp: (alpha, theta) of each ray, for 1 to 10 rays
_POLAR: tuple[tuple[tuple[float, float], ...], ...] = (
    ((0, 0),),
    ((_QUARTER, 1), (-_QUARTER, 1)),
    ((0, 1), (_THIRD, 1), (-_THIRD, 1)),
    ((0, 0), (0, 1), (_THIRD, 1), (-_THIRD, 1)),
    ((0, 0), (0, 1), (_QUARTER, 1), (_HALF, 1), (-_QUARTER, 1)),
    ((0, 0), (0, 1), (_FIFTH, 1), (2 * _FIFTH, 1), (3 * _FIFTH, 1), (4 * _FIFTH, 1)),
    ((0, 0), (0, 1), *((k * _SIXTH, 1) for k in range(1, 6))),
    ((0, 0), (0, 1), *((k * _SEVENTH, 1) for k in range(1, 7))),
    ((0, 0.3), (_THIRD, 0.3), (-_THIRD, 0.3), (0, 1), *((k * _SIXTH, 1) for k in range(1, 6))),
    ((0, 0), (0, 0.5), (_THIRD, 0.5), (-_THIRD, 0.5), (0, 1),
     *((k * _SIXTH, 1) for k in range(1, 6))),
)


def ray_directions(n_rays: int = EYE_RAYS, aperture: float = EYE_APERTURE) -> np.ndarray:
    """Unit ray directions in the sensor's frame (x forward, z up), one row per ray.

    ``WbDistanceSensor::setupRayDirs`` for the predefined layouts (1 to 10 rays) and a
    non-zero aperture (a zero aperture casts one ray).
    """
    if n_rays == 1 or aperture == 0.0:
        return np.array([[1.0, 0.0, 0.0]])
    if not 1 <= n_rays <= len(_POLAR):
        raise ValueError(f"only Webots' predefined layouts of 1 to {len(_POLAR)} rays are "
                         f"ported, not {n_rays}")
    rows = []
    for alpha, theta in _POLAR[n_rays - 1]:
        alpha += _QUARTER  # turned so that the pattern is left/right symmetric
        theta *= aperture / 2
        y0 = -math.sin(theta)  # turned about x (the central ray's axis), then about z
        rows.append((math.cos(theta), y0 * math.cos(alpha), -y0 * math.sin(alpha)))
    return np.array(rows)


def ray_weights(directions: np.ndarray, aperture: float = EYE_APERTURE,
                gaussian_width: float = EYE_GAUSSIAN_WIDTH) -> np.ndarray:
    """``WbDistanceSensor::setupRayWeights``: Gaussian in each ray's angle off the axis,
    normalised to a sum of 1."""
    if len(directions) == 1:
        return np.ones(1)
    theta = np.arccos(directions[:, 0] / np.linalg.norm(directions, axis=1))
    w = np.exp(-((theta / (aperture * gaussian_width)) ** 2))
    return w / w.sum()


@dataclass(frozen=True)
class SensorReadings:
    """What the controller gets after a control step."""

    time: float
    ds_left: float
    ds_right: float
    gps: tuple[float, float, float]
    #: the GPS's speed vector (m/s, world frame), as Webots' GPS gives it
    gps_velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)


@dataclass(frozen=True)
class SensorScript:
    """Scripted sensor values, functions of simulated time, replacing the real ones.

    Used on the bench, where the robot hangs in the air: ``gps`` fixes the elevation
    (and so the controller's mode), ``eyes`` plays an obstacle left, right or none.
    """

    eyes: Callable[[float], tuple[float, float]] | None = None
    gps: Callable[[float], tuple[float, float, float]] | None = None


class Eyes:
    """Both distance sensors; :meth:`read` returns (left, right) in metres."""

    def __init__(self, client: int, robot: int | None = None) -> None:
        """``robot``: the body the eyes are on, if the rays may be skipped when nothing
        else is near them (see :meth:`read_pose`)."""
        self.client = client
        self.robot = robot
        directions = ray_directions()
        self._weights = ray_weights(directions).tolist()
        starts, ends = [], []
        for _name, pos, yaw in EYES:
            c, s = math.cos(yaw), math.sin(yaw)
            turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
            for d in directions:
                starts.append(pos)
                ends.append(tuple(np.asarray(pos) + EYE_RANGE * (turn @ d)))
        #: ray ends in the head frame, as rows of one (3, 24) matrix: starts then ends
        self._local = np.array(starts + ends).T
        #: what the eyes read when no ray hits anything
        self._open_space = self._readings([EYE_RANGE] * (2 * EYE_RAYS))
        #: the box around the rays in the head frame: its centre and half-extents
        low, high = self._local.min(axis=1), self._local.max(axis=1)
        self._box = (((low + high) / 2).tolist(), ((high - low) / 2).tolist())

    def read_pose(self, head_pos: tuple[float, ...],
                  head_quat: tuple[float, ...]) -> tuple[float, float]:
        """:meth:`read` from the head's position and orientation (x, y, z, w), casting no
        ray when the broadphase has nothing but the robot in a box around the rays.

        A ray can only hit what overlaps its bounding box in the broadphase. The box
        that holds all 12 rays in the head's frame, turned with the head (its world
        bounding box: a few products in plain floats), holds them in the world too; one
        query for it costs a tenth of casting the rays, and with nothing but the robot
        in it every ray misses (in open water, nearly always): the eyes read open space,
        the same numbers the rays give.
        """
        r = pb.getMatrixFromQuaternion(head_quat)
        if self.robot is not None:
            (cx, cy, cz), (hx, hy, hz) = self._box
            x, y, z = head_pos
            x += r[0] * cx + r[1] * cy + r[2] * cz
            y += r[3] * cx + r[4] * cy + r[5] * cz
            z += r[6] * cx + r[7] * cy + r[8] * cz
            ex = abs(r[0]) * hx + abs(r[1]) * hy + abs(r[2]) * hz
            ey = abs(r[3]) * hx + abs(r[4]) * hy + abs(r[5]) * hz
            ez = abs(r[6]) * hx + abs(r[7]) * hy + abs(r[8]) * hz
            near = pb.getOverlappingObjects((x - ex, y - ey, z - ez), (x + ex, y + ey, z + ez),
                                            physicsClientId=self.client)
            if not near or all(body == self.robot for body, _ in near):
                return self._open_space
        return self.read(np.asarray(head_pos), np.array(r).reshape(3, 3))

    def read(self, head_pos: np.ndarray, head_rot: np.ndarray) -> tuple[float, float]:
        """Cast the rays from the head at ``head_pos`` with rotation matrix ``head_rot``.

        The rays are moved into the world here (one small matrix product) rather than
        by PyBullet's ``parentObjectUniqueId``, which costs three times as much.
        """
        world = (head_rot @ self._local).T + head_pos
        n = len(world) // 2
        points = world.tolist()
        # (numThreads=1: the same rays, cast inline; PyBullet's default costs 15 % more)
        hits = pb.rayTestBatch(points[:n], points[n:], numThreads=1,
                               collisionFilterMask=ENVIRONMENT_GROUP, physicsClientId=self.client)
        return self._readings([EYE_RANGE * (h[2] if h[0] >= 0 else 1.0) for h in hits])

    def _readings(self, dist: list[float]) -> tuple[float, float]:
        """(left, right) from the 12 rays' distances: each eye's weighted mean, through
        its lookup table."""
        w = self._weights
        k = EYE_RAYS
        left = sum(wi * d for wi, d in zip(w, dist[:k], strict=True))
        right = sum(wi * d for wi, d in zip(w, dist[k:], strict=True))
        return through_lookup_table(left), through_lookup_table(right)


def through_lookup_table(distance: float) -> float:
    """The eye's value for a distance: the proto's lookupTable ``[0 0 0, 0.7 0.7 0]``,
    clamped to its ends as Webots' ``WbLookUpTable::lookup`` does, so open space reads
    exactly 0.7 (the weighted mean of six 0.7s can come out as 0.7000000000000001)."""
    if distance >= EYE_RANGE:
        return EYE_RANGE
    if distance <= 0.0:
        return 0.0
    return distance  # between the two rows, the identity
