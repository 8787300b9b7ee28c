"""Benchmark: what the C compile step costs a student's ``check``, in whole processes.

1. ``prepare`` of the C reference from a cold build cache (the grader's C library
   already built): one new process each time, from its start to the compiled program,
   as ``check`` pays it before its first run;
2. ``salamander-grader check`` of the C reference on one task (``swim_body_wave``: its
   bench scenarios only), from a cold build cache, start to exit.

Each is run ``--repeat`` times; medians are printed. To compare two checkouts, run this
script with each one first on ``PYTHONPATH`` (the ratio of the medians is what counts;
the machine's load moves both). Run: ``python benchmarks/bench_compile_step.py``.
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
C_REFERENCE = ROOT / "reference" / "salamander_reference.c"
PREPARE = ("import sys; from grader.sandbox.runtimes import prepare; "
           "prepare(sys.argv[1])")
LIBRARY = ("from grader.sandbox.runtimes import c_build as b; b._library(*b.compiler())")


def timed(command: list[str], env: dict[str, str]) -> float:
    started = time.perf_counter()
    subprocess.run(command, env=env, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - started


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--no-check", action="store_true", help="measure prepare only")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        library_cache = Path(tmp) / "library"
        env = {**os.environ, "SALAMANDER_GRADER_C_CACHE": str(library_cache)}
        subprocess.run([sys.executable, "-c", LIBRARY], env=env, check=True)
        source = Path(tmp) / "submission" / "salamander.c"
        source.parent.mkdir()
        shutil.copyfile(C_REFERENCE, source)
        prepares, checks = [], []
        for k in range(args.repeat):
            cache = Path(tmp) / f"cache-{k}"
            shutil.copytree(library_cache / "lib", cache / "lib")
            env["SALAMANDER_GRADER_C_CACHE"] = str(cache)
            prepares.append(timed([sys.executable, "-c", PREPARE, str(source)], env))
            if not args.no_check:
                shutil.rmtree(cache / "builds")
                checks.append(timed([sys.executable, "-m", "grader", "check", str(source),
                                     "--task", "swim_body_wave", "--quiet"], env))
        print(f"prepare of the C reference, cold cache, whole process: median "
              f"{statistics.median(prepares):.3f} s (min {min(prepares):.3f}, "
              f"max {max(prepares):.3f}) over {args.repeat}")
        if checks:
            print(f"check --task swim_body_wave of the C reference, cold cache: median "
                  f"{statistics.median(checks):.2f} s (min {min(checks):.2f}, "
                  f"max {max(checks):.2f}) over {args.repeat}")


if __name__ == "__main__":
    main()
