"""What a student may see of a grade that rests on scenarios they do not have.

A hidden scenario set exists so that a controller cannot be tuned to its scripts. Its
scripted eye readings, start positions, durations and timings must therefore never
reach the students: not in a finding's numbers, not in its sentence, not in a plot, not
in a run summary, and not in text the student's own program wrote (a hostile
controller can raise an exception whose message is the reading it was given).

:func:`redact_hidden` keeps, for a task a hidden scenario feeds, the verdict, the
points, the parts' verdicts and each finding's term at fault (its code, which names the
term, and the sentences of its message that hold no number); it drops measured and
expected values, numbers, plots and the hidden runs' summaries and seeds, and names a
hidden scenario only as "a hidden scenario". Tasks only public scenarios feed keep their
whole feedback. Pure data in, pure data out: the writers render the result.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable
from dataclasses import replace

from grader.reports.model import GradeReport
from grader.tasks.result import Cause, Diagnostic, TaskResult

HIDDEN_NAME = "a hidden scenario"
#: said in place of a finding's sentences that all held numbers
NUMBERS_WITHHELD = ("(The numbers behind this finding come from a hidden scenario and are "
                    "not shown.)")

#: names that may hold digits without being a value: motor_1, target_angle[6], 2*pi
_NAMES = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(?:\[[0-9.]+\])?|2\s*\*\s*pi|2π")
_SENTENCE = re.compile(r"(?<=[.!?:;])\s+|\n+")


def redact_hidden(report: GradeReport, hidden_scenarios: Iterable[str],
                  hidden_tasks: Iterable[str]) -> GradeReport:
    """``report`` as a student may see it when ``hidden_scenarios`` were graded, feeding
    ``hidden_tasks`` (see the module docstring). No hidden scenario: ``report`` itself."""
    names = sorted(set(hidden_scenarios), key=len, reverse=True)
    tasks = set(hidden_tasks)
    if not names:
        return report

    pattern = re.compile("|".join(rf"(?<![A-Za-z0-9_]){re.escape(n)}(?![A-Za-z0-9_])"
                                  for n in names))

    def text(s: str, strict: bool) -> str:
        s = pattern.sub(HIDDEN_NAME, s)
        return _without_numbers(s) if strict else s

    def names_hidden(d: Diagnostic) -> bool:
        return bool(pattern.search(d.message) or (d.cause and pattern.search(d.cause.summary)))

    def task(t: TaskResult) -> TaskResult:
        strict = t.id in tasks
        # a finding that names a hidden scenario rests on it, whichever task gave it
        diagnostics = [_diagnostic(d, strict or names_hidden(d), text) for d in t.diagnostics]
        if not strict:
            return replace(t, diagnostics=diagnostics)
        parts = t.metrics.get("components")
        metrics = {"components": {
            name: {k: part[k] for k in ("points", "earned", "passed") if k in part}
            for name, part in parts.items() if isinstance(part, dict)}} \
            if isinstance(parts, dict) else {}
        return replace(t, diagnostics=diagnostics, metrics=metrics, figures=[])

    return replace(
        report,
        tasks=[task(t) for t in report.tasks],
        reason=text(report.reason, True) or "It could not be graded on a hidden scenario.",
        scenarios=[s for s in report.scenarios if s.get("scenario") not in names],
        seeds={k: v for k, v in report.seeds.items() if k not in names},
        replays={k: v for k, v in report.replays.items() if k not in names},
        build=report.build,
    )


def _diagnostic(d: Diagnostic, strict: bool, text: Callable[[str, bool], str]) -> Diagnostic:
    cause = d.cause
    if cause is not None:
        cause = Cause(kind=cause.kind, summary=text(cause.summary, strict),
                      evidence={} if strict else cause.evidence)
    if not strict:
        return replace(d, message=text(d.message, False), cause=cause)
    message = text(d.message, True) or NUMBERS_WITHHELD
    return Diagnostic(code=d.code, message=message, severity=d.severity, cause=cause)


def has_number(sentence: str) -> bool:
    """Whether ``sentence`` holds a digit outside a name (``motor_1``, ``target_angle[6]``
    and ``2*pi`` are names, ``0.45`` and ``t = 3 s`` are numbers)."""
    return any(ch.isdigit() for ch in _NAMES.sub("", sentence))


def _without_numbers(text: str) -> str:
    """The sentences of ``text`` that hold no number, in order."""
    kept = [s for s in _SENTENCE.split(text) if s.strip() and not has_number(s)]
    return " ".join(s.strip() for s in kept)
