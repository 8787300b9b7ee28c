"""``salamander-grader bundle --out student.zip``: the students' distribution.

The controller template, the grader as a wheel with pinned requirements, the public
scenarios with the course's rubric (``--assignment``: its points, tolerances and
options, so that a student's local check scores out of what Gradescope scores) and a
README for students. Never the reference solution, never a hidden scenario (there is
no option to add one: ``--assignment`` takes the rubric alone).

Exit status: 0 when written, 2 on a bad assignment, 1 if the build failed.
"""

from __future__ import annotations

import argparse
import sys

from grader.commands import exit_codes

PROG = "salamander-grader bundle"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "bundle", help="build the zip given to students (template, grader, public scenarios)",
        description=exit_codes.plain(__doc__),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--out", required=True, metavar="FILE.zip", help="the zip to write")
    parser.add_argument("--assignment", metavar="FILE|DIR",
                        help="the course's assignment.yaml (or the folder of the set that "
                             "holds it, e.g. the hidden one): its rubric, never its scenarios")
    return parser


def run(args: argparse.Namespace) -> int:
    from grader.config import ConfigError
    from grader.distribution.student_bundle import build_student_bundle
    from grader.distribution.wheel import DistributionError

    try:
        path = build_student_bundle(args.out, assignment=args.assignment)
    except ConfigError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except (DistributionError, OSError) as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 1
    print(f"wrote {path}")
    return 0
