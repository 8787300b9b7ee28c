"""The table ``check`` prints: one row per task, the total and a verdict line.

Plain text first (it must read well piped into a file or a CI log); colour only when
the stream is a terminal and ``NO_COLOR`` is unset (https://no-color.org). Text that
may come from the student's program is stripped of control characters so that it
cannot move the cursor, clear the screen or fake a colour.
"""

from __future__ import annotations

import os
import shutil
import sys
import textwrap
from collections.abc import Callable
from typing import TextIO

from grader.reports.formatting import first_diagnostic, format_number, format_score
from grader.reports.model import GradeReport

_COLOURS = {
    "passed": "\033[32m",
    "partial": "\033[33m",
    "failed": "\033[31m",
    "error": "\033[1;31m",
    "bold": "\033[1m",
    "dim": "\033[2m",
}
_RESET = "\033[0m"
MIN_WIDTH = 60
#: the narrowest column a first finding is wrapped in; below it, lines of its own
MIN_FINDING_WIDTH = 30
DEFAULT_WIDTH = 100


def use_colour(stream: TextIO) -> bool:
    """Colour only for a terminal, and never when NO_COLOR is set or TERM is dumb."""
    if "NO_COLOR" in os.environ or os.environ.get("TERM") == "dumb":
        return False
    isatty = getattr(stream, "isatty", None)
    return bool(isatty and isatty())


def clean_text(text: object) -> str:
    """One line of printable text: control characters (ESC, CR, ...) become spaces."""
    return " ".join("".join(c if c.isprintable() else " " for c in str(text)).split())


def keep_columns(text: object) -> str:
    """One line of printable text with its spacing kept (a compiler's caret stays under
    its column): tabs expanded, control characters (ESC, CR, ...) become spaces."""
    line = str(text).expandtabs(8)
    return "".join(c if c.isprintable() else " " for c in line).rstrip()


def truncate(text: str, width: int) -> str:
    """``text`` cut to ``width`` characters, with an ellipsis when cut."""
    if width <= 0:
        return ""
    return text if len(text) <= width else text[: max(width - 1, 0)] + "…"


def render_console(report: GradeReport, *, width: int | None = None, colour: bool = False,
                   verbose: bool = False) -> str:
    """The whole console summary as a string (ends with a newline).

    Each task's first finding is shown whole, wrapped in its column (on lines of its own
    below the row when the terminal is too narrow for a column), never cut: its end is
    usually the fix. ``verbose``: every finding of every task follows the table, with its
    severity and its cause."""
    width = max(width or DEFAULT_WIDTH, MIN_WIDTH)

    def paint(text: str, style: str) -> str:
        return f"{_COLOURS[style]}{text}{_RESET}" if colour and style in _COLOURS else text

    out: list[str] = []
    out.append(truncate(f"Controller: {clean_text(report.controller)}", width))
    if not report.gradable:
        bar = "!" * min(width, 72)
        out += [
            paint(bar, "error"),
            paint("NOT GRADED: this controller could not be graded.", "error"),
            "This is not a score of 0: nothing could be measured. Fix this first:",
        ]
        out += _wrap(clean_text(report.reason), width, indent="  ")
        if report.build.get("output"):  # the compiler's own words, with file and line
            out += ["  " + keep_columns(line)
                    for line in str(report.build["output"]).splitlines()[:40]]
        out.append(paint(bar, "error"))
    for note in report.build.get("notes", [])[:20]:
        out.append(truncate(f"Compiler warning: {clean_text(note)}", width))
    for note in report.build.get("source_notes", [])[:20]:
        out.append(truncate(f"Source note: {clean_text(note)}", width))
    for note in report.build.get("source_checks_unavailable", []):
        out.append(truncate(f"Source checks: {clean_text(note)}", width))

    if report.tasks:
        id_w = max(len("Task"), *(len(clean_text(t.id)) for t in report.tasks))
        scores = [format_score(t.score, t.max_score) for t in report.tasks]
        total = format_score(report.score, report.max_score)
        sc_w = max(len("Score"), len(total), *(len(s) for s in scores))
        st_w = max(len("Status"), *(len(t.status) for t in report.tasks))
        fixed = 2 + id_w + 2 + sc_w + 2 + st_w + 2
        diag_w = width - fixed
        out.append("")
        out.append(
            paint(
                f"  {'Task':<{id_w}}  {'Score':>{sc_w}}  {'Status':<{st_w}}  "
                + ("First finding" if diag_w >= MIN_FINDING_WIDTH else ""),
                "bold",
            ).rstrip()
        )
        for task, score in zip(report.tasks, scores, strict=True):
            d = first_diagnostic(task.diagnostics)
            finding = f"{clean_text(d.code)}: {clean_text(d.message)}" if d else ""
            if d and not report.gradable and d.message == report.reason:
                finding = f"{clean_text(d.code)}: see above"  # said once, at the top
            status = paint(f"{task.status:<{st_w}}", task.status)
            row = f"  {clean_text(task.id):<{id_w}}  {score:>{sc_w}}  {status}  "
            if diag_w >= MIN_FINDING_WIDTH:
                lines = textwrap.wrap(finding, width=diag_w) or [""]
                out.append((row + lines[0]).rstrip())
                out += [" " * fixed + line for line in lines[1:]]
            else:  # too narrow for a column: the finding below the row, whole
                out.append(row.rstrip())
                out += _wrap(finding, width, indent="    ") if finding else []
        out.append("  " + "-" * (min(width, fixed + 20) - 2))
        out.append(paint(f"  {'Total':<{id_w}}  {total:>{sc_w}}", "bold"))

    if verbose and report.tasks:
        out += _all_findings(report, width)
    out.append("")
    out += _verdict(report, paint, width)
    return "\n".join(out) + "\n"


