from __future__ import annotations

import json
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from grader.reports.model import GradeReport
from grader.reports.outputs import ReportWriteError, write_outputs


def test_writes_only_what_was_asked(ungradable: GradeReport, tmp_path: Path) -> None:
    written = write_outputs(
        ungradable, json_path=tmp_path / "g.json", junit_path=tmp_path / "j.xml"
    )
    assert written == [tmp_path / "g.json", tmp_path / "j.xml"]
    assert json.loads((tmp_path / "g.json").read_text())["gradable"] is False
    ET.parse(tmp_path / "j.xml")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["g.json", "j.xml"]


def test_html_goes_into_the_report_folder(ungradable: GradeReport, tmp_path: Path) -> None:
    (path,) = write_outputs(ungradable, report_dir=tmp_path / "rep")
    assert path == tmp_path / "rep" / "report.html" and path.read_text().startswith("<!DOCTYPE")


def test_an_unwritable_target_is_named_and_the_others_still_written(
    ungradable: GradeReport, tmp_path: Path
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(ReportWriteError, match=r"cannot write .*file/g\.json"):
        write_outputs(ungradable, json_path=blocker / "g.json", junit_path=tmp_path / "j.xml")
    assert (tmp_path / "j.xml").exists()
