"""Confinement of a controller child: limits, Landlock, user switch, seccomp.

Standard library only. :func:`confine_process` is the one entry point: "confine this
process as the limits say", called by ``_grader_child.py`` before anything of the
student's is importable, and usable before an ``exec`` of a compiled controller (every
step below is inherited across ``execve``). In this order:

1. **Landlock** (Linux 5.13+, :func:`confine`): this process and everything it starts
   can read (and execute) only beneath the ``read`` paths the grader passed (the Python
   installation, the ``controller`` module's folder, the student's own folder, system
   libraries), write, create and delete only beneath the ``write`` paths (its working
   folder), open no TCP connection and bind no TCP port (ABI 4+), send no signal to and
   reach no abstract socket of a process outside its sandbox, the grader included
   (ABI 6+). Files the grader opened before (the pipes, the log) stay usable.
2. as root, **become an unprivileged user** for good (:func:`become_user`); otherwise
   drop every capability (those a user namespace gave);
3. the **resource limits** (:func:`set_limits`): after the user switch, so that the
   process limit counts that user's processes and an ``exec`` is not refused for it;
4. the **seccomp** filter of ``_grader_seccomp.py`` (no sockets, no namespaces, ...),
   with ``no_new_privs``;
5. the **parent-death signal**: if the supervisor above it dies, this process is killed.

What a kernel lacks is returned (the grader reports a degraded confinement), never
silently skipped; a step that fails where it must not (the user switch) raises.
Why not rely on permissions: the grader, and so the child, usually runs as the TA's own
user, who can read everything a student would like to read.
"""

from __future__ import annotations

import ctypes
import os

_SYS_CREATE_RULESET = 444  # the same numbers on every architecture (new syscalls)
_SYS_ADD_RULE = 445
_SYS_RESTRICT_SELF = 446
_CREATE_RULESET_VERSION = 1
_RULE_PATH_BENEATH = 1
_PR_SET_NO_NEW_PRIVS = 38

# access rights (linux/landlock.h)
_EXECUTE = 1 << 0
_WRITE_FILE = 1 << 1
_READ_FILE = 1 << 2
_READ_DIR = 1 << 3
_REMOVE_DIR = 1 << 4
_REMOVE_FILE = 1 << 5
_MAKE_CHAR = 1 << 6
_MAKE_DIR = 1 << 7
_MAKE_REG = 1 << 8
_MAKE_SOCK = 1 << 9
_MAKE_FIFO = 1 << 10
_MAKE_BLOCK = 1 << 11
_MAKE_SYM = 1 << 12
_REFER = 1 << 13  # ABI 2
_TRUNCATE = 1 << 14  # ABI 3
_IOCTL_DEV = 1 << 15  # ABI 5
_NET_BIND_TCP = 1 << 0  # ABI 4
_NET_CONNECT_TCP = 1 << 1
_SCOPE_ABSTRACT_UNIX_SOCKET = 1 << 0  # ABI 6
_SCOPE_SIGNAL = 1 << 1

_FILE_RIGHTS = _EXECUTE | _WRITE_FILE | _READ_FILE | _TRUNCATE | _IOCTL_DEV


class _RulesetAttr(ctypes.Structure):
    _fields_ = (
        ("handled_access_fs", ctypes.c_uint64),
        ("handled_access_net", ctypes.c_uint64),
        ("scoped", ctypes.c_uint64),
    )


class _PathBeneathAttr(ctypes.Structure):
    _pack_ = 1
    _fields_ = (("allowed_access", ctypes.c_uint64), ("parent_fd", ctypes.c_int32))


