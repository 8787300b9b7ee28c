"""Throughput of ``salamander-grader batch`` (issue 5): the speed-up of ``--jobs 2`` over
``--jobs 1`` (target >= 1.6x on 2 cores) and the time for a class of 100 (target <= 10 min).

The class is generated: the reference, the correct alternatives, the mistakes and the
hostile cases of the tests, in that proportion (about 45% right, 35% mistaken, 20%
hostile), each file made unique by a comment so that nothing is shared between them.
Full scenario set, default limits, a fresh output folder per run (no cache reuse).

Run: /tmp/venv/bin/python benchmarks/bench_batch.py [--n 100] [--speedup-n 16]
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from grader.batch import BatchOptions, run_batch  # noqa: E402
from grader.sandbox.limits import Limits, default_run_as  # noqa: E402
from tests.batch.hostile_cases import CASES, write_case  # noqa: E402
from tests.controllers import variants  # noqa: E402

CONTROLLERS = ROOT / "tests" / "controllers"


def make_class(dest: Path, n: int) -> Path:
    right = [(ROOT / "reference" / "salamander_reference.py").read_text(),
             *(p.read_text() for p in sorted((CONTROLLERS / "correct").glob("*.py"))),
             *(variants.source(name) for name in sorted(variants.CORRECT))]
    mistakes = [variants.source(name) for name in sorted(variants.MISTAKES)]
    hostile = sorted(CASES)
    dest.mkdir(parents=True)
    for i in range(n):
        slot = i % 20
        if slot < 9:
            text = right[i % len(right)]
        elif slot < 16:
            text = mistakes[i % len(mistakes)]
        else:
            case = hostile[i % len(hostile)]
            text = write_case(case, Path(tempfile.mkdtemp())).read_text()
        (dest / f"student_{i:03d}.py").write_text(f"# student {i}\n{text}")
    return dest


def timed_batch(folder: Path, jobs: int) -> tuple[float, float, list[dict]]:
    out = Path(tempfile.mkdtemp(prefix="bench-batch-out-"))
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    started = time.perf_counter()
    result = run_batch(folder, BatchOptions(out=out, jobs=jobs, progress=True,
                                            limits=Limits(run_as=default_run_as())))
    wall = time.perf_counter() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    shutil.rmtree(out, ignore_errors=True)
    return wall, cpu, result.rows


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n", type=int, default=100, help="class size for the total time")
    parser.add_argument("--speedup-n", type=int, default=16,
                        help="class size for the --jobs 1 / --jobs 2 comparison")
    args = parser.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="bench-batch-"))
    try:
        small = make_class(tmp / "small", args.speedup_n)
        w1, c1, _ = timed_batch(small, 1)
        w2, c2, _ = timed_batch(small, 2)
        print(f"{args.speedup_n} submissions: --jobs 1 {w1:.1f} s (cpu {c1:.1f} s), "
              f"--jobs 2 {w2:.1f} s (cpu {c2:.1f} s): speed-up {w1 / w2:.2f}x "
              f"on {os.cpu_count()} cores")
        big = make_class(tmp / "big", args.n)
        wall, cpu, rows = timed_batch(big, 2)
        statuses: dict[str, int] = {}
        for r in rows:
            statuses[r["status"]] = statuses.get(r["status"], 0) + 1
        print(f"{args.n} submissions, --jobs 2: {wall:.1f} s ({wall / 60:.1f} min), cpu "
              f"{cpu:.1f} s, {wall / args.n:.2f} s per submission; statuses {statuses}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
