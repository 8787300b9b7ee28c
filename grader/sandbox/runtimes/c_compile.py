"""Running the C compiler on a student's files: confined, bounded, and never outliving us.

A compile reads untrusted files, so it is treated like a run (see the threat model in
docs/teaching-assistants.md). :func:`run_compiler` forks a child that applies the
run-time sandbox's own confinement (``webots/_grader_confine.py``, see
``_compile_child.py``) and then starts the compiler below it:

* its own session and process group, stdin on ``/dev/null``, no controlling terminal
  (``#include "/dev/stdin"`` or ``"/dev/tty"`` reads nothing from a TA's terminal);
* Landlock: read only the private build folder (the student's sources, copies of our
  headers and library) and the toolchain; write only the build folder;
* as root, the unprivileged user (``nobody``): without Landlock the compiler then reads
  only what every user may read;
* rlimits: CPU per process, address space (a macro bomb, ``#include "/dev/zero"``), file
  size (``.skip 0x30000000``), processes;
* the seccomp filter of the run (no sockets, no namespaces, no tracing);
* a wall-clock timeout, after which the whole process group is killed (cc1, as, collect2,
  ld), as it is after every compile for stragglers; a bound on the output kept.
"""

from __future__ import annotations

import contextlib
import os
import select
import signal
import time
from dataclasses import dataclass
from pathlib import Path

from grader.sandbox.forking import fork_held, release_in_child
from grader.sandbox.runtimes import _compile_child

#: what every compile may read besides its build folder: the toolchain and the C
#: library's files (world-readable system folders; never /tmp, /home, /root, /opt,
#: /autograder, where submissions, references and hidden scenarios live)
TOOLCHAIN_READ_PATHS = ("/usr", "/lib", "/lib64", "/lib32", "/libx32", "/bin",
                        "/etc/ld.so.cache", "/dev/null")
#: confine with Landlock where the kernel has it; tests set it False to see what holds
#: on a kernel without (the child then does what it does when Landlock is missing)
LANDLOCK = True


@dataclass(frozen=True)
class Bounds:
    """What one compile may use."""

    #: wall-clock seconds for the whole compile
    wall_s: float = 30.0
    #: CPU seconds of each compiler process
    cpu_s: int = 30
    #: address space of each compiler process (bytes); the C reference needs a fifth of it,
    #: and Gradescope's container has 768 MB in all
    memory_bytes: int = 512 * 1024 * 1024
    #: largest file a compiler process may write (bytes): objects, the program
    file_size_bytes: int = 64 * 1024 * 1024
    #: processes the compile may run besides the ones its user had when it started (a
    #: compile runs five; the rest is room for a batch's other jobs of the same user)
    processes: int = 64
    #: bytes of compiler output kept (the rest is read and dropped)
    output_bytes: int = 64 * 1024


@dataclass(frozen=True)
class CompilerRun:
    """How a compile ended."""

    #: the compiler driver's exit status (128 + N: killed by signal N); None: timed out
    returncode: int | None
    #: what it printed (stdout and stderr), at most ``Bounds.output_bytes`` of it
    output: str
    #: bytes of output dropped beyond the bound
    dropped: int = 0
    #: why the confinement could not be set up (our problem, never the student's)
    confinement_failed: str = ""


def toolchain_read_paths(cc: str) -> list[str]:
    """The toolchain's folders: the system's, and the compiler's own prefix if elsewhere."""
    paths = list(TOOLCHAIN_READ_PATHS)
    real = Path(os.path.realpath(cc))
    if not any(real.is_relative_to(p) for p in TOOLCHAIN_READ_PATHS if p != "/dev/null"):
        paths.append(str(real.parent.parent))  # /opt/gcc-13/bin/gcc: /opt/gcc-13
    return paths


def _user_process_count(uid: int) -> int:
    count = 0
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            with contextlib.suppress(OSError):
                if os.stat(f"/proc/{entry}").st_uid == uid:
                    count += 1
    return count


def run_compiler(argv: list[str], build_dir: Path, *, cwd: Path, read_paths: list[str],
                 run_as: tuple[int, int] | None, bounds: Bounds,
                 env: dict[str, str]) -> CompilerRun:
    """Run ``argv`` (the compiler and its arguments) in ``cwd``, confined and bounded: it
    may read ``read_paths`` and ``build_dir``, and write ``build_dir`` only."""
    uid = run_as[0] if run_as else os.getuid()
    limits: dict[str, object] = {
        "cpu_s": bounds.cpu_s,
        "memory_bytes": bounds.memory_bytes,
        "file_size_bytes": bounds.file_size_bytes,
        "nproc": _user_process_count(uid) + bounds.processes,
        "seccomp": True,
    }
    if LANDLOCK:
        limits["confine"] = {"read": [*read_paths, str(build_dir)],
                             "write": [str(build_dir), "/dev/null"]}
    if run_as:
        limits["run_as"] = list(run_as)
    read_end, write_end = os.pipe()
    null = os.open(os.devnull, os.O_RDONLY)
    parent = os.getpid()
    pid = fork_held()  # (see there: the terminal's Ctrl-C stays the grader's)
    if pid == 0:  # the child: never returns to the grader's code
        try:
            os.setsid()
            release_in_child()
            os.dup2(null, 0)
            os.dup2(write_end, 1)
            os.dup2(write_end, 2)
            os.closerange(3, 1 << 20)
            os.chdir(cwd)
            _compile_child.supervise(limits, argv, env, parent)
        finally:
            os._exit(70)
    os.close(write_end)
    os.close(null)
    kept = bytearray()
    dropped = 0
    deadline = time.monotonic() + bounds.wall_s
    timed_out = False
    try:
        while True:
            left = deadline - time.monotonic()
            if left <= 0:
                timed_out = True
                break
            ready, _, _ = select.select([read_end], [], [], left)
            if not ready:
                continue
            chunk = os.read(read_end, 65536)
            if not chunk:  # every writer is gone: the compile is over
                break
            room = max(bounds.output_bytes - len(kept), 0)
            kept += chunk[:room]
            dropped += max(len(chunk) - room, 0)
    finally:
        # the whole group: cc1, as, collect2, ld, and anything they left behind
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(pid, signal.SIGKILL)
        os.close(read_end)
        _, status = os.waitpid(pid, 0)
    code = os.waitstatus_to_exitcode(status)
    text = kept.decode("utf-8", "replace")
    if timed_out:
        return CompilerRun(None, text, dropped)
    if code == 70 and text.startswith(_compile_child.MARK):
        return CompilerRun(code, "", 0, text[len(_compile_child.MARK):].strip())
    return CompilerRun(code, text, dropped)
