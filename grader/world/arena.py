"""Arena parts (flat land, the beach slope, pool floors, walls, boxes) and their outlines.

An :class:`ArenaSpec` is plain data: a list of parts and a water surface. ``build``
puts it into a PyBullet client; ``outline`` describes it top-down for plots. Walls
and boxes are *obstacles*: contacts with them are recorded; ground parts are not.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from grader.world import contacts
from grader.world.bullet import pb
from grader.world.sensors import ENVIRONMENT_GROUP


@dataclass(frozen=True)
class Box:
    """A static box: centre, full size, yaw about z and pitch/roll (for the slope)."""

    centre: tuple[float, float, float]
    size: tuple[float, float, float]
    yaw: float = 0.0
    roll: float = 0.0
    obstacle: bool = True
    name: str = "box"
    rgba: tuple[float, float, float, float] = (0.6, 0.6, 0.65, 1.0)

    def footprint(self) -> list[list[float]]:
        """Corners of the top-down outline (x, y)."""
        hx, hy = self.size[0] / 2, self.size[1] * math.cos(self.roll) / 2
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        pts = []
        for dx, dy in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)):
            pts.append([self.centre[0] + c * dx - s * dy, self.centre[1] + s * dx + c * dy])
        return pts


@dataclass(frozen=True)
class Plane:
    """Infinite flat ground at height ``z``.

    ``solid=False`` makes it scenery only (drawn, never collided with): the floor of
    deep water or under the bench, which the robot cannot reach. That matters for
    speed: an infinite plane overlaps every link in PyBullet's broadphase, and the
    narrowphase tests against it cost three quarters of a step even with no contact.
    """

    z: float = 0.0
    name: str = "ground"
    solid: bool = True
    #: colour in replays and the GUI: grass, or :data:`UNDER_WATER` for a floor under
    #: water (PyBullet's renderers draw no translucent surface, so the floor shows it)
    rgba: tuple[float, float, float, float] = (0.55, 0.7, 0.45, 1.0)


#: the colour of ground seen through water
UNDER_WATER = (0.22, 0.42, 0.68, 1.0)


def wall(start: tuple[float, float], end: tuple[float, float], *, height: float = 0.7,
         thickness: float = 0.05, base_z: float = -1.0, name: str = "wall") -> Box:
    """A wall from ``start`` to ``end`` (x, y), standing from ``base_z`` to ``height``."""
    (x0, y0), (x1, y1) = start, end
    length = math.hypot(x1 - x0, y1 - y0)
    top = height
    return Box(centre=((x0 + x1) / 2, (y0 + y1) / 2, (top + base_z) / 2),
               size=(length, thickness, top - base_z), yaw=math.atan2(y1 - y0, x1 - x0),
               name=name, rgba=(0.75, 0.5, 0.35, 1.0))


@dataclass(frozen=True)
class WaterRegion:
    """Where the water is, for plots: a rectangle (x0, y0, x1, y1) at the surface ``level``."""

    level: float
    rect: tuple[float, float, float, float]


@dataclass(frozen=True)
class ArenaSpec:
    parts: tuple[Box | Plane, ...] = ()
    water: WaterRegion | None = None
    #: shown in plots as the arena's bounds (x0, y0, x1, y1)
    bounds: tuple[float, float, float, float] = (-3.0, -3.0, 3.0, 3.0)
    extra: dict[str, Any] = field(default_factory=dict)


#: The arena's parts never move: static collision objects (PyBullet's "maximal
#: coordinates"), as a Webots Solid without Physics is to ODE (no body, only a geometry),
#: rather than multibodies with a fixed base, which the solver carries as more
#: articulated bodies: a step on land costs 12-21 % less, the contacts the same
#: (``tests/world/test_webots_fidelity.py``).
STATIC = {"useMaximalCoordinates": True}


def _add_box(client: int, box: Box) -> int:
    half = [s / 2 for s in box.size]
    col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=client)
    vis = pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=box.rgba,
                               physicsClientId=client)
    orn = pb.getQuaternionFromEuler((box.roll, 0.0, box.yaw))
    return pb.createMultiBody(0.0, col, vis, box.centre, orn, physicsClientId=client,
                              **STATIC)


def build(client: int, arena: ArenaSpec, *, step_s: float) -> list[int]:
    """Create the parts in ``client``; returns the body ids of the obstacles.

    Contacts with the parts are Webots' (:mod:`grader.world.contacts`) at the physics
    step ``step_s``: the ground is the world file's "floor", obstacles have no material.
    """
    obstacles = []
    for part in arena.parts:
        if isinstance(part, Plane):
            col = (pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=client)
                   if part.solid else -1)
            # a plane has no visual in PyBullet (it prints a warning); a thin box does
            vis = pb.createVisualShape(pb.GEOM_BOX, halfExtents=(30.0, 30.0, 0.001),
                                       visualFramePosition=(0.0, 0.0, -0.001),
                                       rgbaColor=part.rgba, physicsClientId=client)
            body = pb.createMultiBody(0.0, col, vis, (0.0, 0.0, part.z), physicsClientId=client,
                                      **STATIC)
            if not part.solid:
                continue
        else:
            body = _add_box(client, part)
            if part.obstacle:
                obstacles.append(body)
        if isinstance(part, Box) and part.obstacle:
            contacts.obstacle(client, body, step_s=step_s)
        else:
            contacts.ground(client, body, step_s=step_s)
        pb.setCollisionFilterGroupMask(body, -1, ENVIRONMENT_GROUP, 0xFFFF,
                                       physicsClientId=client)
    return obstacles


def outline(arena: ArenaSpec) -> list[dict[str, Any]]:
    """Top-down shapes for plots: obstacles and ground boxes as polygons, the water."""
    shapes: list[dict[str, Any]] = []
    if arena.water is not None:
        x0, y0, x1, y1 = arena.water.rect
        shapes.append({"kind": "water", "name": "water",
                       "xy": [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]})
    for part in arena.parts:
        if isinstance(part, Box):
            shapes.append({"kind": "polygon" if part.obstacle else "ground", "name": part.name,
                           "xy": part.footprint()})
    return shapes


def ground_height(arena: ArenaSpec, x: float, y: float) -> float:
    """Height of the highest ground part under (x, y), for placing the robot."""
    best = -math.inf
    for part in arena.parts:
        if isinstance(part, Plane):
            if part.solid:
                best = max(best, part.z)
        elif not part.obstacle:
            # top surface of a (possibly rolled) box, assuming (x, y) is within it
            local = np.array([x - part.centre[0], y - part.centre[1]])
            c, s = math.cos(-part.yaw), math.sin(-part.yaw)
            lx, ly = c * local[0] - s * local[1], s * local[0] + c * local[1]
            if abs(lx) <= part.size[0] / 2 and abs(ly) <= part.size[1] / 2 * math.cos(part.roll):
                top = part.centre[2] + math.tan(part.roll) * ly + part.size[2] / 2 / math.cos(
                    part.roll)
                best = max(best, top)
    return best
