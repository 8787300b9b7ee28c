"""salamander-grader batch SUBMISSIONS --out DIR: grade a whole class.

SUBMISSIONS is a folder of .py or .c files, a folder of per-student folders (the
controller of each is its only .py or .c file, or the one that builds a Robot or calls
wb_robot_init), a zip of either, or an LMS's "download all submissions" as the LMS
wrote it (Moodle, Canvas, Gradescope), zipped or not: each student's name and id then
go into the gradebook, and DIR gets that LMS's grade import beside grades.csv.

Writes grades.csv, grades.json, summary.html and, per submission,
reports/<name>/report.json and report.html. A rerun skips what is already graded with
the same files, scenarios, limits and grader (--force regrades everything); a batch
stopped by Ctrl-C writes the gradebook of what it graded and resumes when run again;
a failed grading run never replaces an earlier grade.

--dry-run lists the file chosen for each student and grades nothing. --student NAME
regrades one student into an existing gradebook. --shard K/N grades the K-th of N
slices of the class (one machine or job each); `salamander-grader merge` joins them.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from grader.commands import exit_codes
from grader.commands.limit_options import add_limit_options, limits_from_args
from grader.commands.usage import UsageError, check_output_dir

PROG = "salamander-grader batch"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "batch", help="grade a class: a folder, zip or LMS export -> gradebook, reports",
        description=exit_codes.plain(__doc__), epilog=exit_codes.EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("submissions", metavar="SUBMISSIONS",
                        help="folder of .py/.c files or of per-student folders, a zip, "
                             "or an LMS export (Moodle, Canvas, Gradescope)")
    parser.add_argument("--out", required=True, metavar="DIR", help="output folder")
    parser.add_argument("--jobs", type=int, metavar="N",
                        help="submissions graded at once, one core each (default: cores)")
    parser.add_argument("--scenarios", metavar="DIR",
                        help="scenario set to grade against (default: the public one)")
    parser.add_argument("--task", action="append", default=[], metavar="ID", dest="tasks",
                        help="grade only this task (repeatable)")
    parser.add_argument("--force", action="store_true",
                        help="regrade every submission, even those already graded")
    parser.add_argument("--dry-run", action="store_true",
                        help="list each submission, its student and the file chosen; "
                             "grade nothing, write nothing")
    parser.add_argument("--student", action="append", default=[], metavar="NAME",
                        dest="students",
                        help="regrade only this student (submission name, student id, "
                             "name or file; repeatable) into the existing gradebook")
    parser.add_argument("--shard", metavar="K/N",
                        help="grade only the K-th of N slices of the class (see merge)")
    parser.add_argument("--assignment", metavar="NAME", default="Salamander controller",
                        help="the assignment's name in the LMS: the Canvas import's "
                             "column (default: %(default)s)")
    parser.add_argument("--run-as", metavar="USER", default=None,
                        help="when run as root, run student code as USER "
                             "(default: nobody; '' to keep root)")
    parser.add_argument("--no-progress", action="store_true",
                        help="no line per submission on stderr")
    add_limit_options(parser)
    return parser


def run(args: argparse.Namespace) -> int:
    from grader.batch import BatchOptions, run_batch
    from grader.batch.discovery import DiscoveryError
    from grader.batch.selection import parse_shard
    from grader.config import ConfigError

    if args.jobs is not None and args.jobs < 1:
        print(f"{PROG}: error: --jobs must be at least 1, not {args.jobs}", file=sys.stderr)
        return exit_codes.USAGE
    try:
        from grader.sandbox.limits import default_run_as

        limits = limits_from_args(
            args, run_as=default_run_as() if args.run_as is None else args.run_as)
        if limits.run_as:
            from grader.sandbox.process import child_user

            child_user(limits.run_as)
        if args.shard and args.students:
            raise ValueError("--shard and --student do not go together: regrade a student "
                             "in the shard's output folder, or in the merged one")
        options = BatchOptions(out=Path(args.out),
                               scenarios=Path(args.scenarios) if args.scenarios else None,
                               task_ids=list(args.tasks), jobs=args.jobs, force=args.force,
                               limits=limits, progress=not args.no_progress,
                               shard=parse_shard(args.shard) if args.shard else None,
                               students=list(args.students), dry_run=args.dry_run,
                               assignment=args.assignment)
        _check_out(Path(args.out), dry_run=args.dry_run, regrade=bool(args.students))
        result = run_batch(args.submissions, options)
    except (DiscoveryError, ConfigError, KeyError, ValueError, UsageError) as exc:
        message = exc.args[0] if isinstance(exc, KeyError) and exc.args else exc
        print(f"{PROG}: error: {message}", file=sys.stderr)
        return exit_codes.USAGE
    except Exception as exc:
        return exit_codes.internal_error(PROG, exc)
    if args.dry_run:
        print("\n".join(result.plan))
        count = sum(not line.startswith(" ") for line in result.plan)
        print(f"{count} submissions; nothing graded, nothing written (--dry-run)")
        return exit_codes.OK
    if result.interrupted:
        print(f"{PROG}: interrupted: {result.graded + result.reused} graded, "
              f"{result.left} left; the gradebook of those graded is in {args.out}; "
              f"run the same command again to go on", file=sys.stderr)
        return exit_codes.INTERRUPTED
    rows = result.rows
    graded = [r for r in rows if r["gradable"]]
    print(f"{len(rows)} submissions: {result.graded} graded now, {result.reused} already "
          f"graded, {result.failed} not graded by the grader; {len(graded)} gradable; "
          f"{result.wall_time_s:.1f} s")
    for path in result.files:
        print(f"wrote {path}")
    return exit_codes.OK


def _check_out(out: Path, *, dry_run: bool, regrade: bool) -> None:
    """ValueError, before any grading, for an output folder that cannot be used."""
    if out.exists() and not out.is_dir():
        raise ValueError(f"--out is a file, not a folder: {out}")
    if regrade and not (out / "grades.csv").is_file():
        raise ValueError(f"--student regrades into an existing gradebook, and {out} has "
                         f"none: run the whole batch first")
    if not dry_run:
        check_output_dir(str(out), "out", create=False)
