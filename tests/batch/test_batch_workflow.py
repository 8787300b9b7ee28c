"""A TA's workflow around `batch`, on cheap classes (one bench task, a few files): LMS
exports in and imports out, --dry-run, regrading one student into an existing gradebook,
a line per student, --shard K/N joined by `merge` (identical to one run), and Ctrl-C."""

from __future__ import annotations

import csv
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from grader import cli
from tests.batch.conftest import LIMITS_ARGS, REFERENCE, REPO
from tests.lms.exports import TEMPLATE, canvas, moodle

TASK = ["--task", "swim_legs"]
SLEEPER = REPO / "tests" / "controllers" / "endings" / "sleep_forever.py"


def _rows(out: Path) -> dict[str, dict[str, str]]:
    with open(out / "grades.csv", newline="", encoding="utf-8") as fh:
        return {r["submission"]: r for r in csv.DictReader(fh)}


def _batch(*argv: str) -> int:
    return cli.main(["batch", *argv, "--jobs", "2", *TASK, *LIMITS_ARGS])


def _plain_class(dest: Path) -> Path:
    """A reference, the template, a syntax error and a folder with no controller."""
    dest.mkdir(parents=True)
    shutil.copy(REFERENCE, dest / "ref.py")
    shutil.copy(TEMPLATE, dest / "template.py")
    (dest / "broken.py").write_text("from controller import Robot\nrobot = Robot(\n")
    (dest / "empty_folder").mkdir()
    (dest / "empty_folder" / "notes.txt").write_text("nothing here")
    (dest / "zipped").mkdir()  # a student who uploaded a zip of their folder
    shutil.make_archive(str(dest / "zipped" / "work"), "zip", root_dir=dest, base_dir="ref.py")
    return dest


def test_a_moodle_export_gives_names_ids_and_both_moodle_imports(tmp_path, capsys):
    moodle(tmp_path / "export")
    out = tmp_path / "out"
    assert _batch(str(tmp_path / "export"), "--out", str(out)) == 0
    rows = _rows(out)
    assert set(rows) == {"Łukasz_Żółw_101", "Ann_Lee_102", "Zoë_Brown_103"}
    lukasz = rows["Łukasz_Żółw_101"]
    assert (lukasz["name"], lukasz["student_id"], lukasz["late"]) == ("Łukasz Żółw", "101",
                                                                      "false")
    assert lukasz["score"] == "10" and lukasz["status"] == "ok"
    assert rows["Ann_Lee_102"]["gradable"] == "true"  # her pasted online text was graded
    assert rows["Zoë_Brown_103"]["status"] == "no_controller"
    sheet = list(csv.DictReader((out / "moodle_grading_worksheet.csv").open(encoding="utf-8")))
    assert {r["Identifier"] for r in sheet} == {"Participant 101", "Participant 102",
                                                "Participant 103"}
    assert (out / "moodle_feedback" / "Łukasz Żółw_101_assignfeedback_file_"
            / "report.html").is_file()
    assert not (out / "canvas_gradebook_import.csv").exists()
    summary = (out / "summary.html").read_text(encoding="utf-8")
    assert "<td>Łukasz Żółw (101)</td>" in summary
    assert "href='reports/%C5%81ukasz_%C5%BB%C3%B3%C5%82w_101/report.html'" in summary
    err = capsys.readouterr().err.splitlines()  # a line per student as each finishes
    assert sorted(line.split("]")[0] for line in err) == ["[1/2", "[2/2"]
    assert any("Łukasz_Żółw_101 (Łukasz Żółw): 10/10, ok" in line for line in err)


def test_dry_run_lists_the_file_chosen_per_student_and_writes_nothing(tmp_path, capsys):
    canvas(tmp_path / "export")
    out = tmp_path / "out"
    assert cli.main(["batch", str(tmp_path / "export"), "--out", str(out), "--dry-run"]) == 0
    printed = capsys.readouterr().out
    assert "zowlukasz_201 (zowlukasz, id 201): zowlukasz_201_9001_salamander-2.py [to grade]" \
        in printed
    assert "skipped zowlukasz_201_9001_salamander-1.py: an earlier upload" in printed
    assert "leeann_202 (leeann, id 202, late): leeann_LATE_202_9002_salamander.py" in printed
    assert "2 submissions; nothing graded" in printed
    assert not out.exists()


