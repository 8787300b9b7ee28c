"""Benchmark: what the causes cost a ``check``: the source evidence and the experiments.

For the references (Python and C) and one controller with a slip of each kind, the
whole ``check`` on the bench scenarios of one task, with and without the evidence steps
(source checks: clang-tidy cold, then cached by content; AST and ruff; the slip
catalogue; the experiments, which run only on a failed world part). Prints wall seconds
and the ratio new/without. Whole-process figures: run it on an idle machine.

Run: ``python benchmarks/bench_evidence.py [--repeat N]``
(compare whole checks of two versions with benchmarks/bench_check.py, run once from
each checkout).
"""

from __future__ import annotations

import argparse
import os
import shutil
import tempfile
import time
from pathlib import Path

from grader import grading
from grader.config import default_scenarios_dir, load_config

ROOT = Path(__file__).resolve().parents[1]
REFERENCES = (ROOT / "reference" / "salamander_reference.py",
              ROOT / "reference" / "salamander_reference.c")


def _bench_config():
    d = Path(tempfile.mkdtemp(prefix="bench-evidence-"))
    for f in default_scenarios_dir().glob("*.yaml"):
        if f.name == "assignment.yaml" or "world: bench" in f.read_text():
            shutil.copy(f, d)
    return load_config(d)


def _timed(path: Path, config, task: str) -> float:
    t0 = time.perf_counter()
    grading.grade(path, task_ids=[task], config=config, jobs=2)
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    config = _bench_config()
    os.environ["SALAMANDER_GRADER_C_CACHE"] = tempfile.mkdtemp(prefix="bench-evidence-cache-")
    for path in REFERENCES:
        cold = _timed(path, config, "swim_body_wave")  # clang-tidy and the build, uncached
        with_evidence = min(_timed(path, config, "swim_body_wave") for _ in range(args.repeat))
        real = grading._source_evidence
        grading._source_evidence = lambda *a, **k: {}  # type: ignore[assignment]
        try:
            without = min(_timed(path, config, "swim_body_wave") for _ in range(args.repeat))
        finally:
            grading._source_evidence = real  # type: ignore[assignment]
        t0 = time.perf_counter()
        real([], str(path), "c" if path.suffix == ".c" else "python", {})
        step = time.perf_counter() - t0
        print(f"{path.name}: first check {cold:.2f} s; check {with_evidence:.2f} s with the "
              f"source evidence ({step * 1000:.0f} ms of it, cached), {without:.2f} s "
              f"without: ratio {with_evidence / without:.3f}")


if __name__ == "__main__":
    main()
