"""Usage errors of the commands: one clear line on stderr and exit status 2."""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path


class UsageError(Exception):
    """Bad command-line input: reported in one line, exit status 2."""


def existing_controller(name: str) -> Path:
    """The controller file named on the command line; UsageError when there is none."""
    path = Path(name)
    if path.is_dir():
        raise UsageError(f"{name} is a folder, not a controller file: name the .py or .c "
                         f"file in it (a folder of submissions is graded by "
                         f"salamander-grader batch)")
    if not path.is_file():
        raise UsageError(f"controller file not found: {name}")
    try:
        with open(path, "rb"):
            pass
    except OSError as exc:
        raise UsageError(f"cannot read the controller file {name}: "
                         f"{exc.strerror or exc}") from None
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
        _writable(Path(target), option)


def check_output_dir(target: str | None, option: str, *, create: bool = True) -> None:
    """UsageError, before any grading, when the output folder ``target`` is a file or
    cannot be made or written to: it is made now (or, without ``create``, its nearest
    existing folder is tried) and a file is written and removed in it (permission bits
    alone would not tell, for root, a read-only mount or /proc)."""
    if not target:
        return
    path = Path(target)
    if path.exists() and not path.is_dir():
        raise UsageError(f"--{option}: {target} is a file, not a folder")
    try:
        if create or path.exists():
            path.mkdir(parents=True, exist_ok=True)
            _probe(path)
        else:
            nearest = next(p for p in path.absolute().parents if p.exists())
            if not nearest.is_dir():
                raise NotADirectoryError(20, "Not a directory")
            _probe(nearest)
    except OSError as exc:
        raise UsageError(f"--{option}: cannot write in {target}: "
                         f"{exc.strerror or exc}") from None


def _writable(target: Path, option: str) -> None:
    try:
        if target.exists():
            with open(target, "ab"):
                pass
        else:
            _probe(target.resolve().parent)
    except OSError as exc:
        raise UsageError(f"--{option}: cannot write {target}: {exc.strerror or exc}") from None


def _probe(folder: Path) -> None:
    """Write and remove a file in ``folder`` (OSError when that cannot be done)."""
    with tempfile.TemporaryFile(dir=folder, prefix=".salamander-probe-"):
        pass
