"""The grader's side of a controller child process: spawn, step, check, time out, classify.

A :class:`ControllerProcess` runs one student file in a fresh interpreter (see
``webots/_grader_child.py``) and speaks the fixed binary frames of
``webots/_grader_protocol.py`` over two inherited pipes. Everything the child sends is
checked here; the run's status is decided here from what this process observes (frames,
timing, the child's exit status), and the child's own reports only add words to the
message. Statuses:

``ok``              the run reached its end (``step`` returned -1 to the controller)
``error``           the controller raised, crashed, or wrote more than the file-size limit
``timeout``         a wall-clock limit (startup, per step, per run) or the CPU limit was hit
``exited_early``    the script returned, called ``sys.exit``/``os._exit`` or closed the pipe
``invalid_command`` a NaN target or velocity (the API ignores NaN, as Webots does, so one on
                    the wire means the controller went around it), a broken frame, or a
                    frame the protocol does not expect then (a step before reading the readings)
``disk_limit``      the controller filled the disk it may write (its working folder's tmpfs)

Every read and write on the child's pipes is non-blocking and bounded by the step's
deadline; stopping a run kills every process the controller started (see
``webots/_grader_namespaces.py``). A child whose bootstrap (ours) fails or never confines
it, before anything of the student's runs, is no status at all: :class:`SandboxError`,
the grader's failure.
"""

from __future__ import annotations

import ast
import contextlib
import fcntl
import json
import marshal
import math
import os
import select
import shutil
import signal
import subprocess
import sys
import termios
import time
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Literal

from grader.sandbox import host, runtimes
from grader.sandbox.controller_output import LiveOutput
from grader.sandbox.host import SandboxError
from grader.sandbox.limits import Limits
from grader.sandbox.runtimes import EndingFacts, Prepared, PrepareError
from grader.sandbox.scratch import make_scratch
from grader.sandbox.webots import _grader_protocol as proto

Status = Literal["ok", "error", "timeout", "exited_early", "invalid_command", "disk_limit"]
STATUSES: tuple[str, ...] = ("ok", "error", "timeout", "exited_early", "invalid_command",
                             "disk_limit")

MOTOR_NAMES = proto.MOTOR_NAMES
_N = proto.N_MOTORS
BASIC_TIME_STEP_MS = proto.BASIC_TIME_STEP_MS
WEBOTS_DIR = Path(__file__).resolve().parent / "webots"
BOOTSTRAP = WEBOTS_DIR / "_grader_child.py"
#: how the child runs the bootstrap: imported as a module, from its folder (given as the
#: first argument), so that its bytecode is read, not compiled anew (a script run as
#: ``__main__`` always is: a fifth of the child's start-up)
BOOTSTRAP_CODE = ("import sys; sys.path.insert(0, sys.argv[1]); "
                  "import _grader_child; _grader_child.main(sys.argv[1:])")
_MAX_NOTES = 2000
#: without a tmpfs of its own, the working folder is measured this often (ms) ...
_DISK_CHECK_MS = 100
#: ... and may hold this many files and folders (a tmpfs's nr_inodes)
MAX_FILES = 10_000


@dataclass
class Ending:
    """How a run ended: status, a one-line message, and the student's traceback if any."""

    status: Status
    message: str
    traceback: str = ""
    sim_time_s: float = 0.0


