"""``summary.html``: how the class did, at a glance (one self-contained file).

A histogram of the scores (gradable submissions only), per-task pass rates (passed /
partial / failed / error), the diagnostic codes most submissions hit with how many hit
each, the count per status, and the gradebook (with each student's name and id when
the class came from an LMS) with a link to every report. It reads the
gradebook rows only: it knows nothing of how the scores were made.
"""

from __future__ import annotations

import base64
import html
import io
from collections import Counter
from pathlib import Path
from typing import Any
from urllib.parse import quote

from grader.config import GradingConfig
from grader.reports.atomic import write_text_atomic

#: how many diagnostic codes the summary lists
TOP_CODES = 15
_STATUSES = ("passed", "partial", "failed", "error")
_CSS = """
body{font-family:system-ui,sans-serif;margin:2em auto;max-width:70em;color:#222}
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:.25em .6em}
th{background:#f3f3f3}td.num{text-align:right}.bad{color:#a40000}.ok{color:#1a7f37}
"""


def score_histogram_png(scores: list[float], max_score: float) -> bytes:
    """A PNG histogram of ``scores`` (0..max_score, ten bins)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 3.2), dpi=100)
    top = max_score or 1.0
    ax.hist(scores, bins=10, range=(0.0, top), color="#4477aa", edgecolor="white")
    ax.set_xlabel(f"score (of {max_score:g})")
    ax.set_ylabel("submissions")
    ax.set_xlim(0.0, top)
    ax.yaxis.get_major_locator().set_params(integer=True)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    return buf.getvalue()


def summary_html(rows: list[dict[str, Any]], config: GradingConfig,
                 task_ids: list[str]) -> str:
    e = html.escape
    graded = [r for r in rows if r["gradable"] and r["score"] is not None]
    scores = [float(r["score"]) for r in graded]
    max_score = config.assignment.max_score(task_ids)
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>Class summary</title>"
             f"<style>{_CSS}</style></head><body><h1>Class summary</h1>"]
    mean = sum(scores) / len(scores) if scores else float("nan")
    median = sorted(scores)[len(scores) // 2] if scores else float("nan")
    parts.append(f"<p>{len(rows)} submissions, {len(graded)} graded, "
                 f"{len(rows) - len(graded)} not gradable. "
                 + (f"Mean {mean:.1f}, median {median:.1f} of {max_score:g}." if scores else "")
                 + "</p>")
    if scores:
        png = base64.b64encode(score_histogram_png(scores, max_score)).decode()
        parts.append(f"<h2>Scores</h2><img alt='histogram of the scores' "
                     f"src='data:image/png;base64,{png}'>")
    parts.append("<h2>Tasks</h2><table><tr><th>task</th><th>points</th>"
                 + "".join(f"<th>{s}</th>" for s in _STATUSES)
                 + "<th>pass rate</th><th>mean score</th></tr>")
    for tid in task_ids:
        counts = Counter(r["tasks"][tid]["status"] for r in graded if tid in r["tasks"])
        n = sum(counts.values())
        mean_t = (sum(r["tasks"][tid]["score"] for r in graded if tid in r["tasks"]) / n
                  if n else 0.0)
        rate = f"{100 * counts['passed'] / n:.0f}%" if n else "-"
        parts.append(f"<tr><td>{e(config.assignment.tasks[tid].title)} ({e(tid)})</td>"
                     f"<td class=num>{config.assignment.tasks[tid].points:g}</td>"
                     + "".join(f"<td class=num>{counts[s]}</td>" for s in _STATUSES)
                     + f"<td class=num>{rate}</td><td class=num>{mean_t:.1f}</td></tr>")
    parts.append("</table>")
    codes = Counter(c for r in rows for c in r["codes"])
    parts.append("<h2>Most common diagnostics</h2>")
    if codes:
        parts.append("<table><tr><th>code</th><th>submissions</th></tr>")
        for code, n in sorted(codes.items(), key=lambda kv: (-kv[1], kv[0]))[:TOP_CODES]:
            parts.append(f"<tr><td>{e(code)}</td><td class=num>{n}</td></tr>")
        parts.append("</table>")
    else:
        parts.append("<p>None.</p>")
    statuses = Counter(r["status"] for r in rows)
    parts.append("<h2>Statuses</h2><table><tr><th>status</th><th>submissions</th></tr>")
    for status, n in sorted(statuses.items(), key=lambda kv: (-kv[1], kv[0])):
        parts.append(f"<tr><td>{e(str(status))}</td><td class=num>{n}</td></tr>")
    parts.append("</table><h2>Gradebook</h2><table><tr><th>submission</th><th>student</th>"
                 "<th>score</th><th>status</th><th>message</th></tr>")
    for r in rows:
        name = e(r["submission"])
        href = e(quote(f"reports/{r['submission']}/report.html"))
        link = f"<a href='{href}'>{name}</a>" if r["tasks"] else name
        who = " ".join(x for x in (r.get("name") or "", f"({r['student_id']})"
                                   if r.get("student_id") else "") if x)
        score = "-" if r["score"] is None or not r["gradable"] else f"{r['score']:.1f}"
        cls = "ok" if r["status"] == "ok" else "bad"
        parts.append(f"<tr><td>{link}</td><td>{e(who)}</td><td class=num>{score}</td>"
                     f"<td class={cls}>{e(str(r['status']))}</td>"
                     f"<td>{e(str(r['message'] or ''))}</td></tr>")
    parts.append("</table></body></html>\n")
    return "".join(parts)


def write_summary(rows: list[dict[str, Any]], path: Path, config: GradingConfig,
                  task_ids: list[str]) -> Path:
    return write_text_atomic(path, summary_html(rows, config, task_ids))
