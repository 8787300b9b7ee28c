"""The named worlds: arenas plus where the robot starts and whether it is held.

``webots_world`` replicates ``salamander.wbt``; the others isolate one behaviour
(swimming, walking, avoiding a wall) so that it can be measured on its own.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from grader.world.arena import UNDER_WATER, ArenaSpec, Box, Plane, WaterRegion, wall
from grader.world.water import Fluid

#: Head height that floats the robot at rest (80 % of its volume under water).
FLOAT_HEIGHT = -0.018
#: Head height above flat ground: the proto's default translation.
STAND_HEIGHT = 0.044


@dataclass(frozen=True)
class WorldSpec:
    name: str
    description: str
    arena: ArenaSpec
    #: start pose of the head: x, y, z (world), yaw (rad, 0 = facing +x)
    start: tuple[float, float, float, float]
    fluid: Fluid | None = None
    #: the robot hangs on a stand: its head is fixed in space
    fixed_base: bool = False
    #: the start's pitch (rad) about the robot's own left axis, nose down positive: on a
    #: slope, the robot stands along it instead of with its tail in the ground
    start_pitch: float = 0.0

    def with_start(self, x: float | None = None, y: float | None = None,
                   z: float | None = None, yaw: float | None = None, *,
                   pitch: float | None = None) -> WorldSpec:
        sx, sy, sz, syaw = self.start
        return replace(self, start=(sx if x is None else x, sy if y is None else y,
                                    sz if z is None else z, syaw if yaw is None else yaw),
                       start_pitch=self.start_pitch if pitch is None else pitch)


def _wall_at_45(floor: tuple[Box | Plane, ...], base_z: float) -> tuple[Box | Plane, ...]:
    """A long wall ahead-right at 45 deg: the line x - y = 1 (1 m ahead of the start)."""
    return (*floor, wall((-2.5, -3.5), (4.5, 3.5), base_z=base_z, name="wall"))


def _open_water() -> tuple[Box | Plane, ...]:
    return (Plane(z=-3.0, name="lake floor", solid=False, rgba=UNDER_WATER),)


def _webots_arena() -> ArenaSpec:
    slope = math.atan(0.5 / 5.72)  # 0.0873 rad, the world file's 5 deg
    half_y = 2.86
    slope_len = 2 * half_y / math.cos(slope)
    t = 0.2
    parts: list[Box | Plane] = [
        Box(centre=(0.0, 4.43, -0.75), size=(8.0, 3.14, 1.0), obstacle=False,
            name="pool floor", rgba=UNDER_WATER),
        Box(centre=(0.0, -(6 + half_y) / 2, 0.25 - 0.25), size=(8.0, 6 - half_y, 0.5),
            obstacle=False, name="land", rgba=(0.55, 0.7, 0.45, 1)),
        Box(centre=(0.0, 0.0, -t / 2 / math.cos(slope)), size=(8.0, slope_len, t),
            roll=-slope, obstacle=False, name="slope", rgba=(0.7, 0.65, 0.5, 1)),
        Box(centre=(-1.5, -1.5, 0.0), size=(1.4, 1.4, 1.4), yaw=math.pi / 4, name="island"),
        Box(centre=(1.5, 1.5, 0.0), size=(0.8, 0.8, 0.8), yaw=math.pi / 4, name="island"),
    ]
    base = -0.3
    parts += [
        wall((-4.0, -6.0), (4.0, -6.0), base_z=base, name="wall"),
        wall((4.0, -6.0), (4.0, 6.0), base_z=base, name="wall"),
        wall((4.0, 6.0), (-4.0, 6.0), base_z=base, name="wall"),
        wall((-4.0, 6.0), (-4.0, -6.0), base_z=base, name="wall"),
    ]
    return ArenaSpec(parts=tuple(parts), water=WaterRegion(0.0, (-4.0, 0.0, 4.0, 6.0)),
                     bounds=(-4.2, -6.2, 4.2, 6.2))


def _pool_arena() -> ArenaSpec:
    x, y = 2.5, 1.75
    base = -0.6
    parts: tuple[Box | Plane, ...] = (
        Plane(z=-0.5, name="pool floor", solid=False, rgba=UNDER_WATER),
        wall((-x, -y), (x, -y), base_z=base), wall((x, -y), (x, y), base_z=base),
        wall((x, y), (-x, y), base_z=base), wall((-x, y), (-x, -y), base_z=base),
    )
    return ArenaSpec(parts=parts, water=WaterRegion(0.0, (-x, -y, x, y)),
                     bounds=(-x - 0.2, -y - 0.2, x + 0.2, y + 0.2))


WORLDS: dict[str, WorldSpec] = {}


def _register(spec: WorldSpec) -> None:
    WORLDS[spec.name] = spec


_register(WorldSpec(
    "swim_open_water", "deep open water, no wall within reach of the eyes; floating, facing +x",
    ArenaSpec(parts=_open_water(), water=WaterRegion(0.0, (-20, -20, 20, 20)),
              bounds=(-1.0, -2.0, 6.0, 2.0)),
    start=(0.0, 0.0, FLOAT_HEIGHT, 0.0), fluid=Fluid()))
_register(WorldSpec(
    "walk_flat", "flat land, no water, nothing in sight; standing, facing +x",
    ArenaSpec(parts=(Plane(z=0.0),), bounds=(-1.0, -2.0, 4.0, 2.0)),
    start=(0.0, 0.0, STAND_HEIGHT, 0.0)))
_register(WorldSpec(
    "swim_wall", "open water, a long wall at 45 deg ahead-right, 1 m away; floating, facing +x",
    ArenaSpec(parts=_wall_at_45(_open_water(), -3.0), water=WaterRegion(0.0, (-3, -4, 5, 4)),
              bounds=(-1.0, -2.5, 3.5, 2.5)),
    start=(0.0, 0.0, FLOAT_HEIGHT, 0.0), fluid=Fluid()))
_register(WorldSpec(
    "walk_wall", "flat land, a long wall at 45 deg ahead-right, 1 m away; standing, facing +x",
    ArenaSpec(parts=_wall_at_45((Plane(z=0.0),), 0.0), bounds=(-1.0, -2.5, 3.5, 2.5)),
    start=(0.0, 0.0, STAND_HEIGHT, 0.0)))
_register(WorldSpec(
    "swim_pool", "a walled pool 5 m x 3.5 m; floating at the centre, facing +x",
    _pool_arena(), start=(0.0, 0.0, FLOAT_HEIGHT, 0.0), fluid=Fluid()))
_register(WorldSpec(
    "webots_world",
    "replica of salamander.wbt: land, 5 deg slope, pool, two islands, walls; the sample's start",
    _webots_arena(), start=(-3.15, -3.4, 0.294, math.pi / 2), fluid=Fluid()))
_register(WorldSpec(
    "bench", "held on a stand in the air, clear of everything (use with scripted sensors)",
    ArenaSpec(parts=(Plane(z=0.0, solid=False),), bounds=(-1.0, -1.0, 1.0, 1.0)),
    start=(0.0, 0.0, 1.0, 0.0), fixed_base=True))


def get_world(name: str) -> WorldSpec:
    """The world called ``name``; ``KeyError`` lists the known ones."""
    try:
        return WORLDS[name]
    except KeyError:
        known = ", ".join(sorted(WORLDS))
        raise KeyError(f"unknown world {name!r}; known worlds: {known}") from None
