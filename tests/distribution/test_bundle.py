"""The students' bundle: template, grader wheel, public scenarios, README; never the
reference solution nor a hidden scenario set."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

from grader import cli
from grader.config import default_scenarios_dir
from grader.distribution.student_bundle import build_student_bundle

REPO = Path(__file__).resolve().parents[2]
REFERENCE = REPO / "reference" / "salamander_reference.py"


def test_the_bundle_holds_the_template_grader_and_public_scenarios_only(tmp_path, grader_wheel):
    bundle = build_student_bundle(tmp_path / "student.zip", wheel=grader_wheel)
    with zipfile.ZipFile(bundle) as zf:
        names = zf.namelist()
        contents = [zf.read(n) for n in names]
        wheel = next(n for n in names if n.startswith("wheels/") and n.endswith(".whl"))
        zf.extract(wheel, tmp_path)
    with zipfile.ZipFile(tmp_path / wheel) as wz:
        inner = wz.namelist()
        inner_contents = [wz.read(n) for n in inner]
    assert "README.md" in names and "salamander/salamander.py" in names
    assert (REPO / "student_template" / "salamander.py").read_bytes() in contents
    public = sorted(p.name for p in default_scenarios_dir().glob("*.yaml"))
    assert sorted(n.split("/", 1)[1] for n in names if n.startswith("scenarios/")) == public
    # the reference solution: by name and by content, in the zip and in the wheel
    for listing, blobs in ((names, contents), (inner, inner_contents)):
        assert not [n for n in listing if "salamander_reference" in n
                    or n.startswith("reference/")]
        assert REFERENCE.read_bytes() not in blobs


def test_a_hidden_scenario_set_never_reaches_the_bundle(tmp_path, grader_wheel):
    # a hidden set exists next to the public one (e.g. used for a Gradescope build) ...
    hidden = tmp_path / "hidden"
    hidden.mkdir()
    marker = b"# HIDDEN-SET-7f3a\n"
    for p in default_scenarios_dir().glob("*.yaml"):
        (hidden / f"secret_{p.name}").write_bytes(marker + p.read_bytes())
    bundle = build_student_bundle(tmp_path / "student.zip", wheel=grader_wheel)
    with zipfile.ZipFile(bundle) as zf:
        assert not [n for n in zf.namelist() if "secret_" in n]
        assert not any(marker in zf.read(n) for n in zf.namelist())


def test_bundle_through_the_cli(tmp_path, capsys, monkeypatch, grader_wheel):
    import grader.distribution.student_bundle as sb

    monkeypatch.setattr(sb, "build_wheel", lambda dest: grader_wheel)
    assert cli.main(["bundle", "--out", str(tmp_path / "s.zip")]) == 0
    assert zipfile.is_zipfile(tmp_path / "s.zip")
    assert "wrote" in capsys.readouterr().out


def test_the_bundle_ships_the_c_template_and_the_wheel_the_c_api(tmp_path, grader_wheel):
    bundle = build_student_bundle(tmp_path / "student.zip", wheel=grader_wheel)
    with zipfile.ZipFile(bundle) as zf:
        names = zf.namelist()
        assert zf.read("salamander/salamander.c") == \
            (REPO / "student_template" / "salamander.c").read_bytes()
        assert (REPO / "reference" / "salamander_reference.c").read_bytes() not in \
            [zf.read(n) for n in names]
    with zipfile.ZipFile(grader_wheel) as wz:
        inner = wz.namelist()
    for header in ("robot.h", "motor.h", "distance_sensor.h", "gps.h", "keyboard.h", "types.h"):
        assert f"grader/sandbox/runtimes/c_api/include/webots/{header}" in inner
    assert "grader/sandbox/runtimes/c_api/src/webots_api.c" in inner


COURSE_TASKS = """  swim_body_wave: {points: 30}
  swim_legs: {points: 15, tolerances: {park_angle_rad: 0.3}}
  walk_body: {}
  walk_legs: {required_gaits: [trot]}
  obstacle_avoidance: {visibility: after_due_date}
  amphibious_course: {}"""


def _course_set(tmp_path: Path) -> Path:
    """A hidden set as an instructor makes one: own scenarios, own rubric."""
    from tests.bench_only import SHIPPED_TASKS

    hidden = tmp_path / "hidden"
    hidden.mkdir()
    for p in default_scenarios_dir().glob("*.yaml"):
        (hidden / p.name).write_bytes(b"# HIDDEN-SET-7f3a\n" + p.read_bytes())
    shipped = (default_scenarios_dir() / "assignment.yaml").read_text()
    assert SHIPPED_TASKS in shipped
    (hidden / "assignment.yaml").write_text(shipped.replace(SHIPPED_TASKS, COURSE_TASKS))
    return hidden


def test_the_bundle_carries_the_courses_rubric_so_check_scores_out_of_the_same(
        tmp_path, grader_wheel):
    from grader.config import load_config
    from grader.grading import grade

    hidden = _course_set(tmp_path)
    bundle = build_student_bundle(tmp_path / "student.zip", wheel=grader_wheel,
                                  assignment=hidden)
    with zipfile.ZipFile(bundle) as zf:
        zf.extractall(tmp_path / "student")
        assert not any(b"HIDDEN-SET-7f3a" in zf.read(n) for n in zf.namelist()
                       if not n.endswith("assignment.yaml"))
        wheel = next(n for n in zf.namelist() if n.startswith("wheels/"))
    local = load_config(tmp_path / "student" / "scenarios").assignment
    course = load_config(hidden).assignment
    assert local.max_score() == course.max_score() == 110
    assert load_config().assignment.tasks["swim_body_wave"].points == 25  # the shipped one
    for tid, task in course.tasks.items():
        mine = local.tasks[tid]
        assert (mine.points, mine.weights, mine.tolerances, mine.options, mine.visibility) \
            == (task.points, task.weights, task.tolerances, task.options, task.visibility)
    assert local.tasks["swim_body_wave"].points == 30
    # and the student's check grades out of the course's points
    report = grade(REFERENCE, tmp_path / "student" / "scenarios", ["swim_legs"], jobs=1)
    assert (report.score, report.max_score) == (15.0, 15.0)
    # the grader they install grades by the course's rubric with no option at all
    target = tmp_path / "installed"
    done = subprocess.run([sys.executable, "-m", "pip", "install", "--quiet", "--no-deps",
                           "--no-index", "--target", str(target),
                           str(tmp_path / "student" / wheel)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    probe = subprocess.run(
        [sys.executable, "-c", "import grader.config as c; a = c.load_config().assignment; "
         "print(c.__file__, a.max_score(), a.tasks['walk_legs'].option('required_gaits'))"],
        capture_output=True, text=True, cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(target)})
    assert probe.returncode == 0, probe.stderr
    where, total, gaits = probe.stdout.split(" ", 2)
    assert where.startswith(str(target)) and float(total) == 110 and "trot" in gaits


def test_a_rubric_that_cannot_grade_the_public_scenarios_is_refused(tmp_path, capsys,
                                                                    monkeypatch, grader_wheel):
    import grader.distribution.student_bundle as sb

    monkeypatch.setattr(sb, "build_wheel", lambda dest: grader_wheel)
    bad = tmp_path / "assignment.yaml"
    bad.write_text((default_scenarios_dir() / "assignment.yaml").read_text().replace(
        "  swim_legs: {}", "  swim_legs: {pionts: 15}"))
    assert cli.main(["bundle", "--out", str(tmp_path / "s.zip"),
                     "--assignment", str(bad)]) == 2
    err = capsys.readouterr().err
    assert str(bad) in err and "pionts" in err and "Traceback" not in err
    assert not (tmp_path / "s.zip").exists()
