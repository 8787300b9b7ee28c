"""How much a controller may use: time, CPU, memory, processes, disk, log."""

from __future__ import annotations

from dataclasses import asdict, dataclass


@dataclass(frozen=True)
class Limits:
    """Limits on one controller run; every one ends the run with a clear status when hit.

    Wall-clock limits count only the time the grader waits for the controller (from
    sending it the sensor readings to receiving its next targets), not the simulation.
    ``cpu_s``, ``memory_mb``, ``file_size_mb`` and ``max_extra_processes`` are kernel
    resource limits (``setrlimit``) in the child. Caveat: a process running as root is
    not bound by the process limit and may raise its own limits; run the grader as an
    unprivileged user for high-stakes grading (the wall-clock limits hold regardless,
    because the grader kills the child's whole process group).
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
    #: how much of the child's stdout/stderr is kept for the report (bytes)
    log_bytes: int = 64_000
    #: time given to the controller to exit once ``step`` has returned -1 (s)
    exit_grace_s: float = 0.5

    def to_dict(self) -> dict[str, float | int]:
        return asdict(self)
