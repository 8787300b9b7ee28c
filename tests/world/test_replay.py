"""Replays: a GIF of the run, taken without touching the physics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

from grader.world.replay import ReplayOptions
from grader.world.simulation import Simulation


def _swim(duration_s: float, replay: ReplayOptions | None) -> Simulation:
    sim = Simulation("swim_open_water", duration_s=duration_s, replay=replay)
    sim.reset()
    k = 0
    while not sim.done:
        phase = 2 * np.pi * 1.4 * 0.032 * k
        sim.step(np.array([0.4 * np.sin(phase - 2 * np.pi * i / 5) for i in range(6)]
                          + [0.0] * 4))
        k += 1
    sim.close()
    return sim


def test_a_replay_is_a_gif_of_the_run_and_changes_nothing_in_it(tmp_path: Path) -> None:
    path = tmp_path / "replay.gif"
    filmed = _swim(1.0, ReplayOptions(path, fps=4.0, width=64, height=48))
    plain = _swim(1.0, None)  # loaded without visual shapes: nothing to render
    assert filmed.replay_path == path and plain.replay_path is None
    with Image.open(path) as gif:
        assert gif.size == (64, 48)
        assert gif.n_frames == 4  # at 0.032, 0.256, 0.512, 0.768 s of a 1 s run
        pixels = np.asarray(gif.convert("RGB"))
    assert pixels.std() > 0  # a picture, not a blank frame
    a, b = filmed.recording, plain.recording
    assert a.n == b.n
    for name in ("base_pos", "base_quat", "measured", "com_pos", "eyes"):
        assert np.array_equal(getattr(a, name)[: a.n], getattr(b, name)[: b.n]), name