def test_one_student_is_regraded_alone_into_the_existing_gradebook(tmp_path):
    folder = _plain_class(tmp_path / "class")
    out = tmp_path / "out"
    assert _batch(str(folder), "--out", str(out)) == 0
    before = _rows(out)
    assert before["zipped"]["score"] == "10"  # graded from the zip in the folder
    assert before["broken"]["gradable"] == "false"
    records = {p.name: (p.read_bytes(), p.stat().st_mtime_ns)
               for p in (out / ".records").glob("*.json")}
    shutil.copy(REFERENCE, folder / "template.py")  # the template's student resubmits
    assert _batch(str(folder), "--out", str(out), "--student", "template") == 0
    after = _rows(out)
    assert after["template"]["score"] == "10" and before["template"]["score"] == "0"
    assert {k: v for k, v in after.items() if k != "template"} == \
        {k: v for k, v in before.items() if k != "template"}
    for path in (out / ".records").glob("*.json"):
        if path.name != "template.json":
            assert (path.read_bytes(), path.stat().st_mtime_ns) == records[path.name]
    assert _batch(str(folder), "--out", str(out), "--student", "nobody") == 2


def test_three_shards_merged_equal_one_unsharded_batch(tmp_path):
    folder = _plain_class(tmp_path / "class")
    shutil.copy(TEMPLATE, folder / "another.py")
    whole = tmp_path / "whole"
    assert _batch(str(folder), "--out", str(whole)) == 0
    shards = [tmp_path / f"shard{k}" for k in (1, 2, 3)]
    for k, shard in enumerate(shards, 1):
        assert _batch(str(folder), "--out", str(shard), "--shard", f"{k}/3",
                      "--no-progress") == 0
    slices = [set(_rows(s)) for s in shards]
    assert sum(len(s) for s in slices) == len(_rows(whole)) and set.union(*slices) == \
        set(_rows(whole))
    assert cli.main(["merge", str(tmp_path / "merged"), *map(str, shards[:2])]) == 2
    assert cli.main(["merge", str(tmp_path / "merged"), *map(str, shards)]) == 0
    merged = tmp_path / "merged"
    for name in ("grades.csv", "summary.html"):
        assert (merged / name).read_bytes() == (whole / name).read_bytes(), name
    assert (merged / "grades.json").read_bytes() == (whole / "grades.json").read_bytes()
    for sub in _rows(whole):
        if (whole / "reports" / sub / "report.json").is_file():
            assert (merged / "reports" / sub / "report.html").is_file()


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["ctrl_c", "sigterm"])
def test_ctrl_c_prints_one_line_writes_what_is_done_and_resumes(tmp_path, sig):
    folder = tmp_path / "class"
    folder.mkdir()
    shutil.copy(TEMPLATE, folder / "a_quick.py")
    for name in ("b_slow.py", "c_slow.py"):
        shutil.copy(SLEEPER, folder / name)
    out = tmp_path / "out"
    argv = [sys.executable, "-m", "grader", "batch", str(folder), "--out", str(out),
            "--jobs", "1", *TASK, *LIMITS_ARGS, "--step-s", "60", "--wall-s", "60",
            "--cpu-s", "60"]
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, cwd=tmp_path)
    assert proc.stderr is not None
    first = proc.stderr.readline()  # the quick one's line: the slow one is now running
    assert first.startswith("[1/3] a_quick: 0/10"), first
    time.sleep(1.0)
    # what Ctrl-C sends: SIGINT to the whole process group; a scheduler: SIGTERM
    if sig == signal.SIGINT:
        os.killpg(proc.pid, sig)
    else:
        proc.send_signal(sig)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 130, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and "interrupted: 1 graded, 2 left" in lines[0], stderr
    assert "Traceback" not in stderr and stdout == ""
    assert set(_rows(out)) == {"a_quick"}
    plan = subprocess.run([*argv, "--dry-run"], capture_output=True, text=True, timeout=60,
                          cwd=tmp_path)
    assert "a_quick: a_quick.py [already graded]" in plan.stdout
    assert "b_slow: b_slow.py [to grade]" in plan.stdout
    leftover = subprocess.run(["pgrep", "-f", str(folder)], capture_output=True, text=True)
    assert leftover.stdout == ""


@pytest.mark.parametrize("layout", ["empty", "only_notes"])
def test_an_empty_submissions_folder_is_an_error(tmp_path, capsys, layout):
    folder = tmp_path / "class"
    folder.mkdir()
    if layout == "only_notes":
        (folder / "README.txt").write_text("hi")
    assert cli.main(["batch", str(folder), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert "no submissions in" in err and str(folder) in err
    assert not (tmp_path / "out").exists()
