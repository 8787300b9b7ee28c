"""The batch: discover, skip what is graded, grade the rest in parallel, write the outputs.

Each submission is graded in a process of its own (forked from this one, so that the
grader is imported once), at most ``jobs`` at a time: one core each. That process may
fail in any way (our exception, a crash, a hang past its deadline); this one notices,
writes the row as not graded with the reason, keeps any earlier grade, and goes on.
Nothing a worker does can stop the batch or reach another submission's record.

Ctrl-C (SIGINT) and SIGTERM are the batch's: the workers ignore them, the batch stops
the running ones (their submissions stay to grade), writes the gradebook of what is
graded and returns with ``interrupted`` set; a rerun resumes.

Output folder ``OUT``::

    grades.csv, grades.json     the gradebook (grader.batch.gradebook)
    summary.html                the class at a glance (grader.batch.summary)
    reports/<name>/report.json  the submission's check --json
    reports/<name>/report.html  and its HTML report
    canvas_*, moodle_*          the LMS imports (grader.lms), for an LMS's export
    batch.json                  the class, tasks, scenarios, shard (grader.batch.manifest)
    .records/<name>.json        what a rerun reuses (grader.batch.cache)
"""

from __future__ import annotations

import contextlib
import json
import multiprocessing
import os
import shutil
import signal
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field, replace
from multiprocessing.connection import wait
from pathlib import Path
from typing import Any

from grader.batch import cache
from grader.batch.discovery import Submission, discover
from grader.batch.gradebook import gradebook_rows, write_gradebook
from grader.batch.manifest import Manifest
from grader.batch.selection import Shard, pick_students, plan_lines
from grader.batch.summary import write_summary
from grader.batch.worker import OUTCOME, grade_submission
from grader.config import default_scenarios_dir, load_config, require_every_part_shown
from grader.sandbox import host
from grader.sandbox.limits import Limits
from grader.sandbox.placement import CoreSlots
from grader.sandbox.process import check_child_can_read, child_user
from grader.sandbox.scratch import make_scratch

REPORTS_DIR = "reports"
#: what stops a batch between submissions (Ctrl-C, a scheduler's end of job)
_STOP_SIGNALS = {signal.SIGINT, signal.SIGTERM}


@dataclass
class BatchOptions:
    """How to grade the class (the ``batch`` command's options)."""

    out: Path
    scenarios: Path | None = None
    task_ids: list[str] = field(default_factory=list)
    jobs: int | None = None
    force: bool = False
    limits: Limits = field(default_factory=Limits)
    #: a line on stderr per submission as it finishes
    progress: bool = True
    #: seconds a worker may take per submission beyond what its runs' limits allow
    grace_s: float = 120.0
    #: seconds a worker may take per submission in all; None: from the limits + grace_s
    submission_timeout_s: float | None = None
    #: grade only this slice of the class (``--shard K/N``)
    shard: Shard | None = None
    #: regrade only these students into the existing gradebook (``--student``)
    students: list[str] = field(default_factory=list)
    #: list what would be graded, grade nothing, write nothing (``--dry-run``)
    dry_run: bool = False
    #: the assignment's name in the LMS (the Canvas import's column)
    assignment: str = "Salamander controller"


@dataclass
class BatchResult:
    """What a batch did: the gradebook rows and how many were graded now or reused."""

    rows: list[dict[str, Any]]
    graded: int = 0
    reused: int = 0
    failed: int = 0
    wall_time_s: float = 0.0
    files: list[Path] = field(default_factory=list)
    #: --dry-run: the plan's lines
    plan: list[str] = field(default_factory=list)
    #: stopped by Ctrl-C (SIGINT) or SIGTERM: how many were left to grade
    interrupted: bool = False
    left: int = 0


class _Stop:
    """Ctrl-C (SIGINT) or SIGTERM during a batch: noted, acted on between submissions, so
    that no record or report is ever left half written."""

    def __init__(self) -> None:
        self.requested = False
        self._old: dict[int, Any] = {}

    def __enter__(self) -> _Stop:
        if threading.current_thread() is threading.main_thread():  # else Python refuses
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._old[sig] = signal.signal(sig, self._note)
        return self

    def __exit__(self, *exc: object) -> None:
        for sig, handler in self._old.items():
            signal.signal(sig, handler)

    def _note(self, signum: int, _frame: object) -> None:
        self.requested = True


