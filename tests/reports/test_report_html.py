from __future__ import annotations

import base64
import io
from html.parser import HTMLParser
from pathlib import Path

import pytest
from PIL import Image
from sample_reports import HOSTILE

from grader.reports import html_report
from grader.reports.html_report import anchor, render_html, write_html_report
from grader.reports.model import GradeReport
from grader.reports.plots import DPI, WIDTH_IN


class Collector(HTMLParser):
    """Collects tags with their attributes, the ids, and the text per element class."""

    def __init__(self) -> None:
        super().__init__()
        self.tags: list[tuple[str, dict[str, str | None]]] = []
        self.ids: set[str] = set()

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        self.tags.append((tag, a))
        if a.get("id"):
            self.ids.add(a["id"])


def parse(text: str) -> Collector:
    c = Collector()
    c.feed(text)
    c.close()
    return c


def test_one_embedded_image_per_figure_and_replay(graded_html: tuple[GradeReport, str]) -> None:
    report, text = graded_html
    imgs = [a for tag, a in parse(text).tags if tag == "img"]
    n_figures = sum(len(t.figures) for t in report.tasks)
    pngs = [a["src"] for a in imgs if a["src"].startswith("data:image/png;base64,")]
    gifs = [a["src"] for a in imgs if a["src"].startswith("data:image/gif;base64,")]
    assert len(pngs) == n_figures and len(gifs) == len(report.replays) == 1
    png = Image.open(io.BytesIO(base64.b64decode(pngs[0].split(",", 1)[1])))
    assert png.format == "PNG" and png.width == round(WIDTH_IN * DPI)
    assert base64.b64decode(gifs[0].split(",", 1)[1]).startswith(b"GIF8")


def test_nothing_is_loaded_from_outside_the_file(graded_html: tuple[GradeReport, str]) -> None:
    _, text = graded_html
    doc = parse(text)
    assert not [t for t, _ in doc.tags if t in {"script", "link", "iframe", "object", "embed"}]
    for _, attrs in doc.tags:
        for name, value in attrs.items():
            if name in {"src", "srcset", "data", "poster"}:
                assert value and value.startswith("data:"), (name, value)
            if name == "href":
                assert value and value.startswith("#") and value[1:] in doc.ids, value
            assert "http://" not in (value or "") and "https://" not in (value or "")
    assert "url(" not in text and "@import" not in text


def test_student_text_is_escaped(graded_html: tuple[GradeReport, str]) -> None:
    _, text = graded_html
    assert "<script" not in text and "<b>controller" not in text
    assert "&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; ]]&gt;" in text
    assert "\x00" not in text and "\x1b" not in text
    assert HOSTILE not in text


def test_a_section_per_task_with_verdict_findings_and_numbers(
    graded_html: tuple[GradeReport, str],
) -> None:
    report, text = graded_html
    doc = parse(text)
    sections = [a["id"] for tag, a in doc.tags if tag == "section" and a.get("class") == "task"]
    assert sections == [anchor(t.id) for t in report.tasks]
    summary_links = [a["href"] for tag, a in doc.tags if tag == "a"]
    assert all(f"#{anchor(t.id)}" in summary_links for t in report.tasks)
    legs = text[
        text.index(f'id="{anchor("swim_legs")}"') : text.index(
            f'id="{anchor("obstacle_avoidance")}"'
        )
    ]
    assert "partial credit" in legs and "legs wrong angle" in legs
    assert "-1.571" in legs  # expected value next to the measured one
    assert "Fits each body joint" in text  # the description
    assert 'id="scenarios"' in text and "swim_pool" in text


def test_ungradable_report_puts_the_reason_first(ungradable: GradeReport) -> None:
    text = render_html(ungradable)
    banner = text.index('class="ungradable"')
    assert banner < text.index("SyntaxError in bob.py") < text.index("</header>")
    assert "points (" not in text  # no score shown as if it were a grade


def test_missing_replay_and_failing_plot_are_reported_not_raised(
    graded: GradeReport, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    graded.replays = {"swim_pool": tmp_path / "gone.gif"}

    def broken(spec: object) -> bytes:
        raise ValueError("bad plot data")

    monkeypatch.setattr(html_report, "render_png", broken)
    path = write_html_report(graded, tmp_path / "r" / "report.html")
    text = path.read_text()
    assert "could not be drawn: ValueError: bad plot data" in text
    assert "Replay of <code>swim_pool</code> is missing" in text


def test_a_tasks_parts_are_a_table_of_points_and_verdicts() -> None:
    from grader.tasks.result import TaskResult

    task = TaskResult(
        id="amphibious_course", title="Amphibious course", score=3.5, max_score=10,
        status="partial",
        metrics={"components": {
            "switch_elevation": {"passed": True, "verdict": "passed", "points": 2.5,
                                 "earned": 2.5},
            "phase_handover": {"passed": False, "verdict": "not judged", "points": 2.5,
                               "earned": 0.0}},
            "not_judged": {"phase_handover": "walk_legs did not pass"},
            "switch_count": 2})
    from sample_reports import graded_report

    report = graded_report()
    report.tasks = [task]
    text = render_html(report)
    parts = text.split('<table class="parts">', 1)[1].split("</table>", 1)[0]
    assert "<td>switch elevation</td>" in parts and "passed" in parts
    assert "not judged" in parts and "walk_legs did not pass" in parts
    assert "the whole (every part right)" in parts and ">5<" in parts.replace(" ", "")
    assert "{&#x27;passed&#x27;" not in text and "{'passed'" not in text
    assert "switch count" in text


def test_compiler_warnings_are_notes_and_a_compile_error_shows_the_compiler(ungradable):
    from dataclasses import replace

    from grader.reports.html_report import render_html

    warned = replace(ungradable, gradable=True, language="c", build={
        "notes": ["salamander.c:70:9: warning: suggest parentheses [-Wparentheses]"]})
    text = render_html(warned)
    assert "Compiler warnings" in text and "salamander.c:70:9" in text and "points (" in text
    broken = replace(ungradable, language="c", build={
        "notes": [], "output": "salamander.c:3:18: error: expected ';' before '}' token"})
    assert "salamander.c:3:18: error" in render_html(broken)
