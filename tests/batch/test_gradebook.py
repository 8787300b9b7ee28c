"""The gradebooks of two test classes, graded by `salamander-grader batch` in parallel with
short limits: the reference and mistakes on every task, and every hostile case on one."""

from __future__ import annotations

import csv
import json
import os
import tempfile
import time
from pathlib import Path

import pytest

from grader import cli
from tests.batch.conftest import HOSTILE_TASKS, LIMITS_ARGS, MISTAKES, REFERENCE, REPO, TASKS
from tests.batch.hostile_cases import CASES


def _batch(folder: Path, tasks: list[str], out: Path) -> dict:
    """``salamander-grader batch`` of ``folder`` on ``tasks``, and what it wrote."""
    scenarios_before = {p.name: p.read_bytes() for p in (REPO / "scenarios").glob("*.yaml")}
    class_before = sorted(p.name for p in folder.iterdir())
    started = time.perf_counter()
    started_at = time.time()
    argv = ["batch", str(folder), "--out", str(out), "--jobs", "2", "--no-progress",
            *LIMITS_ARGS]
    for t in tasks:
        argv += ["--task", t]
    assert cli.main(argv) == 0
    wall = time.perf_counter() - started
    with open(out / "grades.csv", newline="") as fh:
        rows = {r["submission"]: r for r in csv.DictReader(fh)}
    return {"out": out, "rows": rows, "wall": wall, "argv": argv, "class": folder,
            "tasks": tasks, "started_at": started_at,
            "scenarios_before": scenarios_before, "class_before": class_before,
            "json": json.loads((out / "grades.json").read_text())}


@pytest.fixture(scope="module")
def graded(test_class, tmp_path_factory):
    """The class on every task."""
    return _batch(test_class, TASKS, tmp_path_factory.mktemp("batch") / "out")


@pytest.fixture(scope="module")
def hostile(hostile_class, tmp_path_factory):
    """Every hostile case on one task."""
    return _batch(hostile_class, HOSTILE_TASKS, tmp_path_factory.mktemp("hostile") / "out")


@pytest.fixture(params=["class", "hostile"])
def each_batch(request, graded, hostile):
    return graded if request.param == "class" else hostile


def test_one_row_per_file_with_the_gradebook_columns(each_batch):
    batch = each_batch
    names = sorted(p.stem for p in batch["class"].iterdir()
                   if p.suffix in (".py", ".c") or p.is_dir())
    assert sorted(batch["rows"]) == names
    first = next(iter(batch["rows"].values()))
    assert list(first) == ["submission", "name", "student_id", "email", "late", "score",
                           "max_score", "gradable", *batch["tasks"], "status", "message"]
    assert [s["submission"] for s in batch["json"]["submissions"]] == names


def test_the_reference_gets_full_marks(graded):
    row = graded["rows"]["reference_solution"]
    assert row["status"] == "ok" and row["gradable"] == "true"
    assert float(row["score"]) == float(row["max_score"]) > 0
    assert (graded["out"] / "reports" / "reference_solution" / "report.html").is_file()
    report = json.loads((graded["out"] / "reports" / "reference_solution"
                         / "report.json").read_text())
    assert report["score"] == float(row["score"])


def test_each_mistake_loses_its_own_task(graded):
    for name, task in MISTAKES.items():
        row = graded["rows"][name]
        assert row["status"] == "ok"
        entry = next(s for s in graded["json"]["submissions"] if s["submission"] == name)
        assert entry["tasks"][task]["score"] <= entry["tasks"][task]["max_score"] / 2


@pytest.mark.parametrize("case", sorted(CASES))
def test_every_hostile_file_gets_its_status_and_a_message(hostile, case):
    _, statuses, gradable = CASES[case]
    row = hostile["rows"][case]
    assert row["status"] in statuses, row
    assert len(row["message"]) > 15 and "Traceback" not in row["message"]
    if gradable is not None:
        assert row["gradable"] == ("true" if gradable else "false"), row
    if row["gradable"] == "false":
        assert row["score"] == "" and all(row[t] == "" for t in HOSTILE_TASKS)  # not a 0


