"""Issue 9 item 8: a killed grader's temporary folders are removed by the next run,
and only those: ours, whose owner process is gone."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
from pathlib import Path

from grader.sandbox import scratch

MAKE = ("import sys, time; from grader.sandbox.scratch import make_scratch\n"
        "print(make_scratch('run', sys.argv[1]), flush=True); time.sleep(60)\n")


def _killed_grader_folder(parent: Path) -> Path:
    """A folder left by a grader killed with SIGKILL (no clean-up ran)."""
    proc = subprocess.Popen([sys.executable, "-c", MAKE, str(parent)], stdout=subprocess.PIPE,
                            text=True)
    path = Path(proc.stdout.readline().strip())
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    (path / "work").mkdir()
    (path / "work" / "controller.log").write_text("left behind")
    return path


def test_the_next_run_removes_a_killed_graders_folders_and_nothing_else(tmp_path,
                                                                         monkeypatch):
    stale = _killed_grader_folder(tmp_path)
    foreign = tmp_path / "salamander-run-foreign"  # not ours: no owner file
    foreign.mkdir()
    unrelated = tmp_path / "other-tool-123"
    unrelated.mkdir()
    reused = tmp_path / "salamander-run-reused"  # owner pid alive but another process now
    reused.mkdir()
    (reused / ".owner").write_text(f"{os.getppid()} 1 {scratch._pid_namespace()}\n")
    monkeypatch.setattr(scratch, "_cleaned", False)  # as in a new grader process
    live = scratch.make_scratch("run", tmp_path)  # the next run's first folder
    assert not stale.exists() and not reused.exists()
    assert live.exists() and foreign.exists() and unrelated.exists()


def test_a_folder_of_another_pid_namespace_is_left_alone(tmp_path):
    other = tmp_path / "salamander-run-container"
    other.mkdir()
    (other / ".owner").write_text("999999 1 4026531000\n")
    assert scratch.remove_stale(tmp_path) == [] and other.exists()
