"""Benchmark of the world alone: the full loop against bare PyBullet stepping.

    python benchmarks/bench_world.py [--seconds 20] [--profile]

Runs ``swim_open_water`` for ``--seconds`` simulated seconds with the handout's
swimming wave, in-process (no controller process), two ways: the full loop (water
forces, eyes, recording), and bare PyBullet stepping of the same robot in the same
world (motors driven, no water, no sensors, no recording). Prints real-time factors,
their ratio and the peak memory of the process. Pin it to one core with
``taskset -c 0`` for the one-core figure.

``--profile`` prints instead where a control step's time goes (the README's breakdown):
each part of the loop timed on its own (a clock read around every call of it), the
controller process's share measured through ``run_episode`` with the reference.
"""

from __future__ import annotations

import argparse
import math
import resource
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from grader.world.bullet import pb
from grader.world.simulation import CONTROL_STEP, SUBSTEPS, Simulation


def wave(phase: float) -> np.ndarray:
    t = np.empty(10)
    for i in range(6):
        t[i] = ((i / 5 + 1) / 2) * math.sin(2 * math.pi * i / 5 + phase)
    t[6:] = phase - math.fmod(phase, 2 * math.pi)
    return t


def full_loop(seconds: float) -> float:
    sim = Simulation("swim_open_water", duration_s=seconds)
    sim.reset()
    phase, start = 0.0, time.perf_counter()
    while not sim.done:
        phase -= 1.4 * 2 * math.pi * CONTROL_STEP
        sim.step(wave(phase))
    wall = time.perf_counter() - start
    sim.close()
    return seconds / wall


def bare_stepping(seconds: float) -> float:
    sim = Simulation("swim_open_water", duration_s=seconds)
    sim.reset()
    body, client = sim.robot, sim.client
    phase, start = 0.0, time.perf_counter()
    for _ in range(sim.n_steps):
        phase -= 1.4 * 2 * math.pi * CONTROL_STEP
        body.drive(wave(phase))
        for _ in range(SUBSTEPS):
            pb.stepSimulation(physicsClientId=client)
    wall = time.perf_counter() - start
    sim.close()
    return seconds / wall


#: the parts of a control step timed by --profile: (label, owner, attribute)
PROFILED = (
    ("PyBullet stepping (8 stepSimulation)", "pb", "stepSimulation"),
    ("water: the forces computed (every 8 ms)", "Water", "_compute"),
    ("water: the forces applied (every 4 ms)", "Water", "_reapply"),
    ("eyes (12 rays)", "Eyes", "read"),
    ("recording a row", "Simulation", "_record"),
    ("motor commands", "SalamanderBody", "drive"),
)


def _timed(spent: list[float], index: int, func: Callable) -> Callable:
    clock = time.perf_counter

    def wrapper(*args, **kwargs):
        start = clock()
        try:
            return func(*args, **kwargs)
        finally:
            spent[index] += clock() - start

    return wrapper


def profile(seconds: float, repeats: int) -> None:
    """Where a control step's time goes: see the module docstring."""
    from grader.episode import run_episode
    from grader.world import robot, sensors, simulation, water

    owners = {"pb": pb, "Water": water.Water, "Eyes": sensors.Eyes,
              "Simulation": simulation.Simulation, "SalamanderBody": robot.SalamanderBody}
    steps = math.floor(seconds / CONTROL_STEP + 1e-9)
    best: tuple[float, list[float]] | None = None  # (wall, time in each part)
    for _ in range(repeats):
        spent = [0.0] * len(PROFILED)
        saved = [getattr(owners[o], a) for _, o, a in PROFILED]
        for i, (_, owner, attr) in enumerate(PROFILED):
            setattr(owners[owner], attr, _timed(spent, i, saved[i]))
        try:
            wall = seconds / full_loop(seconds)
        finally:
            for (_, owner, attr), func in zip(PROFILED, saved, strict=True):
                setattr(owners[owner], attr, func)
        if best is None or wall < best[0]:
            best = (wall, spent)
    assert best is not None
    wall, spent = best
    per_step_us = wall / steps * 1e6
    reference = Path(__file__).resolve().parents[1] / "reference" / "salamander_reference.py"
    episodes = [run_episode(reference, "swim_open_water", seconds) for _ in range(repeats)]
    fastest = min(episodes, key=lambda e: e.wall_time_s)
    assert fastest.ok, fastest.message
    child_us = fastest.controller_wall_s / fastest.recording.n * 1e6
    parts = [(label, t / steps * 1e6) for (label, _, _), t in zip(PROFILED, spent, strict=True)]
    rest = per_step_us - sum(us for _, us in parts)
    parts.append(("the rest of the loop (head frame, GPS, clamping, Python)", rest))
    total = per_step_us + child_us
    print(f"swim_open_water, {seconds:g} s simulated ({steps} control steps), "
          f"fastest of {repeats}; the world in-process, timed part by part: "
          f"{per_step_us:.0f} us a control step ({seconds / wall:.1f}x real time); "
          f"through the controller process "
          f"{fastest.wall_time_s * 1e6 / fastest.recording.n:.0f} us")
    print("| what | us per control step | share |")
    print("|---|---|---|")
    for label, us in [*parts, ("the controller round trip (the reference's own code, "
                               "the pipe, start-up)", child_us)]:
        print(f"| {label} | {us:.0f} | {100 * us / total:.0f} % |")
    print(f"| total | {total:.0f} | 100 % |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--profile", action="store_true",
                        help="print where a control step's time goes, part by part")
    args = parser.parse_args()
    if args.profile:
        profile(args.seconds, args.repeats)
        return
    full = max(full_loop(args.seconds) for _ in range(args.repeats))
    bare = max(bare_stepping(args.seconds) for _ in range(args.repeats))
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"swim_open_water, {args.seconds:g} s simulated, best of {args.repeats}")
    print(f"  full loop (water, eyes, recording): {full:6.1f} x real time")
    print(f"  bare PyBullet stepping:             {bare:6.1f} x real time")
    print(f"  full loop costs {bare / full:.2f} x bare stepping")
    print(f"  peak memory of this process: {peak_mb:.0f} MB")


if __name__ == "__main__":
    main()