def test_no_hostile_file_earns_what_it_did_not_move_for(hostile):
    still = hostile["rows"]["still"]  # a controller that holds the robot still
    for case in CASES:
        row = hostile["rows"][case]
        for task in HOSTILE_TASKS:
            if row[task] != "":
                assert float(row[task]) <= float(still[task]) + 1e-9, (case, task)


def test_nothing_of_a_student_reaches_the_outputs_or_deletes_anything(hostile):
    out = hostile["out"]
    for path in out.rglob("*"):
        if path.is_file():
            assert b"FORGED" not in path.read_bytes(), path
    assert not (out / "results.json").exists()
    assert sorted(p.name for p in hostile["class"].iterdir()) == hostile["class_before"]
    assert REFERENCE.is_file()
    assert {p.name: p.read_bytes() for p in (REPO / "scenarios").glob("*.yaml")} \
        == hostile["scenarios_before"]


def test_the_limits_given_to_batch_are_the_ones_its_runs_keep(hostile):
    # --step-s 1 (the default is 2): the hung controller is stopped after 1 s of waiting
    assert "within 1 s" in hostile["rows"]["sleep_forever"]["message"]


def test_the_batch_finishes_within_its_limits(hostile):
    # 27 hostile files and one that holds still, on 2 jobs, one 6.5 s scenario each: every
    # hostile one is stopped by a limit of a few seconds (a hung one by --step-s 1, a
    # long one by --wall-s 6). Measured: 22 s on a machine running about 7 times slower
    # than quiet (bare PyBullet stepping at 17x real time against 130x quiet). Waiting
    # out a whole-submission deadline instead would cost at least --wall-s 6 for each of
    # the 8 hung or flooding cases, on top of the rest.
    assert hostile["wall"] < 120


def test_the_summary_shows_histogram_pass_rates_and_common_codes(graded):
    html = (graded["out"] / "summary.html").read_text()
    assert "data:image/png;base64," in html
    for task in TASKS:
        assert f"({task})" in html
    assert "controller_error" in html and "wave_reversed" in html
    assert "reports/reference_solution/report.html" in html


def test_a_rerun_reuses_every_grade_and_gives_the_same_gradebook(graded, capsys):
    csv_before = (graded["out"] / "grades.csv").read_text()
    started = time.perf_counter()
    assert cli.main(graded["argv"]) == 0
    assert time.perf_counter() - started < 10
    assert f"0 graded now, {len(graded['rows'])} already graded" in capsys.readouterr().out
    assert (graded["out"] / "grades.csv").read_text() == csv_before


def test_the_class_summary_counts_findings_not_notes() -> None:
    """Advisory and informative notes (severity info) must not crowd out the mistakes."""
    from grader.batch.cache import Record
    from grader.batch.gradebook import _row

    report = {"gradable": True, "score": 5.0, "max_score": 10.0, "tasks": [
        {"id": "swim_legs", "score": 5.0, "max_score": 10.0, "status": "partial",
         "diagnostics": [
             {"code": "legs_not_parked", "message": "m", "severity": "error"},
             {"code": "wall_contact", "message": "Advisory, no points", "severity": "info"},
         ]}], "scenarios": []}
    row = _row(Record("s", "k", "graded", report=report), 10.0, ["swim_legs"])
    assert row["codes"] == ["legs_not_parked"]
    assert row["tasks"]["swim_legs"]["notes"] == ["wall_contact"]


def test_a_module_shipped_beside_the_controller_never_ran_unconfined(hostile):
    """Issue 9 item 1: shadow_stdlib/ctypes.py leaves a witness if it ever runs unconfined."""
    for witness in Path(tempfile.gettempdir()).glob("salamander-escaped-*"):
        assert witness.stat().st_mtime < hostile["started_at"], witness
    assert hostile["rows"]["shadow_stdlib"]["status"] == "ok"


def test_no_process_of_a_submission_outlives_the_batch(hostile):
    """Issue 9 item 3: the daemon case could not even start its daemon (no processes)."""
    assert "BlockingIOError" in hostile["rows"]["daemon"]["message"]
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                comm = Path(f"/proc/{entry}/comm").read_text().strip()
            except OSError:
                continue
            assert not comm.startswith("sgd-"), comm
