"""Moodle's assignment: "Download all submissions" in, grading worksheet and feedback out.

Moodle writes one folder per student and submission plugin,
``Full Name_<participant id>_assignsubmission_file_/`` (files) and
``..._assignsubmission_onlinetext_/onlinetext.html`` (online text); Moodle 4.1 and later
drop the last ``_``, and with "download submissions in folders" off the files sit flat as
``Full Name_<id>_assignsubmission_file_<file>``. One student's folders are one submission:
the online text is not a missing controller. A student who pasted the controller as online
text only is graded from it.

Back to Moodle:

* ``moodle_grading_worksheet.csv``: the offline grading worksheet, as the assignment's
  "Upload grading worksheet" reads it (``Identifier`` ``Participant <id>``, ``Grade``,
  ``Last modified (grade)`` required; ``Feedback comments`` taken when that feedback
  type is on);
* ``moodle_feedback/`` and ``moodle_feedback.zip``: one folder per student,
  ``Full Name_<id>_assignfeedback_file_/report.html``, as "Upload multiple feedback files
  in a zip" reads it (the second ``_``-separated part is the participant id).
"""

from __future__ import annotations

import html
import io
import re
import zipfile
from pathlib import Path
from typing import Any

from grader.batch.discovery import Submission, builds_robot, folder_submission
from grader.lms.base import ImportContext, Student, nfc
from grader.lms.files import csv_text, entries, gather, rows_from, spreadsheet_safe
from grader.reports.atomic import write_bytes_atomic, write_text_atomic
from grader.sandbox.runtimes.c import calls_robot_init

_ENTRY = re.compile(r"^(?P<name>.+)_(?P<id>\d+)_(?P<plugin>assignsubmission_[a-z]+)_?(?P<rest>.*)$",
                    re.S)
#: the worksheet's columns, in the order Moodle's own "Download grading worksheet" has them
WORKSHEET_COLUMNS = ("Identifier", "Full name", "Email address", "Status", "Grade",
                     "Maximum Grade", "Grade can be changed", "Last modified (submission)",
                     "Last modified (grade)", "Feedback comments")
WORKSHEET = "moodle_grading_worksheet.csv"
FEEDBACK_DIR = "moodle_feedback"
FEEDBACK_ZIP = "moodle_feedback.zip"


def feedback_folder(name: str, participant: str) -> str:
    """The folder Moodle's feedback upload maps to ``participant`` (no ``_`` or ``/`` in
    the name part, which Moodle splits on)."""
    clean = re.sub(r"[_/\\\\\x00-\x1f]+", " ", name).strip() or "Participant"
    return f"{clean}_{participant}_assignfeedback_file_"


def _online_text(path: Path) -> str:
    """The text of Moodle's onlinetext.html, line breaks and indentation kept."""
    raw = path.read_text(encoding="utf-8", errors="replace")
    raw = re.sub(r"(?i)<br\s*/?>|</p\s*>|</div\s*>|</pre\s*>", "\n", raw)
    text = html.unescape(re.sub(r"<[^>]*>", "", raw)).replace("\xa0", " ")
    return text.strip("\n") + "\n"


