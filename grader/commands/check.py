"""``salamander-grader check CONTROLLER``: grade one controller file, task by task.

Runs the scenarios (in parallel), prints a table per task and the total, and writes
what was asked for: ``--json`` (the machine-readable result), ``--report DIR`` (one
self-contained HTML file with plots), ``--junit FILE`` (one test case per task),
``--replays`` (an animated GIF per world scenario, embedded in the report).

Exit status: 0 when the file was graded (whatever its score), 1 when ``--fail-under``
is not met or the file could not be graded, 2 for a usage error (missing file, bad
scenario folder, unknown task, a hidden scenario set the controller could read), with
one line on stderr; 3 if the grader itself failed (a bug of ours, or a sandbox this
machine cannot give: the message says so).

Where this machine's sandbox is degraded (no namespaces, no Landlock, an old Landlock
ABI), the console says what did not hold, after the table.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import traceback
from pathlib import Path

from grader.commands import exit_codes
from grader.commands.limit_options import add_limit_options, limits_from_args
from grader.commands.staging import staged_controller
from grader.commands.usage import (
    UsageError,
    check_output_dir,
    check_output_folders,
    existing_controller,
)
from grader.config.errors import ConfigError
from grader.sandbox.host import SandboxError, hidden_set_exposed
from grader.sandbox.limits import default_run_as

PROG = "salamander-grader check"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "check", help="grade a controller file: a verdict per task, reports, plots",
        description=exit_codes.plain(__doc__), epilog=exit_codes.EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("controller", metavar="CONTROLLER",
                        help="the controller file (.py, or .c: C, compiled)")
    parser.add_argument("--task", action="append", dest="tasks", metavar="ID",
                        help="grade only this task (repeatable; default: all)")
    parser.add_argument("--scenarios", metavar="DIR",
                        help="grade against this scenario folder (default: the shipped set)")
    parser.add_argument("--json", metavar="FILE", help="write the result as JSON")
    parser.add_argument("--report", metavar="DIR", help="write DIR/report.html")
    parser.add_argument("--junit", metavar="FILE", help="write a JUnit XML file, a case per task")
    parser.add_argument("--fail-under", type=float, metavar="SCORE",
                        help="exit 1 when the total is below SCORE")
    parser.add_argument("--jobs", type=int, metavar="N",
                        help="scenarios run at once (default: the number of cores)")
    parser.add_argument("--replays", action="store_true",
                        help="record a GIF of each world scenario into the report")
    parser.add_argument("--replays-beside", metavar="CONTROLLER",
                        help="with --replays: run CONTROLLER (e.g. the reference) on the "
                             "same scenarios and show its replay beside each one")
    parser.add_argument("--quiet", action="store_true", help="no progress line")
    parser.add_argument("--verbose", "-v", action="store_true",
                        help="list every finding of every task (with its cause), not only "
                             "the first")
    add_limit_options(parser)
    return parser


def _validate(args: argparse.Namespace) -> Path:
    path = existing_controller(args.controller)
    if args.scenarios is not None and not Path(args.scenarios).is_dir():
        raise UsageError(f"--scenarios: not a folder: {args.scenarios}")
    if args.jobs is not None and args.jobs < 1:
        raise UsageError(f"--jobs must be 1 or more, not {args.jobs}")
    if args.replays_beside is not None:
        if not args.replays:
            raise UsageError("--replays-beside needs --replays")
        existing_controller(args.replays_beside)
    check_output_folders(args, ("json", "junit"))
    check_output_dir(args.report, "report")
    return path


class _ProgressLine:
    """One line on stderr, rewritten in place: how many scenarios are done of how many."""

    def __init__(self, enabled: bool) -> None:
        self.enabled = enabled and sys.stderr.isatty()
        self.started = 0

    def __call__(self, event: str, scenario: str, done: int, total: int) -> None:
        if not self.enabled:
            return
        if event == "start":
            return
        sys.stderr.write(f"\r  running scenarios: {done}/{total} (last: {scenario})\033[K")
        if done == total:
            sys.stderr.write("\r\033[K")
        sys.stderr.flush()


def run(args: argparse.Namespace) -> int:
    from grader.grading import grade
    from grader.reports.console import print_console
    from grader.reports.outputs import ReportWriteError, write_outputs

    try:
        path = _validate(args)
        limits = limits_from_args(args, run_as=default_run_as())
        if args.scenarios is not None:
            exposed = hidden_set_exposed(Path(args.scenarios), limits.confine_files,
                                         limits.run_as)
            if exposed:
                raise UsageError(f"refusing to grade with {args.scenarios}: {exposed}")
    except (UsageError, ValueError) as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return exit_codes.USAGE
    replays: bool | str = False
    if args.replays:
        replays = (str(Path(args.report) / "replays") if args.report
                   else tempfile.mkdtemp(prefix="salamander-replays-"))
    try:
        with staged_controller(path) as staged:  # alone: its folder's other files stay private
            report = grade(staged, scenarios_dir=args.scenarios, task_ids=args.tasks,
                           jobs=args.jobs, progress=_ProgressLine(not args.quiet),
                           replays=replays, limits=limits,
                           replays_beside=args.replays_beside if args.replays else None)
        report.controller = str(path)
    except ConfigError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return exit_codes.USAGE
    except KeyError as exc:
        print(f"{PROG}: error: {exc.args[0] if exc.args else exc}", file=sys.stderr)
        return exit_codes.USAGE
    except SandboxError as exc:  # the machine's, or ours: never the controller's
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return exit_codes.INTERNAL
    except Exception:  # a bug of ours: say so, and where, without pretending a score
        print(f"{PROG}: internal error: the grader failed, not your controller. "
              "Please report this with the traceback below.", file=sys.stderr)
        traceback.print_exc(file=sys.stderr)
        return exit_codes.INTERNAL
    print_console(report, verbose=args.verbose)
    degraded = report.degraded_sandbox
    if degraded:
        print("sandbox: degraded on this machine; what did not hold:")
        for note in degraded:
            print(f"  - {note}")
    try:
        written = write_outputs(report, json_path=args.json, report_dir=args.report,
                                junit_path=args.junit)
    except ReportWriteError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return exit_codes.USAGE
    for out in written:
        print(f"wrote {os.path.relpath(out)}")
    if not report.gradable:
        return exit_codes.NOT_GRADED
    if args.fail_under is not None and report.score + 1e-9 < args.fail_under:
        print(f"score {report.score:g} is below --fail-under {args.fail_under:g}",
              file=sys.stderr)
        return exit_codes.NOT_GRADED
    return exit_codes.OK
