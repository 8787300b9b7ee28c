"""The per-submission HTML report: one self-contained file that opens offline.

Layout: a summary at the top (total, per-task verdicts linking to their sections),
one section per task (verdict, what it checks, findings with measured vs expected,
metrics, plots), the scenarios' run summaries, and the replays when given.

Self-contained means no external reference at all: CSS inline, plots and GIFs as
``data:`` URIs, no scripts. Everything that is not a literal of this module is passed
through :func:`html.escape` (controller messages, file names, diagnostics can hold
anything a student printed), so a student's text can never become markup.
"""

from __future__ import annotations

import base64
import html
import os
import re
from pathlib import Path
from typing import Any

from grader.reports.atomic import write_text_atomic
from grader.reports.formatting import (
    describe_record,
    first_diagnostic,
    format_score,
    format_value,
    humanize,
    measured_and_expected,
    parts_rows,
    readable_metrics,
)
from grader.reports.model import GradeReport
from grader.reports.plots import render_png
from grader.tasks.result import Diagnostic, Figure, TaskResult

#: Run-summary columns in display order, with their headings; other keys follow.
SCENARIO_COLUMNS: dict[str, str] = {
    "scenario": "scenario",
    "sim_time_s": "sim time (s)",
    "wall_time_s": "wall time (s)",
    "realtime_factor": "× real time",
    "body_length_m": "body length (m)",
    "forward_speed_bl_s": "speed (BL/s)",
    "distance_m": "distance (m)",
    "yaw_rate_deg_s": "yaw rate (°/s)",
    "final_position": "final position (m)",
    "mode_time_s": "time per mode (s)",
    "wall_contacts": "wall contacts",
    "controller_status": "controller",
    "controller_message": "controller message",
}
MAX_MESSAGE_CHARS = 2000
STATUS_TEXT = {
    "passed": "passed",
    "partial": "partial credit",
    "failed": "failed",
    "error": "could not be checked",
}

_SEVERITY = {"error": "problem", "warning": "warning", "info": "note"}

