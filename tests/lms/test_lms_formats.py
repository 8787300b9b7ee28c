"""Each LMS's export read as it is written, and its imports in the importer's format.

The column checks follow the importers' documented formats: Canvas's Gradebook import
(Student, ID, SIS User ID, SIS Login ID, Section, then the assignment; a Points Possible
row), Moodle's offline grading worksheet (its importer needs Identifier "Participant <id>",
Grade and Last modified (grade)), and Moodle's "upload multiple feedback files in a zip"
(a folder name whose ``_``-separated parts are name, participant id, plugin type, plugin).
"""

from __future__ import annotations

import csv
import io
import unicodedata
import zipfile
from datetime import datetime

from grader.batch.discovery import discover
from grader.lms.base import ImportContext
from grader.lms.canvas import IMPORT_COLUMNS, CanvasFormat
from grader.lms.gradescope import GradescopeFormat
from grader.lms.moodle import WORKSHEET_COLUMNS, MoodleFormat
from tests.lms.exports import HELPER, REFERENCE, TEMPLATE, canvas, gradescope, moodle

CONTEXT = ImportContext(assignment="Salamander (12345)", graded_at="2026-12-21T10:00:00+00:00")


def _rows(lms: str) -> list[dict]:
    return [
        {"submission": "Łukasz_Żółw_101", "score": 87.5, "max_score": 100.0, "gradable": True,
         "status": "ok", "message": "every run went to its end",
         "tasks": {"swim_legs": {"score": 10.0, "max_score": 10.0}},
         "student": {"lms": lms, "name": "Łukasz Żółw", "id": "101", "email": "l@x.edu"}},
        {"submission": "Ann_Lee_102", "score": None, "max_score": 100.0, "gradable": False,
         "status": "no_controller", "message": "no .py or .c file", "tasks": {},
         "student": {"lms": lms, "name": "Ann_Lee", "id": "102", "email": ""}},
    ]


def test_moodle_online_text_joins_its_student_and_a_pasted_controller_is_graded(tmp_path):
    moodle(tmp_path / "export")
    subs = {s.student.id: s for s in discover(tmp_path / "export", tmp_path / "u")}
    assert len(subs) == 3  # one per student, not one per plugin folder
    lukasz = subs["101"]
    assert lukasz.controller == "salamander.py" and "helper.py" in lukasz.files
    assert any("onlinetext.html" in s for s in lukasz.skipped)
    ann = subs["102"]  # the controller pasted as online text, indentation kept
    assert not ann.problem and ann.controller_path.read_text() == TEMPLATE.read_text()
    assert "online text" in ann.chosen
    zoe = subs["103"]
    assert "only online text" in zoe.problem and "no controller" in zoe.problem


def test_canvas_grades_the_latest_upload_under_its_own_name_and_keeps_late(tmp_path):
    canvas(tmp_path / "export")
    subs = {s.student.id: s for s in discover(tmp_path / "export", tmp_path / "u")}
    lukasz, ann = subs["201"], subs["202"]
    assert lukasz.controller == "salamander.py"  # -2 renamed back: imports still work
    assert lukasz.controller_path.read_bytes() == REFERENCE.read_bytes()
    assert (lukasz.source / "helper.py").read_text() == HELPER
    assert lukasz.chosen == "zowlukasz_201_9001_salamander-2.py"
    assert sorted(lukasz.skipped) == [
        "zowlukasz_201_9001_salamander-1.py: an earlier upload of salamander.py",
        "zowlukasz_201_9001_salamander.py: an earlier upload of salamander.py"]
    assert ann.student.late and not lukasz.student.late
    assert ann.student.submission_id == "9002" and ann.student.login == "leeann"


def test_gradescope_metadata_gives_names_emails_and_sids(tmp_path):
    gradescope(tmp_path / "export")
    subs = {s.student.id: s for s in GradescopeFormat().submissions(tmp_path / "export",
                                                                   tmp_path / "u")}
    assert subs["s301"].student.name == "Łukasz Żółw"
    assert subs["s301"].student.email == "lukasz@example.edu"
    assert subs["s302"].student.submission_id == "submission_302"


