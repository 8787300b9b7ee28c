"""Canvas: "Download Submissions" in, a gradebook import out.

Canvas names each file ``<login>_<user id>_<submission id>_<file name>`` in one flat
folder, ``<login>_LATE_<user id>_...`` when it came after the due date, and renames a file
uploaded again under the same name ``<stem>-1``, ``<stem>-2``... One student's files are
one submission, each file under its own name again (``salamander.py``, the helper it
imports); of the versions of one file only the latest (the highest ``-N``) is graded, the
others are listed as skipped. Lateness is kept (the ``late`` of the student).

Back to Canvas: ``canvas_gradebook_import.csv``, as the Gradebook's "Import" reads it:
``Student``, ``ID`` (Canvas's user id: what the import matches on), ``SIS User ID``,
``SIS Login ID``, ``Section``, then one column named after the assignment, with a
``Points Possible`` row first. An ungradable submission's cell is empty: Canvas leaves
that grade alone.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

from grader.batch.discovery import Submission
from grader.lms.base import ImportContext, Student, nfc
from grader.lms.files import csv_text, entries, gather, rows_from, spreadsheet_safe
from grader.reports.atomic import write_text_atomic

_FILE = re.compile(r"^(?P<login>[^_]+)(?P<late>_LATE)?_(?P<uid>\d+)_(?P<sid>\d+)_(?P<file>.+)$",
                   re.S)
_AGAIN = re.compile(r"^(?P<stem>.+)-(?P<n>\d+)$")
#: the import's fixed columns, before the assignment's, as Canvas's export has them
IMPORT_COLUMNS = ("Student", "ID", "SIS User ID", "SIS Login ID", "Section")
IMPORT_FILE = "canvas_gradebook_import.csv"


def original_name(file: str) -> tuple[str, int]:
    """(the name the student gave the file, which upload of it): ``a-2.py`` -> (a.py, 2)."""
    path = Path(file)
    m = _AGAIN.match(path.stem)
    if m is None:
        return file, 0
    return m["stem"] + path.suffix, int(m["n"])


class CanvasFormat:
    """Canvas's assignments."""

    name = "canvas"
    title = "Canvas"

    def recognises(self, folder: Path) -> bool:
        found = entries(folder)
        matching = [e for e in found if e.is_file() and _FILE.match(e.name)]
        return bool(matching) and 2 * len(matching) >= len(found)

    def submissions(self, folder: Path, unpack_dir: Path) -> list[Submission]:
        by_user: dict[str, list[tuple[re.Match[str], Path]]] = {}
        for entry in entries(folder):
            m = _FILE.match(entry.name) if entry.is_file() else None
            if m is not None:
                by_user.setdefault(m["uid"], []).append((m, entry))
        subs = []
        for uid, files in sorted(by_user.items(), key=lambda kv: (kv[1][0][0]["login"], kv[0])):
            first = files[0][0]
            student = Student(self.name, name=nfc(first["login"]), id=uid,
                              login=nfc(first["login"]),
                              submission_id=max(m["sid"] for m, _ in files),
                              late=any(m["late"] for m, _ in files))
            latest: dict[str, tuple[tuple[int, int], Path]] = {}
            skipped = []
            for m, path in files:
                name, again = original_name(nfc(m["file"]))
                rank = (again, int(m["sid"]))
                if name in latest:
                    older = min(latest[name], (rank, path))
                    skipped.append(f"{older[1].name}: an earlier upload of {name}")
                    latest[name] = max(latest[name], (rank, path))
                else:
                    latest[name] = (rank, path)
            sub = gather({n: p for n, (_, p) in latest.items()}, unpack_dir / uid, student,
                         f"{first['login']}_{uid}")
            sub.skipped += sorted(skipped)
            subs.append(sub)
        return subs

    def write_imports(self, rows: list[dict[str, Any]], out: Path,
                      context: ImportContext) -> list[Path]:
        mine = rows_from(rows, self.name)
        if not mine:
            return []
        table = [[*IMPORT_COLUMNS, context.assignment],
                 ["Points Possible", "", "", "", "", f"{mine[0]['max_score']:g}"]]
        for row in mine:
            student, score = row["student"], row["score"]
            table.append([spreadsheet_safe(student["name"]), student["id"], "", "", "",
                          "" if score is None else f"{score:.2f}"])
        return [write_text_atomic(out / IMPORT_FILE, csv_text(table))]
