"""What this machine gives a controller's sandbox, settled in the grader before any child.

Each run's child reports what held for it (``ControllerProcess.confinement``); some
questions must be answered before a child runs, in the grader's own process:

* can the child read the Python installation once it is another user? As root it keeps
  CAP_DAC_READ_SEARCH (Landlock, not the permissions, then limits what it reads), but a
  container may not grant it (Docker's default set does not): then every folder of the
  installation must be open to other users (:func:`check_reachable`);
* can one controller signal another job's, or the grader (:func:`signals_confined`: a PID
  namespace or Landlock's ABI 6 scopes refuse it)? Where not, a batch gives every job its
  own user (:func:`free_uids`, as root) or grades one submission at a time;
* could the controller read a scenario set it must not see
  (:func:`readable_by_controller`)?

:class:`SandboxError` is the grader's failure to set up a sandbox: never the student's.
"""

from __future__ import annotations

import contextlib
import functools
import os
import stat
from collections.abc import Iterable
from pathlib import Path

from grader.sandbox.webots import _grader_confine

#: candidate uids for per-job users (as root): below 65536, so that a container whose
#: users are remapped (16-bit ranges) has them too, and outside the usual system and
#: login ranges and systemd's dynamic users (61184-65519)
_JOB_UID_BASE = 47_000
_JOB_UID_COUNT = 2_000


class SandboxError(Exception):
    """The controller's sandbox could not be set up or did not start: a failure of the
    grader or of the machine, reported as such (never as the student's ending)."""


@functools.cache
def landlock_abi() -> int:
    """The kernel's Landlock ABI version (0: none), as a child will find it."""
    return _grader_confine.abi_version()


@functools.cache
def has_read_search() -> bool:
    """Whether this (root) process may keep CAP_DAC_READ_SEARCH for a child it switches
    to another user."""
    return _grader_confine.has_capability(_grader_confine._CAP_DAC_READ_SEARCH)


@functools.cache
def namespaces_available() -> bool:
    """Whether a child can have its own PID namespace here (tried in a forked process)."""
    from grader.sandbox.forking import fork_held, release_in_child
    from grader.sandbox.webots import _grader_namespaces

    pid = fork_held()  # (see there: the terminal's Ctrl-C stays the grader's)
    if pid == 0:  # pragma: no cover - the child only tries, and says by its exit code
        code = 1
        try:
            os.setsid()
            release_in_child()
            code = 0 if _grader_namespaces.can_unshare() else 1
        finally:
            os._exit(code)
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status) == 0


def signals_confined(confine_files: bool = True, isolate: bool = True) -> bool:
    """Whether a controller can signal nothing outside its own run: a PID namespace, or
    Landlock's signal scope (ABI 6)."""
    return (isolate and namespaces_available()) or (confine_files and landlock_abi() >= 6)


def _uid_in_use(uid: int) -> bool:
    import grp
    import pwd

    try:
        pwd.getpwuid(uid)
        return True
    except KeyError:
        pass
    try:
        grp.getgrgid(uid)
        return True
    except KeyError:
        pass
    return False


def free_uids(count: int) -> list[int]:
    """``count`` user ids (each also a free group id) no account, group or process uses:
    one per concurrent batch job, so that no job's controller can signal, read or write
    another's. ValueError when there are not enough."""
    busy: set[int] = set()
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            with contextlib.suppress(OSError):
                busy.add(os.stat(f"/proc/{entry}").st_uid)
    uids = []
    for uid in range(_JOB_UID_BASE, _JOB_UID_BASE + _JOB_UID_COUNT):
        if uid not in busy and not _uid_in_use(uid):
            uids.append(uid)
            if len(uids) == count:
                return uids
    raise ValueError(f"no {count} free user ids in {_JOB_UID_BASE}-"
                     f"{_JOB_UID_BASE + _JOB_UID_COUNT - 1} for the batch's jobs")


def _unreachable(path: Path) -> Path | None:
    """The first folder down to ``path`` that other users cannot enter, else None."""
    try:
        resolved = path.resolve()
        for folder in [*reversed(resolved.parents), resolved]:
            if folder.is_dir() and not folder.stat().st_mode & stat.S_IXOTH:
                return folder
    except OSError:
        return None
    return None


def check_reachable(paths: Iterable[Path], run_as: str, why: str) -> None:
    """SandboxError unless other users can enter every folder down to each of ``paths``
    (what a child switched to ``run_as`` must read, without a capability to read more).
    ``why``: the reason the child has no such capability, for the message."""
    for path in paths:
        folder = _unreachable(path)
        if folder is not None:
            raise SandboxError(
                f"cannot run controllers as {run_as!r}: {path} is inside {folder}, which "
                f"other users cannot enter, and {why} (open it to others, e.g. "
                f"chmod o+x {folder}, or install the grader where all users can read it)")


def readable_by_controller(folder: Path, *, other_user: bool) -> Path | None:
    """A file of ``folder`` a controller without Landlock could read, else None.

    ``other_user``: the controller runs as another user than the grader (root switched
    it); then only what is open to other users is readable. Otherwise it is the grader's
    own user and reads everything the grader can.
    """
    files = sorted(p for p in Path(folder).rglob("*") if p.is_file())
    if not other_user:
        return files[0] if files else Path(folder)
    for path in files:
        if _unreachable(path.parent) is None and path.stat().st_mode & stat.S_IROTH:
            return path
    return None


def hidden_set_exposed(folder: Path, confine_files: bool, run_as: str,
                       what: str = "the scenario set") -> str:
    """Why a controller could read ``folder`` ("" if it cannot): a scenario set, or a
    class's submissions (``what`` names it in the sentence).

    Landlock keeps every controller out of it; without Landlock only the permissions do,
    and only for a controller that runs as another user (the grader is root)."""
    if confine_files and landlock_abi() > 0:
        return ""
    other_user = os.geteuid() == 0 and bool(run_as)
    exposed = readable_by_controller(folder, other_user=other_user)
    if exposed is None:
        return ""
    if other_user:
        return (f"this machine has no Landlock and {exposed} is readable by other users, "
                f"so a controller could read {what}: make it private "
                f"(chmod -R go-rwx {folder}) or grade on a kernel with Landlock (Linux 5.13+)")
    return (f"this machine has no Landlock and the controllers would run as your own user, "
            f"who can read {folder}: grade as root (controllers then run as another user) "
            f"with {what} private, or on a kernel with Landlock (Linux 5.13+)")


#: the folders every user may write, where a controller without Landlock leaves files
SHARED_WRITABLE = ("/tmp", "/var/tmp", "/dev/shm")


def clear_user(uid: int, shared: tuple[str, ...] = SHARED_WRITABLE) -> int:
    """Kill every process of ``uid`` and remove what it left in the folders every user
    may write: a batch job's own user, before another job (another student) gets it.
    Returns how many processes were signalled. Links are removed, never followed."""
    import shutil
    import signal

    killed = 0
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                if os.stat(f"/proc/{entry}").st_uid == uid:
                    os.kill(int(entry), signal.SIGKILL)
                    killed += 1
            except OSError:
                pass
    for folder in shared:
        try:
            entries = list(os.scandir(folder))
        except OSError:
            continue
        for item in entries:
            with contextlib.suppress(OSError):
                if item.stat(follow_symlinks=False).st_uid != uid:
                    continue
                if item.is_dir(follow_symlinks=False):
                    shutil.rmtree(item.path, ignore_errors=True)
                else:
                    os.unlink(item.path)
    return killed