def _all_findings(report: GradeReport, width: int) -> list[str]:
    """Every finding of every task, in the task's order (root cause first)."""
    out = ["", "Findings (every one, root cause first; only errors cost points):"]
    for task in report.tasks:
        out.append(f"  {clean_text(task.id)} ({task.status}):")
        if not task.diagnostics:
            out.append("    none")
        for d in task.diagnostics:
            out += _wrap(f"[{d.severity}] {clean_text(d.code)}: {clean_text(d.message)}",
                         width, indent="    ")
            cause = d.cause
            if cause is not None:
                out += _wrap(f"cause ({clean_text(cause.kind)}): {clean_text(cause.summary)}",
                             width, indent="      ")
    return out


def print_console(report: GradeReport, stream: TextIO | None = None,
                  verbose: bool = False) -> None:
    """Print :func:`render_console` to ``stream`` (stdout), sized to the terminal."""
    stream = stream or sys.stdout
    width = shutil.get_terminal_size((DEFAULT_WIDTH, 24)).columns
    stream.write(render_console(report, width=width, colour=use_colour(stream),
                                verbose=verbose))
    stream.flush()


def _verdict(report: GradeReport, paint: Callable[[str, str], str], width: int) -> list[str]:
    if not report.gradable:
        return [paint("Verdict: NOT GRADED (see the reason above)", "error")]
    statuses = ("passed", "partial", "failed", "error")
    counts = {s: sum(t.status == s for t in report.tasks) for s in statuses}
    detail = ", ".join(f"{n} {s}" for s, n in counts.items() if n)
    pct = format_number(round(100 * report.fraction, 1))
    style = "passed" if report.fraction >= 1 else "failed" if report.fraction < 0.5 else "partial"
    text = f"Verdict: {format_score(report.score, report.max_score)} points ({pct}%)"
    text += f" - {detail}" if detail else ""
    return [paint(line, style) for line in _wrap(text, width, indent="")]


def _wrap(text: str, width: int, indent: str) -> list[str]:
    lines = textwrap.wrap(text, width=width, initial_indent=indent, subsequent_indent=indent)
    return lines or [indent]
