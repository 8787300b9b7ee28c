"""Grade one controller: run the scenarios its tasks need (in parallel), then the tasks.

One way through: scenario files (grader.config) -> one worker process per scenario,
each running the world and the controller's own child process (grader.episode) -> a
:class:`~grader.tasks.context.ScenarioRun` of plain numpy data back in this process ->
the task graders (grader.tasks) -> a :class:`~grader.reports.model.GradeReport`.

Deterministic whatever ``jobs`` is: each scenario runs in a fresh world in its own
process, results are collected by scenario name, and tasks are graded in rubric order.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor, ThreadPoolExecutor, as_completed
from pathlib import Path
from typing import TYPE_CHECKING, Any

from grader.sandbox.limits import Limits
from grader.sandbox.placement import CoreSlots, claim_core
from grader.sandbox.runtimes import PrepareError, prepare, runtime_for

if TYPE_CHECKING:
    from grader.config import GradingConfig, Scenario
    from grader.reports.model import GradeReport
    from grader.tasks.context import ScenarioRun, TaskContext
    from grader.tasks.result import TaskResult
    from grader.tasks.source_causes import SourceEvidence

# (the tasks, the reports and the scenario files' validator are imported where they are
# used: a check starts its scenarios before it needs them, see grade())

#: progress(event, scenario_name, done_count, total_count)
Progress = Callable[[str, str, int, int], None]


def scenario_world(scenario: Scenario) -> Any:
    """The scenario's world, with its start pose if it sets one (a ``WorldSpec``)."""
    from grader.world.worlds import get_world

    spec = get_world(scenario.world)
    if scenario.start is not None:
        import math

        x, y, z = scenario.start.position
        start = scenario.start
        yaw = None if start.yaw_deg is None else math.radians(start.yaw_deg)
        pitch = None if start.pitch_deg is None else math.radians(start.pitch_deg)
        spec = spec.with_start(x, y, z, yaw, pitch=pitch)
    return spec


def run_scenario(controller_path: str, scenario: Scenario,
                 replay_dir: str | None = None, limits: Limits | None = None,
                 replay_as: str = "yours", transform: Any = None) -> ScenarioRun:
    """Run one scenario (in a worker process) and return its outcome as plain data.

    ``limits``: the controller's (:class:`Limits`' defaults when None). ``replay_as``:
    whose run a replay shows (drawn on its frames, and in its file name unless
    "yours"). ``transform``: an experiment's change to the targets sent
    (grader.episode.TargetTransform)."""
    from grader.analysis.locomotion import run_summary
    from grader.config import to_sensor_script
    from grader.episode import run_episode
    from grader.sandbox.controller_output import bounded
    from grader.tasks.context import ScenarioRun
    from grader.world.arena import outline

    spec = scenario_world(scenario)
    replay = None
    if replay_dir is not None and not scenario.is_bench:
        from grader.world.replay import ReplayOptions

        suffix = "" if replay_as == "yours" else f".{replay_as}"
        replay = ReplayOptions(path=Path(replay_dir) / f"{scenario.name}{suffix}.gif",
                               label=f"{scenario.name}: {replay_as}")
    episode = run_episode(controller_path, spec, scenario.duration_s,  # type: ignore[arg-type]
                          sensor_script=to_sensor_script(scenario.sensors), seed=scenario.seed,
                          replay=replay, hold_body=scenario.hold_body, limits=limits,
                          transform=transform)
    summary = run_summary(episode, scenario.name)
    summary["hold_body"] = scenario.hold_body
    summary["controller_output"] = bounded(episode.log)
    if episode.confinement:
        summary["confinement"] = episode.confinement
    if episode.replay_path:
        summary["replay_path"] = episode.replay_path
    return ScenarioRun(scenario=scenario, status=episode.status, message=episode.message,
                       recording=episode.recording, summary=summary,
                       arena=outline(spec.arena))


def _task_order(config: GradingConfig, task_ids: list[str]) -> list[str]:
    """Requested tasks in rubric order, prerequisites first."""
    tasks = config.assignment.tasks
    order: list[str] = []

    def visit(tid: str, stack: tuple[str, ...]) -> None:
        if tid in order or tid in stack:
            return
        for pre in tasks[tid].prerequisites:
            if pre in task_ids:
                visit(pre, (*stack, tid))
        order.append(tid)

    for tid in tasks:
        if tid in task_ids:
            visit(tid, ())
    return order


