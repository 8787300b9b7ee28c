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
                    the wire means the controller went around it), or a broken frame
"""

from __future__ import annotations

import contextlib
import json
import marshal
import math
import os
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from grader.sandbox import runtimes
from grader.sandbox.limits import Limits
from grader.sandbox.runtimes import EndingFacts, Prepared, PrepareError
from grader.sandbox.webots import _grader_protocol as proto

Status = Literal["ok", "error", "timeout", "exited_early", "invalid_command"]
STATUSES: tuple[str, ...] = ("ok", "error", "timeout", "exited_early", "invalid_command")

MOTOR_NAMES = proto.MOTOR_NAMES
_N = proto.N_MOTORS
BASIC_TIME_STEP_MS = proto.BASIC_TIME_STEP_MS
WEBOTS_DIR = Path(__file__).resolve().parent / "webots"
BOOTSTRAP = WEBOTS_DIR / "_grader_child.py"
_MAX_NOTES = 2000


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

    ``run_as`` is a user name or a numeric uid; an unknown user is a ValueError.
    """
    if not run_as or os.geteuid() != 0:
        return None
    import pwd

    try:
        entry = pwd.getpwuid(int(run_as)) if run_as.isdigit() else pwd.getpwnam(run_as)
    except (KeyError, ValueError):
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


def landlock_abi() -> int:
    """The kernel's Landlock ABI version (0: none), as the child will find it."""
    from grader.sandbox.webots import _grader_confine

    return _grader_confine.abi_version()