def run_batch(submissions: str | os.PathLike[str], options: BatchOptions) -> BatchResult:
    """Grade every submission in ``submissions`` (or the shard, or the students asked
    for) into ``options.out``."""
    from grader.lms.registry import write_imports  # the LMS formats use discovery's rules

    started = time.perf_counter()
    out = Path(options.out)
    scenarios = Path(options.scenarios) if options.scenarios else default_scenarios_dir()
    config = load_config(scenarios)  # ConfigError for the caller, before any work
    all_ids = list(config.assignment.tasks)
    unknown = [t for t in options.task_ids if t not in all_ids]
    if unknown:
        raise KeyError(f"unknown task {', '.join(unknown)}; tasks are {', '.join(all_ids)}")
    task_ids = [t for t in all_ids if t in options.task_ids] if options.task_ids else all_ids
    require_every_part_shown(config, task_ids)  # before any work, as a bad file is
    if options.scenarios is not None and scenarios.resolve() != default_scenarios_dir().resolve():
        exposed = host.hidden_set_exposed(scenarios, options.limits.confine_files,
                                          options.limits.run_as)
        if exposed:
            raise ValueError(f"refusing to grade with {scenarios}: {exposed}")
    _check_class_private(Path(submissions), options.limits)
    if child_user(options.limits.run_as) is not None:  # SandboxError now, not once a row
        check_child_can_read(options.limits)
    jobs = max(1, options.jobs or os.cpu_count() or 1)
    jobs, job_uids = _job_users(options.limits, jobs)
    scratch = make_scratch("batch")  # names its owner: removed by a later run if we are killed
    os.chmod(scratch, 0o711)  # a child may enter its own staging folder, not list others
    result = BatchResult(rows=[])
    try:
        (scratch / "unpacked").mkdir(mode=0o700)  # the class's files: no child may read them
        subs = discover(submissions, scratch / "unpacked")
        chosen = subs
        if options.shard is not None:
            chosen = [s for s in chosen if options.shard.holds(s.name)]
        if options.students:
            chosen = pick_students(chosen, options.students)
        limits_key = options.limits.to_dict()
        keys = {s.name: cache.grade_key(s, scenarios, task_ids, limits_key)
                for s in chosen if not s.problem}
        reusable = {s.name for s in chosen if s.name in keys and not options.force
                    and not options.students and _reusable(out, s, keys[s.name])}
        if options.dry_run:
            result.plan = plan_lines(chosen, reusable)
            return result
        out.mkdir(parents=True, exist_ok=True)
        records: dict[str, cache.Record] = {}
        todo: list[tuple[Submission, str]] = []
        for sub in chosen:
            if sub.problem:
                records[sub.name] = cache.Record(sub.name, "", cache.NO_CONTROLLER,
                                                 message=sub.problem, label=sub.label,
                                                 student=_student(sub))
                cache.save_record(out, records[sub.name])
            elif sub.name in reusable:
                old = cache.load_record(out, sub.name)
                assert old is not None
                records[sub.name] = replace(old, label=sub.label, student=_student(sub))
                result.reused += 1
            else:
                todo.append((sub, keys[sub.name]))
        deadline = options.submission_timeout_s or (
            _deadline_s(config, task_ids, options.limits) + options.grace_s)
        with _Stop() as stop:
            for sub, key, outcome, work in _run_pool(todo, options, scenarios, task_ids,
                                                     jobs, deadline, scratch, stop,
                                                     job_uids):
                records[sub.name] = _settle(out, sub, key, outcome, work)
                if records[sub.name].has_grade and records[sub.name].key == key:
                    result.graded += 1
                else:
                    result.failed += 1
                if options.progress:
                    _progress_line(records[sub.name], result.graded + result.failed,
                                   len(todo), config, task_ids)
            result.interrupted = stop.requested
        result.left = len(chosen) - len(records)
        in_book = chosen
        if options.students:  # into the existing gradebook: everyone else as recorded
            others = {s.name: cache.load_record(out, s.name) for s in subs
                      if s.name not in records}
            records.update({n: r for n, r in others.items() if r is not None})
            in_book = [s for s in subs if s.name in records]
        else:
            in_book = [s for s in chosen if s.name in records]
        rows = gradebook_rows([records[s.name] for s in in_book], config, task_ids)
        result.rows = rows
        result.files = write_gradebook(rows, out, task_ids)
        result.files.append(write_summary(rows, out / "summary.html", config, task_ids))
        result.files += write_imports(rows, out, options.assignment)
        Manifest(submissions=[s.name for s in subs], task_ids=task_ids,
                 scenarios=str(scenarios.resolve()),
                 scenarios_digest=cache.folder_digest(scenarios),
                 grader=cache.grader_digest(),
                 shard=[options.shard.index, options.shard.count] if options.shard else None,
                 assignment=options.assignment,
                 graded=[s.name for s in in_book]).write(out)
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    result.wall_time_s = time.perf_counter() - started
    return result


