"""A seccomp filter for a controller child: no sockets, no namespaces, no tracing.

Standard library only (loaded by ``_grader_child.py`` before anything of the student's).
:func:`install` refuses, for this process and everything it starts or executes:

* ``socket()`` of every family (``EPERM``): no TCP, no UDP, no Unix-domain socket to a
  session bus or an ssh agent outside, no netlink, no raw packets. (``socketpair()`` is
  left alone: its two ends are both inside the process.) io_uring is refused as well
  (``ENOSYS``): it can create sockets without the ``socket`` system call;
* new namespaces (``unshare``, ``setns``, ``clone`` with a namespace flag), ``mount``,
  ``ptrace`` and ``process_vm_*``, ``bpf``, ``perf_event_open``, ``userfaultfd``, the
  kernel keyring and ``open_by_handle_at`` (``EPERM``): kernel surface no controller
  needs. ``clone3`` answers ``ENOSYS``: its flags sit behind a pointer a filter cannot
  read, and the C library then falls back to ``clone``, whose flags it can;
* a system call of another architecture than the interpreter's (the 32-bit and x32
  entry points of x86-64 have other numbers): the process is killed;
* where nothing else keeps its signals inside its run (no PID namespace, no Landlock
  signal scope: ``signals_of``), a signal to any process but its own and its own
  process group (``EPERM``): ``kill(-1, SIGKILL)`` reaches no other job, and not the
  grader. ``kill``, ``tgkill`` and ``rt_(tg)sigqueueinfo`` are checked on their target,
  ``tkill``, ``pidfd_send_signal`` and ``pidfd_getfd`` refused.

The filter is a classic BPF program built here with ``ctypes``; it needs
``no_new_privs`` (set by :func:`install`) and a kernel with ``CONFIG_SECCOMP_FILTER``
(Linux 3.5+). Architectures other than x86-64 and AArch64 get no filter (the reason is
returned), never a filter with wrong numbers.
"""

from __future__ import annotations

import ctypes
import errno
import os

_PR_SET_NO_NEW_PRIVS = 38
_PR_SET_SECCOMP = 22
_SECCOMP_MODE_FILTER = 2

_LD_W_ABS = 0x20  # BPF_LD | BPF_W | BPF_ABS
_JEQ_K = 0x15  # BPF_JMP | BPF_JEQ | BPF_K
_JGE_K = 0x35  # BPF_JMP | BPF_JGE | BPF_K
_JSET_K = 0x45  # BPF_JMP | BPF_JSET | BPF_K
_RET_K = 0x06  # BPF_RET | BPF_K

_RET_ALLOW = 0x7FFF0000
_RET_KILL_PROCESS = 0x80000000
_RET_ERRNO = 0x00050000

# struct seccomp_data: int nr; __u32 arch; __u64 instruction_pointer; __u64 args[6]
_OFF_NR, _OFF_ARCH, _OFF_ARG0 = 0, 4, 16

#: every namespace flag of clone(2): CLONE_NEWNS, NEWCGROUP, NEWUTS, NEWIPC, NEWUSER,
#: NEWPID, NEWNET
_CLONE_NAMESPACES = 0x00020000 | 0x02000000 | 0x04000000 | 0x08000000 | 0x10000000 \
    | 0x20000000 | 0x40000000
_X32_SYSCALL_BIT = 0x40000000

#: machine -> (AUDIT_ARCH_*, system call numbers by name)
_ARCHES: dict[str, tuple[int, dict[str, int]]] = {
    "x86_64": (0xC000003E, {
        "socket": 41, "clone": 56, "ptrace": 101, "pivot_root": 155, "mount": 165,
        "umount2": 166, "add_key": 248, "request_key": 249, "keyctl": 250,
        "unshare": 272, "perf_event_open": 298, "open_by_handle_at": 304, "setns": 308,
        "process_vm_readv": 310, "process_vm_writev": 311, "bpf": 321, "userfaultfd": 323,
        "io_uring_setup": 425, "io_uring_enter": 426, "io_uring_register": 427,
        "clone3": 435, "kill": 62, "tkill": 200, "tgkill": 234, "rt_sigqueueinfo": 129,
        "rt_tgsigqueueinfo": 297, "pidfd_send_signal": 424, "pidfd_getfd": 438}),
    "aarch64": (0xC00000B7, {
        "socket": 198, "clone": 220, "ptrace": 117, "pivot_root": 41, "mount": 40,
        "umount2": 39, "add_key": 217, "request_key": 218, "keyctl": 219,
        "unshare": 97, "perf_event_open": 241, "open_by_handle_at": 265, "setns": 268,
        "process_vm_readv": 270, "process_vm_writev": 271, "bpf": 280, "userfaultfd": 282,
        "io_uring_setup": 425, "io_uring_enter": 426, "io_uring_register": 427,
        "clone3": 435, "kill": 129, "tkill": 130, "tgkill": 131, "rt_sigqueueinfo": 138,
        "rt_tgsigqueueinfo": 240, "pidfd_send_signal": 424, "pidfd_getfd": 438}),
}

