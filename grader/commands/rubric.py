"""``salamander-grader rubric [--scenarios DIR] [--markdown]``: what is graded, for how much.

Prints every task's points, parts (with their weights and the points each earns), its
tolerances and options, each with its value in the assignment and what it means. The
assignment is the one a scenario set brings (``--scenarios DIR`` with an
``assignment.yaml``), else the shipped one: the same that ``check`` grades with.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from grader.commands import exit_codes

PROG = "salamander-grader rubric"


def add_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    parser = subparsers.add_parser(
        "rubric", help="print every task's points, parts, tolerances and options",
        description=exit_codes.plain(__doc__), epilog=exit_codes.EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scenarios", metavar="DIR",
                        help="a scenario set whose assignment.yaml to print")
    parser.add_argument("--markdown", action="store_true",
                        help="a Markdown table of keys instead of text")
    return parser


def run(args: argparse.Namespace) -> int:
    from grader.config import ConfigError
    from grader.config.loader import ASSIGNMENT_FILE, default_scenarios_dir, load_assignment
    from grader.config.rubric import rubric_markdown, rubric_text

    folder = Path(args.scenarios) if args.scenarios else default_scenarios_dir()
    own = folder / ASSIGNMENT_FILE
    try:
        if not folder.is_dir():
            raise ConfigError(folder, "no such scenario folder")
        assignment = load_assignment(own if own.is_file()
                                     else default_scenarios_dir() / ASSIGNMENT_FILE)
    except ConfigError as exc:
        print(f"{PROG}: error: {exc}", file=sys.stderr)
        return exit_codes.USAGE
    sys.stdout.write(rubric_markdown(assignment) if args.markdown else rubric_text(assignment))
    return exit_codes.OK
