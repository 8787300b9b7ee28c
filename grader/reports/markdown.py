"""A task's feedback as Markdown (Gradescope's ``output_format: "md"``, usable elsewhere).

Diagnostics messages can carry text from the student's program (exception messages,
device names), so everything that is not ours is escaped: HTML-significant characters
become entities and Markdown punctuation is backslash-escaped, so that nothing a
student prints can become a link, an image, a heading or markup in the rendered page.
"""

from __future__ import annotations

import base64
import re

from grader.reports.formatting import (
    format_score,
    humanize,
    measured_and_expected,
    parts_rows,
    readable_metrics,
)
from grader.reports.model import GradeReport
from grader.tasks.result import TaskResult

#: characters that are markup anywhere in a line
_MD_INLINE = re.compile(r"([\\`*_\[\]|~])")
#: markup only at the start of a line: headings, list items, numbered lists
_MD_LINE_START = re.compile(r"^(\s*)([#+-])", re.MULTILINE)
_MD_NUMBERED = re.compile(r"^(\s*\d+)([.)])", re.MULTILINE)
_SEVERITY_LABEL = {"error": "Problem", "warning": "Warning", "info": "Note"}
_STATUS_LABEL = {
    "passed": "passed",
    "partial": "partial credit",
    "failed": "failed",
    "error": "could not be checked",
}


def escape_md(text: object) -> str:
    """``text`` safe to embed in Markdown: no markup, no HTML, no links; newlines kept."""
    s = str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    s = "".join(ch for ch in s if ch in "\n\t" or ch.isprintable())
    s = _MD_INLINE.sub(r"\\\1", s)
    s = _MD_LINE_START.sub(r"\1\\\2", s)
    s = _MD_NUMBERED.sub(r"\1\\\2", s)
    # "\://" keeps URLs from becoming autolinks (CommonMark drops the backslash)
    return s.replace("://", "\\://").replace("\n", "  \n")


def task_markdown(task: TaskResult, *, include_metrics: bool = True,
                  images: list[tuple[str, bytes]] | None = None) -> str:
    """Feedback for one task: score and verdict, what it checks, findings (each with its
    measured and expected values side by side), its parts, numbers and ``images``
    ((title, PNG bytes), embedded as data URIs)."""
    lines = [
        f"**{escape_md(format_score(task.score, task.max_score))} points: "
        f"{_STATUS_LABEL.get(task.status, escape_md(task.status))}**",
        "",
    ]
    if task.description:
        lines += [escape_md(task.description), ""]
    if task.diagnostics:
        for d in task.diagnostics:
            label = _SEVERITY_LABEL.get(d.severity, "Finding")
            # a hard line break ("  " at the end) keeps the numbers under their finding
            rows = measured_and_expected(d.measured, d.expected)
            lines.append(f"- **{label}: {escape_md(humanize(_code(d.code)))}.** "
                         f"{escape_md(d.message)}")
            for quantity, measured, expected in rows:
                sides = [f"measured {measured}" if measured else "",
                         f"expected {expected}" if expected else ""]
                lines.append("    - " + escape_md(f"{quantity}: "
                                                 f"{', '.join(x for x in sides if x)}"))
        lines.append("")
    elif task.status == "passed":
        lines += ["Everything this task checks is right.", ""]
    if include_metrics:
        parts = parts_rows(task.score, task.max_score, task.metrics)
        if parts:
            lines += ["Parts:", ""]
            lines += ["- " + escape_md(f"{name}: {earned} of {of} points, {verdict}")
                      for name, earned, of, verdict in parts]
            lines.append("")
        numbers = readable_metrics(task.metrics)
        if numbers:
            lines += ["Measured values:", ""]
            for quantity, values in numbers:
                if len(values) == 1:
                    lines.append("- " + escape_md(f"{quantity}: {values[0]}"))
                else:
                    lines.append("- " + escape_md(f"{quantity}:"))
                    lines += ["    - " + escape_md(v) for v in values]
            lines.append("")
    for title, png in images or []:
        data = base64.b64encode(png).decode("ascii")
        lines += [f"![{escape_md(title)}](data:image/png;base64,{data})", ""]
    return "\n".join(lines).rstrip() + "\n"


def summary_markdown(report: GradeReport) -> str:
    """The top-level summary: total, and the reason when the submission is ungradable."""
    if not report.gradable:
        return (
            "**This controller could not be graded** (this is not a score of 0 for "
            "your work: nothing could be measured).\n\n"
            f"Reason: {escape_md(report.reason)}\n"
        )
    counts = {s: sum(t.status == s for t in report.tasks) for s in _STATUS_LABEL}
    parts = [f"{n} {_STATUS_LABEL[s]}" for s, n in counts.items() if n]
    return (
        f"**Total: {escape_md(format_score(report.score, report.max_score))} points** "
        f"({escape_md(', '.join(parts))})\n"
    )


def _code(code: str) -> str:
    """Diagnostic codes are ours (snake_case); drop anything that could close the span."""
    return re.sub(r"[^A-Za-z0-9_.:-]", "", code)
