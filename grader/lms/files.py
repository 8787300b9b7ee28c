"""The file-level steps the LMS formats share: a student's files copied under their
original names into a folder of their own, and the rows an import is written for."""

from __future__ import annotations

import csv
import io
import shutil
from pathlib import Path
from typing import Any

from grader.batch.discovery import MAX_SUBMISSION_MB, Submission, folder_submission, visible_entries
from grader.lms.base import Student


def gather(files: dict[str, Path], dest: Path, student: Student, name: str) -> Submission:
    """The submission of ``files`` (name in the submission -> file in the export), copied
    into ``dest`` and chosen from as a student's folder is."""
    unsafe = sorted(n for n in files if n in ("", ".", "..") or n.startswith(".")
                    or "/" in n or "\\" in n or "\x00" in n)
    files = {n: p for n, p in files.items() if n not in unsafe}
    size_mb = sum(p.stat().st_size for p in files.values()) / 1e6
    if size_mb > MAX_SUBMISSION_MB:
        sub = Submission(name, dest, files=[])
        sub.problem = f"the files hold {size_mb:.0f} MB, more than {MAX_SUBMISSION_MB:g} MB"
    else:
        dest.mkdir(parents=True, exist_ok=True)
        for rel, src in files.items():
            shutil.copyfile(src, dest / rel)
        sub = folder_submission(dest, dest.parent / f".{dest.name}.unzipped")
    sub.name = name
    sub.student = student
    sub.skipped += [f"{files_name!r}: a hidden or unsafe file name, not copied"
                    for files_name in unsafe]
    if sub.controller and not sub.origin and sub.controller in files:
        sub.origin = files[sub.controller].name
    return sub


def csv_text(table: list[list[str]]) -> str:
    """``table`` as CSV (RFC 4180 quoting, ``\n`` line ends, UTF-8 when written), as the
    LMS importers read it."""
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(table)
    return buf.getvalue()


def spreadsheet_safe(text: str) -> str:
    """``text`` that a spreadsheet opening the import will not run as a formula."""
    return "'" + text if text[:1] in ("=", "+", "-", "@") else text


def rows_from(rows: list[dict[str, Any]], lms: str) -> list[dict[str, Any]]:
    """The gradebook rows whose student came from ``lms``."""
    return [r for r in rows if (r.get("student") or {}).get("lms") == lms]


def entries(folder: Path) -> list[Path]:
    """The visible entries of an export folder, by name."""
    return visible_entries(folder)
