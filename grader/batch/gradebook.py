"""The gradebook: one row per submission, as ``grades.csv`` and ``grades.json``.

Columns: ``submission``, ``name``, ``student_id``, ``email`` (the student, as the LMS
whose export was graded wrote them; empty for a plain folder), ``late`` (the LMS marked
it late), ``score``, ``max_score``,
``gradable``, one per task id (its score), ``status``, ``message``. A submission that
could not be graded has empty score cells (not 0: ungradable is not a zero) and
``gradable`` false.

``status`` is one word for the TA to sort by: ``ok`` (every run went to its end), the
first controller ending otherwise (``error``, ``timeout``, ``exited_early``,
``invalid_command``, by scenario name), ``not_compiled`` (a C file that does not
compile), ``no_controller`` (no controller could be chosen
in the folder) or ``grader_error`` (our grading failed; any earlier grade is kept and
shown). ``message`` says what happened in words, with the scenario it happened in.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path
from typing import Any

from grader import __version__
from grader.batch.cache import GRADER_ERROR, NO_CONTROLLER, Record
from grader.config import GradingConfig
from grader.reports.atomic import write_text_atomic

BASE_COLUMNS = ("submission", "name", "student_id", "email", "late", "score", "max_score",
                "gradable")
TAIL_COLUMNS = ("status", "message")


def columns(task_ids: list[str]) -> list[str]:
    return [*BASE_COLUMNS, *task_ids, *TAIL_COLUMNS]


def gradebook_rows(records: list[Record], config: GradingConfig,
                   task_ids: list[str]) -> list[dict[str, Any]]:
    """One row per record, in the order given."""
    max_score = config.assignment.max_score(task_ids)
    return [_row(r, max_score, task_ids) for r in records]


def _row(record: Record, max_score: float, task_ids: list[str]) -> dict[str, Any]:
    row: dict[str, Any] = {c: None for c in columns(task_ids)}
    student = record.student or {}
    row.update(submission=record.submission, max_score=max_score, gradable=False,
               controller=record.label, tasks={}, codes=[], student=record.student,
               name=student.get("name", ""), student_id=student.get("id", ""),
               email=student.get("email", ""), late=bool(student.get("late")))
    report = record.report
    if report is None:
        row["status"] = record.state if record.state in (NO_CONTROLLER, GRADER_ERROR) \
            else GRADER_ERROR
        row["message"] = record.message
        return row
    row["gradable"] = bool(report.get("gradable"))
    row["max_score"] = float(report.get("max_score", max_score))
    tasks = {t["id"]: t for t in report.get("tasks", [])}
    # findings (errors, warnings) apart from notes (info: advisories, "% is fine", a
    # component not judged again), so that the class summary counts mistakes only
    row["tasks"] = {tid: {"score": t["score"], "max_score": t["max_score"],
                          "status": t["status"],
                          "codes": [d["code"] for d in t.get("diagnostics", [])
                                    if d.get("severity", "error") != "info"],
                          "notes": [d["code"] for d in t.get("diagnostics", [])
                                    if d.get("severity", "error") == "info"]}
                    for tid, t in tasks.items()}
    row["codes"] = sorted({c for t in row["tasks"].values() for c in t["codes"]})
    if row["gradable"]:
        row["score"] = float(report["score"])
        for tid in task_ids:
            if tid in tasks:
                row[tid] = float(tasks[tid]["score"])
    status, message = _ending(report)
    if record.state == GRADER_ERROR:  # an earlier grade, kept; say why it is not new
        status, message = GRADER_ERROR, record.message
    row["status"], row["message"] = status, message
    return row


def _ending(report: dict[str, Any]) -> tuple[str, str]:
    """The first controller ending that was not "ok", by scenario; else ok. A submission
    that could not be graded at all (it does not compile, or fails before its first step,
    the same way in every scenario) gets the reason check gives, with no scenario name."""
    if not report.get("gradable"):
        codes = {d.get("code") for t in report.get("tasks", []) for d in t.get("diagnostics", [])}
        endings = [s.get("controller_status") for s in report.get("scenarios", [])
                   if s.get("controller_status", "ok") != "ok"]
        status = "not_compiled" if "not_compiled" in codes else (endings or ["error"])[0]
        return status, report.get("reason", "")
    for s in sorted(report.get("scenarios", []), key=lambda s: str(s.get("scenario"))):
        status = s.get("controller_status", "ok")
        if status != "ok":
            return status, f"{s.get('scenario')}: {s.get('controller_message', '')}"
    degraded = sorted({n for s in report.get("scenarios", []) for n in s.get("confinement", [])})
    if degraded:  # the sandbox was weaker than asked: say so on the row
        return "ok", "every run went to its end; degraded confinement: " + "; ".join(degraded)
    return "ok", "every run went to its end"


def grades_csv(rows: list[dict[str, Any]], task_ids: list[str]) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns(task_ids), extrasaction="ignore",
                            lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: _cell(v) for k, v in row.items()})
    return buf.getvalue()


def _cell(value: Any) -> Any:
    if value is None:
        return ""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:.4g}" if abs(value) < 1e4 else f"{value:.0f}"
    if isinstance(value, str):
        # a spreadsheet must not run a formula a student wrote in a message
        return "'" + value if value[:1] in ("=", "+", "-", "@") else value
    return value


def grades_document(rows: list[dict[str, Any]], task_ids: list[str]) -> dict[str, Any]:
    return {
        "grader_version": __version__,
        "task_ids": list(task_ids),
        "submissions": [
            {**{k: row[k] for k in columns(task_ids)}, "controller": row["controller"],
             "student": row["student"],
             "tasks": row["tasks"], "codes": row["codes"],
             "report": (f"reports/{row['submission']}/report.json"
                        if row["tasks"] else None)}
            for row in rows
        ],
    }


def write_gradebook(rows: list[dict[str, Any]], out: Path, task_ids: list[str]) -> list[Path]:
    """Write ``grades.csv`` and ``grades.json`` into ``out`` (atomically)."""
    return [
        write_text_atomic(out / "grades.csv", grades_csv(rows, task_ids)),
        write_text_atomic(out / "grades.json",
                          json.dumps(grades_document(rows, task_ids), indent=1,
                                     allow_nan=False) + "\n"),
    ]
