"""Grading one submission, in a worker process of the batch (one core of work).

:func:`grade_submission` runs in a fresh process per submission (see
:mod:`grader.batch.runner`): the scenarios run one after the other (``grade(...,
jobs=1)``), so that ``--jobs N`` keeps N cores busy and no more. It copies the
submission into a private folder, grades it, writes ``report.json`` and
``report.html`` into a new folder that the batch moves into place only when all went
well, and leaves its outcome in ``outcome.json`` for the batch to read once this
process has exited.

A probe comes first: the shortest scenario alone. A controller that cannot reach its
first ``robot.step()`` there (a syntax error, a missing module, an exit or an endless
loop at start-up) fails the same way in every scenario, because it has seen nothing of
the world yet; it is reported not gradable at once, with the probe's reason, instead of
waiting for the start-up limit in every scenario.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import sys
import tempfile
import traceback
from pathlib import Path
from typing import Any

from grader.batch.discovery import Submission
from grader.config import GradingConfig, load_config
from grader.reports.html_report import write_html_report
from grader.reports.model import GradeReport
from grader.reports.outputs import write_outputs
from grader.reports.redaction import redact_hidden
from grader.sandbox.limits import Limits
from grader.sandbox.placement import pin_to
from grader.tasks.scoring import ENDING_CODES

OUTCOME = "outcome.json"
#: a student's whole report, for the staff, when a hidden scenario was graded
STAFF_HTML = "staff-report.html"


def grade_submission(sub: Submission, work: Path, scenarios: str | None,
                     task_ids: list[str], limits: Limits, staging_root: Path,
                     core: int | None = None) -> None:
    """Grade ``sub``; reports go to ``work/report/``, the outcome to ``work/outcome.json``.
    ``core``: the CPU core this worker (and the controllers it starts) runs on.

    Never raises: an exception of ours becomes ``{"ok": false, "error": ...}``.
    """
    signal.signal(signal.SIGTERM, _stop)  # runs the finally clauses: children are killed
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the batch's to act on
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})
    pin_to(core)
    outcome: dict[str, Any]
    stage = Path(tempfile.mkdtemp(prefix=f"{sub.name}-", dir=staging_root))
    try:
        os.chmod(stage, 0o755)
        controller = sub.stage(stage / "submission")
        config = load_config(scenarios)
        report = grade_with_probe(controller, config, task_ids, limits)
        report.controller = sub.label
        out = work / "report"
        # report.html is what a student may be shown: a hidden scenario's scripts never in
        # it; the staff keep everything (report.json, and staff-report.html beside it)
        shown = redact_hidden(report, config.hidden_scenarios, config.tasks_fed_by_hidden())
        write_outputs(report, json_path=out / "report.json")
        write_outputs(shown, report_dir=out)
        if shown is not report:
            write_html_report(report, out / STAFF_HTML)
        outcome = {"ok": True, "report": report.to_dict()}
    except BaseException as exc:  # every failure of ours becomes a row
        outcome = {"ok": False,
                   "error": f"{type(exc).__name__}: {exc}".strip()[:500],
                   "traceback": traceback.format_exc()[-4000:]}
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    (work / OUTCOME).write_text(json.dumps(outcome, allow_nan=False), encoding="utf-8")


def _stop(signum: int, _frame: object) -> None:
    sys.exit(128 + signum)


def grade_with_probe(controller: Path, config: GradingConfig, task_ids: list[str],
                     limits: Limits | None = None) -> GradeReport:
    """Grade ``controller`` (one scenario at a time) after the start-up probe."""
    from grader.grading import grade, not_gradable, run_scenario
    from grader.sandbox.runtimes import PrepareError, prepare

    wanted = task_ids or list(config.assignment.tasks)
    scenarios = config.scenarios_for(wanted)
    try:
        prepare(controller)  # C: compiled (and cached) here, as check does it
    except PrepareError:  # not_compiled, or not a controller file: said as check says it
        return grade(controller, task_ids=wanted, jobs=1, config=config, limits=limits)
    if scenarios:
        probe = min(scenarios, key=lambda s: (s.duration_s, s.name))
        run = run_scenario(str(controller), probe, limits=limits)
        if run.status != "ok" and (run.recording is None or run.recording.n == 0):
            # it never reached its first step: not gradable, without the other scenarios
            reason = run.message or f"the controller could not be run ({run.status})"
            return not_gradable(config, wanted, ENDING_CODES.get(run.status, "controller_error"),
                                reason, scenarios=[run.summary],
                                assignment=config.assignment.constants.to_dict(),
                                seeds={run.scenario.name: run.scenario.seed})
    return grade(controller, task_ids=wanted, jobs=1, config=config, limits=limits)
