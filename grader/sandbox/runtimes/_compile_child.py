"""Bootstrap of a compile: confine this process, then run the compiler below it.

Run by the grader (:mod:`grader.sandbox.runtimes.c_compile`) as
``python -I -S -B _compile_child.py CONFINE_DIR LIMITS CC ARG...`` (LIMITS: a dict in
``marshal`` format, as hex), in its own session, stdin on ``/dev/null``, with a clean
environment and its working folder the private build folder. Standard library only.

1. confine this process with the run-time sandbox's own code
   (``_grader_confine``, imported from CONFINE_DIR), in its order: Landlock (read the
   build folder, the toolchain; write the build folder only), the user switch when the
   grader is root, the resource limits (CPU, address space, file size, processes), the
   seccomp filter; every step is inherited by the compiler and what it starts (``cc1``,
   ``as``, ``collect2``, ``ld``);
2. start the compiler as a child and stay as its supervisor: when the grader dies
   (the parent-death signal) or asks (SIGTERM), kill this whole process group, so that
   no compiler process outlives the grader;
3. exit with the compiler's status (a signal as 128 + its number).

If a confinement step fails, print one line starting with ``MARK`` and exit 70 without
running the compiler.
"""

from __future__ import annotations

import marshal
import os
import signal
import sys

MARK = "salamander-grader compile confinement failed: "
_PR_SET_PDEATHSIG = 1


def _kill_group(*_: object) -> None:
    os.killpg(0, signal.SIGKILL)


def main() -> None:
    confine_dir, limits_hex, *argv = sys.argv[1:]
    parent = os.getppid()
    sys.path.insert(0, confine_dir)
    try:
        import ctypes
        import resource  # noqa: F401  (the same: set_limits imports it)

        import _grader_confine
        import _grader_seccomp  # (imported before Landlock closes its folder)

        limits = marshal.loads(bytes.fromhex(limits_hex))
        if limits.get("confine"):
            limits["landlock"] = _grader_confine.confine(limits["confine"]["read"],
                                                         limits["confine"]["write"])
        if limits.get("run_as"):  # every file it needs is readable by that user: no
            uid, gid = limits["run_as"]  # capability is kept
            _grader_confine.become_user(int(uid), int(gid), keep_read_search=False)
        elif os.geteuid() != 0:
            _grader_confine.drop_capabilities()
        _grader_confine.set_limits(limits)
        if limits.get("seccomp"):
            _grader_seccomp.install()
    except Exception as exc:
        print(f"{MARK}{exc}", flush=True)
        os._exit(70)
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
        try:
            os.execv(argv[0], argv)
        except OSError as exc:
            print(f"{MARK}cannot run {argv[0]}: {exc.strerror}", flush=True)
        os._exit(70)
    _, status = os.waitpid(pid, 0)
    code = os.waitstatus_to_exitcode(status)
    os._exit(code if code >= 0 else 128 - code)


if __name__ == "__main__":
    main()
