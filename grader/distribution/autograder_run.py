"""What ``run_autograder`` runs on Gradescope: grade the submission, write results.json.

``python -m grader.distribution.autograder_run --root /autograder --scenarios DIR``.
The submission folder's controller is chosen as in a batch (the only ``.py`` or ``.c``
file, or the one that builds a Robot or calls ``wb_robot_init``: ``salamander.py`` or
``salamander.c``), copied to a private folder and graded there, one scenario
after the other (Gradescope gives half a CPU and 768 MB). As root (Gradescope's
default) the student's code runs as ``nobody``, confined by Landlock where the kernel
has it, and the results folder is closed to other users before it runs.

Whatever happens, ``results/results.json`` is written once, at the end, by this process
and in Gradescope's format; a failure of ours gives the "could not grade" results, and
the traceback goes to stdout, which only the staff see. So does what of the sandbox did
not hold on this machine (a container without namespaces or Landlock), after the grade.
"""

from __future__ import annotations

import argparse
import os
import shutil
import sys
import time
import traceback
from dataclasses import replace
from pathlib import Path

from grader.sandbox.limits import Limits

#: Gradescope's default machine: 768 MB for everything and half a CPU. The child's
#: address space stays well inside; the wall-clock limits allow for half a CPU.
GRADESCOPE_LIMITS = Limits(wall_s=90.0, step_s=4.0, startup_s=20.0, cpu_s=90,
                           memory_mb=512, file_size_mb=8.0)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="run_autograder")
    parser.add_argument("--root", default=os.environ.get("AUTOGRADER_ROOT", "/autograder"))
    parser.add_argument("--scenarios", default=None)
    parser.add_argument("--run-as", default=None,
                        help="user for student code when root (default nobody)")
    args = parser.parse_args(argv)
    started = time.perf_counter()
    root = Path(args.root)
    results = root / "results" / "results.json"
    max_score: float | None = None
    try:
        from grader.config import load_config
        from grader.reports.gradescope import gradescope_results, write_results

        results.parent.mkdir(parents=True, exist_ok=True)
        scenarios = args.scenarios if args.scenarios and Path(args.scenarios).is_dir() \
            else None
        if os.geteuid() == 0:  # the student's user may not write (or read) the results,
            # nor read the autograder's own files (the scenarios, maybe a hidden set)
            for private in (results.parent, root / "source", scenarios):
                if private and Path(private).is_dir():
                    os.chmod(private, 0o700)
        config = load_config(scenarios)
        max_score = config.assignment.max_score()
        from grader.sandbox.host import hidden_set_exposed
        from grader.sandbox.limits import default_run_as

        run_as = default_run_as() if args.run_as is None else args.run_as
        exposed = hidden_set_exposed(Path(scenarios), True, run_as) if scenarios else ""
        if exposed:
            raise PermissionError(f"refusing to grade with {scenarios}: {exposed}")
        report = _grade(root / "submission", config, replace(GRADESCOPE_LIMITS,
                                                             run_as=run_as))
        from grader.reports.redaction import redact_hidden

        # students never see a hidden scenario's scripts, in any test's feedback
        shown = redact_hidden(report, config.hidden_scenarios, config.tasks_fed_by_hidden())
        write_results(gradescope_results(shown, task_visibility={
            tid: task.visibility for tid, task in config.assignment.tasks.items()}), results)
        print(f"graded {report.controller}: {report.score:g}/{report.max_score:g} "
              f"(gradable: {report.gradable}) in {time.perf_counter() - started:.1f} s")
        if report.scenarios:  # (nothing ran for a submission without a controller)
            degraded = report.degraded_sandbox
            print("sandbox: degraded on this machine; what did not hold:" if degraded
                  else "sandbox: complete (namespaces, seccomp filter, Landlock)")
            for note in degraded:
                print(f"  - {note}")
    except BaseException as exc:  # always a valid results.json, whatever failed
        traceback.print_exc(file=sys.stdout)
        from grader.reports.gradescope import could_not_grade_results, write_results

        write_results(could_not_grade_results(f"{type(exc).__name__}: {exc}",
                                              max_score=max_score,
                                              execution_time_s=time.perf_counter() - started),
                      results)
    return 0


def _grade(submission: Path, config, limits: Limits):  # type: ignore[no-untyped-def]
    from grader.batch.discovery import folder_submission
    from grader.batch.worker import grade_with_probe
    from grader.reports.model import GradeReport

    if not submission.is_dir():
        raise FileNotFoundError(f"no submission folder at {submission}")
    sub = folder_submission(submission)
    if sub.problem:
        return GradeReport(controller=submission.name, gradable=False,
                           reason=f"no controller to grade: {sub.problem}",
                           max_score=config.assignment.max_score())
    from grader.sandbox.scratch import make_scratch

    scratch = make_scratch("gradescope")
    try:
        os.chmod(scratch, 0o711)
        controller = sub.stage(scratch / "submission")
        report = grade_with_probe(controller, config, [], limits)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    report.controller = sub.controller
    return report


if __name__ == "__main__":
    sys.exit(main())
