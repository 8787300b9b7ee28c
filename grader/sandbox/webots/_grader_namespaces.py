"""Namespaces of a controller child: its own PID, network, IPC and mount namespaces.

Standard library only (loaded by ``_grader_child.py`` before anything of the student's).

:func:`enter` unshares them: as root directly; as another user inside a new user
namespace that maps only that user onto itself (where the kernel lets unprivileged users
make one). Then

* **network**: the new network namespace has only a loopback device, down: no TCP, UDP
  or abstract Unix socket reaches anything outside;
* **disk**: the working folder becomes a fresh ``tmpfs`` of the size the grader allows
  (and a bounded number of files), seen by this process only: the total the controller
  can write is capped there, and :func:`supervise` tells the grader when it is full;
* **processes**: the process that will run the student's file is forked as the first
  process (PID 1) of the new PID namespace. When it ends, however it ends, the kernel
  kills every process left in that namespace, double-forked ``setsid`` daemons
  included, before its parent sees it end.

The forking parent stays outside as a small supervisor (:func:`supervise`): it runs no
student code, holds none of the protocol pipes, kills PID 1 when the grader asks
(SIGTERM), waits until the namespace is empty, writes how it ended on the supervisor
pipe and exits the same way.
"""

from __future__ import annotations

import ctypes
import os

_CLONE_NEWNS = 0x00020000
_CLONE_NEWIPC = 0x08000000
_CLONE_NEWUSER = 0x10000000
_CLONE_NEWPID = 0x20000000
_CLONE_NEWNET = 0x40000000
_MS_REC = 0x4000
_MS_PRIVATE = 0x40000
_MS_NOSUID, _MS_NODEV = 0x2, 0x4
#: at most this many files and folders in the working folder (each costs kernel memory)
MAX_INODES = 10_000


def _libc() -> ctypes.CDLL:
    return ctypes.CDLL(None, use_errno=True)


def _write(path: str, text: str) -> None:
    fd = os.open(path, os.O_WRONLY)
    try:
        os.write(fd, text.encode())
    finally:
        os.close(fd)


def _flags() -> int:
    flags = _CLONE_NEWNS | _CLONE_NEWPID | _CLONE_NEWNET | _CLONE_NEWIPC
    return flags | _CLONE_NEWUSER if os.geteuid() != 0 else flags


def can_unshare() -> bool:
    """Whether this process may enter the namespaces :func:`enter` makes. It does enter
    them: call it in a process of its own (the grader forks one to ask)."""
    return _libc().unshare(_flags()) == 0


def enter(work: str, disk_bytes: int, owner: tuple[int, int]) -> dict[str, object]:
    """Unshare the namespaces and mount the working folder; what was done, and why not.

    ``owner``: (uid, gid) the working folder belongs to (the user the child becomes).
    """
    libc = _libc()
    uid, gid = os.geteuid(), os.getegid()
    if libc.unshare(_flags()) != 0:
        return {"namespaces": f"unshare refused: {os.strerror(ctypes.get_errno())}"}
    done: dict[str, object] = {"pid_namespace": True, "network_namespace": True}
    if uid != 0:  # map the user onto itself: files keep their owner, nothing is gained
        _write("/proc/self/setgroups", "deny")
        _write("/proc/self/uid_map", f"{uid} {uid} 1")
        _write("/proc/self/gid_map", f"{gid} {gid} 1")
    if libc.mount(None, b"/", None, _MS_REC | _MS_PRIVATE, None) != 0:
        done["disk"] = f"mount namespace refused: {os.strerror(ctypes.get_errno())}"
        return done
    if disk_bytes > 0:
        options = (f"size={disk_bytes},nr_inodes={MAX_INODES},mode=0700,"
                   f"uid={owner[0]},gid={owner[1]}").encode()
        if libc.mount(b"salamander-work", work.encode(), b"tmpfs", _MS_NOSUID | _MS_NODEV,
                      options) != 0:
            done["disk"] = f"tmpfs refused: {os.strerror(ctypes.get_errno())}"
        else:
            done["disk_bytes"] = disk_bytes
            os.chdir(work)  # the current folder was the folder beneath the mount
    return done


def disk_full(work: str, disk_bytes: int) -> bool:
    """Whether the working folder's tmpfs is (about) full, in bytes or in files."""
    try:
        st = os.statvfs(work)
    except OSError:
        return False
    free = st.f_bavail * st.f_frsize
    return free < max(256 * 1024, disk_bytes // 100) or st.f_favail == 0


def supervise(child: int, fd_sup: int, work: str, disk_bytes: int) -> None:
    """The supervisor's whole life: wait for PID 1 ``child``, report, exit alike."""
    import _signal

    def stop(_signum: int, _frame: object) -> None:
        try:
            os.kill(child, _signal.SIGKILL)
        except OSError:
            pass

    _signal.signal(_signal.SIGTERM, stop)
    while True:
        try:
            _, status = os.waitpid(child, 0)
            break
        except ChildProcessError:
            status = 9
            break
    # PID 1 has been reaped: the kernel had emptied its namespace before that
    full = disk_bytes > 0 and disk_full(work, disk_bytes)
    try:
        os.write(fd_sup, f"end {status} {int(full)}\n".encode())
    except OSError:
        pass
    if os.WIFSIGNALED(status):
        sig = os.WTERMSIG(status)
        try:
            if sig not in (_signal.SIGKILL, _signal.SIGSTOP):
                _signal.signal(sig, _signal.SIG_DFL)
            os.kill(os.getpid(), sig)
        except (OSError, ValueError):
            pass
        os._exit(128 + sig)
    os._exit(os.waitstatus_to_exitcode(status) & 0xFF)
