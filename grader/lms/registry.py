"""Every LMS format, registered in one place (tests/lms/test_lms_contract.py runs each).

An export is read by the first format that recognises its folder; a folder none
recognises is a plain class folder (grader.batch.discovery). Gradescope comes first: its
metadata file is certain, the others go by file names.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

from grader.lms.base import ImportContext, LmsFormat
from grader.lms.canvas import CanvasFormat
from grader.lms.gradescope import GradescopeFormat
from grader.lms.moodle import MoodleFormat

LMS_FORMATS: dict[str, LmsFormat] = {f.name: f for f in (GradescopeFormat(), MoodleFormat(),
                                                         CanvasFormat())}


def format_of(folder: Path) -> LmsFormat | None:
    """The format whose export ``folder`` is, or None."""
    for lms in LMS_FORMATS.values():
        if lms.recognises(folder):
            return lms
    return None


def write_imports(rows: list[dict[str, Any]], out: Path, assignment: str) -> list[Path]:
    """Every LMS import the rows call for, beside grades.csv."""
    context = ImportContext(assignment=assignment,
                            graded_at=time.strftime("%Y-%m-%dT%H:%M:%S+00:00", time.gmtime()))
    written: list[Path] = []
    for lms in LMS_FORMATS.values():
        written += lms.write_imports(rows, out, context)
    return written
