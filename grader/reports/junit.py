"""JUnit XML for CI systems (GitHub Classroom, GitLab, Jenkins): one test case per task.

Shape (valid per the common Ant/Jenkins JUnit schema, which has properties on the
suite only):

    <testsuites name tests failures errors time>
      <testsuite name="salamander-grader" tests failures errors skipped time timestamp
                 hostname>
        <properties>  score, max_score, gradable, controller, grader_version and
                      <task id>.score / <task id>.max_score per task </properties>
        <testcase classname="salamander-grader" name="<task id>" time>
          <failure message type="<code>"> diagnostics </failure>  (partial, failed)
          <error message type="<code>"> diagnostics </error>      (status error)
        </testcase>
      </testsuite>
    </testsuites>

An ungradable submission adds a test case ``submission`` with an ``error`` element
holding the reason, so that CI goes red rather than reporting zero tests.

xml.etree escapes markup; characters that XML 1.0 cannot hold at all (NUL, ESC,
lone surrogates: a student can print them) are removed first.
"""

from __future__ import annotations

import os
import re
import xml.etree.ElementTree as ET
from datetime import datetime, timezone
from pathlib import Path

from grader.reports.atomic import write_bytes_atomic
from grader.reports.formatting import first_diagnostic, format_measurements, format_number
from grader.reports.model import GradeReport
from grader.tasks.result import TaskResult

CLASSNAME = "salamander-grader"
MAX_MESSAGE_ATTR = 300
_XML_INVALID = re.compile("[^\t\n\r\x20-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def xml_text(value: object) -> str:
    """``value`` as text that XML 1.0 can hold."""
    return _XML_INVALID.sub("", str(value))


def junit_xml(report: GradeReport, *, timestamp: datetime | None = None) -> bytes:
    """The JUnit XML document (UTF-8 bytes with an XML declaration)."""
    cases = [_testcase(t) for t in report.tasks]
    if not report.gradable:
        case = ET.Element("testcase", classname=CLASSNAME, name="submission", time="0")
        err = ET.SubElement(
            case,
            "error",
            message=xml_text(_cut(f"not gradable: {report.reason}")),
            type="not_gradable",
        )
        err.text = xml_text(report.reason)
        cases.insert(0, case)
    n_fail = sum(c.find("failure") is not None for c in cases)
    n_err = sum(c.find("error") is not None for c in cases)
    time_s = f"{float(report.wall_time_s):.3f}"
    when = (timestamp or datetime.now(timezone.utc)).replace(microsecond=0, tzinfo=None)

    root = ET.Element(
        "testsuites",
        name=CLASSNAME,
        tests=str(len(cases)),
        failures=str(n_fail),
        errors=str(n_err),
        time=time_s,
    )
    suite = ET.SubElement(
        root,
        "testsuite",
        name=CLASSNAME,
        tests=str(len(cases)),
        failures=str(n_fail),
        errors=str(n_err),
        skipped="0",
        time=time_s,
        timestamp=when.isoformat(),
        hostname="localhost",
    )
    props = ET.SubElement(suite, "properties")
    values: list[tuple[str, str]] = [
        ("controller", report.controller),
        ("score", format_number(round(float(report.score), 4))),
        ("max_score", format_number(float(report.max_score))),
        ("gradable", "true" if report.gradable else "false"),
        ("grader_version", report.grader_version),
    ]
    for t in report.tasks:
        values.append((f"{t.id}.score", format_number(round(float(t.score), 4))))
        values.append((f"{t.id}.max_score", format_number(float(t.max_score))))
    for name, value in values:
        ET.SubElement(props, "property", name=xml_text(name), value=xml_text(value))
    suite.extend(cases)
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"


def write_junit(report: GradeReport, path: str | os.PathLike[str]) -> Path:
    """Write the JUnit XML for ``report`` to ``path`` atomically."""
    return write_bytes_atomic(path, junit_xml(report))


def _testcase(task: TaskResult) -> ET.Element:
    case = ET.Element("testcase", classname=CLASSNAME, name=xml_text(task.id), time="0")
    if task.status == "passed":
        return case
    tag = "error" if task.status == "error" else "failure"
    d = first_diagnostic(task.diagnostics)
    score = f"{format_number(round(float(task.score), 2))}/{format_number(float(task.max_score))}"
    headline = f"{task.status}, {score} points" + (f": {d.code}: {d.message}" if d else "")
    element = ET.SubElement(
        case,
        tag,
        message=xml_text(_cut(headline)),
        type=xml_text(d.code if d else task.status),
    )
    lines = [f"{task.title or task.id}: {task.status}, {score} points"]
    for diag in task.diagnostics:
        lines.append(f"[{diag.severity}] {diag.code}: {diag.message}")
        if diag.measured:
            lines.append(f"    measured: {format_measurements(diag.measured)}")
        if diag.expected:
            lines.append(f"    expected: {format_measurements(diag.expected)}")
    element.text = xml_text("\n".join(lines))
    return case


def _cut(text: str) -> str:
    text = " ".join(text.split())
    return text if len(text) <= MAX_MESSAGE_ATTR else text[: MAX_MESSAGE_ATTR - 1] + "…"
