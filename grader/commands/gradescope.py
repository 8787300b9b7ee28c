"""``salamander-grader gradescope build --out autograder.zip [--scenarios DIR]``.

Writes the zip to upload as a Gradescope programming assignment's autograder: setup.sh,
run_autograder, the grader's wheel, pinned requirements and the scenario set (the
public one, or DIR: an instructor's hidden set). Never the reference solution.
See docs/teaching-assistants.md for the steps on Gradescope.

Exit status: 0 when written, 2 on a usage error, 1 if the build failed.
"""

from __future__ import annotations

import argparse
import sys

from grader.commands import exit_codes

PROG = "salamander-grader gradescope"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "gradescope", help="build the Gradescope autograder zip",
        description=exit_codes.plain(__doc__),
        formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="gradescope_command", metavar="ACTION")
    build = sub.add_parser("build", help="write the autograder zip")
    build.add_argument("--out", required=True, metavar="FILE.zip", help="the zip to write")
    build.add_argument("--scenarios", metavar="DIR",
                       help="scenario set to grade against (default: the public one)")
    return parser


def run(args: argparse.Namespace) -> int:
    from grader.config import ConfigError
    from grader.distribution.gradescope_zip import build_autograder_zip
    from grader.distribution.wheel import DistributionError

    if args.gradescope_command != "build":
        print(f"{PROG}: error: say what to do: `{PROG} build --out autograder.zip`",
              file=sys.stderr)
        return 2
    try:
        path = build_autograder_zip(args.out, args.scenarios)
    except ConfigError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 2
    except (DistributionError, OSError) as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return 1
    print(f"wrote {path}: upload it as the autograder of a Gradescope programming "
          f"assignment")
    return 0
