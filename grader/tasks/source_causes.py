"""The source's own evidence joined to the findings it explains.

For a C controller: clang-tidy's bugprone checks (grader.sandbox.clang_tidy) and the
compiler's warnings of the declared kinds (the build's); for Python: the AST's checks and
ruff's (grader.analysis.source_checks, grader.sandbox.ruff_lint). A diagnostic on a line
that computes a failing task's targets, directly or through a variable or macro the line
defines (grader.analysis.source_checks.SourceFlow), joins that task's first finding as its
likely cause (a :class:`Cause` of kind "source", with file:line and the line quoted). The
others stay notes of the build. Where a tool cannot run, grading goes on and the notes
say so.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from grader.analysis.source_checks import (
    SourceFlow,
    SourceNote,
    compiler_notes,
    python_notes,
)
from grader.tasks.result import Cause, Diagnostic, TaskResult


@dataclass
class SourceEvidence:
    """What the source shows, and what of it could not be looked at."""

    notes: list[SourceNote] = field(default_factory=list)
    flows: dict[str, SourceFlow] = field(default_factory=dict)
    #: tools that could not run, and why (for the report)
    unavailable: list[str] = field(default_factory=list)


#: a source larger than this is not read for evidence (a controller is a few KiB)
MAX_SOURCE_BYTES = 256 * 1024


def gather(controller: str | Path, language: str, warnings: list[str] | tuple[str, ...] = ()
           ) -> SourceEvidence:
    """The source evidence of ``controller`` (a ``language`` file that prepared); a
    submission too large or too deeply nested to read is graded without it, and the
    evidence says so."""
    try:
        return _gather(Path(controller), language, warnings)
    except (RecursionError, MemoryError):
        return SourceEvidence(unavailable=[
            "the source is too deeply nested to be read for evidence; it is graded on "
            "its runs alone"])


def _gather(path: Path, language: str, warnings: list[str] | tuple[str, ...]
            ) -> SourceEvidence:
    evidence = SourceEvidence()
    try:
        size = path.stat().st_size
    except OSError:
        return evidence
    if size > MAX_SOURCE_BYTES:
        evidence.unavailable.append(
            f"{path.name} is {size // 1024} KiB, more than the {MAX_SOURCE_BYTES // 1024} KiB "
            "read for evidence; it is graded on its runs alone")
        return evidence
    if language == "c":
        from grader.sandbox import clang_tidy
        from grader.sandbox.runtimes.c import controller_sources

        try:
            sources = controller_sources(path)
        except OSError:
            return evidence
        if sum(len(data) for data in sources.values()) > MAX_SOURCE_BYTES:
            evidence.unavailable.append("the sources are too large to be read for evidence")
            return evidence
        texts = {name: data.decode("utf-8", "replace") for name, data in sources.items()}
        tidy = clang_tidy.tidy(sources)
        if not tidy.ran:
            evidence.unavailable.append(f"{tidy.reason}; C is graded without its checks")
        evidence.notes.extend(tidy.notes)
        evidence.notes.extend(compiler_notes(warnings, texts))
        evidence.flows = {name: SourceFlow.of(text, "c") for name, text in texts.items()}
    elif language == "python":
        from grader.sandbox.ruff_lint import ruff_notes

        try:
            text = path.read_text(encoding="utf-8", errors="replace")
        except OSError:
            return evidence
        evidence.notes.extend(python_notes(text, path.name))
        found, why = ruff_notes(text, path.name)
        evidence.notes.extend(found)
        if why:
            evidence.unavailable.append(f"{why}; Python is graded with the AST's checks only")
        evidence.flows = {path.name: SourceFlow.of(text, "python")}
    evidence.notes.sort(key=lambda n: (n.file, n.line, n.column, n.rule))
    return evidence


#: rule -> what it means for a controller and how it is fixed, in the student's terms;
#: also the order in which rules are preferred when several point at one finding
RULE_HINTS: dict[str, str] = {
    "bugprone-integer-division": (
        "an int divided by an int is an int (CONTROL_STEP / 1000 is 0, i / L is 0 until i "
        "reaches L, 2 / 3 is 0): make one operand a double, as the handout's "
        "(double)CONTROL_STEP / 1000.0 and (double)i / L do"),
    "floor-division-in-factor": "use / for a factor, not //",
    "-Wabsolute-value": (
        "abs() is for ints: on a double it truncates toward 0; fabs() is the double one, and "
        "a signed difference needs no abs() at all"),
    "int-truncation": "int() of a fraction is 0: leave the value a float",
    "abs-of-difference": "the sign of eyeR_val - eyeL_val says which way to turn: keep it",
    "bugprone-assignment-in-if-condition": "= assigns, == compares",
    "-Wparentheses": "= assigns, == compares (and a && b || c needs its parentheses)",
    "assignment-in-if-condition": "== compares; := assigns",
    "B015": "a comparison on its own line does nothing: = assigns",
    "-Wimplicit-fallthrough": "a case without break runs on into the next case",
    "readability-misleading-indentation": (
        "only the first statement after an if without braces is conditional: add { }"),
    "-Wmisleading-indentation": (
        "only the first statement after an if without braces is conditional: add { }"),
    "missing-parentheses": "x / (2 * pi) needs its parentheses",
    "bugprone-macro-parentheses": (
        "a macro is pasted as text: #define GAIN 2 / 3 makes GAIN * x read 2 / 3 * x; put "
        "the replacement in parentheses"),
    "bugprone-narrowing-conversions": "a double stored in an int loses its fraction",
    "bugprone-sizeof-expression": "this sizeof is not the size of the array meant",
}


def _preference(note: SourceNote) -> tuple[int, str, int, int]:
    order = list(RULE_HINTS)
    rank = order.index(note.rule) if note.rule in order else len(order)
    return rank, note.file, note.line, note.column


def source_cause(note: SourceNote) -> Cause:
    tool = {"clang-tidy": "clang-tidy", "compiler": "the compiler", "ruff": "ruff",
            "python-ast": "the grader's reading of your code"}[note.tool]
    hint = RULE_HINTS.get(note.rule)
    return Cause("source", f"Likely cause, {note.where}: `{note.text}`: {tool} says "
                 f"{note.message} [{note.rule}]" + (f"; {hint}." if hint else "."),
                 note.to_dict())


def _first_finding(task: TaskResult) -> Diagnostic | None:
    return next((d for d in task.diagnostics if d.severity != "info"), None)


def attach_sources(tasks: list[TaskResult], evidence: SourceEvidence) -> list[str]:
    """Join each note to the first finding of the failing tasks its line feeds, in place;
    the notes that join no finding, as lines for the build notes."""
    failing = {t.id: t for t in tasks if t.status != "passed"}
    unjoined: list[str] = []
    quoted: set[int] = set()  # findings that quote a line already: one line each
    for note in sorted(evidence.notes, key=_preference):
        flow = evidence.flows.get(note.file)
        try:
            fed = flow.tasks_fed(note.line, note.macros) if flow is not None else set()
        except RecursionError:  # a chain of thousands of names: said as a note only
            fed = set()
        joined = False
        for tid in sorted(fed & set(failing)):
            first = _first_finding(failing[tid])
            if first is None:
                continue
            joined = True
            if id(first) in quoted:
                continue  # one line per finding: the first (by line) is the one quoted
            quoted.add(id(first))
            cause = source_cause(note)
            if first.cause is None or first.cause.kind == "prerequisite":
                first.cause = cause
            else:  # a slip the numbers name, or an experiment: the line backs it
                first.cause.evidence.setdefault("source", []).append(note.to_dict())
            if cause.summary not in first.message:
                first.message = f"{first.message} {cause.summary}"
        if not joined and note.tool != "compiler":  # the compiler's are in the notes already
            unjoined.append(note.said())
    return unjoined