def test_a_zipped_export_keeps_unicode_names_whatever_the_zip_tool(tmp_path, monkeypatch):
    moodle(tmp_path / "export")
    archive = tmp_path / "moodle.zip"
    # as many zip tools write names: UTF-8 bytes without the UTF-8 flag (which Python
    # reads as cp437), and decomposed as macOS spells them
    monkeypatch.setattr(zipfile.ZipInfo, "_encodeFilenameFlags",
                        lambda self: (self.filename.encode("utf-8"), self.flag_bits))
    with zipfile.ZipFile(archive, "w") as zf:
        for path in sorted((tmp_path / "export").rglob("*")):
            if path.is_file():
                rel = str(path.relative_to(tmp_path / "export"))
                zf.writestr(unicodedata.normalize("NFD", rel), path.read_bytes())
    monkeypatch.undo()
    assert not any("Łukasz" in n for n in zipfile.ZipFile(archive).namelist())  # cp437
    subs = {s.student.id: s for s in discover(archive, tmp_path / "u")}
    assert subs["101"].student.name == "Łukasz Żółw"
    assert subs["101"].name == "Łukasz_Żółw_101"  # not "ukasz_w"


def test_the_canvas_import_has_the_gradebook_import_columns(tmp_path):
    rows = _rows("canvas")
    [path] = CanvasFormat().write_imports(rows, tmp_path, CONTEXT)
    table = list(csv.reader(io.StringIO(path.read_text(encoding="utf-8"))))
    assert table[0] == [*IMPORT_COLUMNS, "Salamander (12345)"]
    assert list(IMPORT_COLUMNS) == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section"]
    assert table[1][0] == "Points Possible" and table[1][-1] == "100"
    assert table[2][:2] == ["Łukasz Żółw", "101"] and table[2][-1] == "87.50"
    assert table[3][1] == "102" and table[3][-1] == ""  # ungradable: left alone, not 0
    assert all(len(r) == len(table[0]) for r in table)


def test_the_moodle_worksheet_is_what_its_importer_reads(tmp_path):
    written = MoodleFormat().write_imports(_rows("moodle"), tmp_path, CONTEXT)
    worksheet = next(p for p in written if p.suffix == ".csv")
    table = list(csv.DictReader(io.StringIO(worksheet.read_text(encoding="utf-8"))))
    assert list(table[0]) == list(WORKSHEET_COLUMNS)
    # what assignfeedback_offline's importer looks up: Identifier, Grade, Last modified
    for column in ("Identifier", "Grade", "Last modified (grade)"):
        assert column in WORKSHEET_COLUMNS
    assert table[0]["Identifier"] == "Participant 101"
    assert table[0]["Identifier"][len("Participant "):].isdigit()
    assert table[0]["Full name"] == "Łukasz Żółw"
    assert float(table[0]["Grade"]) == 87.5 and table[1]["Grade"] == ""
    datetime.fromisoformat(table[0]["Last modified (grade)"])  # a date strtotime reads
    assert "87.5/100" in table[0]["Feedback comments"]


def test_the_moodle_feedback_zip_maps_each_report_to_its_participant(tmp_path):
    for sub in ("Łukasz_Żółw_101", "Ann_Lee_102"):
        (tmp_path / "reports" / sub).mkdir(parents=True)
        (tmp_path / "reports" / sub / "report.html").write_text(f"<p>{sub}</p>")
    written = MoodleFormat().write_imports(_rows("moodle"), tmp_path, CONTEXT)
    archive = next(p for p in written if p.suffix == ".zip")
    with zipfile.ZipFile(archive) as zf:
        names = zf.namelist()
        assert len(names) == 2
        for name in names:
            folder, file = name.split("/")
            # Moodle's importer: explode('_', part, 5) -> name, id, plugin type, plugin
            parts = folder.split("_", 4)
            assert parts[1].isdigit() and parts[2:4] == ["assignfeedback", "file"]
            assert file == "report.html"
            sub = "Łukasz_Żółw_101" if parts[1] == "101" else "Ann_Lee_102"
            assert zf.read(name).decode() == f"<p>{sub}</p>"
        assert "Łukasz Żółw_101_assignfeedback_file_/report.html" in names
        assert "Ann Lee_102_assignfeedback_file_/report.html" in names  # "_" of a name
    assert (tmp_path / "moodle_feedback" / "Ann Lee_102_assignfeedback_file_").is_dir()


