"""A private copy of the controller file that `check` and `run` grade, as `batch` does.

A TA who runs ``check submissions/alice.py`` must not let alice's file read the rest of
``submissions/``: the controller runs from a copy of that one file in a folder of its
own (exactly what a batch does for a ``.py`` file in a class folder), readable by the
unprivileged user it runs as when the grader is root. A controller that ships helper
modules is graded as a folder by ``batch`` (each student's folder is staged whole).
"""

from __future__ import annotations

import contextlib
import os
import shutil
from collections.abc import Iterator
from pathlib import Path

from grader.batch.discovery import Submission
from grader.sandbox.scratch import make_scratch


@contextlib.contextmanager
def staged_controller(path: Path) -> Iterator[Path]:
    """The path of a private copy of ``path``, removed on exit."""
    folder = make_scratch("stage")
    try:
        os.chmod(folder, 0o755)
        yield Submission(path.stem, path, files=[""]).stage(folder / "submission")
    finally:
        shutil.rmtree(folder, ignore_errors=True)
