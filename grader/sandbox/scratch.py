"""The grader's temporary folders: each names its owner, and stale ones are removed.

A grader killed from outside (``kill -9``, an out-of-memory kill, a closed terminal) runs
no ``finally`` clause and leaves its temporary folders behind: a controller's working
folder, a staged submission, a batch's scratch folder. :func:`make_scratch` creates
every such folder as ``salamander-<kind>-XXXXXXXX`` in the temporary directory with an
``.owner`` file inside: the process id, the process's start time (so that a reused
process id is not taken for the owner) and the PID namespace. :func:`remove_stale` (run
once per grader process, at its first :func:`make_scratch`) removes the folders whose
owner is gone, and nothing else: only ``salamander-`` folders with an ``.owner`` file,
owned by this user, from this PID namespace, whose process is dead or is another
process now.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path

PREFIX = "salamander-"
OWNER_FILE = ".owner"
_cleaned = False


def _start_time(pid: int) -> str:
    """The start time of process ``pid`` (clock ticks since boot), "" if there is none."""
    try:
        with open(f"/proc/{pid}/stat", "rb") as fh:
            stat = fh.read()
    except OSError:
        return ""
    return stat[stat.rindex(b")") + 2 :].split()[19].decode()


def _pid_namespace() -> str:
    try:
        return str(os.stat("/proc/self/ns/pid").st_ino)
    except OSError:
        return ""


def _owner_line(pid: int) -> str:
    return f"{pid} {_start_time(pid)} {_pid_namespace()}"


def make_scratch(kind: str, parent: str | os.PathLike[str] | None = None) -> Path:
    """A new private folder ``salamander-<kind>-XXXXXXXX`` (mode 0700) that names its owner."""
    global _cleaned
    if not _cleaned:
        _cleaned = True
        remove_stale(parent)
    path = Path(tempfile.mkdtemp(prefix=f"{PREFIX}{kind}-", dir=parent))
    (path / OWNER_FILE).write_text(_owner_line(os.getpid()) + "\n", encoding="ascii")
    return path


def is_stale(path: Path) -> bool:
    """Whether ``path`` is one of our folders whose owner process is gone."""
    try:
        if not path.name.startswith(PREFIX) or path.is_symlink() or not path.is_dir():
            return False
        if path.stat().st_uid != os.geteuid():
            return False
        fields = (path / OWNER_FILE).read_text(encoding="ascii").split()
    except (OSError, UnicodeDecodeError):
        return False
    if len(fields) != 3 or not fields[0].isdigit():
        return False
    pid, started, namespace = int(fields[0]), fields[1], fields[2]
    if namespace != _pid_namespace():  # another container's: its processes are not ours
        return False
    if pid == os.getpid():
        return False
    now = _start_time(pid)
    return now == "" or now != started


def remove_stale(parent: str | os.PathLike[str] | None = None) -> list[Path]:
    """Remove the stale folders of dead graders in ``parent`` (the temporary directory)."""
    folder = Path(parent or tempfile.gettempdir())
    removed = []
    try:
        entries = [e for e in folder.iterdir() if e.name.startswith(PREFIX)]
    except OSError:
        return removed
    for entry in entries:
        if is_stale(entry):
            shutil.rmtree(entry, ignore_errors=True)
            removed.append(entry)
    return removed
