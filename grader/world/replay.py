"""Replays: an animated GIF of a run, rendered with PyBullet's TinyRenderer.

Frames are taken every ``1 / fps`` simulated seconds with a camera that follows the
robot from behind and above; they are written with Pillow when the run ends.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from grader.world.bullet import pb

if TYPE_CHECKING:  # Pillow is imported when a frame is taken: most runs record none
    from PIL import Image


@dataclass
class ReplayOptions:
    path: Path
    fps: float = 5.0
    width: int = 320
    height: int = 240
    #: camera distance (m), pitch (deg, negative looks down)
    distance: float = 1.6
    pitch: float = -40.0


@dataclass
class GifRecorder:
    options: ReplayOptions
    client: int
    frames: list[Image.Image] = field(default_factory=list)
    _next_t: float = 0.0

    def maybe_capture(self, t: float, target: np.ndarray, yaw: float) -> None:
        if t + 1e-9 < self._next_t:
            return
        self._next_t += 1.0 / self.options.fps
        o = self.options
        view = pb.computeViewMatrixFromYawPitchRoll(
            cameraTargetPosition=target.tolist(), distance=o.distance,
            yaw=float(np.degrees(yaw)) - 90.0, pitch=o.pitch, roll=0.0, upAxisIndex=2,
            physicsClientId=self.client)
        proj = pb.computeProjectionMatrixFOV(fov=60.0, aspect=o.width / o.height, nearVal=0.05,
                                             farVal=30.0, physicsClientId=self.client)
        _, _, rgba, _, _ = pb.getCameraImage(o.width, o.height, view, proj,
                                             renderer=pb.ER_TINY_RENDERER,
                                             physicsClientId=self.client)
        img = np.reshape(np.asarray(rgba, dtype=np.uint8), (o.height, o.width, 4))[:, :, :3]
        from PIL import Image

        self.frames.append(Image.fromarray(img))

    def write(self) -> Path | None:
        if not self.frames:
            return None
        path = Path(self.options.path)
        path.parent.mkdir(parents=True, exist_ok=True)
        duration_ms = round(1000 / self.options.fps)
        self.frames[0].save(path, save_all=True, append_images=self.frames[1:],
                            duration=duration_ms, loop=0, optimize=True)
        return path
