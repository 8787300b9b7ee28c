"""The robot's sensors: two distance-sensor "eyes" and a GPS on the head.

Eyes, as in the proto: ``ds_left`` at (0, +0.02, 0.03) on the head turned +45 deg
about z, ``ds_right`` at (0, -0.02, 0.03) turned -45 deg; 6 rays over an aperture of
0.8 rad, range 0.7 m, lookup table distance -> same distance, no noise. The reading
is the Gaussian-weighted mean of the rays' distances (Webots' ``gaussianWidth`` 1:
``w = exp(-(angle / (aperture * width))^2)``), a ray that hits nothing counting 0.7,
so an eye reads 0.7 in open space. The rays are spread evenly across the aperture in
the sensor's horizontal plane (so that on flat ground the eyes see walls and
obstacles, not the floor in front of the robot).

All 12 rays are cast in one ``rayTestBatch`` given in the head's own frame (PyBullet
moves them with the head), with a collision mask that the robot's links are not in:
the robot never sees itself.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from grader.world.bullet import pb

EYE_RANGE = 0.7
EYE_RAYS = 6
EYE_APERTURE = 0.8
EYE_GAUSSIAN_WIDTH = 1.0
#: (name, position on the head, yaw of the sensor axis)
EYES = (("ds_left", (0.0, 0.02, 0.03), 0.785205), ("ds_right", (0.0, -0.02, 0.03), -0.785795))

#: Collision groups: the environment is in group 1, the robot in group 2; rays only
#: test group 1.
ENVIRONMENT_GROUP = 1
ROBOT_GROUP = 2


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


def _ray_offsets() -> np.ndarray:
    if EYE_RAYS == 1:
        return np.zeros(1)
    return np.linspace(-EYE_APERTURE / 2, EYE_APERTURE / 2, EYE_RAYS)


class Eyes:
    """Both distance sensors; :meth:`read` returns (left, right) in metres."""

    def __init__(self, client: int) -> None:
        self.client = client
        offsets = _ray_offsets()
        weights = np.exp(-((offsets / (EYE_APERTURE * EYE_GAUSSIAN_WIDTH)) ** 2))
        self._weights = (weights / weights.sum()).tolist()
        starts, ends = [], []
        for _name, pos, yaw in EYES:
            for off in offsets:
                a = yaw + off
                starts.append(pos)
                ends.append((pos[0] + EYE_RANGE * math.cos(a),
                             pos[1] + EYE_RANGE * math.sin(a), pos[2]))
        #: ray ends in the head frame, as rows of one (3, 24) matrix: starts then ends
        self._local = np.array(starts + ends).T

    def read(self, head_pos: np.ndarray, head_rot: np.ndarray) -> tuple[float, float]:
        """Cast the rays from the head at ``head_pos`` with rotation matrix ``head_rot``.

        The rays are moved into the world here (one small matrix product) rather than
        by PyBullet's ``parentObjectUniqueId``, which costs three times as much.
        """
        world = (head_rot @ self._local).T + head_pos
        n = len(world) // 2
        points = world.tolist()
        hits = pb.rayTestBatch(points[:n], points[n:], collisionFilterMask=ENVIRONMENT_GROUP,
                               physicsClientId=self.client)
        w = self._weights
        k = EYE_RAYS
        dist = [EYE_RANGE * (h[2] if h[0] >= 0 else 1.0) for h in hits]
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
