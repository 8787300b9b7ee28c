"""`salamander-grader check` as a user runs it: exit codes, outputs, usage errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
TEMPLATE = ROOT / "student_template" / "salamander.py"
REFERENCE = ROOT / "reference" / "salamander_reference.py"
#: a bench-only task keeps these runs to a second or two
QUICK = ["--task", "swim_legs", "--quiet"]


def check(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "grader", "check", *args], cwd=cwd,
                          capture_output=True, text=True, timeout=300)


def test_reference_passes_fail_under_and_writes_every_output(tmp_path: Path) -> None:
    out = check(str(REFERENCE), *QUICK, "--fail-under", "10", "--json", str(tmp_path / "r.json"),
                "--junit", str(tmp_path / "r.xml"), "--report", str(tmp_path / "report"))
    assert out.returncode == 0, out.stderr
    assert "swim_legs" in out.stdout and "10/10" in out.stdout
    data = json.loads((tmp_path / "r.json").read_text())
    for key in ("controller", "score", "max_score", "gradable", "tasks", "scenarios",
                "assignment", "grader_version", "wall_time_s"):
        assert key in data, key
    assert data["score"] == data["max_score"] == 10
    assert (tmp_path / "report" / "report.html").stat().st_size > 10_000
    assert "<testcase" in (tmp_path / "r.xml").read_text()
    assert not out.stderr.strip()  # nothing from PyBullet or our internals


def test_template_is_graded_not_failed_and_fail_under_exits_1(tmp_path: Path) -> None:
    out = check(str(TEMPLATE), *QUICK, "--fail-under", "1", "--json", str(tmp_path / "t.json"))
    assert out.returncode == 1
    assert "below --fail-under" in out.stderr
    data = json.loads((tmp_path / "t.json").read_text())
    assert data["gradable"] is True and data["score"] == 0
    assert data["tasks"][0]["diagnostics"][0]["code"] == "no_motion"


def test_a_syntax_error_is_not_graded_which_is_not_a_zero(tmp_path: Path) -> None:
    bad = tmp_path / "broken.py"
    bad.write_text("from controller import Robot\nrobot = Robot(\n")
    out = check(str(bad), *QUICK, "--json", str(tmp_path / "b.json"))
    assert out.returncode == 1
    assert "NOT GRADED" in out.stdout
    data = json.loads((tmp_path / "b.json").read_text())
    assert data["gradable"] is False and "broken.py" in data["reason"]
    assert "line 2" in data["reason"] or "line 3" in data["reason"]


@pytest.mark.parametrize(("args", "message"), [
    (["missing.py"], "controller file not found: missing.py"),
    ([str(TEMPLATE), "--task", "flying"], "unknown task flying"),
    ([str(TEMPLATE), "--scenarios", "no/such/dir"], "--scenarios: not a folder"),
    ([str(TEMPLATE), "--jobs", "0"], "--jobs must be 1 or more"),
    ([str(TEMPLATE), "--step-s", "0"], "--step-s must be positive, not 0"),
    ([str(TEMPLATE), "--memory-mb", "-5"], "--memory-mb must be positive, not -5"),
])
def test_usage_errors_exit_2_with_one_clear_line(args: list[str], message: str) -> None:
    out = check(*args)
    assert out.returncode == 2
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and message in lines[0], out.stderr
    assert "Traceback" not in out.stderr


def test_limit_options_reach_the_controller_runs(tmp_path: Path) -> None:
    hung = ROOT / "tests" / "controllers" / "endings" / "sleep_forever.py"
    out = check(str(hung), *QUICK, "--step-s", "1", "--json", str(tmp_path / "h.json"))
    data = json.loads((tmp_path / "h.json").read_text())
    (diagnostic,) = data["tasks"][0]["diagnostics"]
    assert diagnostic["code"] == "controller_timeout"
    assert "within 1 s" in diagnostic["message"]  # not the default 2 s
    assert out.returncode == 0  # graded (it ran before it hung): a low score, not an error


def test_a_bad_scenario_file_names_the_file_and_the_key(tmp_path: Path) -> None:
    (tmp_path / "swim.yaml").write_text(
        "world: swim_open_water\nduration_s: 5\nfeeds: [swim_legs]\ncolour: blue\n")
    out = check(str(TEMPLATE), "--scenarios", str(tmp_path), "--quiet")
    assert out.returncode == 2
    assert "swim.yaml" in out.stderr and "colour" in out.stderr
    assert "Traceback" not in out.stderr


def test_a_scenario_set_that_cannot_show_a_part_is_a_usage_error(tmp_path: Path) -> None:
    for f in (ROOT / "scenarios").glob("bench_*.yaml"):
        (tmp_path / f.name).write_text(f.read_text())
    out = check(str(TEMPLATE), "--scenarios", str(tmp_path), "--quiet")
    assert out.returncode == 2
    assert "swims_forward" in out.stderr and "weight" in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1 and "Traceback" not in out.stderr
