"""``salamander-grader batch SUBMISSIONS --out DIR``: grade a whole class.

SUBMISSIONS is a folder of ``.py`` or ``.c`` files, a folder of per-student folders (the
controller of each is its only ``.py`` or ``.c`` file, or the one that builds a Robot or
calls ``wb_robot_init``), or a zip of
either. Writes ``grades.csv``, ``grades.json``, ``summary.html`` and, per submission,
``reports/<name>/report.json`` and ``report.html``. A rerun skips what is already graded
with the same files, scenarios, limits and grader (``--force`` regrades everything); a
stopped batch resumes; a failed grading run never replaces an earlier grade.

Exit status: 0 when the gradebook was written (whatever the students' files did), 2 on
a usage error (missing folder, bad scenarios, unknown task, bad limit), 1 if the grader
itself failed.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from grader.commands.limit_options import add_limit_options, limits_from_args

PROG = "salamander-grader batch"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "batch", help="grade a class: a folder or zip of submissions -> gradebook, reports",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("submissions", metavar="SUBMISSIONS",
                        help="folder of .py/.c files or of per-student folders, or a zip")
    parser.add_argument("--out", required=True, metavar="DIR", help="output folder")
    parser.add_argument("--jobs", type=int, metavar="N",
                        help="submissions graded at once, one core each (default: cores)")
    parser.add_argument("--scenarios", metavar="DIR",
                        help="scenario set to grade against (default: the public one)")
    parser.add_argument("--task", action="append", default=[], metavar="ID", dest="tasks",
                        help="grade only this task (repeatable)")
    parser.add_argument("--force", action="store_true",
                        help="regrade every submission, even those already graded")
    parser.add_argument("--run-as", metavar="USER", default=None,
                        help="when run as root, run student code as USER "
                             "(default: nobody; '' to keep root)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    add_limit_options(parser)
    return parser


def run(args: argparse.Namespace) -> int:
    from grader.batch import BatchOptions, run_batch
    from grader.batch.discovery import DiscoveryError
    from grader.config import ConfigError

    if args.jobs is not None and args.jobs < 1:
        print(f"{PROG}: error: --jobs must be at least 1, not {args.jobs}", file=sys.stderr)
        return 2
    try:
        from grader.sandbox.limits import default_run_as

        limits = limits_from_args(
            args, run_as=default_run_as() if args.run_as is None else args.run_as)
        if limits.run_as:
            from grader.sandbox.process import child_user

            child_user(limits.run_as)
        options = BatchOptions(out=Path(args.out),
                               scenarios=Path(args.scenarios) if args.scenarios else None,
                               task_ids=list(args.tasks), jobs=args.jobs, force=args.force,
                               limits=limits, progress=not args.no_progress)
        if Path(args.out).exists() and not Path(args.out).is_dir():
            raise ValueError(f"--out is a file, not a folder: {args.out}")
        result = run_batch(args.submissions, options)
    except (DiscoveryError, ConfigError, KeyError, ValueError) as exc:
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        print(f"{PROG}: error: {message}", file=sys.stderr)
        return 2
    except Exception as exc:
        if os.environ.get("SALAMANDER_GRADER_DEBUG"):
            raise
        print(f"{PROG}: internal error: {type(exc).__name__}: {exc} "
              f"(set SALAMANDER_GRADER_DEBUG=1 for details)", file=sys.stderr)
        return 1
    rows = result.rows
    graded = [r for r in rows if r["gradable"]]
    print(f"{len(rows)} submissions: {result.graded} graded now, {result.reused} already "
          f"graded, {result.failed} not graded by the grader; {len(graded)} gradable; "
          f"{result.wall_time_s:.1f} s")
    for path in result.files:
        print(f"wrote {path}")
    return 0
