"""Issue 9 items 2, 3, 5 and 6: files that attack the sandbox rather than the robot.

Through `salamander-grader check` in its own process, with a time bound on the whole
command, so that a grader that hangs fails the test instead of hanging the suite.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pytest
from conftest import CONTROLLERS, FAST
from fake_simulation import FakeSimulation

from grader.episode import run_in_simulation

HOSTILE = CONTROLLERS / "hostile"
SMALL = ["--wall-s", "6", "--step-s", "1", "--startup-s", "3", "--cpu-s", "8",
         "--memory-mb", "512"]
needs_root = pytest.mark.skipif(os.geteuid() != 0, reason="the root cases need root")


def check(controller: Path, tmp_path: Path, *extra: str, bound_s: float = 90.0
          ) -> tuple[subprocess.CompletedProcess[str], dict, float]:
    out = tmp_path / "result.json"
    started = time.perf_counter()
    done = subprocess.run([sys.executable, "-m", "grader", "check", str(controller),
                           "--task", "swim_legs", "--quiet", "--jobs", "1", "--json", str(out),
                           *SMALL, *extra], capture_output=True, text=True, timeout=bound_s,
                          cwd=tmp_path)
    wall = time.perf_counter() - started
    assert done.returncode in (0, 1), done.stderr
    return done, json.loads(out.read_text()), wall


def test_a_controller_flooding_a_shrunk_pipe_ends_with_a_protocol_violation(tmp_path):
    _, result, wall = check(HOSTILE / "pipe_flood.py", tmp_path)
    statuses = {s["controller_status"] for s in result["scenarios"]}
    assert statuses == {"invalid_command"}, result["scenarios"]
    message = result["scenarios"][0]["controller_message"]
    assert "before the simulator's readings" in message
    assert wall < 60


def test_filling_the_disk_ends_with_its_own_status_quickly(tmp_path):
    """960 MB in 15 MB files: the disk limit (64 MB by default) stops it first."""
    _, result, wall = check(HOSTILE / "disk_fill.py", tmp_path, "--file-size-mb", "16")
    statuses = {s["controller_status"] for s in result["scenarios"]}
    assert statuses == {"disk_limit"}, result["scenarios"]
    assert "64 MB of disk" in result["scenarios"][0]["controller_message"]
    assert wall < 60


def test_the_disk_limit_is_an_option(tmp_path):
    episode = run_in_simulation(HOSTILE / "disk_fill.py", lambda: FakeSimulation(1.0),
                                world="fake", duration_s=1.0,
                                limits=replace(FAST, disk_mb=4, file_size_mb=16))
    assert episode.status == "disk_limit", episode.message
    assert "4 MB of disk" in episode.message


def _daemon_name(folder: Path) -> str:
    return "sgd-" + hashlib.sha256(folder.name.encode()).hexdigest()[:8]


def _running(name: str) -> list[int]:
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                if Path(f"/proc/{entry}/comm").read_text().strip() == name:
                    found.append(int(entry))
            except OSError:
                pass
    return found


@needs_root
@pytest.mark.parametrize("run_as", ["", "nobody"])
def test_a_double_forked_daemon_ends_with_its_run(tmp_path, run_as):
    """As root (the child root too, or switched to nobody with processes allowed)."""
    student = tmp_path / f"student-{run_as or 'root'}"
    student.mkdir()
    shutil.copy(HOSTILE / "daemon.py", student / "daemon.py")
    name = _daemon_name(student)
    limits = replace(FAST, run_as=run_as, max_extra_processes=5)
    try:
        episode = run_in_simulation(student / "daemon.py", lambda: FakeSimulation(0.5),
                                    world="fake", duration_s=0.5, limits=limits)
        assert episode.status == "ok", episode.message
        assert _running(name) == []
    finally:
        for pid in _running(name):
            os.kill(pid, 9)


def test_by_default_a_controller_starts_no_process_at_all(tmp_path):
    student = tmp_path / "student-default"
    student.mkdir()
    shutil.copy(HOSTILE / "daemon.py", student / "daemon.py")
    limits = replace(FAST, run_as="nobody" if os.geteuid() == 0 else "")
    episode = run_in_simulation(student / "daemon.py", lambda: FakeSimulation(0.5),
                                world="fake", duration_s=0.5, limits=limits)
    assert episode.status == "error" and "BlockingIOError" in episode.message
    assert _running(_daemon_name(student)) == []


def test_check_stages_the_file_alone_and_the_folder_stays_private(tmp_path):
    """Issue 9 item 6: `check submissions/alice.py` must not expose bob.py."""
    submissions = tmp_path / "submissions"
    submissions.mkdir()
    shutil.copy(HOSTILE / "read_folder.py", submissions / "alice.py")
    (submissions / "bob.py").write_text("# bob's work, SECRET\n")
    _, result, _ = check(submissions / "alice.py", tmp_path)
    assert result["scenarios"][0]["controller_status"] == "ok"
    assert "LISTED ['alice.py']" in result["scenarios"][0]["controller_output"]  # JSON keeps it
    assert "SECRET" not in json.dumps(result) and "bob.py" not in json.dumps(result)


@needs_root
def test_check_as_root_runs_the_controller_as_nobody(tmp_path):
    probe = tmp_path / "whoami.py"
    probe.write_text("import os\nfrom controller import Robot\nrobot = Robot()\n"
                     "if os.getuid() == 0:\n    raise SystemExit('ran as root')\n"
                     "while robot.step(32) != -1:\n    pass\n")
    _, result, _ = check(probe, tmp_path)
    assert result["scenarios"][0]["controller_status"] == "ok", result["scenarios"]

