"""Benchmark of the world alone: the full loop against bare PyBullet stepping.

    python benchmarks/bench_world.py [--seconds 20]

Runs ``swim_open_water`` for ``--seconds`` simulated seconds with the handout's
swimming wave, in-process (no controller process), three ways: the full loop (water
forces, eyes, recording), and bare PyBullet stepping of the same robot in the same
world (motors driven, no water, no sensors, no recording). Prints real-time factors,
their ratio and the peak memory of the process. Pin it to one core with
``taskset -c 0`` for the one-core figure.
"""

from __future__ import annotations

import argparse
import math
import resource
import time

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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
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
