"""Benchmark: the cost of running the controller in its own process.

1. Round trip of the child protocol per control step, with a trivial controller and no
   world at all (the parent answers every step at once): steps/s and microseconds/step.
2. ``swim_open_water`` for 20 simulated seconds with the reference solution through
   ``run_episode`` (child process included): the realtime factor, next to the same world
   driven in-process with the same targets (the physics alone), which gives the cost of
   the process boundary per step.
3. The same at the scenario's own length (6 s, what ``run --scenario swim_open_water``
   does by default), where the fixed cost of a run (the child's interpreter, building
   the world) weighs more, and both lengths again free to use every core (a student's
   machine: the grader pairs itself with its child on one core once the child is up).

Items 1 and 2 are pinned to one CPU core (the child inherits it), as the acceptance asks.
Run: ``python benchmarks/bench_controller_process.py``. ``--once`` runs item 2's episode
alone, once, and prints its real-time factor: for timing whole processes from outside
(two checkouts side by side; pin the process to one core with ``taskset -c 0``).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from grader.episode import run_episode
from grader.sandbox.limits import Limits
from grader.sandbox.process import Command, ControllerProcess

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "reference" / "salamander_reference.py"
TRIVIAL = """from controller import Robot
robot = Robot()
motor = robot.getDevice("motor_1")
while robot.step(32) != -1:
    motor.setPosition(0.1)
"""
LIMITS = [(-1.13446, 1.13446)] * 6 + [(0.0, 0.0)] * 4


def bench_round_trip(steps: int) -> tuple[float, float, float]:
    """(steps per second, microseconds per step) of the bare protocol, and the child's
    start-up: from starting it to its first ``robot.step`` (ms)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "trivial.py"
        path.write_text(TRIVIAL)
        started = time.perf_counter()
        with ControllerProcess(path, limits=Limits(), motor_limits=LIMITS) as proc:
            first = proc.request()  # start-up: timed apart
            startup_ms = (time.perf_counter() - started) * 1000
            assert isinstance(first, Command)
            gps = (0.0, 0.0, 0.0)
            t0 = time.perf_counter()
            for k in range(steps):
                proc.send_readings(0.032 * (k + 1), 0.7, 0.7, gps)
                reply = proc.request()
                assert isinstance(reply, Command), reply
            elapsed = time.perf_counter() - t0
            proc.finish()
    return steps / elapsed, elapsed / steps * 1e6, startup_ms


def bench_physics_alone(duration_s: float, targets: np.ndarray) -> float:
    """Wall time of the world driven in-process with recorded targets (no child)."""
    from grader.world.simulation import Simulation

    t0 = time.perf_counter()
    sim = Simulation("swim_open_water", duration_s=duration_s)
    sim.reset()
    k = 0
    while not sim.done:
        sim.step(targets[k])
        k += 1
    sim.close()
    return time.perf_counter() - t0


def best_wall(duration_s: float, repeat: int) -> float:
    """Fastest wall time of ``repeat`` reference runs of swim_open_water (status ok)."""
    walls = []
    for _ in range(repeat):
        episode = run_episode(REFERENCE, "swim_open_water", duration_s)
        assert episode.status == "ok", episode.message
        walls.append(episode.wall_time_s)
    return min(walls)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20_000)
    parser.add_argument("--duration", type=float, default=20.0)
    parser.add_argument("--short", type=float, default=6.0,
                        help="the scenario's own length (s)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--once", action="store_true",
                        help="one episode of --duration through run_episode, nothing else")
    args = parser.parse_args()
    if args.once:
        episode = run_episode(REFERENCE, "swim_open_water", args.duration)
        assert episode.status == "ok", episode.message
        print(f"{episode.recording.duration_s / episode.wall_time_s:.1f}x real time")
        return
    every_core = os.sched_getaffinity(0)
    free = {d: best_wall(d, args.repeat) for d in (args.duration, args.short)}
    os.sched_setaffinity(0, {min(every_core)})
    print(f"pinned to CPU {os.sched_getaffinity(0)}")

    trips = [bench_round_trip(args.steps) for _ in range(args.repeat)]
    best = max(trips, key=lambda r: r[0])
    print(f"protocol round trip, trivial controller, no world: {best[0]:,.0f} steps/s "
          f"({best[1]:.1f} us per step); child start-up to its first step "
          f"{min(t[2] for t in trips):.1f} ms (fastest of {args.repeat})")

    episodes = [run_episode(REFERENCE, "swim_open_water", args.duration)
                for _ in range(args.repeat)]
    fastest = min(episodes, key=lambda e: e.wall_time_s)
    assert fastest.status == "ok", fastest.message
    rec = fastest.recording
    sim_s, wall = rec.duration_s, fastest.wall_time_s
    ctrl = fastest.controller_wall_s
    print(f"swim_open_water {sim_s:.1f} s, reference, through run_episode: {wall:.3f} s wall, "
          f"{sim_s / wall:.1f}x real time")
    print(f"  of which the controller process: {ctrl:.3f} s ({ctrl / rec.n * 1e6:.0f} us per "
          f"control step, start-up and the reference's own computation included; "
          f"child CPU {fastest.cpu_time_s:.3f} s)")
    print(f"  of which the world (physics, sensors, recording): {wall - ctrl:.3f} s "
          f"({sim_s / (wall - ctrl):.1f}x real time on its own)")
    alone = min(bench_physics_alone(args.duration, rec.commanded) for _ in range(args.repeat))
    print(f"same world and targets driven in-process, no child: {alone:.3f} s wall, "
          f"{sim_s / alone:.1f}x real time")
    short = best_wall(args.short, args.repeat)
    fixed = short - args.short * wall / sim_s
    print(f"swim_open_water {args.short:.0f} s (the scenario's length), one core: {short:.3f} s "
          f"wall, {args.short / short:.1f}x real time; fixed cost of a run about "
          f"{1000 * fixed:.0f} ms")
    for d, w in free.items():
        print(f"every core ({len(every_core)}), {d:.0f} s: {w:.3f} s wall, "
              f"{d / w:.1f}x real time")


if __name__ == "__main__":
    main()
