"""Gradescope's ``results.json`` from a :class:`GradeReport`, and the fallback for our bugs.

One Gradescope test per task (name, number "1", "2", ..., score, max_score, status,
Markdown feedback, visibility), the total as the top-level ``score`` (it overrides
the tests' sum, so rounding cannot make them disagree), ``execution_time`` in whole
seconds, a Markdown summary as ``output``, and stdout hidden from students (it may
hold the student's own prints and our logs).

:func:`write_results` validates against :data:`GRADESCOPE_RESULTS_SCHEMA` before it
writes; content that does not validate is replaced by :func:`could_not_grade_results`,
so the file on disk is always one Gradescope accepts ("The autograder failed to
execute correctly" is never what a student sees).
"""

from __future__ import annotations

import json
import math
import os
import re
from pathlib import Path
from typing import Any

import jsonschema

from grader.reports.atomic import write_text_atomic
from grader.reports.formatting import humanize
from grader.reports.gradescope_schema import GRADESCOPE_RESULTS_SCHEMA
from grader.reports.markdown import escape_md, summary_markdown, task_markdown
from grader.reports.model import GradeReport
from grader.reports.plain import to_plain
from grader.reports.plots import render_png
from grader.tasks.result import TaskResult

COULD_NOT_GRADE = (
    "**The autograder could not grade this submission** because of a problem in the "
    "autograder itself, not in your code. The 0 shown is not your grade: please tell "
    "the course staff, who can rerun it."
)


#: the most plot bytes (PNG, before base64) one results.json carries; later plots are
#: left out (the HTML report has them all)
MAX_PLOT_BYTES = 1_000_000


def gradescope_results(
    report: GradeReport,
    *,
    visibility: str = "visible",
    stdout_visibility: str = "hidden",
    task_visibility: dict[str, str] | None = None,
    plots: bool = True,
) -> dict[str, Any]:
    """The results.json content for a graded (or ungradable) submission.

    ``task_visibility``: task id -> Gradescope visibility of its test (``visibility``
    for the others). A report graded on hidden scenarios must be given here as students
    may see it (:func:`grader.reports.redaction.redact_hidden`). ``plots`` embeds each
    task's plots in its feedback.
    """
    tests: list[dict[str, Any]] = []
    budget = MAX_PLOT_BYTES if plots else 0
    for i, task in enumerate(report.tasks, 1):
        images, budget = _plots(task, budget)
        test: dict[str, Any] = {
            "name": task.title or humanize(task.id),
            "number": str(i),
            "score": _points(task.score),
            "max_score": _points(task.max_score),
            "output": task_markdown(task, images=images),
            "output_format": "md",
            "visibility": (task_visibility or {}).get(task.id, visibility),
            "extra_data": {
                "task_id": task.id,
                "status": task.status,
                "codes": [d.code for d in task.diagnostics],
            },
        }
        # Gradescope knows passed and failed only: partial credit is neither, so it is
        # left to Gradescope to show from the score and max_score, never as "failed"
        if task.status in _STATUS:
            test["status"] = _STATUS[task.status]
        tests.append(test)
    if not report.gradable and not tests:
        tests.append(
            {
                "name": "Submission can be graded",
                "number": "1",
                "score": 0.0,
                "max_score": _points(report.max_score),
                "status": "failed",
                "output": summary_markdown(report),
                "output_format": "md",
                "visibility": visibility,
            }
        )
    return {
        "score": _points(report.score if report.gradable else 0.0),
        "execution_time": _seconds(report.wall_time_s),
        "output": summary_markdown(report) + compiler_block(report),
        "output_format": "md",
        "stdout_visibility": stdout_visibility,
        "extra_data": {
            "grader_version": report.grader_version,
            "gradable": report.gradable,
            "max_score": _points(report.max_score),
            "seeds": to_plain(report.seeds),
        },
        "tests": tests,
    }


def compiler_block(report: GradeReport) -> str:
    """The compiler's whole message, as a code block (Markdown inside it is inert; the
    fence is longer than any run of backticks in the message, so it cannot be closed)."""
    output = str(report.build.get("output") or "").rstrip()
    if report.gradable or not output:
        return ""
    output = "".join(c for c in output if c in "\n\t" or c.isprintable())
    longest = max((len(run) for run in re.findall(r"`+", output)), default=0)
    fence = "`" * max(3, longest + 1)
    return f"\nThe compiler's message:\n\n{fence}text\n{output}\n{fence}\n"


_STATUS = {"passed": "passed", "failed": "failed", "error": "failed"}


def _plots(task: TaskResult, budget: int) -> tuple[list[tuple[str, bytes]], int]:
    """The task's plots as PNG while ``budget`` (bytes) lasts, and what is left of it; a
    plot that cannot be drawn is left out (the HTML report says why)."""
    out = []
    for figure in task.figures:
        if budget <= 0:
            break
        try:
            png = render_png(figure)
        except Exception:  # one bad plot must not cost the student the feedback
            continue
        if len(png) <= budget:
            out.append((figure.title, png))
        budget -= len(png)
    return out, budget


def could_not_grade_results(
    explanation: str,
    *,
    max_score: float | None = None,
    execution_time_s: float = 0.0,
) -> dict[str, Any]:
    """A valid results.json for when our own code failed: score 0 and why.

    ``explanation`` is shown to the student (keep tracebacks for stdout, which only
    instructors see).
    """
    output = f"{COULD_NOT_GRADE}\n\nWhat went wrong: {escape_md(explanation)}\n"
    test: dict[str, Any] = {
        "name": "Autograder ran",
        "number": "1",
        "score": 0.0,
        "status": "failed",
        "output": output,
        "output_format": "md",
        "visibility": "visible",
    }
    if max_score is not None and math.isfinite(max_score):
        test["max_score"] = _points(max_score)
    return {
        "score": 0.0,
        "execution_time": _seconds(execution_time_s),
        "output": output,
        "output_format": "md",
        "stdout_visibility": "hidden",
        "extra_data": {"autograder_error": True},
        "tests": [test],
    }


def validation_errors(results: dict[str, Any]) -> list[str]:
    """Why ``results`` is not a valid results.json (empty when it is)."""
    validator = jsonschema.Draft202012Validator(GRADESCOPE_RESULTS_SCHEMA)
    return [
        f"{'/'.join(str(p) for p in e.absolute_path) or '(top level)'}: {e.message}"
        for e in validator.iter_errors(results)
    ]


def results_json(results: dict[str, Any]) -> str:
    """Serialise results (plain JSON, no NaN), falling back to "could not grade"."""
    try:
        errors = validation_errors(results)
        text = json.dumps(results, indent=2, allow_nan=False) if not errors else None
    except (TypeError, ValueError) as exc:
        errors, text = [f"not serialisable: {exc}"], None
    if text is None:
        fallback = could_not_grade_results(
            "the grader produced malformed results (" + "; ".join(errors[:3]) + ")"
        )
        text = json.dumps(fallback, indent=2)
    return text + "\n"


def write_results(results: dict[str, Any], path: str | os.PathLike[str]) -> Path:
    """Write a results.json atomically, always in a form Gradescope accepts."""
    return write_text_atomic(path, results_json(results))


def _points(x: float) -> float:
    value = round(float(x), 4)
    return value if math.isfinite(value) else 0.0


def _seconds(x: float) -> int:
    value = float(x)
    return max(math.ceil(value), 0) if math.isfinite(value) else 0
