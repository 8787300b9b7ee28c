"""The files ``check`` writes for its output flags, in one call for the CLI.

``--json FILE`` -> :func:`write_json_report`, ``--report DIR`` -> ``DIR/report.html``,
``--junit FILE`` -> :func:`write_junit`. Each is written atomically; an error writing
one (a full disk, a folder that is a file) is raised as :class:`ReportWriteError`
naming the file, after the others have been tried.

The HTML writer (and with it matplotlib, for its figures) is imported only when an
HTML report is asked for: a check without ``--report`` does not pay for it.
"""

from __future__ import annotations

import os
from pathlib import Path

from grader.reports.json_report import write_json_report
from grader.reports.junit import write_junit
from grader.reports.model import GradeReport

HTML_NAME = "report.html"


class ReportWriteError(Exception):
    """One or more output files could not be written; the message names each."""


def _write_html(report: GradeReport, path: Path) -> Path:
    from grader.reports.html_report import write_html_report

    return write_html_report(report, path)


def write_outputs(
    report: GradeReport,
    *,
    json_path: str | os.PathLike[str] | None = None,
    report_dir: str | os.PathLike[str] | None = None,
    junit_path: str | os.PathLike[str] | None = None,
) -> list[Path]:
    """Write the requested outputs; returns the paths written."""
    jobs = []
    if json_path is not None:
        jobs.append((Path(json_path), write_json_report))
    if report_dir is not None:
        jobs.append((Path(report_dir) / HTML_NAME, _write_html))
    if junit_path is not None:
        jobs.append((Path(junit_path), write_junit))
    written, errors = [], []
    for path, write in jobs:
        try:
            written.append(write(report, path))
        except OSError as exc:
            errors.append(f"cannot write {path}: {exc.strerror or exc}")
    if errors:
        raise ReportWriteError("; ".join(errors))
    return written
