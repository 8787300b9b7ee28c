"""Running an analysis tool (clang-tidy, ruff) on a copy of a submission, bounded.

The student's files are untrusted: they are copied into a fresh folder and the tool runs
there with stdin closed, in its own process group (killed whole when it ends or times
out), with CPU, memory, output-size and core limits and a minimal environment. The tool
only reads what it is given; keeping its reads inside the copy is the caller's part
(clang-tidy: no include outside the submission, no configuration or database files).
"""

from __future__ import annotations

import contextlib
import os
import resource
import signal
import subprocess
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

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


def _limits(timeout_s: float) -> Callable[[], None]:
    def apply() -> None:  # in the child, before exec
        cpu = int(timeout_s) + 1
        resource.setrlimit(resource.RLIMIT_CPU, (cpu, cpu))
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_BYTES, MEMORY_BYTES))
        resource.setrlimit(resource.RLIMIT_FSIZE, (OUTPUT_CAP_BYTES, OUTPUT_CAP_BYTES))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
    return apply


def ending(code: int | None) -> str:
    """A process's ending in words."""
    if code is not None and code < 0:
        with contextlib.suppress(ValueError):
            return f"signal {signal.Signals(-code).name}"
    return f"exit status {code}"


def run_on_copy(command: Callable[[Path], list[str]], sources: dict[str, bytes],
                timeout_s: float) -> ToolRun:
    """Run ``command(folder)`` in a fresh copy of ``sources`` (relative name -> bytes)."""
    with tempfile.TemporaryDirectory(prefix="salamander-tool-") as tmp:
        work = Path(tmp) / "src"
        for name, data in sources.items():
            target = work / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        out_path = Path(tmp) / "out.txt"
        failure = ""
        with open(out_path, "wb") as out:
            proc = subprocess.Popen(command(work), cwd=work, stdin=subprocess.DEVNULL,
                                    stdout=out, stderr=subprocess.STDOUT,
                                    start_new_session=True, preexec_fn=_limits(timeout_s),
                                    env={"PATH": "/usr/bin:/bin", "LC_ALL": "C", "LANG": "C",
                                         "HOME": tmp, "TMPDIR": tmp})
            try:
                proc.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                failure = f"did not finish within {timeout_s:g} s"
            finally:
                with contextlib.suppress(ProcessLookupError, PermissionError):
                    os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()
        output = out_path.read_bytes()[:OUTPUT_CAP_BYTES].decode("utf-8", "replace")
        output = output.replace(f"{work}/", "").replace(str(work), ".")
        return ToolRun(output, proc.returncode, failure)
