"""Every registered LMS format honours the interface: it recognises its own export and
no other (nor a plain class folder), reads each student with their name and id as the
LMS wrote them, and writes imports only for its own students."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from grader.lms.base import ImportContext
from grader.lms.registry import LMS_FORMATS, format_of
from tests.lms.exports import EXPORTS, TEMPLATE

CONTEXT = ImportContext(assignment="Salamander", graded_at="2026-12-21T10:00:00+00:00")


def test_every_registered_format_has_a_sample_export() -> None:
    assert sorted(EXPORTS) == sorted(LMS_FORMATS)


@pytest.mark.parametrize("name", sorted(LMS_FORMATS))
def test_a_format_recognises_its_own_export_and_no_other(name: str, tmp_path: Path) -> None:
    for other, make in EXPORTS.items():
        make(tmp_path / other)
        assert LMS_FORMATS[name].recognises(tmp_path / other) is (other == name), other
        assert format_of(tmp_path / other) is LMS_FORMATS[other]
    plain = tmp_path / "plain"
    plain.mkdir()
    shutil.copy(TEMPLATE, plain / "alice.py")
    (plain / "bob_smith").mkdir()
    shutil.copy(TEMPLATE, plain / "bob_smith" / "salamander.py")
    assert not LMS_FORMATS[name].recognises(plain)


@pytest.mark.parametrize("name", sorted(LMS_FORMATS))
def test_a_format_reads_every_student_with_name_and_id(name: str, tmp_path: Path) -> None:
    expected = EXPORTS[name](tmp_path / "export")
    subs = LMS_FORMATS[name].submissions(tmp_path / "export", tmp_path / "unpack")
    by_id = {s.student.id: s for s in subs if s.student is not None}
    assert sorted(by_id) == sorted(expected)
    for sid, sub in by_id.items():
        assert sub.student.lms == name
        assert sub.student.name == expected[sid]["name"]  # Unicode, as written
        if expected[sid]["file"]:
            assert not sub.problem, sub.problem
            assert expected[sid]["file"] in sub.chosen
            assert sub.controller_path.is_file()
        else:
            assert sub.problem


@pytest.mark.parametrize("name", sorted(LMS_FORMATS))
def test_a_format_writes_imports_for_its_own_rows_only(name: str, tmp_path: Path) -> None:
    row = {"submission": "x", "score": 5.0, "max_score": 10.0, "gradable": True,
           "status": "ok", "message": "", "tasks": {},
           "student": {"lms": name, "name": "Łukasz Żółw", "id": "7", "email": ""}}
    foreign = {**row, "student": {**row["student"], "lms": "elsewhere"}}
    lms = LMS_FORMATS[name]
    assert lms.write_imports([foreign], tmp_path / "none", CONTEXT) == []
    written = lms.write_imports([row], tmp_path / "out", CONTEXT)
    for path in written:
        assert path.exists() and tmp_path / "out" in path.parents
