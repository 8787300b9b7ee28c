"""What a replay costs: one world run with and without filming it, as a ratio.

    /tmp/venv/bin/python benchmarks/bench_replay.py [--world swim_open_water]
        [--seconds 4] [--fps 5] [--size 640x480] [--repeat 3]

Steps the world with a travelling wave (no controller process: the physics and the
camera alone), and prints the median wall and CPU time of a plain run and of a filmed
one, the filmed/plain ratio, the cost per frame split into TinyRenderer's picture and
the overlay (water surface, world grid, caption), and the GIF's size.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from grader.world import replay as replay_mod
from grader.world.replay import ReplayOptions
from grader.world.simulation import Simulation


def run(world: str, seconds: float, options: ReplayOptions | None) -> None:
    sim = Simulation(world, duration_s=seconds, replay=options)
    sim.reset()
    k = 0
    while not sim.done:
        phase = -2 * np.pi * 1.4 * 0.032 * k
        sim.step(np.array([0.6 * np.sin(phase + 2 * np.pi * i / 5) for i in range(6)]
                          + [0.0] * 4))
        k += 1
    sim.close()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--world", default="swim_open_water")
    parser.add_argument("--seconds", type=float, default=4.0)
    parser.add_argument("--fps", type=float, default=5.0)
    parser.add_argument("--size", default="640x480")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    spent = {"picture": 0.0, "overlay": 0.0}
    render, overlay = replay_mod.pb.getCameraImage, replay_mod.overlay_planes

    def timed(name, fn):  # type: ignore[no-untyped-def]
        def wrapper(*a, **k):  # type: ignore[no-untyped-def]
            started = time.process_time()
            try:
                return fn(*a, **k)
            finally:
                spent[name] += time.process_time() - started
        return wrapper

    replay_mod.pb.getCameraImage = timed("picture", render)  # type: ignore[attr-defined]
    replay_mod.overlay_planes = timed("overlay", overlay)  # type: ignore[assignment]
    with tempfile.TemporaryDirectory() as tmp:
        gif = Path(tmp) / "replay.gif"
        rows = {}
        for name, options in (("plain run", None),
                              ("filmed run", ReplayOptions(gif, fps=args.fps, width=width,
                                                           height=height))):
            walls, cpus = [], []
            for _ in range(args.repeat):
                w, c = time.perf_counter(), time.process_time()
                run(args.world, args.seconds, options)
                walls.append(time.perf_counter() - w)
                cpus.append(time.process_time() - c)
            rows[name] = (statistics.median(walls), statistics.median(cpus))
        frames = args.repeat * max(1, round(args.seconds * args.fps))
        size = gif.stat().st_size
    print(f"{args.world}, {args.seconds:g} s at {args.fps:g} fps, {width}x{height}")
    print(f"{'what':<12} {'wall (s)':>9} {'CPU (s)':>9}   (median of {args.repeat})")
    for name, (w, c) in rows.items():
        print(f"{name:<12} {w:9.3f} {c:9.3f}")
    print(f"filmed / plain: {rows['filmed run'][1] / rows['plain run'][1]:.1f}x CPU")
    print(f"per frame (CPU): picture {1000 * spent['picture'] / frames:.0f} ms, "
          f"overlay {1000 * spent['overlay'] / frames:.0f} ms")
    print(f"GIF: {size / 1e6:.2f} MB for {frames // args.repeat} frames")
    return 0


if __name__ == "__main__":
    sys.exit(main())