def _reusable(out: Path, sub: Submission, key: str) -> bool:
    old = cache.load_record(out, sub.name)
    return (old is not None and old.has_grade and old.key == key
            and (out / REPORTS_DIR / sub.name / "report.json").is_file())


def _progress_line(record: cache.Record, done: int, total: int, config: Any,
                   task_ids: list[str]) -> None:
    """One line on stderr as a submission finishes: who, and how it went."""
    [row] = gradebook_rows([record], config, task_ids)
    who = f" ({row['name']})" if row["name"] and row["name"] != record.submission else ""
    if row["gradable"]:
        how = f"{row['score']:g}/{row['max_score']:g}, {row['status']}"
    else:
        how = f"not graded: {row['status']}: {row['message']}"
    line = f"[{done}/{total}] {record.submission}{who}: {how}"
    sys.stderr.write(" ".join(line.split())[:300] + "\n")
    sys.stderr.flush()


def _check_class_private(submissions: Path, limits: Limits) -> None:
    """A folder of submissions that the controllers could read without Landlock: refused
    as root (where permissions are what keeps one student from another's files), said
    otherwise (a controller of the grader's own user can read all it can anyway). A zip
    is unpacked into a private folder: nothing to check."""
    if not submissions.is_dir():
        return
    exposed = host.hidden_set_exposed(submissions, limits.confine_files, limits.run_as,
                                      "the other students' files")
    if exposed and os.geteuid() == 0 and limits.run_as:
        raise ValueError(f"refusing to grade {submissions}: {exposed}")
    if exposed:
        print(f"salamander-grader batch: warning: {exposed}", file=sys.stderr)


def _job_users(limits: Limits, jobs: int) -> tuple[int, list[int]]:
    """(jobs, a user id per concurrent job or []) so that no job's controller can reach
    another job's, or the grader, where the sandbox alone does not keep its signals in:
    as root, a user of its own per job; otherwise one submission at a time. Said on
    stderr when it applies."""
    if jobs <= 1 or host.signals_confined(limits.confine_files, limits.isolate):
        return jobs, []
    why = (f"this machine's sandbox cannot keep a controller's signals inside its run (no "
           f"PID namespace, Landlock ABI {host.landlock_abi()} < 6)")
    if os.geteuid() == 0 and limits.run_as:
        uids = host.free_uids(jobs)
        print(f"salamander-grader batch: {why}: each job runs its controllers as a user of "
              f"its own (uids {uids[0]}-{uids[-1]})", file=sys.stderr)
        return jobs, uids
    print(f"salamander-grader batch: {why}, and the grader cannot switch users (not "
          f"root): grading one submission at a time", file=sys.stderr)
    return 1, []


def _deadline_s(config: Any, task_ids: list[str], limits: Limits) -> float:
    """Longest a worker may take for one submission, from its runs' own limits."""
    runs = config.scenarios_for(task_ids)
    per_run = [min(limits.wall_s, limits.startup_s + limits.step_s * s.duration_s / 0.032)
               + 4.0 * s.duration_s + 10.0 for s in runs]
    return sum(per_run) + (min(per_run) if per_run else 0.0)  # the probe runs one twice


def _student(sub: Submission) -> dict[str, Any] | None:
    return sub.student.to_dict() if sub.student is not None else None


def _settle(out: Path, sub: Submission, key: str, outcome: dict[str, Any],
            work: Path) -> cache.Record:
    """Store a finished worker's outcome; a failure keeps the earlier grade."""
    if outcome.get("ok"):
        target = out / REPORTS_DIR / sub.name
        target.parent.mkdir(parents=True, exist_ok=True)
        fresh = out / REPORTS_DIR / f".{sub.name}.new"
        shutil.rmtree(fresh, ignore_errors=True)
        shutil.move(str(work / "report"), fresh)
        old = out / REPORTS_DIR / f".{sub.name}.old"
        shutil.rmtree(old, ignore_errors=True)
        if target.exists():
            target.rename(old)
        fresh.rename(target)
        shutil.rmtree(old, ignore_errors=True)
        record = cache.Record(sub.name, key, cache.GRADED, report=outcome["report"],
                              label=sub.label, student=_student(sub))
        cache.save_record(out, record)
        return record
    reason = f"the grader failed on this submission ({outcome.get('error', 'unknown')})"
    failed = cache.Record(sub.name, key, cache.GRADER_ERROR, message=reason, label=sub.label,
                          student=_student(sub))
    if cache.save_record(out, failed):
        return failed
    earlier = cache.load_record(out, sub.name)
    assert earlier is not None
    return replace(earlier, state=cache.GRADER_ERROR,
                   message=f"{reason}; the grade shown is the earlier one, of "
                           f"{earlier.recorded_at} (rerun the batch to retry)")


