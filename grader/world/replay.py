"""Replays: an animated GIF of a run, rendered with PyBullet's TinyRenderer.

Frames are taken every ``1 / fps`` simulated seconds, 640 x 480 by default, with a
camera that follows the robot from behind and above (its target and heading smoothed,
so that the body wave does not shake the picture). Drawn on each frame, from the
camera's own matrices and depth buffer (so that the robot hides what is behind it):

* the water surface, a translucent blue over the water's region at its level (PyBullet's
  renderers draw no translucent surface themselves);
* a grid fixed to the world, every :data:`GRID_M` metres, on the water surface and on
  the ground, so that the robot's motion over the world shows, backward included;
* the time and the mode of the commands (walk or swim), and the run's label.

:func:`side_by_side` joins two replays of the same scenario (a controller's and the
reference's) frame by frame into one animation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from grader.world.bullet import pb

if TYPE_CHECKING:  # Pillow is imported when a frame is taken: most runs record none
    from PIL import Image

    from grader.world.arena import ArenaSpec

#: spacing of the world-fixed grid (m)
GRID_M = 0.5
#: the grid's line width on the plane (m)
GRID_LINE_M = 0.012
WATER_RGB = np.array([70.0, 140.0, 210.0])
WATER_ALPHA = 0.35
GRID_RGB = np.array([255.0, 255.0, 255.0])
GRID_ALPHA = 0.55
#: time constant of the camera's smoothing (s)
CAMERA_LAG_S = 1.0


@dataclass
class ReplayOptions:
    path: Path
    fps: float = 5.0
    width: int = 640
    height: int = 480
    #: camera distance (m), pitch (deg, negative looks down)
    distance: float = 1.6
    pitch: float = -35.0
    #: drawn in the corner of each frame (e.g. the scenario and whose run it is)
    label: str = ""


@dataclass(frozen=True)
class Scene:
    """What the overlay draws, from the arena: the water (level and x-y rectangle) and
    the ground's height."""

    water_level: float | None = None
    water_rect: tuple[float, float, float, float] | None = None
    #: the robot's body id: the grid is drawn on the world, never on the robot
    robot: int | None = None

    @classmethod
    def of(cls, arena: ArenaSpec | None, robot: int | None = None) -> Scene:
        if arena is None or arena.water is None:
            return cls(robot=robot)
        return cls(arena.water.level, tuple(arena.water.rect), robot)  # type: ignore[arg-type]


@dataclass
class GifRecorder:
    options: ReplayOptions
    client: int
    scene: Scene = field(default_factory=Scene)
    frames: list[Image.Image] = field(default_factory=list)
    _next_t: float = 0.0
    _target: np.ndarray | None = None
    _yaw: float = 0.0

    def maybe_capture(self, t: float, target: np.ndarray, yaw: float,
                      mode: str | None = None) -> None:
        if t + 1e-9 < self._next_t:
            return
        dt = 1.0 / self.options.fps
        self._next_t += dt
        self._follow(np.asarray(target, float), yaw, dt)
        o = self.options
        assert self._target is not None
        view = pb.computeViewMatrixFromYawPitchRoll(
            cameraTargetPosition=self._target.tolist(), distance=o.distance,
            yaw=math.degrees(self._yaw) - 90.0, pitch=o.pitch, roll=0.0, upAxisIndex=2,
            physicsClientId=self.client)
        proj = pb.computeProjectionMatrixFOV(fov=60.0, aspect=o.width / o.height, nearVal=0.05,
                                             farVal=30.0, physicsClientId=self.client)
        _, _, rgba, depth, seg = pb.getCameraImage(o.width, o.height, view, proj,
                                                   renderer=pb.ER_TINY_RENDERER,
                                                   physicsClientId=self.client)
        img = np.reshape(np.asarray(rgba, dtype=np.uint8), (o.height, o.width, 4))[:, :, :3]
        zbuf = np.reshape(np.asarray(depth, dtype=np.float64), (o.height, o.width))
        ids = np.reshape(np.asarray(seg, dtype=np.int64), (o.height, o.width))
        robot = (ids >= 0) & ((ids & 0xFFFFFF) == self.scene.robot) \
            if self.scene.robot is not None else np.zeros(ids.shape, bool)
        pixels = overlay_planes(img, zbuf, view, proj, self.scene, robot)
        from PIL import Image

        frame = Image.fromarray(pixels)
        caption = f"t = {t:5.2f} s" + (f"   {mode.upper()}" if mode else "")
        draw_caption(frame, caption, o.label)
        self.frames.append(frame)

    def _follow(self, target: np.ndarray, yaw: float, dt: float) -> None:
        """Move the camera's target and heading toward the robot's, smoothed."""
        if self._target is None:
            self._target, self._yaw = target.copy(), yaw
            return
        k = 1.0 - math.exp(-dt / CAMERA_LAG_S)
        self._target = self._target + k * (target - self._target)
        turn = (yaw - self._yaw + math.pi) % (2 * math.pi) - math.pi
        self._yaw += k * turn

    def write(self) -> Path | None:
        if not self.frames:
            return None
        return write_gif(self.frames, Path(self.options.path), self.options.fps)


