"""Benchmark: a controller's start-up in its sandbox, and a ``check``, against another
checkout of the grader (the code before a change), as whole processes.

1. start-up: a process that starts one controller (the template's trivial loop), waits
   for its first ``robot.step()``, ends the run and closes it; ``--runs`` of them;
2. check: ``salamander-grader check`` of the reference on one bench task
   (``swim_legs``: the sandbox's share of a check is largest there).

Both checkouts run alternately, one process at a time, so that the load of a shared
machine falls on both alike; medians are reported, and the ratio new / old.

Run: ``python benchmarks/bench_sandbox_startup.py --old /path/to/old/checkout``
(``git archive <commit> | tar -x -C /tmp/old`` makes one).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "reference" / "salamander_reference.py"
TRIVIAL = """from controller import Robot
robot = Robot()
while robot.step(32) != -1:
    pass
"""
STARTUP = """
import sys, time
from grader.sandbox.limits import Limits
from grader.sandbox.process import Command, ControllerProcess
runs = int(sys.argv[2])
for _ in range(runs):
    with ControllerProcess(sys.argv[1], limits=Limits(), motor_limits=[(-1.0, 1.0)] * 10,
                           run_duration_s=1.0) as proc:
        assert isinstance(proc.request(), Command)
        proc.finish()
"""


def timed(argv: list[str], checkout: Path) -> float:
    env = {**os.environ, "PYTHONPATH": str(checkout)}
    started = time.perf_counter()
    subprocess.run(argv, env=env, check=True, capture_output=True, cwd=tempfile.gettempdir())
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--old", required=True, type=Path, help="the other checkout")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--runs", type=int, default=10, help="controllers per start-up round")
    args = parser.parse_args()
    controller = Path(tempfile.mkdtemp()) / "trivial.py"
    controller.write_text(TRIVIAL)
    os.chmod(controller.parent, 0o755)
    cases = {
        "start-up": [sys.executable, "-c", STARTUP, str(controller), str(args.runs)],
        "check": [sys.executable, "-m", "grader", "check", str(REFERENCE), "--task",
                  "swim_legs", "--quiet", "--jobs", "1"],
    }
    for name, argv in cases.items():
        times: dict[str, list[float]] = {"old": [], "new": []}
        for _ in range(args.rounds):
            for label, checkout in (("old", args.old.resolve()), ("new", ROOT)):
                times[label].append(timed(argv, checkout))
        old, new = (statistics.median(times[k]) for k in ("old", "new"))
        unit = f" ({args.runs} controllers)" if name == "start-up" else ""
        print(f"{name}{unit}: old {old:.3f} s, new {new:.3f} s, new/old {new / old:.3f}")


if __name__ == "__main__":
    main()