_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;margin:0 auto;
max-width:1000px;padding:1rem 1.5rem;color:#222;line-height:1.45}
h1{margin-bottom:.2rem}h2{border-bottom:2px solid #ddd;padding-bottom:.2rem;margin-top:2.2rem}
code{background:#f3f3f3;padding:0 .25em;border-radius:3px}
table{border-collapse:collapse;margin:.5rem 0;max-width:100%}
td,th{border:1px solid #ddd;padding:.25rem .5rem;text-align:left;vertical-align:top}
td{overflow-wrap:break-word}th{background:#f6f6f6;color:#222;white-space:nowrap}
td.num{text-align:right}
.wide{overflow-x:auto;max-width:100%}.wide table{font-size:.9em}
.msg{white-space:pre-wrap;max-width:18rem;font-family:monospace;font-size:.85em}
table.runs{font-size:.8em}table.runs th{white-space:normal}
.badge{display:inline-block;padding:.05rem .5rem;border-radius:.8rem;font-size:.85em;
vertical-align:middle;white-space:nowrap}
.badge.passed{background:#1a7340;color:#fff}.badge.partial{background:#8a5a00;color:#fff}
.badge.failed{background:#c0392b;color:#fff}.badge.error{background:#7b241c;color:#fff}
.total{font-size:1.6rem;font-weight:bold;margin:.5rem 0}
.ungradable{border:3px solid #c0392b;background:#fdedec;padding:.8rem 1rem;margin:1rem 0}
.diag{border-left:4px solid #c0392b;padding:.2rem .8rem;margin:.6rem 0;background:#fafafa}
.diag.sev-warning{border-color:#b9770e}.diag.sev-info{border-color:#2e86c1}
.sev{font-weight:bold;text-transform:uppercase;font-size:.75em;margin-right:.4em}
figure{margin:1rem 0}figure img{max-width:100%;height:auto;border:1px solid #eee}
figcaption{color:#555;font-size:.9em}.plot-error{color:#c0392b}
figure.replay img{width:100%;max-width:960px}
footer{margin-top:3rem;color:#666;font-size:.85em}
"""


def esc(value: object) -> str:
    """HTML-escape any value (quotes too, so it is safe in attributes).

    Control characters (NUL, ESC, ...) are dropped: they are not allowed in HTML.
    """
    text = "".join(c for c in str(value) if c.isprintable() or c in "\n\t")
    return html.escape(text, quote=True)


def anchor(task_id: str) -> str:
    """The section id of a task (only [A-Za-z0-9_-], so it is a valid fragment)."""
    return "task-" + re.sub(r"[^A-Za-z0-9_-]", "-", task_id)


def render_html(report: GradeReport) -> str:
    """The complete HTML document for ``report``."""
    parts = [
        "<!DOCTYPE html>",
        '<html lang="en"><head><meta charset="utf-8">',
        '<meta name="viewport" content="width=device-width, initial-scale=1">',
        f"<title>Grade report: {esc(Path(report.controller).name)}</title>",
        f"<style>{_CSS}</style></head><body>",
        _summary(report),
    ]
    parts += [_task_section(i, t) for i, t in enumerate(report.tasks, 1)]
    if report.scenarios:
        parts.append(_scenarios(report.scenarios))
        parts.append(_controller_output(report.scenarios))
    if report.replays:
        parts.append(_replays(report.replays))
    parts.append(_footer(report))
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


def write_html_report(report: GradeReport, path: str | os.PathLike[str]) -> Path:
    """Render and write the report atomically; returns the path."""
    return write_text_atomic(path, render_html(report))


def _badge(status: str) -> str:
    return f'<span class="badge {esc(status)}">{esc(STATUS_TEXT.get(status, status))}</span>'


def _summary(report: GradeReport) -> str:
    out = [
        "<header>",
        "<h1>Grade report</h1>",
        f"<p>Controller: <code>{esc(report.controller)}</code></p>",
    ]
    if not report.gradable:
        out.append(
            '<div class="ungradable"><strong>This controller could not be graded.</strong> '
            "This is not a score of 0: nothing could be measured. Fix this first:"
            f'<p class="msg">{esc(report.reason)}</p>'
            + (f'<pre>{esc(report.build["output"])}</pre>' if report.build.get("output") else "")
            + "</div>"
        )
    else:
        pct = 100 * report.fraction
        out.append(
            f'<div class="total">{esc(format_score(report.score, report.max_score))} points '
            f"({pct:.1f}%)</div>"
        )
    if report.build.get("notes"):  # compiler warnings often point at the very line
        out.append("<p>Compiler warnings (notes, not errors):</p><ul>"
                   + "".join(f"<li><code>{esc(n)}</code></li>" for n in report.build["notes"])
                   + "</ul>")
    if report.tasks:
        out.append(
            "<table><tr><th>task</th><th>score</th><th>verdict</th><th>first finding</th></tr>"
        )
        for t in report.tasks:
            d = first_diagnostic(t.diagnostics)
            finding = (f"<strong>{esc(humanize(d.code))}</strong>: "
                       f"{esc(_shorten(d.message, 160))}" if d else "")
            out.append(
                f'<tr><td><a href="#{anchor(t.id)}">{esc(t.title or t.id)}</a></td>'
                f'<td class="num">{esc(format_score(t.score, t.max_score))}</td>'
                f"<td>{_badge(t.status)}</td><td>{finding}</td></tr>"
            )
        out.append("</table>")
    links = []
    if report.scenarios:
        links.append('<a href="#scenarios">scenario runs</a>')
    if report.replays:
        links.append('<a href="#replays">replays</a>')
    if links:
        out.append("<p>See also: " + " · ".join(links) + "</p>")
    out.append("</header>")
    return "\n".join(out)


def _task_section(number: int, task: TaskResult) -> str:
    out = [
        f'<section class="task" id="{anchor(task.id)}">',
        f"<h2>{number}. {esc(task.title or task.id)} {_badge(task.status)} "
        f"<small>{esc(format_score(task.score, task.max_score))} points</small></h2>",
        f"<p>Task id: <code>{esc(task.id)}</code></p>",
    ]
    if task.description:
        out.append(f"<p><strong>What this checks.</strong> {esc(task.description)}</p>")
    out.append("<h3>Findings</h3>")
    if task.diagnostics:
        out += [_diagnostic(d) for d in task.diagnostics]
    else:
        out.append(
            "<p>No findings: everything this task checks is right.</p>"
            if task.status == "passed"
            else "<p>No findings were reported.</p>"
        )
    parts = parts_rows(task.score, task.max_score, task.metrics)
    if parts:
        out.append("<h3>Parts</h3>")
        out.append(_parts_table(parts))
    numbers = readable_metrics(task.metrics)
    if numbers:
        out.append("<h3>Numbers</h3>")
        out.append(_numbers_table(numbers))
    if task.figures:
        out.append("<h3>Plots</h3>")
        out += [_figure(f) for f in task.figures]
    out.append("</section>")
    return "\n".join(out)


def _diagnostic(d: Diagnostic) -> str:
    out = [
        f'<div class="diag sev-{esc(d.severity)}"><p><span class="sev">'
        f"{esc(_SEVERITY.get(d.severity, d.severity))}</span>"
        f"<strong>{esc(humanize(d.code))}.</strong> {esc(d.message)}</p>"
    ]
    rows = measured_and_expected(d.measured, d.expected)
    if rows:
        out.append("<table><tr><th>quantity</th><th>measured</th><th>expected</th></tr>")
        for quantity, m, e in rows:
            out.append(
                f'<tr><td>{esc(quantity)}</td><td class="num">{esc(m)}</td>'
                f'<td class="num">{esc(e)}</td></tr>'
            )
        out.append("</table>")
    out.append("</div>")
    return "\n".join(out)


def _parts_table(rows: list[tuple[str, str, str, str]]) -> str:
    """The task's parts: points earned, of how many, and the verdict (why, if not
    judged), then the share given only when every part is right."""
    body = "".join(
        f'<tr><td>{esc(name)}</td><td class="num">{esc(earned)}</td>'
        f'<td class="num">{esc(of)}</td><td>{esc(verdict)}</td></tr>'
        for name, earned, of, verdict in rows)
    return ('<div class="wide"><table class="parts"><tr><th>part</th><th>earned</th>'
            f"<th>of</th><th>verdict</th></tr>{body}</table></div>")


def _numbers_table(numbers: list[tuple[str, list[str]]]) -> str:
    rows = "".join(
        f'<tr><td>{esc(quantity)}</td><td class="num">'
        f'{"<br>".join(esc(v) for v in values)}</td></tr>' for quantity, values in numbers)
    return f'<div class="wide"><table><tr><th>quantity</th><th>value</th></tr>{rows}</table></div>'


def _key_value_table(values: dict[str, Any]) -> str:
    rows = "".join(
        f'<tr><td>{esc(k)}</td><td class="num">{esc(format_value(v))}</td></tr>'
        for k, v in values.items()
    )
    return f'<div class="wide"><table><tr><th>quantity</th><th>value</th></tr>{rows}</table></div>'


def _figure(spec: Figure) -> str:
    try:
        png = render_png(spec)
    except Exception as exc:  # one bad plot must not cost the student the whole report
        return (
            f'<p class="plot-error">The plot "{esc(spec.title)}" could not be drawn: '
            f"{esc(type(exc).__name__)}: {esc(exc)}</p>"
        )
    data = base64.b64encode(png).decode("ascii")
    caption = f"<figcaption>{esc(spec.caption)}</figcaption>" if spec.caption else ""
    return (
        f'<figure><img alt="{esc(spec.title)}" src="data:image/png;base64,{data}">'
        f"{caption}</figure>"
    )


def _controller_output(scenarios: list[dict[str, Any]]) -> str:
    """What the controller printed in each run (bounded when it was recorded)."""
    blocks = [f"<h3>{esc(str(s.get('scenario', '')))}</h3><pre>{esc(s['controller_output'])}</pre>"
              for s in scenarios if s.get("controller_output")]
    if not blocks:
        return ""
    return ('<section id="output"><h2>What your controller printed</h2>'
            "<p>Its standard output and errors, per run (long output keeps its head and "
            "tail).</p>" + "".join(blocks) + "</section>")


def _scenarios(scenarios: list[dict[str, Any]]) -> str:
    keys = [k for k in SCENARIO_COLUMNS if any(k in s for s in scenarios)]
    keys += sorted({k for s in scenarios for k in s} - set(SCENARIO_COLUMNS)
                   - {"controller_output", "replay_path"})
    head = "".join(f"<th>{esc(SCENARIO_COLUMNS.get(k, humanize(k)))}</th>" for k in keys)
    rows = []
    for s in scenarios:
        cells = []
        for k in keys:
            value = s.get(k)
            if k == "controller_message":
                text = _shorten(str(value or ""), MAX_MESSAGE_CHARS)
                cells.append(f'<td class="msg">{esc(text)}</td>')
            elif isinstance(value, str):
                cells.append(f"<td>{esc(value)}</td>")
            elif isinstance(value, dict):
                cells.append(f"<td>{esc(describe_record(value))}</td>")
            else:
                text = "" if value is None and k not in s else format_value(value)
                cells.append(f'<td class="num">{esc(text)}</td>')
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return (
        '<section id="scenarios"><h2>Scenario runs</h2>'
        "<p>One row per simulated run. BL/s: body lengths per second.</p>"
        f'<div class="wide"><table class="runs"><tr>{head}</tr>{"".join(rows)}</table></div>'
        "</section>"
    )


def _replays(replays: dict[str, Path]) -> str:
    out = ['<section id="replays"><h2>Replays</h2>']
    for name, path in sorted(replays.items()):
        try:
            data = Path(path).read_bytes()
        except OSError as exc:
            out.append(f"<p>Replay of <code>{esc(name)}</code> is missing: {esc(exc.strerror)}</p>")
            continue
        if not data.startswith((b"GIF87a", b"GIF89a")):
            out.append(f"<p>Replay of <code>{esc(name)}</code> is not a GIF; not shown.</p>")
            continue
        b64 = base64.b64encode(data).decode("ascii")
        out.append(
            f'<figure class="replay"><img alt="replay of {esc(name)}" '
            f'src="data:image/gif;base64,{b64}">'
            f"<figcaption>{esc(name)}</figcaption></figure>"
        )
    out.append("</section>")
    return "\n".join(out)


def _footer(report: GradeReport) -> str:
    out = [
        "<footer>",
        f"<p>salamander-grader {esc(report.grader_version)} · grading took "
        f"{report.wall_time_s:.1f} s of wall time</p>",
    ]
    if report.seeds:
        seeds = ", ".join(f"{k}={v}" for k, v in sorted(report.seeds.items()))
        out.append(f"<p>Seeds: {esc(seeds)}</p>")
    if report.assignment:
        out.append("<details><summary>Assignment constants used</summary>")
        out.append(_key_value_table(report.assignment))
        out.append("</details>")
    out.append("</footer>")
    return "\n".join(out)


def _shorten(text: str, limit: int) -> str:
    return text if len(text) <= limit else text[: limit - 1] + "…"
