"""What a grade depends on, and the stored record of each submission (resume, --force).

A grade depends on the submission's files, the scenario set, the tasks asked for, the
limits, and the grader itself. :func:`grade_key` hashes all of them with sha256 (the
grader by its version *and* the contents of its source files, so that a fix to the
grader regrades everyone). A record whose key matches is reused by a rerun unless
``--force``; any other is graded again.

Records live in ``OUT/.records/<submission>.json``, written atomically by the batch's
own process. :func:`save_record` refuses to replace a record holding a grade with one
that holds none (a failed grading run never overwrites an existing grade).
"""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import asdict, dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

import grader
from grader.batch.discovery import Submission
from grader.reports.atomic import write_text_atomic

RECORDS_DIR = ".records"

#: record states: a grade exists / our grading failed / no controller could be chosen
GRADED, GRADER_ERROR, NO_CONTROLLER = "graded", "grader_error", "no_controller"


@dataclass
class Record:
    """What the batch knows of one submission, kept between runs."""

    submission: str
    key: str
    state: str
    #: the GradeReport in its JSON form (``check --json``), when graded
    report: dict[str, Any] | None = None
    #: why it was not graded (grader error, no controller); "" when graded
    message: str = ""
    #: the controller, as the TA knows it (``folder/file.py`` or ``file.py``)
    label: str = ""
    #: who it belongs to when it came from an LMS's export (grader.lms.base.Student)
    student: dict[str, Any] | None = None
    #: when this record was made (ISO 8601, UTC)
    recorded_at: str = field(default_factory=lambda: time.strftime("%Y-%m-%dT%H:%M:%SZ",
                                                                      time.gmtime()))

    @property
    def has_grade(self) -> bool:
        return self.state == GRADED and self.report is not None


def _hash_files(h: Any, root: Path, rels: list[str]) -> None:
    for rel in sorted(rels):
        path = root / rel if rel else root
        h.update(rel.encode() + b"\0")
        h.update(hashlib.sha256(path.read_bytes()).digest())


def submission_digest(sub: Submission) -> str:
    """sha256 of the submission's file names and contents."""
    h = hashlib.sha256()
    _hash_files(h, sub.source, sub.files if sub.controller else [""])
    h.update(sub.controller.encode())
    return h.hexdigest()


def folder_digest(folder: Path) -> str:
    """sha256 of every file beneath ``folder`` (names and contents)."""
    h = hashlib.sha256()
    folder = folder.resolve()
    rels = [str(p.relative_to(folder)) for p in folder.rglob("*")
            if p.is_file() and "__pycache__" not in p.parts]
    _hash_files(h, folder, rels)
    return h.hexdigest()


@cache
def grader_digest() -> str:
    """The grader's version and a sha256 of its own source files."""
    package = Path(grader.__file__).resolve().parent
    h = hashlib.sha256(grader.__version__.encode())
    rels = [str(p.relative_to(package)) for p in package.rglob("*.py")]
    _hash_files(h, package, rels)
    return h.hexdigest()


def grade_key(sub: Submission, scenarios: Path, task_ids: list[str],
              limits: dict[str, Any]) -> str:
    """The sha256 that a reusable grade of ``sub`` must have been made under."""
    parts = {
        "submission": submission_digest(sub),
        "scenarios": folder_digest(scenarios),
        "tasks": sorted(task_ids),
        "limits": limits,
        "grader": grader_digest(),
    }
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()


def record_path(out: Path, name: str) -> Path:
    return out / RECORDS_DIR / f"{name}.json"


def load_record(out: Path, name: str) -> Record | None:
    """The stored record of ``name``; None when there is none or it is unreadable."""
    try:
        data = json.loads(record_path(out, name).read_text(encoding="utf-8"))
        return Record(**{k: v for k, v in data.items() if k in Record.__dataclass_fields__})
    except (OSError, ValueError, TypeError):
        return None


def save_record(out: Path, record: Record) -> bool:
    """Store ``record`` unless it would replace a grade with none; True if stored."""
    old = load_record(out, record.submission)
    if old is not None and old.has_grade and not record.has_grade \
            and record.state == GRADER_ERROR:
        return False
    write_text_atomic(record_path(out, record.submission),
                      json.dumps(asdict(record), indent=1, allow_nan=False) + "\n")
    return True


def stale_records(out: Path, names: set[str]) -> list[Path]:
    """Records of submissions that are no longer in the class (left alone, listed)."""
    folder = out / RECORDS_DIR
    if not folder.is_dir():
        return []
    return sorted(p for p in folder.glob("*.json") if p.stem not in names)


