"""Running an analysis tool (clang-tidy, ruff) on a copy of a submission, confined.

The student's files are untrusted, and a tool that reads them is treated as the compile
is (``runtimes/c_compile.py``, the threat model in docs/teaching-assistants.md): they are
copied into a fresh private folder and the tool runs there through the compile's own
confinement: its own session and process group (killed whole when it ends or times
out), stdin on ``/dev/null``, Landlock (read the copy, the tool's own install, the
toolchain and our headers; write the copy), the unprivileged user when the grader is
root and the tool is readable by it, the run's seccomp filter, limits on CPU, memory,
file size and output, and a minimal environment. Keeping the tool's reads inside the
copy where Landlock is missing is the caller's part too (clang-tidy: no include outside
the submission, no configuration or database files).
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from grader.sandbox.scratch import make_scratch

#: the most output kept (a diagnostic per line of a huge file stops here)
OUTPUT_CAP_BYTES = 256 * 1024
MEMORY_BYTES = 2 << 30


@dataclass(frozen=True)
class ToolRun:
    #: what the tool printed (stdout and stderr, capped), the copy's folder taken out
    output: str
    returncode: int | None
    #: why it did not finish ("" when it did)
    failure: str = ""


def ending(code: int | None) -> str:
    """A process's ending in words."""
    if code is not None and code < 0:
        with contextlib.suppress(ValueError):
            return f"signal {signal.Signals(-code).name}"
    return f"exit status {code}"


def _install_root(tool: Path) -> Path:
    """The folder a tool's files live in: a wheel's ``data/`` (``data/bin/clang-tidy``
    reads ``data/lib/clang/...``), else the folder of the binary itself."""
    real = tool.resolve()
    return real.parent.parent if real.parent.name == "bin" and (
        real.parent.parent / "lib").is_dir() else real.parent


def run_on_copy(command: Callable[[Path], list[str]], sources: dict[str, bytes],
                timeout_s: float, tool: Path) -> ToolRun:
    """Run ``command(folder)`` (``tool`` and its arguments) in a fresh copy of ``sources``
    (relative name -> bytes), confined as a compile is."""
    from grader.sandbox.runtimes import c_build, c_compile

    user = c_build.compile_user()
    if user is not None and not c_build.readable_by(tool.resolve(), user):
        user = None  # the grader's own user, still under Landlock and the filter
    scratch = make_scratch("tool", c_build.build_parent(user))  # removed if we are killed
    try:
        root = scratch / "t"
        work = root / "src"
        work.mkdir(parents=True)
        c_build.write_sources(work, sources)
        os.chmod(root, 0o700)  # the student's files: no other user reads them
        if user is not None:  # the tool's user enters ``scratch`` and owns its folder
            os.chmod(scratch, 0o711)
            for path in (root, *root.rglob("*")):
                os.chown(path, *user)
        bounds = c_compile.Bounds(wall_s=timeout_s, cpu_s=int(timeout_s) + 1,
                                  memory_bytes=MEMORY_BYTES, file_size_bytes=OUTPUT_CAP_BYTES,
                                  processes=16, output_bytes=OUTPUT_CAP_BYTES)
        read = [*c_compile.TOOLCHAIN_READ_PATHS, str(_install_root(tool)),
                str(c_build.INCLUDE_DIR)]
        ran = c_compile.run_compiler(
            command(work), root, cwd=work, read_paths=read, run_as=user, bounds=bounds,
            env={"PATH": "/usr/bin:/bin", "LC_ALL": "C", "LANG": "C", "HOME": str(root),
                 "TMPDIR": str(root)})
        if ran.confinement_failed:
            return ToolRun("", None, f"could not be confined: {ran.confinement_failed}")
        failure = "" if ran.returncode is not None else f"did not finish within {timeout_s:g} s"
        code = ran.returncode
        if code is not None and code > 128:  # the supervisor's 128 + N: killed by N
            code = -(code - 128)
        output = ran.output.replace(f"{work}/", "").replace(str(work), ".")
        return ToolRun(output, code, failure)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
