"""Shared synthetic reports; the HTML is rendered once per session (plots cost time)."""

from __future__ import annotations

from pathlib import Path

import pytest
from PIL import Image
from sample_reports import graded_report, ungradable_report

from grader.reports.html_report import render_html
from grader.reports.model import GradeReport


@pytest.fixture(scope="session")
def replay_gif(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("replays") / "swim_pool.gif"
    frames = [Image.new("RGB", (40, 30), c) for c in ("blue", "white")]
    frames[0].save(path, save_all=True, append_images=frames[1:], duration=100, loop=0)
    return path


@pytest.fixture
def graded() -> GradeReport:
    return graded_report()


@pytest.fixture
def ungradable() -> GradeReport:
    return ungradable_report()


@pytest.fixture(scope="session")
def graded_html(replay_gif: Path) -> tuple[GradeReport, str]:
    report = graded_report(replay=replay_gif)
    return report, render_html(report)
