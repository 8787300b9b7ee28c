"""The grader's own forked helpers (a confined compile or tool run, the namespace probe)
take no Ctrl-C meant for the grader: the terminal signals the whole foreground group, and
one that reached such a child before it left the group (``setsid``) printed a traceback
under the grader's line, or left a copy of the grader running with its output open."""

from __future__ import annotations

import os
import signal

from grader.sandbox import forking
from grader.sandbox.runtimes import c_compile


def test_a_ctrl_c_that_reaches_the_child_before_its_session_is_dropped() -> None:
    before = signal.pthread_sigmask(signal.SIG_BLOCK, [])
    read, write = os.pipe()
    pid = forking.fork_held()
    if pid == 0:  # the child: the terminal's Ctrl-C arrives now, then it leaves the group
        code = 3
        try:
            os.close(read)
            os.kill(os.getpid(), signal.SIGINT)
            os.setsid()
            forking.release_in_child()
            os.write(write, b"survived")
            code = 0
        finally:
            os._exit(code)
    os.close(write)
    said = os.read(read, 100)
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0 and said == b"survived"
    assert signal.pthread_sigmask(signal.SIG_BLOCK, []) == before  # the grader's as it was


def test_a_ctrl_c_in_a_tool_runs_window_before_its_session_changes_nothing(tmp_path,
                                                                             monkeypatch):
    """run_compiler's child, sent SIGINT just before its setsid (as the terminal's Ctrl-C
    to the group would), still runs its program and reports it as it ended."""
    real_setsid = os.setsid

    def interrupted_setsid() -> None:
        os.kill(os.getpid(), signal.SIGINT)  # (only the forked child calls setsid here)
        real_setsid()

    monkeypatch.setattr(c_compile.os, "setsid", interrupted_setsid)
    ran = c_compile.run_compiler(["/bin/sh", "-c", "echo ran"], tmp_path, cwd=tmp_path,
                                 read_paths=c_compile.toolchain_read_paths("/bin/sh"),
                                 run_as=None, bounds=c_compile.Bounds(wall_s=20.0),
                                 env={"PATH": "/usr/bin:/bin"})
    assert ran.returncode == 0, ran.output
    assert "ran" in ran.output and "Traceback" not in ran.output
