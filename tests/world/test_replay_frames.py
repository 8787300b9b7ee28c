"""What a replay frame shows: large enough, the time and mode, the water surface, a
grid fixed to the world (so a robot going backward looks it), and two runs side by side."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from grader.world.bullet import pb
from grader.world.replay import (
    GRID_M,
    GifRecorder,
    ReplayOptions,
    Scene,
    draw_caption,
    overlay_planes,
    side_by_side,
    write_gif,
)

W, H = 160, 120


def _camera(target: tuple[float, float, float], yaw_deg: float = 0.0):
    client = pb.connect(pb.DIRECT)
    try:
        view = pb.computeViewMatrixFromYawPitchRoll(list(target), 1.5, yaw_deg, -60, 0, 2,
                                                    physicsClientId=client)
        proj = pb.computeProjectionMatrixFOV(60, W / H, 0.05, 30, physicsClientId=client)
    finally:
        pb.disconnect(client)
    return view, proj


def _over_floor(target, scene: Scene, robot=None) -> np.ndarray:
    """The overlay on a grey floor at z = -0.5 seen from ``target`` (its depth computed
    from the same matrices, as the renderer's)."""
    view, proj = _camera(target)
    pv = np.asarray(proj).reshape(4, 4).T @ np.asarray(view).reshape(4, 4).T
    inv = np.linalg.inv(pv)
    u = (np.arange(W) + 0.5) / W * 2 - 1
    v = 1 - (np.arange(H) + 0.5) / H * 2
    x, y = np.meshgrid(u, v)
    near = np.stack([x, y, -np.ones_like(x), np.ones_like(x)], -1) @ inv.T
    far = np.stack([x, y, np.ones_like(x), np.ones_like(x)], -1) @ inv.T
    near, far = near[..., :3] / near[..., 3:], far[..., :3] / far[..., 3:]
    s = (-0.5 - near[..., 2]) / (far[..., 2] - near[..., 2])
    hit = near + s[..., None] * (far - near)
    clip = np.concatenate([hit, np.ones((H, W, 1))], -1) @ pv.T
    depth = np.where((s > 0) & (s < 1), (clip[..., 2] / clip[..., 3] + 1) / 2, 1.0)
    rgb = np.full((H, W, 3), 128, np.uint8)
    return overlay_planes(rgb, depth, view, proj, scene, robot)


def test_replays_are_640_by_480_by_default() -> None:
    o = ReplayOptions(Path("x.gif"))
    assert (o.width, o.height) >= (640, 480)


def test_the_water_is_drawn_over_what_is_under_it_and_the_grid_on_it() -> None:
    dry = _over_floor((0, 0, -0.5), Scene())
    wet = _over_floor((0, 0, -0.5), Scene(water_level=0.0, water_rect=(-50, -50, 50, 50)))
    assert (dry != 128).any()  # the floor's grid
    blue = wet[..., 2].astype(int) - wet[..., 0].astype(int)
    assert np.median(blue) > 30  # tinted blue where the floor is seen through the water
    assert (wet.max(axis=2) > 200).any()  # the grid's lines on the surface


def test_the_grid_is_fixed_to_the_world_not_to_the_camera() -> None:
    scene = Scene()
    here = _over_floor((0.0, 0.0, -0.5), scene)
    a_cell_on = _over_floor((GRID_M, 0.0, -0.5), scene)
    half_a_cell = _over_floor((GRID_M / 2, 0.0, -0.5), scene)
    # a camera moved by a whole cell sees the same picture; by half a cell, another:
    # so a robot moving (backward too) is seen to move against the grid
    assert np.mean(here != a_cell_on) < 0.01
    assert np.mean(here != half_a_cell) > 0.02


def test_no_grid_is_drawn_on_the_robot() -> None:
    robot = np.zeros((H, W), bool)
    robot[40:80, 60:100] = True
    out = _over_floor((0, 0, -0.5), Scene(), robot)
    assert (out[40:80, 60:100] == 128).all()
    assert (out[~robot] != 128).any()


def test_each_frame_shows_its_time_and_mode() -> None:
    frames = []
    for caption in ("t =  1.00 s   WALK", "t =  1.00 s   SWIM", "t =  2.00 s   SWIM"):
        frame = Image.new("RGB", (640, 480), (128, 128, 128))
        draw_caption(frame, caption, "walk_flat: yours")
        frames.append(np.asarray(frame))
    corner = [f[:40, :240] for f in frames]
    assert (corner[0] < 40).any() and (corner[0] > 240).any()  # white text on a dark box
    assert (corner[0] != corner[1]).any() and (corner[1] != corner[2]).any()
    assert (frames[0][:40, -240:] != 128).any()  # the run's label, top right


def test_the_camera_follows_the_robot_smoothly() -> None:
    rec = GifRecorder(ReplayOptions(Path("x.gif"), fps=5.0), client=-1)
    rec._follow(np.zeros(3), 0.0, 0.2)
    for _ in range(50):  # the robot is 2 m on and facing +y: the camera gets there
        rec._follow(np.array([2.0, 0.0, 0.0]), np.pi / 2, 0.2)
    assert rec._target is not None and np.allclose(rec._target, [2, 0, 0], atol=0.01)
    assert abs(rec._yaw - np.pi / 2) < 0.01
    rec._follow(np.array([2.1, 0.0, 0.0]), np.pi / 2, 0.2)  # a wobble moves it a little
    assert rec._target[0] < 2.05


def test_two_runs_side_by_side_in_one_animation(tmp_path: Path) -> None:
    def gif(name: str, colour: tuple[int, int, int], n: int) -> Path:
        frames = []
        for i in range(n):  # frames differ (a replay's time does), or GIF merges them
            frame = Image.new("RGB", (64, 48), colour)
            frame.putpixel((i, 47), (255, 255, 255))
            frames.append(frame)
        return write_gif(frames, tmp_path / name, 5.0)

    out = side_by_side(gif("yours.gif", (255, 0, 0), 4), gif("ref.gif", (0, 0, 255), 3),
                       tmp_path / "beside.gif")
    with Image.open(out) as joined:
        assert joined.size == (64 + 8 + 64, 48) and joined.n_frames == 4
        joined.seek(3)  # the shorter run holds its last frame
        rgb = np.asarray(joined.convert("RGB"))
    assert tuple(rgb[10, 10]) == (255, 0, 0) and tuple(rgb[10, 100]) == (0, 0, 255)
