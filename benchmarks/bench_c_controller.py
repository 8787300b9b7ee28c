"""Benchmark: C controllers against Python ones.

1. Compiling: the C reference with the grader's flags (warnings, debug information, the
   undefined-behaviour sanitizer), cold (the library already built), and a cache hit;
   also the grader's own C library, once per compiler.
2. The round trip of one control step through the child protocol, the parent answering
   every step at once (no world), for a trivial controller in C and in Python, and each
   child's start-up from launch to its first step (the C one goes through the Python
   bootstrap, which applies the limits and the confinement, then execs the program).

A separate, empty build cache is used (``SALAMANDER_GRADER_C_CACHE``). The whole-process
comparison of ``salamander-grader check`` on the two references is made from outside
(README: speed). Run: ``python benchmarks/bench_c_controller.py``.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import tempfile
import time
from pathlib import Path

from grader.sandbox.limits import Limits
from grader.sandbox.process import Command, ControllerProcess
from grader.sandbox.runtimes import c_build, prepare

ROOT = Path(__file__).resolve().parents[1]
C_REFERENCE = ROOT / "reference" / "salamander_reference.c"
TRIVIAL_PY = """from controller import Robot
robot = Robot()
motor = robot.getDevice("motor_1")
while robot.step(32) != -1:
    motor.setPosition(0.1)
"""
TRIVIAL_C = """#include <webots/motor.h>
#include <webots/robot.h>
int main() {
  wb_robot_init();
  WbDeviceTag motor = wb_robot_get_device("motor_1");
  while (wb_robot_step(32) != -1)
    wb_motor_set_position(motor, 0.1);
  return 0;
}
"""
LIMITS = [(-1.13446, 1.13446)] * 6 + [(0.0, 0.0)] * 4


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def bench_compile(repeat: int) -> tuple[float, list[float], list[float], float]:
    """(library build s, cold compiles of the C reference: wall s, CPU s; a cache hit s)."""
    cc, identity = c_build.compiler()
    started = time.perf_counter()
    c_build._library(cc, identity)
    library_s = time.perf_counter() - started
    source = C_REFERENCE.read_bytes()
    cold, cpu = [], []
    for k in range(repeat):  # a comment makes each a new source: a real compile each time
        started, cpu0 = time.perf_counter(), _children_cpu()
        built = c_build.build({"salamander.c": source + f"/* {k} */\n".encode()})
        cold.append(time.perf_counter() - started)
        cpu.append(_children_cpu() - cpu0)
        assert built.ok, built.output
    started = time.perf_counter()
    c_build.build({"salamander.c": source + b"/* 0 */\n"})
    return library_s, cold, cpu, time.perf_counter() - started


def bench_round_trip(path: Path, steps: int) -> tuple[float, float]:
    """(microseconds per step, start-up to the first step in ms)."""
    prepared = prepare(path)
    started = time.perf_counter()
    with ControllerProcess(path, limits=Limits(), motor_limits=LIMITS,
                           prepared=prepared) as proc:
        first = proc.request()
        startup_ms = (time.perf_counter() - started) * 1000
        assert isinstance(first, Command), first
        t0 = time.perf_counter()
        for k in range(steps):
            proc.send_readings(0.032 * (k + 1), 0.7, 0.7, (0.0, 0.0, 0.0))
            reply = proc.request()
            assert isinstance(reply, Command), reply
        elapsed = time.perf_counter() - t0
        proc.finish()
    return elapsed / steps * 1e6, startup_ms


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=5000, help="round trips per run")
    parser.add_argument("--repeat", type=int, default=5, help="runs of each measurement")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        os.environ["SALAMANDER_GRADER_C_CACHE"] = str(Path(tmp) / "cache")
        library_s, cold, cpu, hit = bench_compile(args.repeat)
        print(f"compiler: {c_build.compiler()[1]}")
        print(f"the grader's C library, once per compiler: {library_s:.2f} s")
        print(f"compiling the C reference: median {statistics.median(cold):.2f} s "
              f"(min {min(cold):.2f}, max {max(cold):.2f}), the compiler's CPU time median "
              f"{statistics.median(cpu):.2f} s; a cache hit: {hit * 1000:.1f} ms")
        folder = Path(tmp)
        (folder / "trivial.py").write_text(TRIVIAL_PY)
        (folder / "trivial.c").write_text(TRIVIAL_C)
        for name in ("trivial.py", "trivial.c"):
            runs = [bench_round_trip(folder / name, args.steps) for _ in range(args.repeat)]
            per_step = statistics.median(r[0] for r in runs)
            startup = statistics.median(r[1] for r in runs)
            print(f"{name}: {per_step:.1f} us per step round trip (median of {args.repeat}), "
                  f"start-up to the first step {startup:.1f} ms")


if __name__ == "__main__":
    main()