def write_gif(frames: list[Image.Image], path: Path, fps: float) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    frames[0].save(path, save_all=True, append_images=frames[1:],
                   duration=round(1000 / fps), loop=0, optimize=True)
    return path


def overlay_planes(rgb: np.ndarray, zbuf: np.ndarray, view: tuple[float, ...],
                   proj: tuple[float, ...], scene: Scene,
                   robot: np.ndarray | None = None) -> np.ndarray:
    """``rgb`` with the water surface and the world grid drawn where they are in front
    of what the camera saw (``zbuf``: the renderer's depth, 0 near to 1 far). The grid
    lies on the water surface and on every level or sloping surface of the world (the
    floor, a beach, a ramp), never on the robot (``robot``: its pixels) nor on walls."""
    h, w = zbuf.shape
    # PyBullet's matrices are column-major (OpenGL's)
    pv = np.asarray(proj, float).reshape(4, 4).T @ np.asarray(view, float).reshape(4, 4).T
    inv = np.linalg.inv(pv).astype(np.float32)
    pv = pv.astype(np.float32)
    # float32 is precision enough for a picture, at half the cost of float64
    x = ((np.arange(w) + 0.5) / w * 2.0 - 1.0)[None, :].astype(np.float32)
    y = (1.0 - (np.arange(h) + 0.5) / h * 2.0)[:, None].astype(np.float32)
    zbuf = zbuf.astype(np.float32)

    def unproject(z: float | np.ndarray) -> list[np.ndarray]:
        p = [inv[r, 0] * x + inv[r, 1] * y + (inv[r, 2] * z + inv[r, 3]) for r in range(4)]
        return [p[0] / p[3], p[1] / p[3], p[2] / p[3]]

    out = rgb.astype(np.float32)

    def grid(px: np.ndarray, py: np.ndarray) -> np.ndarray:
        fx = np.abs((px / GRID_M + 0.5) % 1.0 - 0.5) * GRID_M
        fy = np.abs((py / GRID_M + 0.5) % 1.0 - 0.5) * GRID_M
        return (fx < GRID_LINE_M / 2) | (fy < GRID_LINE_M / 2)

    def blend(mask: np.ndarray, colour: np.ndarray, alpha: float) -> None:
        out[mask] = (1.0 - alpha) * out[mask] + alpha * colour.astype(np.float32)

    # the surfaces the camera saw, in world coordinates, and which of them are level
    # enough (a floor, a slope) to carry the grid
    sx, sy, sz = unproject(2.0 * zbuf - 1.0)
    seen_world = (zbuf < 1.0) & ~(robot if robot is not None else np.zeros((h, w), bool))
    level = np.zeros((h, w), bool)
    ax = [np.diff(c, axis=1)[:-1, :] for c in (sx, sy, sz)]
    ay = [np.diff(c, axis=0)[:, :-1] for c in (sx, sy, sz)]
    nx = ax[1] * ay[2] - ax[2] * ay[1]
    ny = ax[2] * ay[0] - ax[0] * ay[2]
    nz = ax[0] * ay[1] - ax[1] * ay[0]
    with np.errstate(divide="ignore", invalid="ignore"):
        level[:-1, :-1] = np.abs(nz) > 0.7 * np.sqrt(nx * nx + ny * ny + nz * nz)
    floor = seen_world & level

    water = np.zeros((h, w), bool)
    if scene.water_level is not None:
        near, far = unproject(-1.0), unproject(1.0)
        z = scene.water_level
        with np.errstate(divide="ignore", invalid="ignore"):
            s = (z - near[2]) / (far[2] - near[2])
            wx = near[0] + s * (far[0] - near[0])
            wy = near[1] + s * (far[1] - near[1])
            cz = pv[2, 0] * wx + pv[2, 1] * wy + (pv[2, 2] * z + pv[2, 3])
            cw = pv[3, 0] * wx + pv[3, 1] * wy + (pv[3, 2] * z + pv[3, 3])
            water = (s > 0) & (s < 1) & ((cz / cw + 1.0) / 2.0 <= zbuf + 2e-5)
        if scene.water_rect is not None:
            x0, y0, x1, y1 = scene.water_rect
            water &= (wx >= x0) & (wx <= x1) & (wy >= y0) & (wy <= y1)
        blend(water, WATER_RGB, WATER_ALPHA)
        blend(water & grid(wx, wy), GRID_RGB, GRID_ALPHA)
    blend(floor & ~water & grid(sx, sy), GRID_RGB, GRID_ALPHA * 0.7)
    return np.clip(out, 0, 255).astype(np.uint8)


