"""The ``check --json`` file: :meth:`GradeReport.to_dict`, serialised deterministically.

Built in memory and written once (atomically), so student prints can never end up in
it and an interrupted run never leaves half a file. Key order: the contract's order
for the report, task and diagnostic records; sorted keys inside free-form mappings
(metrics, measured/expected, assignment, scenario summaries, seeds), so that the same
grading gives byte-identical files.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from grader.reports.atomic import write_text_atomic
from grader.reports.model import GradeReport
from grader.reports.plain import to_plain

#: Records whose key order is part of the contract and kept as built.
_ORDERED_RECORDS = ("report", "task", "diagnostic")


def _canonical(value: Any, record: str | None = None) -> Any:
    """Sort the keys of free-form mappings; keep the contract records' order."""
    if isinstance(value, dict):
        keys = list(value) if record in _ORDERED_RECORDS else sorted(value)
        return {k: _canonical(value[k], _child_record(record, k)) for k in keys}
    if isinstance(value, list):
        return [_canonical(v, record) for v in value]
    return value


def _child_record(record: str | None, key: str) -> str | None:
    if record == "report" and key == "tasks":
        return "task"
    if record == "task" and key == "diagnostics":
        return "diagnostic"
    return None


def report_json(report: GradeReport | dict[str, Any]) -> str:
    """The JSON text for ``report`` (a GradeReport or its dict form). No NaN/inf."""
    data = report.to_dict() if isinstance(report, GradeReport) else to_plain(report)
    return json.dumps(_canonical(data, "report"), indent=2, allow_nan=False) + "\n"


def write_json_report(report: GradeReport, path: str | os.PathLike[str]) -> Path:
    """Write ``report`` as JSON to ``path`` atomically; return the path."""
    return write_text_atomic(path, report_json(report))
