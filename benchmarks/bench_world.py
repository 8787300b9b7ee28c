"""Benchmark of the world alone: the full loop against bare PyBullet stepping.

    python benchmarks/bench_world.py [--seconds 20] [--profile] [--only full|bare]

Runs ``swim_open_water`` for ``--seconds`` simulated seconds with the handout's
swimming wave, in-process (no controller process), two ways: the full loop (water
forces, eyes, recording), and bare PyBullet stepping of the same robot in the same
world (motors driven, no water, no sensors, no recording), in turn (full, bare, full,
bare, ...). Prints the best real-time factors, the median over the pairs of the full
loop's time against bare stepping's (wall clock, and the process's CPU time, which a
machine shared with other work inflates less), and the peak memory of the
process. Pin it to one core with ``taskset -c 0`` for the one-core figure.

``--only full`` (or ``bare``) runs that loop alone, once: for timing the whole process
from outside (two checkouts side by side, or the full loop against bare stepping).

``--water OTHER_CHECKOUT`` times the water's computation and application alone, this
checkout's against another's (its ``grader/world/water.py`` loaded beside this one, on the
same robot in the same state), in turn, best of 40 rounds of 50 each.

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

#: the CPU seconds of each loop run, in order
LOOP_CPU: list[float] = []


def wave(phase: float) -> np.ndarray:
    t = np.empty(10)
    for i in range(6):
        t[i] = ((i / 5 + 1) / 2) * math.sin(2 * math.pi * i / 5 + phase)
    t[6:] = phase - math.fmod(phase, 2 * math.pi)
    return t


def full_loop(seconds: float) -> float:
    """The real-time factor of the full loop (its CPU seconds in :data:`LOOP_CPU`)."""
    sim = Simulation("swim_open_water", duration_s=seconds)
    sim.reset()
    phase, start, cpu = 0.0, time.perf_counter(), time.process_time()
    while not sim.done:
        phase -= 1.4 * 2 * math.pi * CONTROL_STEP
        sim.step(wave(phase))
    wall = time.perf_counter() - start
    LOOP_CPU.append(time.process_time() - cpu)
    sim.close()
    return seconds / wall


def bare_stepping(seconds: float) -> float:
    sim = Simulation("swim_open_water", duration_s=seconds)
    sim.reset()
    body, client = sim.robot, sim.client
    phase, start, cpu = 0.0, time.perf_counter(), time.process_time()
    for _ in range(sim.n_steps):
        phase -= 1.4 * 2 * math.pi * CONTROL_STEP
        body.drive(wave(phase))
        for _ in range(SUBSTEPS):
            pb.stepSimulation(physicsClientId=client)
    wall = time.perf_counter() - start
    LOOP_CPU.append(time.process_time() - cpu)
    sim.close()
    return seconds / wall


#: the parts of a control step timed by --profile: (label, owner, attribute; of "a|b", the
#: first the checkout has)
PROFILED = (
    ("PyBullet stepping (8 stepSimulation)", "pb", "stepSimulation"),
    ("water: the forces computed (every 8 ms)", "Water", "_compute"),
    ("water: the forces applied (every 4 ms)", "Water", "_reapply"),
    ("the robot's state read after a step (shared)", "simulation", "read_body_state"),
    # (an older checkout has no read_pose: its eyes cast the 12 rays in read)
    ("eyes (one overlap query; the 12 rays if anything is near)", "Eyes", "read_pose|read"),
    ("recording a row", "Simulation", "_record"),
    ("motor commands", "SalamanderBody", "drive"),
)
#: the percentile of the per-step times that --profile reports
LOW_PERCENTILE = 10
#: the child's side, timed through run_episode: waiting for its reply, sending readings
ROUND_TRIP = (("ControllerProcess", "request"), ("ControllerProcess", "send_readings"))



def _timed(spent: list[float], index: int, func: Callable) -> Callable:
    clock = time.perf_counter

    def wrapper(*args, **kwargs):
        start = clock()
        try:
            return func(*args, **kwargs)
        finally:
            spent[index] += clock() - start

    return wrapper


def _each_call(durations: list[float], func: Callable) -> Callable:
    clock = time.perf_counter

    def wrapper(*args, **kwargs):
        start = clock()
        try:
            return func(*args, **kwargs)
        finally:
            durations.append(clock() - start)

    return wrapper


def _per_step(owners: dict, timed: tuple, step_owner: object, step_attr: str,
              run: Callable[[], object]) -> np.ndarray:
    """Run ``run()`` with each (owner, attribute) of ``timed`` timed; one row per call of
    ``step_owner.step_attr``: the time of each timed part during it, then its whole time."""
    spent = [0.0] * (len(timed) + 1)
    rows: list[list[float]] = []
    saved = [getattr(owners[o], a) for o, a in timed]
    step = getattr(step_owner, step_attr)
    clock = time.perf_counter

    def timed_step(*args, **kwargs):
        spent[:] = [0.0] * len(spent)
        start = clock()
        try:
            return step(*args, **kwargs)
        finally:
            spent[-1] = clock() - start
            rows.append(list(spent))

    for i, (owner, attr) in enumerate(timed):
        setattr(owners[owner], attr, _timed(spent, i, saved[i]))
    setattr(step_owner, step_attr, timed_step)
    try:
        run()
    finally:
        setattr(step_owner, step_attr, step)
        for (owner, attr), func in zip(timed, saved, strict=True):
            setattr(owners[owner], attr, func)
    return np.array(rows)


def profile(seconds: float, repeats: int) -> None:
    """Where a control step's time goes: see the module docstring. Each part's figure is
    its :data:`LOW_PERCENTILE` th percentile over the control steps (of all ``repeats``
    runs): what a step costs when nothing else took the core meanwhile, which a machine
    shared with other work inflates much less than a mean."""
    from grader import episode
    from grader.sandbox import process
    from grader.world import robot, sensors, simulation, water

    owners = {"pb": pb, "Water": water.Water, "Eyes": sensors.Eyes, "simulation": simulation,
              "Simulation": simulation.Simulation, "SalamanderBody": robot.SalamanderBody}
    # (a part this checkout does not have, e.g. an older one's, is left out)
    profiled = [(label, o, next(a for a in attrs.split("|") if hasattr(owners[o], a)))
                for label, o, attrs in PROFILED
                if any(hasattr(owners[o], a) for a in attrs.split("|"))]
    world = np.concatenate([
        _per_step(owners, tuple((o, a) for _, o, a in profiled), simulation.Simulation, "step",
                  lambda: full_loop(seconds)) for _ in range(repeats)])
    reference = Path(__file__).resolve().parents[1] / "reference" / "salamander_reference.py"

    def through_the_child() -> None:
        ran = episode.run_episode(reference, "swim_open_water", seconds)
        assert ran.ok, ran.message

    # the child's side: every call of request() (waiting for the reply: the pipe both
    # ways and the reference's own code) and of send_readings(), once a control step each
    calls: dict[str, list[float]] = {attr: [] for _, attr in ROUND_TRIP}
    saved = {attr: getattr(process.ControllerProcess, attr) for _, attr in ROUND_TRIP}
    for _, attr in ROUND_TRIP:
        setattr(process.ControllerProcess, attr, _each_call(calls[attr], saved[attr]))
    try:
        for _ in range(repeats):
            through_the_child()
    finally:
        for attr, func in saved.items():
            setattr(process.ControllerProcess, attr, func)
    def low(values: np.ndarray) -> float:
        return float(np.percentile(values, LOW_PERCENTILE)) * 1e6

    parts = [(label, low(world[:, i])) for i, (label, _, _) in enumerate(profiled)]
    parts.append(("the rest of the loop (clamping, GPS, the mode rule, Python)",
                  low(world[:, -1] - world[:, :-1].sum(axis=1))))
    step_us = sum(us for _, us in parts)
    child_us = sum(low(np.array(durations)) for durations in calls.values())
    parts.append(("the controller round trip (the reference's own code, the pipe)", child_us))
    total = step_us + child_us
    print(f"swim_open_water, {seconds:g} s simulated, {repeats} runs, "
          f"{LOW_PERCENTILE}th percentiles over "
          f"{len(world)} control steps: the world {step_us:.0f} us a control step, "
          f"with the controller process {total:.0f} us")
    print("| what | us per control step | share |")
    print("|---|---|---|")
    for label, us in parts:
        print(f"| {label} | {us:.0f} | {100 * us / total:.0f} % |")
    print(f"| total | {total:.0f} | 100 % |")


def water_against(other: Path) -> None:
    """This checkout's water against ``other``'s: see the module docstring."""
    import importlib.util
    import sys

    from grader.world.body_state import read_body_state

    spec = importlib.util.spec_from_file_location("other_water",
                                                  other / "grader" / "world" / "water.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["other_water"] = module  # (its dataclasses look their module up)
    spec.loader.exec_module(module)
    sim = Simulation("swim_open_water", duration_s=2.0)
    sim.reset()
    for phase in np.linspace(0.0, -4.0, 30):  # swimming, every geometry wet
        sim.step(wave(phase))
    ours = sim.water
    assert ours is not None
    theirs = module.Water(sim.client, sim.robot.id, sim.robot.link_index,
                          sim.robot.base_inertial, ours.fluid)
    state = read_body_state(sim.client, sim.robot.id, ours._base_to_head, ours._children)
    best = {(name, part): math.inf for name in ("this", "other") for part in ("compute",
                                                                             "apply")}
    clock = time.perf_counter
    for _ in range(40):
        for name, water in (("this", ours), ("other", theirs)):
            for part, run in (("compute", lambda w=water: w._compute(state)),
                              ("apply", water._reapply)):
                start = clock()
                for _ in range(50):
                    run()
                best[name, part] = min(best[name, part], (clock() - start) / 50)
    sim.close()
    for part in ("compute", "apply"):
        this, that = best["this", part] * 1e6, best["other", part] * 1e6
        print(f"water {part}: this checkout {this:.1f} us, {other}: {that:.1f} us, "
              f"ratio {this / that:.2f}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--profile", action="store_true",
                        help="print where a control step's time goes, part by part")
    parser.add_argument("--water", type=Path, metavar="OTHER_CHECKOUT",
                        help="time the water alone against another checkout's")
    parser.add_argument("--only", choices=("full", "bare"),
                        help="run that loop alone, once, and print its real-time factor")
    args = parser.parse_args()
    if args.profile:
        profile(args.seconds, args.repeats)
        return
    if args.water:
        water_against(args.water)
        return
    if args.only:
        loop = full_loop if args.only == "full" else bare_stepping
        print(f"{args.only}: {loop(args.seconds):.1f} x real time")
        return
    full, bare, wall_ratios, cpu_ratios = [], [], [], []
    for _ in range(args.repeats):  # in turn, so that a drift of the machine's speed pairs
        full.append(full_loop(args.seconds))
        bare.append(bare_stepping(args.seconds))
        wall_ratios.append(bare[-1] / full[-1])
        cpu_ratios.append(LOOP_CPU[-2] / LOOP_CPU[-1])
    peak_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(f"swim_open_water, {args.seconds:g} s simulated, {args.repeats} pairs of runs")
    print(f"  full loop (water, eyes, recording): {max(full):6.1f} x real time (best)")
    print(f"  bare PyBullet stepping:             {max(bare):6.1f} x real time (best)")
    print(f"  full loop costs {np.median(wall_ratios):.2f} x bare stepping (median of the "
          f"pairs; {min(wall_ratios):.2f}-{max(wall_ratios):.2f}), CPU time "
          f"{np.median(cpu_ratios):.2f} x ({min(cpu_ratios):.2f}-{max(cpu_ratios):.2f})")
    print(f"  peak memory of this process: {peak_mb:.0f} MB")


if __name__ == "__main__":
    main()
