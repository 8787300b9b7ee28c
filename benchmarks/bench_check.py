"""Wall and CPU time of a full ``check`` of the reference, in this process and its workers.

Run: python benchmarks/bench_check.py [--jobs N] [CONTROLLER]

For a comparison with other code, time two whole checks in turn instead (this one's
``salamander-grader check`` against the other's, e.g. under ``/usr/bin/time -v``): a
shared machine's speed drifts, and only pairs run in turn keep the ratio meaningful.
"""

from __future__ import annotations

import argparse
import resource
import time
from pathlib import Path

from grader.grading import grade

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--jobs", type=int, default=None)
    parser.add_argument("controller", nargs="?",
                        default=str(ROOT / "reference" / "salamander_reference.py"))
    args = parser.parse_args()
    t0 = time.perf_counter()
    report = grade(args.controller, jobs=args.jobs)
    wall = time.perf_counter() - t0
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime
    sim = sum(s["sim_time_s"] for s in report.scenarios)
    print(f"score {report.score:g}/{report.max_score:g}  wall {wall:.2f} s  cpu {cpu:.2f} s  "
          f"simulated {sim:.1f} s in {len(report.scenarios)} scenarios")


if __name__ == "__main__":
    main()
