"""The ``salamander-grader`` command line (placeholder; subcommands are added per issue)."""

from __future__ import annotations

import argparse
import sys

from grader.commands import run as run_command
from grader.commands import scenarios as scenarios_command

COMMANDS = {"run": run_command, "scenarios": scenarios_command}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="salamander-grader", description=__doc__)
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
    return COMMANDS[args.command].run(args)
