"""salamander-grader: grade a Webots salamander controller in a PyBullet port of its world.

Students: `salamander-grader check salamander.py --report out` grades your file.
"""

from __future__ import annotations

import argparse
import sys

from grader.commands import batch as batch_command
from grader.commands import bundle as bundle_command
from grader.commands import check as check_command
from grader.commands import gradescope as gradescope_command
from grader.commands import rubric as rubric_command
from grader.commands import run as run_command
from grader.commands import scenarios as scenarios_command

COMMANDS = {
    "check": check_command,
    "batch": batch_command,
    "gradescope": gradescope_command,
    "bundle": bundle_command,
    "run": run_command,
    "rubric": rubric_command,
    "scenarios": scenarios_command,
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="salamander-grader", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for command in COMMANDS.values():
        command.add_parser(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return 2
    try:
        return COMMANDS[args.command].run(args)
    except BrokenPipeError:  # `salamander-grader scenarios | head`: the reader left
        sys.stderr.close()
        return 0