def _check_reachable_by_others(path: Path, run_as: str) -> None:
    """ValueError unless every folder down to ``path`` lets other users in."""
    for folder in [*reversed(path.resolve().parents), path.resolve()]:
        if not folder.stat().st_mode & 0o001:
            raise ValueError(
                f"cannot run controllers as {run_as!r}: the Python installation "
                f"({path}) is inside {folder}, which other users cannot enter, and this "
                f"kernel has no Landlock to confine a child that keeps read access")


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

    # -- lifecycle ----------------------------------------------------------------------
    def start(self) -> None:
        lim = self.limits
        user = child_user(lim.run_as)
        if self.prepared is None:
            try:
                self.prepared = runtimes.prepare(self.controller_path)
            except PrepareError as exc:  # not runnable: request() returns this ending
                self._unprepared = Ending("error", exc.message, traceback=exc.details)
                return
        self._tmp = Path(tempfile.mkdtemp(prefix="salamander-run-"))
        work = self._tmp / "work"
        work.mkdir()
        if user is not None:  # the child may enter its folder, not list or change ours
            os.chmod(self._tmp, 0o711)
            os.chown(work, *user)
        self._log_path = self._tmp / "controller.log"
        child_limits: dict[str, object] = {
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
            child_limits["exec"] = {"path": str(program), "env": dict(self.prepared.env)}
            if lim.confine_files:
                child_limits["confine"]["read"].append(str(program.parent))
        if user is not None and not (lim.confine_files and landlock_abi() > 0):
            _check_reachable_by_others(Path(os.__file__).parent, lim.run_as)
        if user is not None:  # the child switches itself, after its limits and confinement
            child_limits["run_as"] = list(user)
        to_child_r, self._to_child = os.pipe()
        self._from_child, from_child_w = os.pipe()
        with open(self._log_path, "wb") as log, open(os.devnull, "rb") as devnull:
            self._proc = subprocess.Popen(
                [
                    sys.executable,
                    "-s",
                    "-P",
                    "-B",
                    str(BOOTSTRAP),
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
                pass_fds=(to_child_r, from_child_w),
                close_fds=True,
                start_new_session=True,
            )
        os.close(to_child_r)
        os.close(from_child_w)
        self._poll = select.poll()
        self._poll.register(self._from_child, select.POLLIN | select.POLLHUP | select.POLLERR)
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
        for fd in ("_to_child", "_from_child"):
            value = getattr(self, fd, None)
            if value is not None:
                with contextlib.suppress(OSError):
                    os.close(value)
                setattr(self, fd, None)
        if self._log_path is not None and not self.log_text:
            self.log_text = self._read_log()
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
        """The child's process id while it runs, else None."""
        if self._proc is None or self._returncode is not None:
            return None
        return self._proc.pid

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
        while True:
            frame = self._next_frame(deadline)
            if frame is None or frame == "eof":
                self.controller_wall_s += time.perf_counter() - started
                if frame is None:
                    return self._timed_out(per_step <= budget)
                return self._ended()
            tag, payload = frame
            if tag == proto.STEP:
                self.controller_wall_s += time.perf_counter() - started
                self._first = False
                duration_ms = payload[0]
                commands = payload[1:]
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
                return Command(targets, velocities, duration_ms)
            if tag == -1:
                self.controller_wall_s += time.perf_counter() - started
                return self._violation(str(payload))
            if tag == proto.NOTE:
                if sum(map(len, self._notes)) < _MAX_NOTES:
                    self._notes.append(payload)
            else:  # ERROR or EXIT: the child is about to exit
                self._report = (tag, payload)

    def send_readings(self, sim_time: float, ds_left: float, ds_right: float,
                      gps: Sequence[float],
                      gps_velocity: Sequence[float] = (0.0, 0.0, 0.0)) -> None:
        self._sim_time = sim_time
        self._sent_at = time.perf_counter()
        self._write(proto.TO_CHILD.pack(proto.READINGS, sim_time, ds_left, ds_right, *gps,
                                        *gps_velocity))

    def finish(self) -> Ending:
        """The run is over: tell the controller (``step`` returns -1), let it exit, stop it."""
        self._write(proto.TO_CHILD.pack(proto.OVER, self._sim_time, *[0.0] * 8))
        deadline = time.perf_counter() + self.limits.exit_grace_s
        while True:  # whatever it says now does not matter
            frame = self._next_frame(deadline)
            if frame is None or frame == "eof" or frame[0] == -1:  # -1: a broken frame,
                break  # which _next_frame returns again and again: it is never consumed
        self._kill()
        self._reap(timeout=None)
        return Ending("ok", f"ran to the end of the run (t = {self._sim_time:.3f} s)",
                      sim_time_s=self._sim_time)

    # -- frames -------------------------------------------------------------------------
    def _write(self, data: bytes) -> None:
        # If the child is gone, the next read sees the end of the pipe.
        with contextlib.suppress(OSError):
            os.write(self._to_child, data)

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
            if not self._poll.poll(max(1, math.ceil(remaining * 1000))):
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

    # -- endings ------------------------------------------------------------------------
    def _at(self) -> str:
        if self._first:
            return "start-up, before the first robot.step()"
        return f"t = {self._sim_time:.3f} s"

    def _timed_out(self, per_step: bool) -> Ending:
        self._kill()
        self._reap(timeout=None)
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

    def _violation(self, what: str) -> Ending:
        self._kill()
        self._reap(timeout=None)
        return Ending("invalid_command",
                      f"the controller broke the grader's protocol ({what}) at {self._at()}",
                      sim_time_s=self._sim_time)

    def _ended(self) -> Ending:
        """The child closed its pipe before the end: why, in the runtime's terms."""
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
        if self._proc is None:
            return
        with contextlib.suppress(ProcessLookupError, PermissionError):
            os.killpg(self._proc.pid, signal.SIGKILL)

    def _reap(self, timeout: float | None) -> None:
        """Wait for the child (up to ``timeout`` s; None: until it is gone), record its CPU."""
        if self._proc is None or self._returncode is not None:
            return
        end = None if timeout is None else time.perf_counter() + timeout
        while True:
            try:
                pid, status, usage = os.wait4(self._proc.pid, 0 if end is None else os.WNOHANG)
            except ChildProcessError:
                self._returncode = -signal.SIGKILL
                self._proc.returncode = self._returncode
                return
            if pid:
                self._returncode = os.waitstatus_to_exitcode(status)
                self._proc.returncode = self._returncode
                self.cpu_time_s = usage.ru_utime + usage.ru_stime
                return
            if time.perf_counter() >= end:  # type: ignore[operator]
                return
            time.sleep(0.002)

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

