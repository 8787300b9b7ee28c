"""salamander-grader: grade a Webots salamander controller in a PyBullet port of its world.

Students: salamander-grader check salamander.py --report out grades your file.
Teaching assistants: salamander-grader batch submissions/ --out graded/ grades a class.
"""

from __future__ import annotations

import argparse
import sys

from grader import __version__
from grader.commands import batch as batch_command
from grader.commands import bundle as bundle_command
from grader.commands import check as check_command
from grader.commands import exit_codes
from grader.commands import gradescope as gradescope_command
from grader.commands import merge as merge_command
from grader.commands import rubric as rubric_command
from grader.commands import run as run_command
from grader.commands import scenarios as scenarios_command

COMMANDS = {
    "check": check_command,
    "batch": batch_command,
    "merge": merge_command,
    "gradescope": gradescope_command,
    "bundle": bundle_command,
    "run": run_command,
    "rubric": rubric_command,
    "scenarios": scenarios_command,
}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="salamander-grader",
                                     description=exit_codes.plain(__doc__),
                                     epilog=exit_codes.EPILOG,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version",
                        version=f"salamander-grader {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for command in COMMANDS.values():
        command.add_parser(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return exit_codes.USAGE
    try:
        return COMMANDS[args.command].run(args)
    except BrokenPipeError:  # `salamander-grader scenarios | head`: the reader left
        sys.stderr.close()
        return 0
    except KeyboardInterrupt:  # Ctrl-C outside a batch's grading (which handles its own)
        print(f"salamander-grader {args.command}: interrupted", file=sys.stderr)
        return exit_codes.INTERRUPTED