def grade_runs(config: GradingConfig, runs: dict[str, ScenarioRun],
               task_ids: list[str],
               experiment: Callable[[ScenarioRun, Any], ScenarioRun] | None = None
               ) -> list[TaskResult]:
    """The task results from finished runs (no simulation here: testable by hand).

    ``experiment(run, transform)``, when given, runs a world scenario again with the
    targets transformed (grader.experiment), for the failed world parts only."""
    from grader.tasks.context import TaskContext
    from grader.tasks.registry import TASKS
    from grader.tasks.slip_causes import attach_slips

    results: dict[str, TaskResult] = {}

    def context(tid: str, runs: dict[str, ScenarioRun]) -> TaskContext:
        task_cfg = config.assignment.tasks[tid]
        feeding = {n: r for n, r in sorted(runs.items()) if tid in r.scenario.feeds}
        failed = [p for p in task_cfg.prerequisites if p in results
                  and results[p].status != "passed"]
        credit = {p: results[p].score / results[p].max_score if results[p].max_score else 0.0
                  for p in task_cfg.prerequisites if p in results}
        findings = {p: [d.code for d in results[p].diagnostics if d.severity == "error"]
                    for p in failed}
        return TaskContext(config.assignment, task_cfg, feeding, failed, credit, findings,
                           dict(sorted(runs.items())))

    experimenter = None
    if experiment is not None:
        from grader.experiment import Experimenter

        experimenter = Experimenter(experiment, lambda tid, r: TASKS[tid](context(tid, r)))
    for tid in _task_order(config, task_ids):
        ctx = context(tid, runs)
        results[tid] = TASKS[tid](ctx)
        attach_slips(ctx, results[tid])
        if experimenter is not None:
            experimenter.explain(ctx, results[tid])
    rubric = [t for t in config.assignment.tasks if t in results]
    return [results[t] for t in rubric]


def _ungradable_reason(runs: dict[str, ScenarioRun]) -> str | None:
    """Why nothing at all can be measured (every run failed before its first step)."""
    if runs and all(r.status != "ok" and (r.recording is None or r.recording.n == 0)
                    for r in runs.values()):
        first = runs[sorted(runs)[0]]
        return first.message or f"the controller could not be run ({first.status})"
    return None