def test_hostile_names_in_an_export_stay_inside_and_out_of_formulas(tmp_path):
    export = tmp_path / "export"
    canvas(export)
    (export / "mallory_203_9003_..").mkdir()  # a folder named like a file: not a file
    (export / "mallory_203_9003_.bashrc").write_text("echo owned\n")
    shutil_ref = (export / "mallory_203_9003_salamander.py")
    shutil_ref.write_bytes(TEMPLATE.read_bytes())
    subs = {s.student.id: s for s in discover(export, tmp_path / "u")}
    mallory = subs["203"]
    assert mallory.controller == "salamander.py"
    assert not any(".bashrc" in f for f in mallory.files)
    assert any(".bashrc" in s for s in mallory.skipped)
    assert all(tmp_path / "u" in (mallory.source / f).resolve().parents for f in mallory.files)
    rows = _rows("canvas")
    rows[0]["student"]["name"] = "=HYPERLINK(\"http://x\")"
    [path] = CanvasFormat().write_imports(rows, tmp_path / "out", CONTEXT)
    table = list(csv.reader(io.StringIO(path.read_text(encoding="utf-8"))))
    assert table[2][0].startswith("'=")


def test_gradescope_metadata_with_ruby_tags_is_read_not_run(tmp_path):
    gradescope(tmp_path / "export")
    meta = tmp_path / "export" / "submission_metadata.yml"
    meta.write_text(meta.read_text(encoding="utf-8").replace(
        "  :score: 0.0\n", "  :score: 0.0\n  :results: !ruby/hash:ActiveSupport::Hash\n"
        "    tests: []\n  :when: !ruby/object:DateTime 2026-12-01\n"), encoding="utf-8")
    subs = {s.student.id: s for s in discover(tmp_path / "export", tmp_path / "u")}
    assert subs["s301"].student.name == "Łukasz Żółw"


def test_a_student_is_named_by_id_name_login_or_file(tmp_path):
    from grader.batch.selection import pick_students

    moodle(tmp_path / "export")
    subs = discover(tmp_path / "export", tmp_path / "u")
    decomposed = unicodedata.normalize("NFD", "łukasz żółw")  # typed on a Mac
    for wanted in ("101", "Łukasz Żółw", decomposed, "Łukasz_Żółw_101"):
        assert [s.student.id for s in pick_students(subs, [wanted])] == ["101"], wanted


def test_a_zip_in_a_students_folder_is_named_where_it_cannot_be_opened(tmp_path):
    from grader.batch.discovery import folder_submission

    folder = tmp_path / "alice"
    folder.mkdir()
    with zipfile.ZipFile(folder / "work.zip", "w") as zf:
        zf.writestr("salamander.py", TEMPLATE.read_text())
    assert "work.zip" in folder_submission(folder).problem
    opened = folder_submission(folder, tmp_path / "unpack")
    assert not opened.problem and opened.controller == "salamander.py"
    assert opened.chosen == "work.zip: salamander.py"


def test_the_gradebook_keeps_name_id_and_lateness_in_columns_of_their_own(tmp_path):
    from grader.batch.cache import NO_CONTROLLER, Record
    from grader.batch.gradebook import gradebook_rows, grades_csv
    from grader.config import load_config

    canvas(tmp_path / "export")
    subs = {s.student.id: s for s in discover(tmp_path / "export", tmp_path / "u")}
    ann = subs["202"]
    record = Record(ann.name, "", NO_CONTROLLER, message="m", student=ann.student.to_dict())
    rows = gradebook_rows([record], load_config(None), ["swim_legs"])
    [row] = list(csv.DictReader(io.StringIO(grades_csv(rows, ["swim_legs"]))))
    assert (row["submission"], row["name"], row["student_id"], row["late"]) == \
        ("leeann_202", "leeann", "202", "true")


def test_a_students_zip_is_bounded_before_it_is_unpacked(tmp_path):
    from grader.batch.discovery import MAX_SUBMISSION_MB, folder_submission

    folder = tmp_path / "alice"
    folder.mkdir()
    with zipfile.ZipFile(folder / "work.zip", "w", zipfile.ZIP_DEFLATED) as zf:
        zf.writestr("salamander.py", TEMPLATE.read_text())
        zf.writestr("big.bin", b"\0" * int((MAX_SUBMISSION_MB + 1) * 1e6))
    assert (folder / "work.zip").stat().st_size < 1e6  # small, but not once unpacked
    sub = folder_submission(folder, tmp_path / "unpack")
    assert "work.zip cannot be opened" in sub.problem and "MB" in sub.problem
    assert not any((tmp_path / "unpack").rglob("big.bin"))