class MoodleFormat:
    """Moodle's assignment activity."""

    name = "moodle"
    title = "Moodle"

    def recognises(self, folder: Path) -> bool:
        found = entries(folder)
        matching = [e for e in found if _ENTRY.match(e.name)]
        return bool(matching) and 2 * len(matching) >= len(found)

    def submissions(self, folder: Path, unpack_dir: Path) -> list[Submission]:
        by_id: dict[str, dict[str, Any]] = {}
        others: list[Submission] = []
        for entry in entries(folder):
            m = _ENTRY.match(entry.name)
            if m is None:
                if entry.is_dir():
                    others.append(folder_submission(entry, unpack_dir / "other" / entry.name))
                continue
            student = by_id.setdefault(m["id"], {"name": nfc(m["name"]), "folders": [],
                                                 "flat": {}, "text": []})
            if m["plugin"] == "assignsubmission_onlinetext":
                student["text"] += [entry] if entry.is_file() else \
                    [p for p in entries(entry) if p.is_file()]
            elif entry.is_dir():
                student["folders"].append(entry)
            elif m["rest"]:
                student["flat"][m["rest"]] = entry
        subs = [self._submission(pid, s, unpack_dir) for pid, s in sorted(
            by_id.items(), key=lambda kv: (kv[1]["name"].casefold(), kv[0]))]
        return subs + others

    def _submission(self, pid: str, found: dict[str, Any], unpack_dir: Path) -> Submission:
        student = Student(self.name, name=found["name"], id=pid)
        label = f"{found['name']}_{pid}"
        texts = [p.name for p in found["text"]]
        if found["folders"] or found["flat"]:
            if len(found["folders"]) == 1 and not found["flat"]:
                folder = found["folders"][0]
                sub = folder_submission(folder, unpack_dir / f"{pid}.unzipped")
                sub.name, sub.student = label, student
                if sub.controller and not sub.origin:
                    sub.origin = f"{folder.name}/{sub.controller}"
            else:
                files = dict(found["flat"])
                for folder in found["folders"]:
                    files.update({p.name: p for p in entries(folder) if p.is_file()})
                sub = gather(files, unpack_dir / pid, student, label)
            sub.skipped += [f"{t}: online text, not graded" for t in texts]
            return sub
        for text_file in found["text"]:  # the controller pasted as online text
            code = _online_text(text_file)
            suffix = ".c" if calls_robot_init(code) else ".py" if builds_robot(code) else ""
            if suffix:
                dest = unpack_dir / pid
                dest.mkdir(parents=True, exist_ok=True)
                (dest / f"salamander{suffix}").write_text(code, encoding="utf-8")
                sub = folder_submission(dest)
                sub.name, sub.student = label, student
                sub.origin = f"{text_file.parent.name}/{text_file.name} (online text)"
                return sub
        sub = Submission(label, found["text"][0].parent if found["text"] else unpack_dir)
        sub.student = student
        sub.problem = ("only online text was submitted and it holds no controller (a .py "
                       "that builds a Robot or a .c that calls wb_robot_init()): upload "
                       "the controller file")
        return sub

    def write_imports(self, rows: list[dict[str, Any]], out: Path,
                      context: ImportContext) -> list[Path]:
        mine = rows_from(rows, self.name)
        if not mine:
            return []
        table = [list(WORKSHEET_COLUMNS)]
        for row in mine:
            student = row["student"]
            graded = row["score"] is not None
            table.append([
                f"Participant {student['id']}", spreadsheet_safe(student["name"]),
                spreadsheet_safe(student.get("email", "")),
                "Graded" if graded else "Not graded",
                f"{row['score']:.2f}" if graded else "", f"{row['max_score']:.2f}", "Yes",
                "", context.graded_at, spreadsheet_safe(feedback_comment(row))])
        written = [write_text_atomic(out / WORKSHEET, csv_text(table))]
        written += self._feedback(mine, out)
        return written

    def _feedback(self, rows: list[dict[str, Any]], out: Path) -> list[Path]:
        folder = out / FEEDBACK_DIR
        archive = io.BytesIO()
        with zipfile.ZipFile(archive, "w", zipfile.ZIP_DEFLATED) as zf:
            for row in rows:
                report = out / "reports" / row["submission"] / "report.html"
                if not report.is_file():
                    continue
                rel = f"{feedback_folder(row['student']['name'], row['student']['id'])}/" \
                      "report.html"
                data = report.read_bytes()
                write_bytes_atomic(folder / rel, data)
                zf.writestr(rel, data)  # names in UTF-8, flagged as such by zipfile
        if not folder.is_dir():
            return []
        return [folder, write_bytes_atomic(out / FEEDBACK_ZIP, archive.getvalue())]


def feedback_comment(row: dict[str, Any]) -> str:
    """One line for the LMS's comment box: the total and why, the report's place."""
    if row["score"] is None:
        return f"Not graded: {row['message']}"
    parts = ", ".join(f"{tid} {task['score']:g}/{task['max_score']:g}"
                      for tid, task in row["tasks"].items())
    return f"{row['score']:g}/{row['max_score']:g} ({parts}); the full report is attached."