def grade(controller_path: str | Path, scenarios_dir: str | Path | None = None,
          task_ids: list[str] | None = None, jobs: int | None = None,
          progress: Progress | None = None, replays: bool | str | Path = False,
          config: GradingConfig | None = None, limits: Limits | None = None,
          replays_beside: str | Path | None = None) -> GradeReport:
    """Grade ``controller_path``; ConfigError for bad scenario files, KeyError for task ids.

    ``replays`` may be True (GIFs in a temporary folder next to nothing: pass a folder to
    keep them) or a folder path. ``replays_beside`` (with ``replays``): a controller (the
    reference) run on each replayed scenario too, its replay beside the graded one's in
    one animation; it costs a run per world scenario and changes no score.

    With workers, the scenarios start before the folder is validated: read as they
    would be once it is (:func:`grader.config.loader.unchecked_scenarios`), they run while
    the validator and the tasks load, a third of the start-up. The runs are kept only if
    the validated folder gives the same scenarios; a folder that is not valid stops them
    and is reported as it always is, before anything is graded.
    """
    from grader.reports.model import GradeReport

    started = time.perf_counter()
    loaded = config is None
    controller = str(Path(controller_path))
    replay_dir: str | None = None
    workers: _Workers | None = None
    prepared = None
    if loaded and (jobs is None or jobs > 1):
        from grader.config.loader import unchecked_scenarios

        early = unchecked_scenarios(scenarios_dir, task_ids)
        n_early = max(1, min(jobs or os.cpu_count() or 1, len(early or ())))
        if early and n_early > 1:
            # prepared once (C: compiled, cached by content) before any worker runs it
            prepared = _prepare(controller)
            if prepared[2] is None:
                replay_dir = _replay_folder(replays)
                workers = _Workers(n_early)
                workers.submit(controller, early, replay_dir, limits)
    try:
        with _ctrl_c_deferred():  # while it imports the validator and the tasks
            if config is None:
                from grader.config import load_config

                config = load_config(scenarios_dir)
            _import_the_grading()
        all_ids = list(config.assignment.tasks)
        wanted = list(task_ids) if task_ids else all_ids
        unknown = [t for t in wanted if t not in config.assignment.tasks]
        if unknown:
            raise KeyError(f"unknown task {', '.join(unknown)}; tasks are {', '.join(all_ids)}")
        if loaded:  # a scenario folder of the caller's: it must show what it gives points for
            from grader.config import require_every_part_shown

            require_every_part_shown(config, wanted)
        scenarios = config.scenarios_for(wanted)
        if workers is not None and workers.scenarios != scenarios:
            workers.end()  # not what the validated folder runs: start again from it
            workers = None
    except KeyboardInterrupt:
        if workers is not None:
            workers.stop()  # at once: the grader answers Ctrl-C with its one line
        raise
    except BaseException:  # the folder is not valid (or a failure of ours)
        if workers is not None:
            workers.end()
        raise
    language, build, unprepared = prepared or _prepare(controller)
    # the most the graded tasks can earn, whatever happens next
    max_score = config.assignment.max_score(wanted)
    if unprepared is not None:
        report = not_gradable(
            config, wanted, "not_compiled" if language == "c" else "controller_error",
            unprepared.message, controller=controller, language=language,
            build={"notes": [], "output": unprepared.details},
            assignment=config.assignment.constants.to_dict())
        report.wall_time_s = time.perf_counter() - started
        return report
    if replay_dir is None:
        replay_dir = _replay_folder(replays)
    runs: dict[str, ScenarioRun] = {}
    n_jobs = max(1, min(jobs or os.cpu_count() or 1, len(scenarios)))
    total = len(scenarios)
    if progress:
        for s in scenarios:
            progress("start", s.name, 0, total)
    evidence: Future[SourceEvidence]  # started once the workers exist: see below
    if workers is None and n_jobs == 1:
        evidence = _gather_meanwhile(controller, language, build)
        for s in scenarios:
            runs[s.name] = run_scenario(controller, s, replay_dir, limits)
            if progress:
                progress("done", s.name, len(runs), total)
    else:
        if workers is None:
            workers = _Workers(n_jobs)
            workers.submit(controller, scenarios, replay_dir, limits)
        # every worker is forked by now (fork starts them all at the first submit,
        # spawn forks none): no fork copies the thread that gathers the evidence
        evidence = _gather_meanwhile(controller, language, build)
        workers.collect(runs, progress, total)
    if replays_beside is not None and replay_dir is not None:
        _replays_beside(str(replays_beside), runs, replay_dir, limits)

    def experiment(run: ScenarioRun, transform: Any) -> ScenarioRun:
        return run_scenario(controller, run.scenario, None, limits, transform=transform)

    from grader.tasks.c_terms import in_language
    from grader.tasks.scoring import ENDING_CODES

    tasks = grade_runs(config, runs, wanted, experiment)
    source_notes = _source_evidence(tasks, evidence.result())
    in_language(tasks, language)
    reason = _ungradable_reason(runs)
    summaries = [runs[n].summary for n in sorted(runs)]
    report_kwargs: dict[str, Any] = dict(
        controller=controller,
        scenarios=summaries,
        assignment=config.assignment.constants.to_dict(),
        seeds={n: runs[n].scenario.seed for n in sorted(runs)},
        replays={n: Path(r.summary["replay_path"]) for n, r in sorted(runs.items())
                 if r.summary.get("replay_path")},
    )
    if reason is not None:
        code = ENDING_CODES.get(runs[sorted(runs)[0]].status, "controller_error")
        report = not_gradable(config, wanted, code, reason, **report_kwargs)
    else:
        report = GradeReport(tasks=tasks, max_score=max_score, **report_kwargs)
    report.language = language
    report.build = {**build, **source_notes}
    report.wall_time_s = time.perf_counter() - started
    return report


def _import_the_grading() -> None:
    """What grading the runs imports, imported now: while the scenarios run, not after
    them, and where a Ctrl-C is held (see :func:`_ctrl_c_deferred`)."""
    import grader.experiment
    import grader.tasks.c_terms
    import grader.tasks.registry
    import grader.tasks.scoring
    import grader.tasks.slip_causes
    import grader.tasks.source_causes  # noqa: F401


def _replay_folder(replays: bool | str | Path) -> str | None:
    """The folder the replays go to (made now), None for none."""
    if not replays:
        return None
    if isinstance(replays, str | Path):
        folder = str(replays)
    else:
        import tempfile

        folder = tempfile.mkdtemp(prefix="salamander-replays-")
    Path(folder).mkdir(parents=True, exist_ok=True)
    return folder