def abi_version() -> int:
    """The kernel's Landlock ABI version; 0 when Landlock is unavailable."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        version = libc.syscall(_SYS_CREATE_RULESET, None, ctypes.c_size_t(0),
                               ctypes.c_uint32(_CREATE_RULESET_VERSION))
    except (OSError, AttributeError):
        return 0
    return max(int(version), 0)


def _fs_rights(abi: int) -> int:
    rights = (1 << 13) - 1  # everything of ABI 1
    if abi >= 2:
        rights |= _REFER
    if abi >= 3:
        rights |= _TRUNCATE
    if abi >= 5:
        rights |= _IOCTL_DEV
    return rights


def confine(read: list[str], write: list[str]) -> str:
    """Restrict this process to ``read`` / ``write``; "" on success, else why not."""
    abi = abi_version()
    if abi < 1:
        return "Landlock is not available in this kernel"
    libc = ctypes.CDLL(None, use_errno=True)
    handled = _fs_rights(abi)
    attr = _RulesetAttr(handled, 0, 0)
    size = 8
    if abi >= 4:
        attr.handled_access_net = _NET_BIND_TCP | _NET_CONNECT_TCP
        size = 16
    if abi >= 6:
        attr.scoped = _SCOPE_ABSTRACT_UNIX_SOCKET | _SCOPE_SIGNAL
        size = 24
    ruleset = libc.syscall(_SYS_CREATE_RULESET, ctypes.byref(attr), ctypes.c_size_t(size),
                           ctypes.c_uint32(0))
    if ruleset < 0:
        return f"Landlock ruleset refused: {os.strerror(ctypes.get_errno())}"
    try:
        read_rights = _EXECUTE | _READ_FILE | _READ_DIR
        write_rights = handled & ~(_MAKE_CHAR | _MAKE_BLOCK)
        for paths, rights in ((read, read_rights), (write, write_rights)):
            for path in paths:
                _allow(libc, ruleset, path, rights & handled)
        if libc.prctl(_PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0:
            return f"no_new_privs refused: {os.strerror(ctypes.get_errno())}"
        if libc.syscall(_SYS_RESTRICT_SELF, ruleset, ctypes.c_uint32(0)) != 0:
            return f"Landlock restriction refused: {os.strerror(ctypes.get_errno())}"
    finally:
        os.close(ruleset)
    return ""


def _allow(libc: ctypes.CDLL, ruleset: int, path: str, rights: int) -> None:
    """Allow ``rights`` beneath ``path`` (file rights only, for a file); skip if missing."""
    try:
        fd = os.open(path, os.O_PATH | os.O_CLOEXEC)
    except OSError:
        return
    try:
        if not os.path.isdir(path):
            rights &= _FILE_RIGHTS
        rule = _PathBeneathAttr(rights, fd)
        # a refused rule only means less access, never more: carry on
        try:
            libc.syscall(_SYS_ADD_RULE, ruleset, _RULE_PATH_BENEATH, ctypes.byref(rule),
                         ctypes.c_uint32(0))
        except OSError:
            pass
    finally:
        os.close(fd)


_PR_SET_KEEPCAPS = 8
_CAP_DAC_READ_SEARCH = 2
_CAPABILITY_VERSION_3 = 0x20080522


class _CapHeader(ctypes.Structure):
    _fields_ = (("version", ctypes.c_uint32), ("pid", ctypes.c_int))


class _CapData(ctypes.Structure):
    _fields_ = (("effective", ctypes.c_uint32), ("permitted", ctypes.c_uint32),
                ("inheritable", ctypes.c_uint32))


def has_capability(bit: int) -> bool:
    """Whether this process may use capability ``bit`` (it is in its permitted set).

    A container's capability set may lack one that root has elsewhere: Docker's default
    set has no CAP_DAC_READ_SEARCH, and asking ``capset`` for it is refused.
    """
    libc = ctypes.CDLL(None, use_errno=True)
    header = _CapHeader(_CAPABILITY_VERSION_3, 0)
    data = (_CapData * 2)()
    if libc.capget(ctypes.byref(header), ctypes.byref(data)) != 0:
        return False
    return bool(data[bit // 32].permitted >> (bit % 32) & 1)


def become_user(uid: int, gid: int, *, keep_read_search: bool) -> bool:
    """Switch this (root) process to ``uid``/``gid`` for good, no supplementary groups.

    Then the kernel's process limit holds (it never does for root) and the child cannot
    raise its own limits, signal root's processes or write root's files.
    ``keep_read_search`` keeps one capability, reading any file Landlock lets it read:
    the Python installation may sit where the user cannot go (``/root/.pyenv``), and
    Landlock, not the file permissions, is what limits reading then. Only pass it after
    :func:`confine` succeeded. It is kept only where this process has it (not in Docker's
    default set): the grader then made sure the installation is open to other users.
    Returns whether it was kept. Raises OSError if a step fails (the child must not go
    on).
    """
    libc = ctypes.CDLL(None, use_errno=True)
    keep_read_search = keep_read_search and has_capability(_CAP_DAC_READ_SEARCH)
    if keep_read_search and libc.prctl(_PR_SET_KEEPCAPS, 1, 0, 0, 0) != 0:
        raise OSError(ctypes.get_errno(), "prctl(PR_SET_KEEPCAPS) refused")
    os.setgroups([])
    os.setgid(gid)
    os.setuid(uid)
    if os.getuid() != uid or os.geteuid() != uid or os.getegid() != gid:
        raise OSError("the user switch did not take effect")
    header = _CapHeader(_CAPABILITY_VERSION_3, 0)
    data = (_CapData * 2)()
    if keep_read_search:
        bit = 1 << _CAP_DAC_READ_SEARCH
        data[0].effective = data[0].permitted = bit
    if libc.capset(ctypes.byref(header), ctypes.byref(data)) != 0:
        raise OSError(ctypes.get_errno(), "capset refused")
    libc.prctl(_PR_SET_KEEPCAPS, 0, 0, 0, 0)
    return keep_read_search


_PR_SET_PDEATHSIG = 1
_SIGKILL = 9


def set_limits(limits: dict, *, namespace_init: bool = False) -> None:
    """The kernel resource limits the grader asked for (``setrlimit``), and no core.

    ``namespace_init``: this process is PID 1 of a PID namespace, which the kernel spares
    the signals it has no handler for (SIGXCPU at the soft CPU limit): the hard limit,
    whose SIGKILL it cannot ignore, is then the CPU limit itself.
    """
    import resource

    def cap(which: int, soft: int, hard: int | None = None) -> None:
        hard = soft if hard is None else hard
        try:
            resource.setrlimit(which, (soft, hard))
        except (ValueError, OSError):  # above the inherited hard limit: that one stays
            pass

    cap(resource.RLIMIT_CORE, 0)
    if limits.get("cpu_s"):
        cpu = int(limits["cpu_s"])
        cap(resource.RLIMIT_CPU, cpu, cpu if namespace_init else cpu + 1)
    if limits.get("memory_bytes"):
        cap(resource.RLIMIT_AS, int(limits["memory_bytes"]))
    if limits.get("file_size_bytes"):
        cap(resource.RLIMIT_FSIZE, int(limits["file_size_bytes"]))
    if limits.get("nproc") is not None:
        cap(resource.RLIMIT_NPROC, int(limits["nproc"]))


def drop_capabilities() -> None:
    """Give up every capability (a user namespace gives its first process all of them)."""
    libc = ctypes.CDLL(None, use_errno=True)
    header = _CapHeader(_CAPABILITY_VERSION_3, 0)
    data = (_CapData * 2)()
    if libc.capset(ctypes.byref(header), ctypes.byref(data)) != 0:
        raise OSError(ctypes.get_errno(), "capset refused")


def die_with_parent(parent: int) -> None:
    """Be killed when ``parent`` (the supervisor) dies; exit now if it is already gone.

    (As PID 1 of a new PID namespace the parent is outside it and ``getppid()`` is 0.
    Until the child has reported its confinement the grader kills the whole process
    group, this process included, so the moment before this call is covered.)
    """
    libc = ctypes.CDLL(None, use_errno=True)
    libc.prctl(_PR_SET_PDEATHSIG, _SIGKILL, 0, 0, 0)
    if os.getppid() not in (parent, 0):
        os._exit(70)


def signals_left_open(supervisor: int, landlock: object) -> bool:
    """Whether nothing keeps this process's signals inside its run: no PID namespace
    (``supervisor`` 0) and no Landlock signal scope (``landlock``: the ABI, ABI 6 has
    it, or why there is none). The seccomp filter then keeps them to its own group."""
    return not supervisor and not (isinstance(landlock, int) and landlock >= 6)


def confine_process(limits: dict, *, supervisor: int = 0) -> dict[str, object]:
    """Confine this process as ``limits`` say (see the module's docstring).

    ``limits``: the grader's dict (``confine``: read/write paths, ``run_as``: (uid, gid),
    the rlimits, ``seccomp``: bool). ``supervisor``: the pid of the supervisor this
    process must not outlive (0: none). Returns what holds: ``landlock`` (the ABI, or
    why not), ``seccomp`` ("" or why not), ``uid``. Raises OSError when the user switch
    fails: the caller must then exit without running anything.
    """
    done: dict[str, object] = {}
    confined = False
    if limits.get("confine"):
        why_not = confine(limits["confine"]["read"], limits["confine"]["write"])
        confined = not why_not
        done["landlock"] = abi_version() if confined else why_not
    if limits.get("run_as"):
        uid, gid = limits["run_as"]
        done["read_search"] = become_user(int(uid), int(gid), keep_read_search=confined)
    elif os.geteuid() != 0:
        drop_capabilities()
    set_limits(limits, namespace_init=bool(supervisor))
    if limits.get("seccomp"):
        import _grader_seccomp  # (here: the grader imports this module for abi_version)

        alone = signals_left_open(supervisor, done.get("landlock"))
        done["seccomp"] = _grader_seccomp.install(os.getpid() if alone else 0)
        if alone and not done["seccomp"]:
            done["signals"] = "own process group only"
    if supervisor:
        die_with_parent(supervisor)  # again: a change of user clears it
    done["uid"] = os.getuid()
    return done
