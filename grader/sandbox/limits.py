"""How much a controller may use: time, CPU, memory, processes, disk, log."""

from __future__ import annotations

import os
from dataclasses import asdict, dataclass


def default_run_as() -> str:
    """The user student code runs as by default: "nobody" when the grader is root.

    (A root child would not be bound by the process limit and could raise its own
    limits; when the grader is not root it cannot switch users, and "" means itself.)
    """
    return "nobody" if os.geteuid() == 0 else ""


@dataclass(frozen=True)
class Limits:
    """Limits on one controller run; every one ends the run with a clear status when hit.

    Wall-clock limits count only the time the grader waits for the controller (from
    sending it the sensor readings to receiving its next targets), not the simulation.
    ``cpu_s``, ``memory_mb``, ``file_size_mb`` and ``max_extra_processes`` are kernel
    resource limits (``setrlimit``) in the child. Caveat: a process running as root is
    not bound by the process limit and may raise its own limits: ``batch`` and
    ``run_autograder`` set ``run_as`` to :func:`default_run_as` ("nobody" when root).
    ``check`` and ``run`` run a student's own file for that student and keep the same
    user. The wall-clock limits hold regardless: the grader kills the child's whole
    process group.
    """

    #: controller time per run (s)
    wall_s: float = 60.0
    #: controller time per control step (s)
    step_s: float = 2.0
    #: time from launch to the first ``robot.step()`` (imports, setup) (s)
    startup_s: float = 10.0
    #: CPU seconds of the child (user + system)
    cpu_s: int = 60
    #: address space of the child (MB)
    memory_mb: int = 1024
    #: processes or threads the controller may start besides itself
    max_extra_processes: int = 0
    #: largest file the child may write, its output log included (MB)
    file_size_mb: float = 16.0
    #: total the child may write in its working folder, a tmpfs of this size (MB); needs
    #: a mount namespace (see ``isolate``), else only ``file_size_mb`` holds
    disk_mb: float = 64.0
    #: how much of the child's stdout/stderr is kept for the report (bytes)
    log_bytes: int = 64_000
    #: time given to the controller to exit once ``step`` has returned -1 (s)
    exit_grace_s: float = 0.5
    #: user (name or uid; a uid needs no account) the child runs as when the grader runs
    #: as root; "" = same user. Ignored when the grader is not root (it cannot switch
    #: users).
    run_as: str = ""
    #: confine the child with Landlock when the kernel has it: it reads only the Python
    #: installation and its own folder, writes only its working folder, no TCP, no
    #: signals to the grader (see ``webots/_grader_confine.py``)
    confine_files: bool = True
    #: run the child in its own PID, network, IPC and mount namespaces where the kernel
    #: allows it (as root, or in a user namespace), and under a seccomp filter (no
    #: sockets): nothing it starts outlives the run, no network, a bounded disk
    isolate: bool = True

    def to_dict(self) -> dict[str, float | int | str | bool]:
        return asdict(self)