@dataclass
class Command:
    """One ``robot.step(duration_ms)``: the motor commands and how long they hold.

    ``targets`` (rad; +-inf: velocity control) and ``velocities`` (rad/s) are 10 numbers
    each, never NaN; see ``webots/_grader_protocol.py``. The step lasts
    :attr:`physics_steps` basic time steps.
    """

    targets: tuple[float, ...]
    velocities: tuple[float, ...]
    duration_ms: int
    #: basic steps before the end at which ds_left, ds_right and the GPS are sampled
    #: (their last refresh in this step, as Webots' WbSensor has it; 0: at the end)
    sample_offsets: tuple[int, ...] = proto.NO_SAMPLE_OFFSETS

    @property
    def physics_steps(self) -> int:
        """Basic time steps this step lasts: Webots answers a controller at the first
        basic step at or after ``request time + duration`` (``WbControlledWorld.cpp``),
        so ``ceil(duration / basicTimeStep)``."""
        return -(-self.duration_ms // BASIC_TIME_STEP_MS)


def invalid_target(values: Sequence[float]) -> int | None:
    """Index of the first NaN (the one value no motor command may be), else None.

    Webots refuses only NaN (``motor.c``: "called with an invalid 'position' argument
    (NaN)"); an infinite target is velocity control and any finite one is clamped to
    the motor's limits, so both are accepted.
    """
    for i, value in enumerate(values):
        if value != value:  # NaN
            return i
    return None


def _signal_name(number: int) -> str:
    try:
        return signal.Signals(number).name
    except ValueError:
        return f"signal {number}"


def _child_env(work_dir: Path) -> dict[str, str]:
    """A clean environment: nothing of the grader's (no PYTHONPATH, tokens, ...)."""
    return {
        "PATH": "/usr/local/bin:/usr/bin:/bin",
        "HOME": str(work_dir),
        "TMPDIR": str(work_dir),
        "LANG": "C.UTF-8",
        "LC_ALL": "C.UTF-8",
        "PYTHONHASHSEED": "0",
        "PYTHONDONTWRITEBYTECODE": "1",
        "PYTHONIOENCODING": "utf-8",
        "OPENBLAS_NUM_THREADS": "1",
        "OMP_NUM_THREADS": "1",
        "MKL_NUM_THREADS": "1",
    }


def _user_process_count(uid: int | None = None) -> int:
    uid = os.getuid() if uid is None else uid
    count = 0
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                if os.stat(f"/proc/{entry}").st_uid == uid:
                    count += 1
            except OSError:
                pass
    return count


def child_user(run_as: str) -> tuple[int, int] | None:
    """(uid, gid) the child runs as: ``run_as`` when the grader is root, else None.

    ``run_as`` is a user name or a numeric uid (one without an account runs with the
    group of the same number: a batch's per-job users, see ``host.free_uids``); an
    unknown user name is a ValueError.
    """
    if not run_as or os.geteuid() != 0:
        return None
    import pwd

    try:
        entry = pwd.getpwuid(int(run_as)) if run_as.isdigit() else pwd.getpwnam(run_as)
    except KeyError:
        if run_as.isdigit():
            return int(run_as), int(run_as)
        raise ValueError(f"cannot run controllers as {run_as!r}: no such user") from None
    except ValueError:
        raise ValueError(f"cannot run controllers as {run_as!r}: no such user") from None
    return entry.pw_uid, entry.pw_gid


#: system paths a Python child needs to read beside its installation (shared libraries,
#: time zones, the user table, randomness, CPU facts); never the whole /etc or /proc
_SYSTEM_READ_PATHS = (
    "/usr", "/lib", "/lib64", "/lib32", "/bin",
    "/etc/ld.so.cache", "/etc/localtime", "/etc/passwd", "/etc/group", "/etc/nsswitch.conf",
    "/dev/null", "/dev/zero", "/dev/urandom", "/dev/random",
    "/proc/cpuinfo", "/proc/meminfo", "/sys/devices/system/cpu",
)


def confinement_paths(student_dir: Path, work_dir: Path) -> dict[str, list[str]]:
    """What a confined child may read and write (see ``webots/_grader_confine.py``)."""
    import site

    packages = [p for p in sys.path if os.path.basename(p) in ("site-packages", "dist-packages")]
    read = {sys.prefix, sys.base_prefix, sys.exec_prefix, sys.base_exec_prefix,
            *site.getsitepackages(), *packages, str(WEBOTS_DIR), str(student_dir),
            *_SYSTEM_READ_PATHS}
    return {"read": sorted(read), "write": [str(work_dir)]}


@cache
def site_dirs() -> list[str]:
    """The site-packages folders ``site`` would put on a child's ``sys.path`` (this
    interpreter's, the venv's if it is one), for the child, which runs without ``site``:
    its start-up, pyvenv.cfg and every ``.pth`` file read, was 40 % of the interpreter's."""
    import site

    return [p for p in site.getsitepackages() if os.path.isdir(p)]


def landlock_abi() -> int:
    """The kernel's Landlock ABI version (0: none), as the child will find it."""
    return host.landlock_abi()


def check_child_can_read(lim: Limits) -> None:
    """SandboxError unless a child switched to another user can read the installation.

    As root the child keeps CAP_DAC_READ_SEARCH where it is confined by Landlock and the
    grader has that capability; otherwise only the permissions let it in."""
    if not (lim.confine_files and landlock_abi() > 0):
        why = "this kernel has no Landlock to confine a child that keeps read access"
    elif not host.has_read_search():
        why = ("the grader may not give the child CAP_DAC_READ_SEARCH (a container's "
               "capabilities, as Docker's default set, lack it)")
    else:
        return
    needed = (Path(os.__file__).parent, Path(sys.executable).parent, WEBOTS_DIR)
    host.check_reachable(needed, lim.run_as, why)


@cache
def bootstrap_bytecode() -> None:
    """Write the bytecode of the child's own modules (``webots/``) once per grader process,
    where this Python may write bytecode at all.

    The child runs with ``-B``: it never writes bytecode, neither beside the student's
    files nor in ours (it could not: it may write its working folder only). Where the
    installation's bytecode was never written (an editable install, ``pip install
    --no-compile``), every child would compile ``controller.py`` and the bootstrap's
    modules again, a quarter of a short run's CPU. The grader writes it instead, as
    ``import`` would (atomically, checked against the source's time stamp); a child that
    cannot read it compiles the source, as before.
    """
    if sys.dont_write_bytecode:
        return
    import compileall

    with contextlib.suppress(OSError):
        compileall.compile_dir(WEBOTS_DIR, maxlevels=0, quiet=2, optimize=0)


class ControllerProcess:
    """One student controller in its own process; use as a context manager.

    The caller alternates :meth:`request` (wait for the next targets) and
    :meth:`send_readings`, and ends with :meth:`finish` when the run is over. Any other
    ending comes back from :meth:`request` as an :class:`Ending`.
    """

    def __init__(
        self,
        controller_path: str | Path,
        *,
        limits: Limits,
        motor_limits: Sequence[tuple[float, float]],
        seed: int = 0,
        run_duration_s: float = 0.0,
        max_velocities: Sequence[float] = (),
        basic_time_step_ms: float = float(BASIC_TIME_STEP_MS),
        live_output: LiveOutput | None = None,
        program: Sequence[str] | None = None,
        prepared: Prepared | None = None,
    ) -> None:
        self.controller_path = Path(controller_path).resolve()
        #: the controller made ready by its runtime (grader.sandbox.runtimes); prepared
        #: in start() when not given (a cache hit once the submission has been prepared)
        self.prepared = prepared
        self._unprepared: Ending | None = None
        self._to_child: int | None = None
        self._from_child: int | None = None
        self.limits = limits
        self.motor_limits = [(float(lo), float(hi)) for lo, hi in motor_limits]
        self.seed = int(seed)
        self.run_duration_s = run_duration_s
        self.basic_time_step_ms = basic_time_step_ms
        self.max_velocities = [float(v) for v in max_velocities] or [0.0] * len(MOTOR_NAMES)
        #: relays the controller's output as it comes (``run``), or None
        self.live_output = live_output
        #: a compiled controller: its argv, executed once the child is confined (it
        #: speaks the protocol on the descriptors named in ``_grader_child.py``'s argv)
        self.program = list(program) if program else None
        self.controller_wall_s = 0.0
        self.cpu_time_s = 0.0
        self.log_text = ""
        self._proc: subprocess.Popen[bytes] | None = None
        self._returncode: int | None = None
        self._buf = bytearray()
        self._notes: list[str] = []
        self._report: tuple[int, str] | None = None
        self._first = True
        self._sim_time = 0.0
        self._sent_at: float | None = None
        self._tmp: Path | None = None
        self._log_path: Path | None = None
        self._supervisor: int | None = None
        self._supervisor_text = b""
        #: what held in the child, as it reported before any student code ran
        self.confinement: dict[str, object] = {}
        #: how the supervisor saw its child end: (wait status, disk full)
        self._supervised_end: tuple[int, bool] | None = None
        #: a write to the child that could not be done by its deadline
        self._write_stuck: str = ""
        #: the process running the controller (below its supervisor, if it has one)
        self._controller_pid: int | None = None
        #: the child's bootstrap said it was confined / why it failed (the supervisor pipe)
        self._confined_seen = False
        self._bootstrap_error = ""
        #: the working folder, measured by the grader where it is no tmpfs of its own
        self._work: Path | None = None
        self._watch_disk = False
        self._disk_checked_at = 0.0

    # -- lifecycle ----------------------------------------------------------------------
    def start(self) -> None:
        lim = self.limits
        user = child_user(lim.run_as)
        if self.prepared is None and not self.program:
            try:
                self.prepared = runtimes.prepare(self.controller_path)
            except PrepareError as exc:  # not runnable: request() returns this ending
                self._unprepared = Ending("error", exc.message, traceback=exc.details)
                return
        self._tmp = make_scratch("run")
        work = self._work = self._tmp / "work"
        work.mkdir()
        if user is not None:  # the child may enter its folder, not list or change ours
            os.chmod(self._tmp, 0o711)
            os.chown(work, *user)
        self._log_path = self._tmp / "controller.log"
        child_limits: dict[str, object] = {
            "site_dirs": site_dirs(),
            "cpu_s": lim.cpu_s,
            "memory_bytes": int(lim.memory_mb * 1024 * 1024),
            "file_size_bytes": int(lim.file_size_mb * 1024 * 1024),
            "nproc": (
                0 if lim.max_extra_processes <= 0
                else _user_process_count(user[0] if user else None) + lim.max_extra_processes
            ),
        }
        if lim.confine_files:
            child_limits["confine"] = confinement_paths(self.controller_path.parent, work)
        program = _stage_program(self.prepared, self._tmp)
        if program is not None:  # the bootstrap runs it in its own place (see runtimes.c)
            child_limits["exec"] = {"argv": [str(program)], "env": dict(self.prepared.env)}
            if lim.confine_files:
                child_limits["confine"]["read"].append(str(program.parent))
        if user is not None:
            check_child_can_read(lim)
        if user is not None:  # the child switches itself, after its limits and confinement
            child_limits["run_as"] = list(user)
        if lim.isolate:
            child_limits.update(namespaces=True, seccomp=True, work=str(work),
                                disk_bytes=int(lim.disk_mb * 1024 * 1024))
        if self.program:  # a program of the caller's own (tests of the exec seam)
            child_limits["exec"] = {"argv": list(self.program), "env": {}}
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()
        self._supervisor, supervisor_w = os.pipe()
        child_limits["supervisor_fd"] = supervisor_w
        bootstrap_bytecode()
        with open(self._log_path, "wb") as log, open(os.devnull, "rb") as devnull:
            self._proc = subprocess.Popen(
                [
                    sys.executable,
                    "-I",  # isolated: nothing of the student's is importable (see there)
                    "-S",  # no site: the bootstrap puts site_dirs on sys.path itself
                    "-B",
                    "-c", BOOTSTRAP_CODE, str(BOOTSTRAP.parent),
                    str(to_child_r),
                    str(from_child_w),
                    str(self.controller_path),
                    marshal.dumps(child_limits).hex(),  # the child has no json: see there
                ],
                stdin=devnull,
                stdout=log,
                stderr=log,
                cwd=work,
                env=_child_env(work),
                pass_fds=(to_child_r, from_child_w, supervisor_w),
                close_fds=True,
                start_new_session=True,
            )
        os.close(to_child_r)
        os.close(from_child_w)
        os.close(supervisor_w)
        if self.live_output is not None:
            self.live_output.attach(self._log_path)
        os.set_blocking(self._to_child, False)
        os.set_blocking(self._supervisor, False)
        self._poll = select.poll()
        self._poll.register(self._from_child, select.POLLIN | select.POLLHUP | select.POLLERR)
        self._poll_out = select.poll()
        self._poll_out.register(self._to_child, select.POLLOUT | select.POLLERR)
        mins = [lo for lo, _ in self.motor_limits]
        maxs = [hi for _, hi in self.motor_limits]
        self._write(proto.HELLO.pack(proto.MAGIC, self.basic_time_step_ms, self.seed, *mins,
                                     *maxs, *self.max_velocities))

    def __enter__(self) -> ControllerProcess:
        self.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Kill whatever is left of the child's process group, collect the log, clean up."""
        if self._proc is not None and self._returncode is None:
            self._kill()
            self._reap(timeout=None)
        self._read_supervisor()
        for fd in ("_to_child", "_from_child", "_supervisor"):
            value = getattr(self, fd, None)
            if value is not None:
                with contextlib.suppress(OSError):
                    os.close(value)
                setattr(self, fd, None)
        if self._log_path is not None and not self.log_text:
            self.log_text = self._read_log()
        if self.live_output is not None:
            self.live_output.close()
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None

    @property
    def notes(self) -> list[str]:
        """What the controller's API noticed and told (NOTE frames: ignored NaN commands,
        missing devices), cleaned; words for the report, never a status."""
        return [_clean(n, 600) for n in self._notes]

    @property
    def pid(self) -> int | None:
        """The process id of the controller's process while it runs, else None (with a
        PID namespace: PID 1 of it, below the supervisor the grader started)."""
        if self._proc is None or self._returncode is not None:
            return None
        if self._controller_pid is None:
            self._read_supervisor()
        return self._controller_pid or self._proc.pid

    # -- stepping -----------------------------------------------------------------------
    def request(self) -> Command | Ending:
        """Wait for the controller's next ``robot.step``; its targets, or how the run ended."""
        if self._unprepared is not None:
            return self._unprepared
        lim = self.limits
        # From the moment the readings were sent: on one core the child computes while
        # the grader is still inside os.write.
        started = self._sent_at if self._sent_at is not None else time.perf_counter()
        self._sent_at = None
        per_step = lim.startup_s if self._first else lim.step_s
        budget = lim.wall_s - self.controller_wall_s
        deadline = started + min(per_step, budget)
        if self._write_stuck:
            return self._stopped("timeout", self._write_stuck)
        if self.live_output is not None:
            self.live_output.poll()
        while True:
            frame = self._next_frame(deadline)
            if frame is None or frame == "eof" or frame == "disk":
                self.controller_wall_s += time.perf_counter() - started
                if frame == "disk":
                    return self._disk_filled()
                if frame is None:
                    return self._timed_out(per_step <= budget)
                return self._ended()
            tag, payload = frame
            if tag == proto.STEP:
                self.controller_wall_s += time.perf_counter() - started
                if self._watch_disk and self._disk_full():
                    return self._disk_filled()
                self._first = False
                if self._unread_by_child():
                    return self._violation("a step sent before the simulator's readings of the "
                                           "previous one were read")
                duration_ms = payload[0]
                commands = payload[1 : 1 + 2 * _N]
                total = sum(commands)
                if total != total:  # a NaN, or inf - inf: look closer (rare)
                    bad = invalid_target(commands)
                    if bad is not None:
                        n = len(MOTOR_NAMES)
                        return self._invalid(bad % n, "a velocity of NaN" if bad >= n
                                             else "a target of NaN")
                targets, velocities = commands[:_N], commands[_N:]
                if duration_ms < 1:
                    return self._violation("a step of 0 ms (robot.step(0) is answered "
                                           "by the controller library itself)")
                command = Command(targets, velocities, duration_ms, payload[1 + 2 * _N :])
                if max(command.sample_offsets) >= command.physics_steps:
                    return self._violation("a sensor sample before the step began")
                return command
            if tag == -1:
                self.controller_wall_s += time.perf_counter() - started
                return self._violation(str(payload))
            if tag == proto.NOTE:
                if sum(map(len, self._notes)) < _MAX_NOTES:
                    self._notes.append(payload)
            elif self._report is None or self._report[0] != proto.ERROR:
                # ERROR or EXIT: the child is about to exit. The first ERROR stands: a C
                # program's abort() that its PID namespace ignores ends in a second fault
                self._report = (tag, payload)

    def send_readings(self, sim_time: float, ds_left: float, ds_right: float,
                      gps: Sequence[float],
                      gps_velocity: Sequence[float] = (0.0, 0.0, 0.0)) -> None:
        self._sim_time = sim_time
        self._sent_at = time.perf_counter()
        self._write(proto.TO_CHILD.pack(proto.READINGS, sim_time, ds_left, ds_right, *gps,
                                        *gps_velocity))

    def finish(self, note: str = "", sim_time: float | None = None) -> Ending:
        """The run is over: tell the controller (``step`` returns -1), let it exit, stop it.

        ``note``: how the run reached its end when the controller did not drive it there
        (a step past the end: the world went on without it), added to the message;
        ``sim_time``: where the world then ended.
        """
        if sim_time is not None:
            self._sim_time = sim_time
        self._write(proto.TO_CHILD.pack(proto.OVER, self._sim_time, *[0.0] * 8))
        deadline = time.perf_counter() + self.limits.exit_grace_s
        while True:  # whatever it says now does not matter
            frame = self._next_frame(deadline)
            if frame is None or frame == "eof" or frame[0] == -1:  # -1: a broken frame,
                break  # which _next_frame returns again and again: it is never consumed
        self._kill()
        self._reap(timeout=None)
        message = f"ran to the end of the run (t = {self._sim_time:.3f} s)"
        return Ending("ok", f"{message}; {note}" if note else message,
                      sim_time_s=self._sim_time)

    # -- frames -------------------------------------------------------------------------
    def _write(self, data: bytes) -> None:
        """Write one frame; never wait for the child longer than a step's limit.

        The pipe is non-blocking: a child that stops reading (it may shrink its pipe to
        one page) cannot block the grader. A write still stuck at the deadline ends the
        run at the next :meth:`request`. If the child is gone, the next read sees the end
        of the pipe.
        """
        if self._write_stuck:
            return
        deadline = time.perf_counter() + self.limits.step_s
        view = memoryview(data)
        while view:
            try:
                view = view[os.write(self._to_child, view):]
                continue
            except BlockingIOError:
                pass
            except OSError:
                return
            remaining = deadline - time.perf_counter()
            if remaining <= 0:
                self._write_stuck = (f"the controller did not read the simulator's readings "
                                     f"within {self.limits.step_s:g} s (at {self._at()}) and "
                                     f"was stopped")
                return
            self._poll_out.poll(max(1, math.ceil(remaining * 1000)))

    def _unread_by_child(self) -> int:
        """Bytes the grader sent that the child has not read yet (FIONREAD on the pipe)."""
        count = bytearray(4)
        try:
            fcntl.ioctl(self._to_child, termios.FIONREAD, count)
        except OSError:
            return 0
        return int.from_bytes(count, sys.byteorder)

    def _read_supervisor(self) -> None:
        """Take in what the child's own set-up and its supervisor reported (trusted: both
        write before, or outside, anything of the student's; see ``_grader_child.py``)."""
        if self._supervisor is None:
            return
        while len(self._supervisor_text) < 16_384:
            try:
                data = os.read(self._supervisor, 4096)
            except OSError:  # BlockingIOError: nothing more for now
                break
            if not data:
                break
            self._supervisor_text += data
        for line in self._supervisor_text.split(b"\n")[:-1]:
            kind, _, rest = line.decode("utf-8", "replace").partition(" ")
            if kind == "bootstrap-error" and not self._bootstrap_error:
                self._bootstrap_error = _clean(rest, 500)
            if kind == "confined":
                self._confined_seen = True
            if kind == "confined" and not self.confinement:
                with contextlib.suppress(ValueError, SyntaxError, MemoryError):
                    record = ast.literal_eval(rest)
                    if isinstance(record, dict):
                        self.confinement = record
                        # no tmpfs of its own: the grader measures its folder itself
                        self._watch_disk = self.limits.disk_mb > 0 and not record.get(
                            "disk_bytes")
            elif kind == "pid" and rest.isdigit():
                self._controller_pid = int(rest)
            elif kind == "end" and self._supervised_end is None:
                fields = rest.split()
                if len(fields) == 2 and all(f.lstrip("-").isdigit() for f in fields):
                    self._supervised_end = (int(fields[0]), fields[1] == "1")

    def confinement_notes(self) -> list[str]:
        """What of the confinement the limits ask for did not hold in this run (the
        kernel lacks it, or it was refused): one sentence each, for the report."""
        lim = self.limits
        self._read_supervisor()
        got = self.confinement
        if not got:
            return []
        notes = []
        landlock = got.get("landlock")
        if lim.confine_files and not isinstance(landlock, int):
            notes.append(f"no file confinement (Landlock: {landlock}): the controller could "
                         f"read and write what the grader's user can")
        elif lim.confine_files and isinstance(landlock, int) and landlock < 6:
            notes.append(f"Landlock ABI {landlock} (< 6): signals to the grader are not "
                         f"refused by Landlock")
        if not got.get("pid_namespace") and not (isinstance(landlock, int) and landlock >= 6):
            notes.append("signals: the controller could signal only its own process group "
                         "(seccomp)" if got.get("signals") else
                         "signals: the controller could signal any process of its user")
        if lim.isolate:
            if not got.get("pid_namespace"):
                notes.append(f"no PID namespace ({got.get('namespaces', 'refused')}): a "
                             f"process the controller starts in a new session could "
                             f"outlive the run (only the process limit holds)")
            if got.get("seccomp"):
                notes.append(f"no seccomp filter ({got['seccomp']}): sockets are not refused"
                             + ("" if got.get("network_namespace") else
                                ", and there is no network namespace either"))
            if not got.get("disk_bytes"):
                notes.append(f"no tmpfs of its own "
                             f"({got.get('disk', got.get('namespaces', ''))}): the grader "
                             f"measured its working folder every {_DISK_CHECK_MS} ms instead")
        return notes

    def _next_frame(self, deadline: float) -> tuple[int, object] | str | None:
        """One complete frame; "eof" when the child closed the pipe; None on timeout."""
        buf = self._buf
        while True:
            if len(buf) >= proto.TEXT_HEADER.size:
                tag, count = proto.TEXT_HEADER.unpack_from(buf)
                if tag == proto.STEP:
                    if len(buf) >= proto.STEP_FRAME.size:
                        values = proto.STEP_FRAME.unpack_from(buf)
                        del buf[: proto.STEP_FRAME.size]
                        return proto.STEP, values[1:]
                elif tag in proto.TEXT_TAGS and count <= proto.MAX_TEXT:
                    end = proto.TEXT_HEADER.size + count
                    if len(buf) >= end:
                        text = bytes(buf[proto.TEXT_HEADER.size : end]).decode("utf-8", "replace")
                        del buf[:end]
                        return tag, text
                else:
                    return -1, f"frame tag {tag}, length {count}"
            remaining = deadline - time.perf_counter()
            if remaining <= 0:
                return None
            wait_ms = max(1, math.ceil(remaining * 1000))
            if self._watch_disk:  # a controller writing instead of stepping is caught too
                wait_ms = min(wait_ms, _DISK_CHECK_MS)
            if not self._poll.poll(wait_ms):
                if self._watch_disk and self._disk_full():
                    return "disk"
                if time.perf_counter() >= deadline:
                    return None
                continue
            try:
                data = os.read(self._from_child, 65536)
            except OSError:
                data = b""
            if not data:
                return "eof"
            buf += data

    def _disk_full(self) -> bool:
        """Whether the working folder holds more than the disk limit (or more files than
        a tmpfs of its own would take); measured at most every ``_DISK_CHECK_MS``."""
        now = time.perf_counter()
        if self._work is None or now - self._disk_checked_at < _DISK_CHECK_MS / 1000:
            return False
        self._disk_checked_at = now
        used, entries = folder_usage(self._work, MAX_FILES)
        return used > self.limits.disk_mb * 1024 * 1024 or entries >= MAX_FILES

    def _disk_filled(self) -> Ending:
        return self._stopped("disk_limit", f"the controller filled the "
                             f"{self.limits.disk_mb:g} MB of disk it may write (files in its "
                             f"working folder) and was stopped at {self._at()}")

    # -- endings ------------------------------------------------------------------------
    def _at(self) -> str:
        if self._first:
            return "start-up, before the first robot.step()"
        return f"t = {self._sim_time:.3f} s"

    def _timed_out(self, per_step: bool) -> Ending:
        self._kill()
        self._reap(timeout=None)
        self._read_supervisor()
        if self._first and not self._confined_seen and not self._bootstrap_error:
            raise SandboxError(f"the controller's sandbox was not set up within "
                               f"{self.limits.startup_s:g} s (an overloaded machine?); the "
                               f"student's code had not started")
        self._bootstrap_failure()
        lim = self.limits
        if not per_step:
            msg = (f"the controller used more than its {lim.wall_s:g} s of wall-clock time "
                   f"for the run (at {self._at()}) and was stopped")
        elif self._first:
            msg = (f"the controller did not reach its first robot.step() within "
                   f"{lim.startup_s:g} s (an endless loop or a long sleep before the main "
                   f"loop?) and was stopped")
        else:
            msg = (f"the controller did not call robot.step() again within {lim.step_s:g} s "
                   f"(stuck after {self._at()}: an endless loop or a long sleep in the main "
                   f"loop?) and was stopped")
        return Ending("timeout", msg, sim_time_s=self._sim_time)

    def _invalid(self, index: int, what: str) -> Ending:
        self._kill()
        self._reap(timeout=None)
        where = f"; {'; '.join(self._notes)}" if self._notes else ""
        msg = (f"invalid command: {MOTOR_NAMES[index]} was sent {what} for the step "
               f"starting at {self._at()}; Webots' API ignores a NaN with an error message, "
               f"so a NaN reaching the simulator means the controller went around the "
               f"API{where}")
        return Ending("invalid_command", _one_line(msg), sim_time_s=self._sim_time)

    def _stopped(self, status: Status, message: str) -> Ending:
        self._kill()
        self._reap(timeout=None)
        return Ending(status, message, sim_time_s=self._sim_time)

    def _violation(self, what: str) -> Ending:
        self._kill()
        self._reap(timeout=None)
        return Ending("invalid_command",
                      f"the controller broke the grader's protocol ({what}) at {self._at()}",
                      sim_time_s=self._sim_time)

    def _bootstrap_failure(self) -> None:
        """SandboxError when the child's bootstrap (ours) failed or never got as far as
        confining it: the student's code has not run, the ending is not theirs."""
        self._read_supervisor()
        if self._bootstrap_error:
            why = self._bootstrap_error
        elif not self._confined_seen and self._returncode is not None:
            code = self._returncode
            how = f"signal {-code}" if code < 0 else f"exit code {code}"
            last = [x for x in (self._read_log() if self._log_path else "").splitlines()
                    if x.strip()]
            why = f"it ended ({how}) before its sandbox was set up" + (
                f": {_clean(last[-1], 300)}" if last else "")
        else:
            return
        self._kill()
        self._reap(timeout=None)
        raise SandboxError(f"the grader could not start the controller's sandbox ({why}); "
                           f"this is not the student's doing")

    def _ended(self) -> Ending:
        """The child closed its pipe before the end: why, in the runtime's terms."""
        self._reap(timeout=max(self.limits.exit_grace_s, 0.05))
        self._bootstrap_failure()
        ending = self._ended_by_status()
        if self.prepared is None:
            return ending
        runtime = runtimes.RUNTIMES[self.prepared.runtime]
        facts = EndingFacts(returncode=self._returncode, report=self._parse_report(),
                            log=self._read_log() if self._log_path else "", at=self._at(),
                            run_duration_s=self.run_duration_s)
        return runtime.read_ending(ending, facts, self.prepared)  # type: ignore[return-value]

    def _ended_by_status(self) -> Ending:
        """The child closed its pipe before the end: decide why from its exit status."""
        self._reap(timeout=max(self.limits.exit_grace_s, 0.05))
        if self._returncode is None:  # closed the pipe but kept running
            self._kill()
            self._reap(timeout=None)
            return Ending("exited_early",
                          f"the controller stopped talking to the simulator at {self._at()} "
                          f"(it closed its connection) before the end of the run")
        self._kill()  # stragglers in its process group
        code = self._returncode
        lim = self.limits
        t = self._sim_time
        if self._supervised_end is not None and self._supervised_end[1]:
            return Ending("disk_limit", f"the controller filled the {lim.disk_mb:g} MB of disk "
                          f"it may write (files in its working folder) and stopped at "
                          f"{self._at()}", sim_time_s=t)
        if code < 0:
            sig = -code
            if sig in (signal.SIGXCPU, signal.SIGKILL) and self.cpu_time_s >= lim.cpu_s - 0.5:
                return Ending("timeout", f"the controller used more than its {lim.cpu_s} s of "
                              f"CPU time (at {self._at()}) and was stopped", sim_time_s=t)
            if sig == signal.SIGXFSZ:
                return Ending("error", f"the controller wrote more than {lim.file_size_mb:g} MB "
                              f"(output or files; printing without end?) and was stopped at "
                              f"{self._at()}", sim_time_s=t)
            return Ending("error", f"the controller crashed ({_signal_name(sig)}) at "
                          f"{self._at()}", sim_time_s=t)
        if self._log_size() >= lim.file_size_mb * 1024 * 1024 - 4096:
            return Ending("error", f"the controller wrote more than {lim.file_size_mb:g} MB "
                          f"of output (printing without end?) and was stopped at {self._at()}",
                          sim_time_s=t)
        report = self._parse_report()
        if report.get("tag") == proto.ERROR and code != 0:
            kind = _clean(report.get("type"), 100) or "Exception"
            text = _clean(report.get("message"), 300)
            file = _clean(report.get("file"), 200)
            line = report.get("line")
            where = ""
            if file:
                where = f" ({file}, line {line})" if isinstance(line, int) else f" ({file})"
            hint = ""
            if kind == "MemoryError":
                hint = f" (the memory limit is {lim.memory_mb} MB)"
            elif "File too large" in text:  # EFBIG: RLIMIT_FSIZE (no SIGXFSZ for a PID 1)
                hint = f" (the limit on one file is {lim.file_size_mb:g} MB)"
            missing = [n for n in self._notes if n.startswith("Device ")]
            if missing and "'NoneType' object has no attribute" in text:
                hint = f" (robot.getDevice() returned None: {_clean(missing[0], 600)})"
            msg = f"{kind}: {text}{where}{hint} at {self._at()}" if text else \
                f"{kind}{where}{hint} at {self._at()}"
            tb = _clean(report.get("traceback"), 8000, keep_newlines=True)
            return Ending("error", _one_line(msg), traceback=tb, sim_time_s=t)
        if report.get("tag") == proto.EXIT and report.get("kind") == "sys.exit":
            how = f"called sys.exit({_clean(report.get('code'), 40)})"
        elif report.get("tag") == proto.EXIT and report.get("kind") == "returned":
            how = "reached the end of the file"
        else:
            how = f"exited with code {code} without a report (os._exit?)"
        return Ending("exited_early", f"the controller {how} at {self._at()}, before the end "
                      f"of the run ({self.run_duration_s:g} s); a controller must loop "
                      f"while robot.step() != -1", sim_time_s=t)

    def _parse_report(self) -> dict[str, object]:
        if self._report is None:
            return {}
        tag, text = self._report
        try:
            data = json.loads(text)
        except ValueError:
            data = {}
        if not isinstance(data, dict):
            data = {}
        data["tag"] = tag
        return data

    # -- process ------------------------------------------------------------------------
    def _kill(self) -> None:
        """Stop the child and everything it started.

        With a PID namespace the supervisor is asked (SIGTERM): it kills PID 1, the kernel
        kills the rest of the namespace, and the supervisor exits once it is empty (see
        :meth:`_reap`). Otherwise, and once the child is gone, the process group is killed.
        """
        if self._proc is None:
            return
        self._read_supervisor()
        if self._returncode is None and self.confinement.get("pid_namespace"):
            with contextlib.suppress(ProcessLookupError, PermissionError):
                os.kill(self._proc.pid, signal.SIGTERM)
            return
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(self._proc.pid, signal.SIGKILL)

    def _reap(self, timeout: float | None) -> None:
        """Wait for the child (up to ``timeout`` s; None: until it is gone), record its CPU.

        Waiting until it is gone never takes long: after 2 s the process group is killed.
        """
        if self._proc is None or self._returncode is not None:
            return
        now = time.perf_counter()
        end = now + (2.0 if timeout is None else timeout)
        while True:
            try:
                pid, status, usage = os.wait4(self._proc.pid, os.WNOHANG)
            except ChildProcessError:
                self._returncode = -signal.SIGKILL
                self._proc.returncode = self._returncode
                return
            if pid:
                self._returncode = os.waitstatus_to_exitcode(status)
                self._proc.returncode = self._returncode
                self.cpu_time_s = usage.ru_utime + usage.ru_stime
                self._read_supervisor()
                return
            if time.perf_counter() >= end:
                if timeout is not None:
                    return
                with contextlib.suppress(ProcessLookupError, PermissionError):
                    os.killpg(self._proc.pid, signal.SIGKILL)
                end = float("inf")
            time.sleep(0.001)

    def _log_size(self) -> int:
        try:
            return self._log_path.stat().st_size if self._log_path else 0
        except OSError:
            return 0

    def _read_log(self) -> str:
        assert self._log_path is not None
        cap = self.limits.log_bytes
        try:
            size = self._log_path.stat().st_size
            with open(self._log_path, "rb") as f:
                if size <= cap:
                    data = f.read()
                    return data.decode("utf-8", "replace")
                head = f.read(cap // 2)
                f.seek(size - cap // 2)
                tail = f.read()
        except OSError:
            return ""
        return (head.decode("utf-8", "replace")
                + f"\n[... {size - len(head) - len(tail)} bytes of output left out ...]\n"
                + tail.decode("utf-8", "replace"))


def folder_usage(folder: Path, max_entries: int) -> tuple[int, int]:
    """(bytes on disk, entries) beneath ``folder``, counting at most ``max_entries``
    entries; symbolic links are not followed."""
    used = entries = 0
    stack = [str(folder)]
    while stack and entries < max_entries:
        try:
            with os.scandir(stack.pop()) as it:
                for entry in it:
                    entries += 1
                    try:
                        st = entry.stat(follow_symlinks=False)
                    except OSError:
                        continue
                    used += st.st_blocks * 512
                    if entry.is_dir(follow_symlinks=False):
                        stack.append(entry.path)
                    if entries >= max_entries:
                        break
        except OSError:
            continue
    return used, entries


def _stage_program(prepared: Prepared | None, run_dir: Path) -> Path | None:
    """A copy of the prepared program in the run's own folder (never run from the build
    cache, which holds other submissions' programs), or None when there is none."""
    if prepared is None or prepared.program is None:
        return None
    folder = run_dir / "program"
    folder.mkdir()
    target = folder / prepared.program.name
    shutil.copyfile(prepared.program, target)
    os.chmod(target, 0o555)
    os.chmod(folder, 0o555)
    return target


def _clean(value: object, limit: int, *, keep_newlines: bool = False) -> str:
    """A child-supplied string made safe for a message: printable and of bounded length."""
    if value is None:
        return ""
    text = str(value)[:limit]
    allowed = "\n" if keep_newlines else ""
    return "".join(ch if ch.isprintable() or ch in allowed else " " for ch in text)


def _one_line(text: str) -> str:
    return " ".join(text.split())