class _Workers:
    """The processes that run a check's scenarios, each on a core of its own (so that
    no two pair up on one: see grader.sandbox.placement), longest scenario first (so
    that the pool is not left waiting on one long world at the end)."""

    def __init__(self, n_jobs: int) -> None:
        from grader.sandbox.scratch import make_scratch

        #: where each worker leaves its runs (see :func:`_run_into`)
        self.results = make_scratch("results")
        context = multiprocessing.get_context()
        slots = CoreSlots(n_jobs)
        cores = [core for core in (slots.take() for _ in range(n_jobs)) if core is not None]
        claimed = context.Value("i", 0)  # how many workers have taken their core
        self.pool = ProcessPoolExecutor(max_workers=n_jobs, mp_context=context,
                                        initializer=_start_worker,
                                        initargs=(claimed, cores, os.getpid()))
        self.scenarios: list[Scenario] = []
        self._futures: dict[Future[ScenarioRun], Scenario] = {}

    def submit(self, controller: str, scenarios: list[Scenario], replay_dir: str | None,
               limits: Limits | None) -> None:
        self.scenarios = list(scenarios)
        ordered = sorted(scenarios, key=lambda s: (-s.duration_s, s.name))
        try:
            # forked with Ctrl-C held: a worker forked then notes one and no more, until
            # its initializer ignores it (the grader alone answers Ctrl-C), and one
            # pressed meanwhile stops the grader once they are forked
            with _ctrl_c_deferred():
                self._futures = {
                    self.pool.submit(_run_into, str(self.results), controller, s, replay_dir,
                                     limits): s
                    for s in ordered}
        except BaseException:
            self.stop()
            raise

    def collect(self, runs: dict[str, ScenarioRun], progress: Progress | None,
                total: int) -> None:
        """Each scenario's run into ``runs`` as it ends; the workers then end."""
        try:
            for fut in as_completed(self._futures):
                s = self._futures[fut]
                runs[s.name] = _taken(fut.result())
                if progress:
                    progress("done", s.name, len(runs), total)
        except BaseException:  # Ctrl-C (or a failure of ours): no scenario more
            self.stop()
            raise
        self.pool.shutdown(wait=True)
        self._remove_results()

    def stop(self) -> None:
        """End the pool at once: its queued scenarios cancelled, its workers (and with
        them their controllers, which end with their parent) terminated, not waited for."""
        processes = list((getattr(self.pool, "_processes", None) or {}).values())
        self.pool.shutdown(wait=False, cancel_futures=True)
        for process in processes:
            with contextlib.suppress(OSError, AttributeError, ValueError):
                process.terminate()
        self._remove_results()

    def _remove_results(self) -> None:
        import shutil

        shutil.rmtree(self.results, ignore_errors=True)

    def end(self) -> None:
        """Stop the workers and wait for them to be gone (killed if they linger): for the
        pool's own thread too, which reaps them as well (until it has, a worker it took
        from under this one's wait still looks alive)."""
        processes = list((getattr(self.pool, "_processes", None) or {}).values())
        manager = getattr(self.pool, "_executor_manager_thread", None)
        self.stop()
        for process in processes:
            process.join(timeout=5.0)
            if process.is_alive():
                process.kill()
                process.join(timeout=5.0)
        if manager is not None:
            manager.join(timeout=5.0)


@contextlib.contextmanager
def _ctrl_c_deferred() -> Iterator[None]:
    """Ctrl-C held until the block ends, then raised: a module's import interrupted
    midway fails as a bug of ours would (``RuntimeError: Error calling __set_name__``),
    and the validated load imports the validator and every task while the scenarios
    already run. It takes a fraction of a second."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pressed: list[int] = []
    previous = signal.signal(signal.SIGINT, lambda number, frame: pressed.append(number))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
    if pressed:
        raise KeyboardInterrupt


def _run_into(folder: str, controller: str, scenario: Scenario, replay_dir: str | None,
              limits: Limits | None) -> str:
    """In a worker: :func:`run_scenario`, its run left in a file of ``folder`` (the grader's
    own, private), whose name is what goes back through the pool's pipe.

    A run's recording is 0.1-1 MB; sent through the pipe, a worker stopped in the middle
    of writing it (Ctrl-C, or a folder found not valid once the scenarios had started)
    left half a message there, and the pool's thread waited for the rest for ever, and
    the grader with it at its exit. A name is shorter than the pipe's atomic write."""
    import pickle
    import tempfile

    run = run_scenario(controller, scenario, replay_dir, limits)
    fd, path = tempfile.mkstemp(prefix=f"{scenario.name}.", suffix=".run", dir=folder)
    with os.fdopen(fd, "wb") as out:
        pickle.dump(run, out, protocol=pickle.HIGHEST_PROTOCOL)
    return path


def _taken(path: str) -> ScenarioRun:
    """The run a worker left at ``path`` (see :func:`_run_into`), the file removed."""
    import pickle

    try:
        with open(path, "rb") as runs:
            return pickle.load(runs)  # (written by our worker, in our private folder)
    finally:
        os.unlink(path)


