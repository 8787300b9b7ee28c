"""Usage errors of the commands: one clear line on stderr and exit status 2."""

from __future__ import annotations

import argparse
from pathlib import Path


class UsageError(Exception):
    """Bad command-line input: reported in one line, exit status 2."""


def existing_controller(name: str) -> Path:
    """The controller file named on the command line; UsageError when there is none."""
    path = Path(name)
    if not path.is_file():
        raise UsageError(f"controller file not found: {name}")
    return path


def check_output_folders(args: argparse.Namespace, options: tuple[str, ...]) -> None:
    """UsageError when an output file option names a folder, or a file in a folder that
    does not exist: said before the run, not found after it."""
    for option in options:
        target = getattr(args, option)
        if not target:
            continue
        if not Path(target).resolve().parent.is_dir():
            raise UsageError(f"--{option}: folder does not exist: {Path(target).parent}")
        if Path(target).is_dir():
            raise UsageError(f"--{option}: {target} is a folder, not a file")