#: system call -> the errno it gets (clone is checked on its flags, below)
_REFUSED = {
    "socket": errno.EPERM, "ptrace": errno.EPERM, "pivot_root": errno.EPERM,
    "mount": errno.EPERM, "umount2": errno.EPERM, "add_key": errno.EPERM,
    "request_key": errno.EPERM, "keyctl": errno.EPERM, "unshare": errno.EPERM,
    "perf_event_open": errno.EPERM, "open_by_handle_at": errno.EPERM,
    "setns": errno.EPERM, "process_vm_readv": errno.EPERM,
    "process_vm_writev": errno.EPERM, "bpf": errno.EPERM, "userfaultfd": errno.EPERM,
    "io_uring_setup": errno.ENOSYS, "io_uring_enter": errno.ENOSYS,
    "io_uring_register": errno.ENOSYS, "clone3": errno.ENOSYS,
}


class _SockFilter(ctypes.Structure):
    _fields_ = (("code", ctypes.c_uint16), ("jt", ctypes.c_uint8), ("jf", ctypes.c_uint8),
                ("k", ctypes.c_uint32))


class _SockFprog(ctypes.Structure):
    _fields_ = (("len", ctypes.c_ushort), ("filter", ctypes.POINTER(_SockFilter)))


#: signal system calls refused outright where signals are kept to the process itself
_SIGNALS_REFUSED = ("tkill", "pidfd_send_signal", "pidfd_getfd")


def _signal_rules(numbers: dict[str, int], pid: int) -> list[tuple[int, int, int, int]]:
    """Let the signal system calls target only ``pid`` (and, for ``kill``, its process
    group: ``pid`` is its leader); every other target gets EPERM."""
    code: list[tuple[int, int, int, int]] = []
    group = (-pid) & 0xFFFFFFFF
    for name, allowed in (("kill", (pid, 0, group)), ("tgkill", (pid,)),
                          ("rt_sigqueueinfo", (pid,)), ("rt_tgsigqueueinfo", (pid,))):
        m = len(allowed)
        code.append((_JEQ_K, 0, m + 3, numbers[name]))
        code.append((_LD_W_ABS, 0, 0, _OFF_ARG0))  # the target (pid_t: the low 32 bits)
        code += [(_JEQ_K, m - i, 0, value) for i, value in enumerate(allowed)]
        code += [(_RET_K, 0, 0, _RET_ERRNO | errno.EPERM), (_RET_K, 0, 0, _RET_ALLOW)]
    for name in _SIGNALS_REFUSED:
        code += [(_JEQ_K, 0, 1, numbers[name]), (_RET_K, 0, 0, _RET_ERRNO | errno.EPERM)]
    return code


def program(machine: str, signals_of: int = 0) -> list[tuple[int, int, int, int]] | None:
    """The filter for ``machine`` (``os.uname().machine``) as BPF instructions, or None.

    ``signals_of``: a process id, to keep signals to that process and its group."""
    if machine not in _ARCHES:
        return None
    arch, numbers = _ARCHES[machine]
    code = [
        (_LD_W_ABS, 0, 0, _OFF_ARCH),
        (_JEQ_K, 1, 0, arch),
        (_RET_K, 0, 0, _RET_KILL_PROCESS),
        (_LD_W_ABS, 0, 0, _OFF_NR),
    ]
    if machine == "x86_64":  # the x32 entry point: the same numbers with bit 30 set
        code += [(_JGE_K, 0, 1, _X32_SYSCALL_BIT), (_RET_K, 0, 0, _RET_KILL_PROCESS)]
    for name, err in _REFUSED.items():
        code += [(_JEQ_K, 0, 1, numbers[name]), (_RET_K, 0, 0, _RET_ERRNO | err)]
    if signals_of:
        code += _signal_rules(numbers, signals_of)
    code += [
        (_JEQ_K, 0, 3, numbers["clone"]),
        (_LD_W_ABS, 0, 0, _OFF_ARG0),  # the flags (low 32 bits, little-endian)
        (_JSET_K, 0, 1, _CLONE_NAMESPACES),
        (_RET_K, 0, 0, _RET_ERRNO | errno.EPERM),
        (_RET_K, 0, 0, _RET_ALLOW),
    ]
    return code


def install(signals_of: int = 0) -> str:
    """Install the filter on this process; "" on success, else why not (nothing changed).

    ``signals_of``: see :func:`program` (this process's id, as its group's leader)."""
    code = program(os.uname().machine, signals_of)
    if code is None:
        return f"no seccomp filter for the {os.uname().machine} architecture"
    libc = ctypes.CDLL(None, use_errno=True)
    if libc.prctl(_PR_SET_NO_NEW_PRIVS, 1, 0, 0, 0) != 0:
        return f"no_new_privs refused: {os.strerror(ctypes.get_errno())}"
    filters = (_SockFilter * len(code))(*[_SockFilter(*ins) for ins in code])
    prog = _SockFprog(len(code), filters)
    if libc.prctl(_PR_SET_SECCOMP, _SECCOMP_MODE_FILTER, ctypes.byref(prog), 0, 0) != 0:
        return f"seccomp refused: {os.strerror(ctypes.get_errno())}"
    return ""
