"""run_autograder on a machine whose sandbox is degraded: the autograder's own files are
closed to the student's user before anything runs, a hidden set a controller could read
is refused in one line, and what did not hold is in the staff output."""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path

import pytest

from grader.config import default_scenarios_dir
from grader.distribution import autograder_run
from grader.reports.model import GradeReport
from grader.sandbox import host

root_only = pytest.mark.skipif(os.geteuid() != 0, reason="the chmod matters as root")


def autograder_root(tmp_path: Path) -> Path:
    root = tmp_path / "autograder"
    source = root / "source"
    shutil.copytree(default_scenarios_dir(), source / "scenarios")
    (root / "submission").mkdir(parents=True)
    for path in [source, *source.rglob("*")]:
        os.chmod(path, 0o755 if path.is_dir() else 0o644)  # as Gradescope unpacks it
    return root


def results(root: Path) -> dict:
    return json.loads((root / "results" / "results.json").read_text())


@root_only
def test_the_source_and_scenarios_are_private_before_any_child_runs(tmp_path, monkeypatch):
    root = autograder_root(tmp_path)
    modes = {}

    def grade(submission, config, limits):  # where a child would run: look first
        for name in ("source", "source/scenarios", "results"):
            modes[name] = (root / name).stat().st_mode & 0o777
        return GradeReport(controller="x", gradable=False, reason="r", max_score=100)

    monkeypatch.setattr(autograder_run, "_grade", grade)
    autograder_run.main(["--root", str(root), "--scenarios", str(root / "source/scenarios")])
    assert modes == {"source": 0o700, "source/scenarios": 0o700, "results": 0o700}


def test_a_hidden_set_a_controller_could_read_is_refused_in_one_line(tmp_path, monkeypatch,
                                                                      capsys):
    root = autograder_root(tmp_path)
    monkeypatch.setattr(host, "landlock_abi", lambda: 0)  # a kernel without Landlock
    monkeypatch.setattr(autograder_run.os, "geteuid", lambda: 1000)  # and not root
    called = []
    monkeypatch.setattr(autograder_run, "_grade", lambda *a: called.append(a))
    autograder_run.main(["--root", str(root), "--scenarios", str(root / "source/scenarios")])
    assert not called
    out = results(root)
    assert out["score"] == 0
    assert "refusing to grade with" in json.dumps(out)
    assert "no Landlock" in capsys.readouterr().out


def test_the_staff_output_says_what_of_the_sandbox_did_not_hold(tmp_path, monkeypatch,
                                                                 capsys):
    root = autograder_root(tmp_path)
    notes = ["no PID namespace (unshare refused: Operation not permitted): ...",
             "no file confinement (Landlock: Landlock is not available in this kernel)"]

    def grade(submission, config, limits):
        return GradeReport(controller="salamander.py", max_score=100, scenarios=[
            {"scenario": "a", "confinement": notes}, {"scenario": "b", "confinement": notes}])

    monkeypatch.setattr(autograder_run, "_grade", grade)
    autograder_run.main(["--root", str(root), "--scenarios", str(root / "source/scenarios")])
    out = capsys.readouterr().out
    assert "sandbox: degraded on this machine" in out
    assert out.count("no PID namespace") == 1 and out.count("no file confinement") == 1
    assert "no PID namespace" not in json.dumps(results(root))  # staff only

    monkeypatch.setattr(autograder_run, "_grade", lambda *a: GradeReport(
        controller="salamander.py", max_score=100, scenarios=[{"scenario": "a"}]))
    autograder_run.main(["--root", str(root), "--scenarios", str(root / "source/scenarios")])
    assert "sandbox: complete" in capsys.readouterr().out


@root_only
def test_in_dockers_capabilities_a_submission_is_graded_and_staff_told_why_degraded(
        tmp_path):
    """Gradescope's container for real (Docker's capability set, so no namespaces), on a
    submission that is quick to grade: a syntax error, not gradable, its line named;
    never "exited with code 70"; the staff output says what did not hold."""
    import subprocess

    from tests.sandbox import degraded

    why = degraded.simulation_works(docker_caps=True)
    python = degraded.reachable_python()
    if why or not python:
        pytest.skip(why or "no system Python of this version to make a venv open to all")
    root = Path(tempfile.mkdtemp(prefix="grader-test-autograder-"))
    try:
        os.chmod(root, 0o755)
        root = autograder_root(root)
        (root / "submission" / "salamander.py").write_text(
            "from controller import Robot\nrobot = Robot(\n")
        proc = subprocess.run(
            [python, "-m", "grader.distribution.autograder_run", "--root", str(root),
             "--scenarios", str(root / "source" / "scenarios")],
            capture_output=True, text=True, timeout=300,
            preexec_fn=degraded.preexec(docker_caps=True))
        out = results(root)
    finally:
        shutil.rmtree(root.parent, ignore_errors=True)
    assert proc.returncode == 0, proc.stderr[-2000:]
    text = json.dumps(out)
    assert "SyntaxError" in text and "code 70" not in text, text[:2000]
    assert "sandbox: degraded on this machine" in proc.stdout
    assert "no PID namespace" in proc.stdout
