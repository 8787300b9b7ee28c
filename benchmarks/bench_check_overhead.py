"""Benchmark: what a ``check`` of the reference costs besides the physics, against another
checkout of the grader (the code before a change), as whole processes.

Each round runs ``salamander-grader check REFERENCE --quiet`` once with each checkout
(alternately, so that a shared machine's load falls on both alike) and reads from the
process itself: its wall time, the CPU of the main process alone (imports, scenario
loading, task grading, source checks, reports: everything but the workers), and the CPU
of its children (the scenario workers with their worlds, and the controllers). The
medians are printed, and the ratio new / old of each. Then, in this checkout only, the
analysis on recorded runs of the reference: the task grading (``grade_runs``) and the
frequency search (``estimate_frequency``) alone.

Run: ``python benchmarks/bench_check_overhead.py --old /path/to/old/checkout``
(``git archive <commit> | tar -x -C /tmp/old`` makes one; compile both checkouts'
bytecode first, ``python -m compileall -q grader``, or neither, so that the two start alike).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CHECK = """
import json, resource, sys, time
started = time.perf_counter()
from grader.cli import main
try:
    main(["check", sys.argv[1], "--quiet"])
except SystemExit:
    pass
own = resource.getrusage(resource.RUSAGE_SELF)
kids = resource.getrusage(resource.RUSAGE_CHILDREN)
print(json.dumps({"wall": time.perf_counter() - started,
                  "main_cpu": own.ru_utime + own.ru_stime,
                  "children_cpu": kids.ru_utime + kids.ru_stime}))
"""


def check(checkout: Path) -> dict[str, float]:
    """One whole check with ``checkout``'s grader (its own reference file)."""
    env = {**os.environ, "PYTHONPATH": str(checkout)}
    done = subprocess.run([sys.executable, "-c", CHECK,
                           str(checkout / "reference" / "salamander_reference.py")],
                          env=env, check=True, capture_output=True, text=True,
                          cwd=tempfile.gettempdir())
    return json.loads(done.stdout.strip().splitlines()[-1])


def analysis(repeats: int) -> None:
    """The analysis of this checkout on the reference's runs, recorded once."""
    import numpy as np

    from grader.analysis.waveform import estimate_frequency
    from grader.config import load_config
    from grader.grading import grade_runs, run_scenario

    config = load_config()
    reference = str(ROOT / "reference" / "salamander_reference.py")
    runs = {name: run_scenario(reference, s) for name, s in config.scenarios.items()}
    tasks = list(config.assignment.tasks)
    grade_runs(config, runs, tasks)  # its imports
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        grade_runs(config, runs, tasks)
        times.append(time.perf_counter() - started)
    print(f"grade_runs on the reference's {len(runs)} runs: median "
          f"{statistics.median(times) * 1e3:.1f} ms")
    rec = runs["bench_swim"].recording
    assert rec is not None
    t, body = np.asarray(rec.t), np.asarray(rec.commanded)[:, :6]
    times = []
    for _ in range(repeats):
        started = time.perf_counter()
        estimate_frequency(t, body)
        times.append(time.perf_counter() - started)
    print(f"estimate_frequency on bench_swim's body ({len(t)} samples): median "
          f"{statistics.median(times) * 1e3:.2f} ms")


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--old", type=Path, help="the other checkout (else: analysis only)")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--repeats", type=int, default=10, help="of each analysis timing")
    args = parser.parse_args()
    if args.old is not None:
        sides = (("old", args.old.resolve()), ("new", ROOT))
        for _, checkout in sides:  # a warm-up each
            check(checkout)
        runs: dict[str, list[dict[str, float]]] = {"old": [], "new": []}
        for _ in range(args.rounds):
            for label, checkout in sides:
                runs[label].append(check(checkout))
        for key in ("wall", "main_cpu", "children_cpu"):
            old, new = (statistics.median(r[key] for r in runs[side]) for side in ("old", "new"))
            print(f"check {key}: old {old:.3f} s, new {new:.3f} s, new/old {new / old:.3f}")
    analysis(args.repeats)


if __name__ == "__main__":
    main()
