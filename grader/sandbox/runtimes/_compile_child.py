"""The process a compile runs in: confined, then the compiler's supervisor.

:func:`supervise` runs in a child forked by the grader (:mod:`.c_compile`), in its own
session, stdin on ``/dev/null``, stdout and stderr on the grader's pipe, no other file
descriptor, its working folder the private build folder. (A fork, not a new
interpreter: the grader has every module it needs loaded already, and a Python start-up
cost a third of a compile.) It never returns:

1. confine this process with the run-time sandbox's own code (``webots/_grader_confine``),
   in its order: Landlock (read the build folder and the toolchain, write the build folder
   only), the user switch when the grader is root (no capability kept: every file the
   compile needs is readable by that user), the seccomp filter. Every step is inherited
   by the compiler and what it starts (``cc1``, ``as``, ``collect2``, ``ld``);
2. start the compiler as a child, with the resource limits (CPU, address space, file
   size, processes) set in that child, and stay as its supervisor: when the grader dies
   (the parent-death signal) or asks (SIGTERM), kill this whole process group, so that
   no compiler process outlives the grader;
3. exit with the compiler's status (a signal as 128 + its number).

If a confinement step fails, print one line starting with ``MARK`` and exit 70 without
running the compiler.
"""

from __future__ import annotations

import ctypes
import os
import resource  # noqa: F401  (loaded before Landlock: set_limits imports it)
import signal
from typing import NoReturn

from grader.sandbox.webots import _grader_confine, _grader_seccomp

MARK = "salamander-grader compile confinement failed: "
_PR_SET_PDEATHSIG = 1


def _kill_group(*_: object) -> None:
    os.killpg(0, signal.SIGKILL)


def _confine(limits: dict) -> None:
    if limits.get("confine"):
        _grader_confine.confine(limits["confine"]["read"], limits["confine"]["write"])
    if limits.get("run_as"):
        uid, gid = limits["run_as"]
        _grader_confine.become_user(int(uid), int(gid), keep_read_search=False)
    elif os.geteuid() != 0:
        _grader_confine.drop_capabilities()
    if limits.get("seccomp"):
        _grader_seccomp.install()


def supervise(limits: dict, argv: list[str], env: dict[str, str], parent: int) -> NoReturn:
    """Confine this (forked) process, run ``argv`` below it, exit with its status."""
    try:
        _confine(limits)
    except Exception as exc:  # any failure: run nothing
        os.write(1, f"{MARK}{exc}\n".encode())
        os._exit(70)
    for number in (signal.SIGINT, signal.SIGQUIT, signal.SIGCHLD, signal.SIGHUP):
        signal.signal(number, signal.SIG_DFL)  # the grader's handlers are not ours
    signal.signal(signal.SIGTERM, _kill_group)
    ctypes.CDLL(None).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
    if os.getppid() != parent:  # the grader died before the signal was asked for
        _kill_group()
    pid = os.fork()
    if pid == 0:
        # Python ignores these; the compiler must not: a file past its size limit stops
        # it, and so does a write to a grader that is gone
        for number in (signal.SIGTERM, signal.SIGPIPE, signal.SIGXFSZ):
            signal.signal(number, signal.SIG_DFL)
        try:  # the limits here, not in the supervisor: it is a copy of the grader, whose
            _grader_confine.set_limits(limits)  # address space may exceed the compiler's
            os.execve(argv[0], argv, env)
        except OSError as exc:
            os.write(1, f"{MARK}cannot run {argv[0]}: {exc.strerror}\n".encode())
        os._exit(70)
    while True:
        try:
            _, status = os.waitpid(pid, 0)
            break
        except InterruptedError:
            continue
    code = os.waitstatus_to_exitcode(status)
    os._exit(code if code >= 0 else 128 - code)