def _run_pool(todo: list[tuple[Submission, str]], options: BatchOptions, scenarios: Path,
              task_ids: list[str], jobs: int, deadline_s: float, scratch: Path,
              stop: _Stop, job_uids: list[int]):
    """Yield (submission, key, outcome, work folder) as each worker finishes; when
    ``stop`` is requested, stop the running workers (their submissions stay to grade).
    ``job_uids``: a user per concurrent job for its controllers ([]: the limits' own)."""
    try:
        ctx = multiprocessing.get_context("fork")
    except ValueError:  # pragma: no cover - not Linux
        ctx = multiprocessing.get_context("spawn")
    pending = list(reversed(todo))
    running: dict[Any, tuple[Any, Submission, str, Path, float, int | None, int | None]] = {}
    free_uids = list(reversed(job_uids))
    cores = CoreSlots(jobs)  # a core per worker: its controllers pair with it there
    staging = scratch / "staging"
    staging.mkdir(mode=0o711)
    os.chmod(staging, 0o711)
    try:
        while (pending or running) and not stop.requested:
            while pending and len(running) < jobs:
                sub, key = pending.pop()
                work = Path(tempfile.mkdtemp(prefix=f"{sub.name}-", dir=scratch))
                core = cores.take()
                uid = free_uids.pop() if job_uids else None
                limits = options.limits if uid is None else replace(options.limits,
                                                                     run_as=str(uid))
                proc = ctx.Process(target=grade_submission, name=f"grade {sub.name}",
                                   args=(sub, work, str(scenarios), task_ids, limits,
                                         staging, core), daemon=False)
                # SIGINT/SIGTERM held across the fork: the worker ignores them (the
                # batch stops it), and one that comes meanwhile reaches this process
                held = signal.pthread_sigmask(signal.SIG_BLOCK, _STOP_SIGNALS)
                try:
                    proc.start()
                finally:
                    signal.pthread_sigmask(signal.SIG_SETMASK, held)
                running[proc.sentinel] = (proc, sub, key, work, time.monotonic(), core,
                                         uid)
            now = time.monotonic()
            timeout = min(max(0.0, entry[4] + deadline_s - now) for entry in running.values())
            ready = wait(list(running), timeout=min(max(timeout, 0.05), 0.5))
            for sentinel in list(running):
                proc, sub, key, work, t0, core, uid = running[sentinel]
                late = time.monotonic() - t0 > deadline_s
                if sentinel not in ready and not late:
                    continue
                if late and proc.is_alive():
                    _stop(proc)
                proc.join()
                del running[sentinel]
                cores.give_back(core)
                if uid is not None:  # nothing of it may meet the next job's controllers
                    host.clear_user(uid)
                    free_uids.append(uid)
                outcome = _outcome(work, proc.exitcode, late, deadline_s)
                yield sub, key, outcome, work
                shutil.rmtree(work, ignore_errors=True)
    finally:
        for proc, *_, uid in running.values():
            _stop(proc)
            if uid is not None:  # a stopped job's controllers go with it
                host.clear_user(uid)


def _stop(proc: Any) -> None:
    """Ask a worker to stop (it kills its controller's processes), then make it."""
    with contextlib.suppress(OSError):
        os.kill(proc.pid, signal.SIGTERM)
    proc.join(5.0)
    if proc.is_alive():
        proc.kill()
        proc.join()


def _outcome(work: Path, exitcode: int | None, late: bool, deadline_s: float) -> dict[str, Any]:
    if late:
        return {"ok": False, "error": f"grading took longer than {deadline_s:.0f} s and "
                                      f"was stopped"}
    try:
        return json.loads((work / OUTCOME).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        how = (f"signal {-exitcode}" if exitcode is not None and exitcode < 0
               else f"exit code {exitcode}")
        return {"ok": False, "error": f"the grading process died ({how})"}