def _font(size: int):  # type: ignore[no-untyped-def]
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=size)
    except TypeError:  # Pillow before 10.1: one small bitmap font
        return ImageFont.load_default()


def draw_caption(frame: Image.Image, text: str, label: str = "") -> None:
    """``text`` (time and mode) top left and ``label`` top right, on dark boxes."""
    from PIL import ImageDraw

    draw = ImageDraw.Draw(frame)
    size = max(12, frame.height // 24)
    font = _font(size)
    pad = size // 3
    for anchor_right, words in ((False, text), (True, label)):
        if not words:
            continue
        x0, y0, x1, y1 = draw.textbbox((0, 0), words, font=font)
        w, h = x1 - x0 + 2 * pad, y1 - y0 + 2 * pad
        left = frame.width - w - pad if anchor_right else pad
        draw.rectangle((left, pad, left + w, pad + h), fill=(20, 20, 20))
        draw.text((left + pad - x0, pad + pad - y0), words, font=font, fill=(255, 255, 255))


def side_by_side(left: Path, right: Path, out: Path, fps: float = 5.0) -> Path:
    """One GIF of ``left`` and ``right`` next to each other, frame by frame (the shorter
    one holds its last frame)."""
    from PIL import Image, ImageSequence

    def frames(path: Path) -> list[Image.Image]:
        with Image.open(path) as gif:
            return [f.convert("RGB") for f in ImageSequence.Iterator(gif)]

    a, b = frames(left), frames(right)
    if not a or not b:
        raise ValueError("a replay without frames")
    gap = 8
    width = a[0].width + gap + b[0].width
    height = max(a[0].height, b[0].height)
    joined = []
    for i in range(max(len(a), len(b))):
        frame = Image.new("RGB", (width, height), (255, 255, 255))
        frame.paste(a[min(i, len(a) - 1)], (0, 0))
        frame.paste(b[min(i, len(b) - 1)], (a[0].width + gap, 0))
        joined.append(frame)
    return write_gif(joined, out, fps)
