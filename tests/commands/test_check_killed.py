"""A check killed from outside leaves no process of its own behind."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "reference" / "salamander_reference.py"


def _children(pid: int) -> set[int]:
    """The processes whose parent is ``pid`` (from /proc)."""
    out = set()
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        # pid (comm) state ppid ...: comm may hold spaces, so split after its ')'
        if int(stat.rsplit(")", 1)[1].split()[1]) == pid:
            out.add(int(entry.name))
    return out


def _descendants(pid: int) -> set[int]:
    out, todo = set(), [pid]
    while todo:
        for child in _children(todo.pop()):
            if child not in out:
                out.add(child)
                todo.append(child)
    return out


def _alive(pid: int) -> bool:
    try:
        state = (Path("/proc") / str(pid) / "stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _start_check(tmp_path: Path, *options: str, **popen: object
                 ) -> tuple[subprocess.Popen, set[int]]:
    """A check of the reference with ``options``, once its two workers are up: the
    process and the workers."""
    proc = subprocess.Popen([sys.executable, "-m", "grader", "check", str(REFERENCE),
                             "--quiet", "--jobs", "2", *options], cwd=tmp_path, **popen)
    workers: set[int] = set()
    deadline = time.monotonic() + 60
    while len(workers) < 2 and time.monotonic() < deadline and proc.poll() is None:
        workers = _children(proc.pid)
        time.sleep(0.02)
    assert len(workers) >= 2, "the check never started its workers"
    return proc, workers


def _assert_all_gone(pids: set[int]) -> None:
    """Within 10 s, none of ``pids`` is left (those that are get killed, so that they
    outlive no test either)."""
    deadline = time.monotonic() + 10
    while any(_alive(p) for p in pids) and time.monotonic() < deadline:
        time.sleep(0.05)
    left = [p for p in pids if _alive(p)]
    for p in left:
        os.kill(p, signal.SIGKILL)
    assert not left, f"processes outlived the check: {left}"


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Linux's /proc")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGKILL])
def test_a_killed_check_takes_its_scenario_workers_with_it(tmp_path, sig) -> None:
    """The grader's pool workers would otherwise wait for work forever once it is gone
    (it cannot shut its pool down when it is killed); their controllers go with them."""
    proc, _ = _start_check(tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(0.3)  # the scenarios under way: controllers running too
    processes = _descendants(proc.pid)
    os.kill(proc.pid, sig)
    proc.wait(timeout=30)
    _assert_all_gone(processes)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Linux's /proc")
@pytest.mark.parametrize("after_s", [0.0, 0.1, 0.2, 0.3, 0.5])
def test_ctrl_c_stops_a_check_with_one_line_and_nothing_left(tmp_path, after_s) -> None:
    """Ctrl-C at a terminal reaches every process of the foreground group: the workers
    ignore it (the one that was starting printed a traceback under the grader's line),
    and the grader stops them, its queued scenarios cancelled, and says it was
    interrupted (exit 130). amphibious_course's two scenarios, a short bench run and the
    long course: one worker soon waits idle for work (an idle worker, interrupted,
    printed its traceback too)."""
    proc, _ = _start_check(tmp_path, "--task", "amphibious_course", start_new_session=True,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # the workers starting (0), the grader validating the folder and importing the
    # grading while they run, its tools forking (0.1-0.3), the scenarios running
    time.sleep(after_s)
    processes = _descendants(proc.pid)
    os.killpg(proc.pid, signal.SIGINT)  # as the terminal does
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert "Traceback" not in err, err
    assert err.strip() == "salamander-grader check: interrupted", err
    _assert_all_gone(processes)