def _start_worker(claimed: Any, cores: list[int], grader_pid: int) -> None:
    """Pool initializer: the worker ends with the grader, then takes its core.

    A grader killed (SIGTERM, SIGKILL) cannot shut its pool down, and its idle workers
    would wait for work forever: on Linux each asks the kernel for SIGTERM when the
    grader's process ends (``PR_SET_PDEATHSIG``), and leaves at once if it already has.
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the grader answers Ctrl-C
    if sys.platform.startswith("linux"):
        import ctypes

        ctypes.CDLL(None).prctl(_PR_SET_PDEATHSIG, signal.SIGTERM, 0, 0, 0)
        if os.getppid() != grader_pid:  # it ended before the request was made
            os._exit(1)
    claim_core(claimed, cores)


#: Linux's prctl option: the signal this process gets when its parent ends
_PR_SET_PDEATHSIG = 1


def _replays_beside(other: str, runs: dict[str, ScenarioRun], replay_dir: str,
                    limits: Limits | None) -> None:
    """Run ``other`` on each scenario that has a replay and make each replay the two runs
    side by side (the graded one left). Its runs are for the pictures only."""
    from grader.config import ConfigError
    from grader.world.replay import side_by_side

    _, _, unprepared = _prepare(other)
    if unprepared is not None:
        raise ConfigError(Path(other), "the controller to replay beside cannot run: "
                          f"{unprepared.message}")
    for name, run in sorted(runs.items()):
        mine = run.summary.get("replay_path")
        if not mine:
            continue
        theirs = run_scenario(other, run.scenario, replay_dir, limits,
                              replay_as="reference").summary.get("replay_path")
        if theirs:
            run.summary["replay_path"] = side_by_side(
                Path(mine), Path(theirs), Path(replay_dir) / f"{name}.beside.gif")


def not_gradable(config: GradingConfig, task_ids: list[str], code: str, reason: str,
                 **report: Any) -> GradeReport:
    """The one way a submission is marked as not gradable (distinct from a 0): every
    wanted task an error with the one finding that says why, in rubric order, no score,
    and the same maximum as a graded run's, so that a gradebook shows "could not be
    graded", never 0 of 0. ``report``: the other fields of the :class:`GradeReport`."""
    from grader.reports.model import GradeReport
    from grader.tasks.result import Diagnostic, TaskResult

    tasks = [TaskResult(id=t, title=config.assignment.tasks[t].title, score=0.0,
                        max_score=float(config.assignment.tasks[t].points), status="error",
                        diagnostics=[Diagnostic(code, reason)])
             for t in config.assignment.tasks if t in task_ids]
    report.setdefault("controller", "")
    return GradeReport(tasks=tasks, gradable=False, reason=reason, score=0.0,
                       max_score=config.assignment.max_score(task_ids), **report)


def _gather_meanwhile(controller: str, language: str, build: dict[str, Any]
                      ) -> Future[SourceEvidence]:
    """The source's evidence (its own checks: the AST's, ruff, clang-tidy), gathered in a
    thread while the scenarios run: it reads the prepared source only, never a run, and
    its tools wait on their own processes (a C file's clang-tidy takes as long as a
    bench scenario). The thread ends with the tools' own time-outs."""
    from grader.tasks.source_causes import gather

    pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="source-evidence")
    try:
        return pool.submit(gather, controller, language, build.get("notes", []))
    finally:
        pool.shutdown(wait=False)


def _source_evidence(tasks: list[TaskResult], evidence: SourceEvidence
                     ) -> dict[str, list[str]]:
    """Join the source's own diagnostics to the findings they explain (in place); what
    stays a note, and which checks could not run, for the report's build section."""
    from grader.tasks.source_causes import attach_sources

    unjoined = attach_sources(tasks, evidence)
    out: dict[str, list[str]] = {}
    if unjoined:
        out["source_notes"] = unjoined
    if evidence.unavailable:
        out["source_checks_unavailable"] = evidence.unavailable
    return out


def _prepare(controller: str) -> tuple[str, dict[str, Any], PrepareError | None]:
    """(language, build notes, the error when it cannot be run) of a controller file."""
    try:
        language = runtime_for(controller).name
    except PrepareError as exc:
        return Path(controller).suffix.lstrip(".") or "unknown", {}, exc
    if not Path(controller).is_file():  # the runs report it, as for any missing file
        return language, {}, None
    try:
        prepared = prepare(controller)
    except PrepareError as exc:
        return language, {}, exc
    return language, ({"notes": list(prepared.notes)} if prepared.notes else {}), None
