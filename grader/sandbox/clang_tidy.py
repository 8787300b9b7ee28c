"""clang-tidy's bugprone checks on a C submission: confined, bounded, cached by content.

clang-tidy comes from its PyPI wheel (the ``clang-tidy`` package, a dependency of the
grader), so ``pip install .`` brings it; where it is missing or cannot run, C still
grades and :attr:`TidyResult.reason` says why, for the report.

The student's files are untrusted, so the run is bounded like the compile
(grader.sandbox.tool_run: a copy of the sources, stdin closed, its own process group,
time, CPU, memory and output limits); clang-tidy reads no configuration file (its
options are given whole by ``--config``) and no compilation database (the flags follow
``--``). It reads only the copied
submission, our Webots headers and the system's standard headers: a submission whose
``#include`` names a path outside itself (absolute, ``..``, computed by a macro) or that
uses ``#embed`` is not analysed at all, and the report says so.

The result is cached by the content of the sources, the checks and the tool's identity,
next to the C builds (grader.sandbox.runtimes.c_build's cache folder).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from grader.analysis.source_checks import SourceNote
from grader.sandbox.runtimes import c_build
from grader.sandbox.tool_run import ending, run_on_copy

#: the checks run (clang-tidy's names); the compiler's warnings come with the build
CHECKS: tuple[str, ...] = (
    "bugprone-integer-division",
    "bugprone-macro-parentheses",
    "bugprone-sizeof-expression",
    "bugprone-assignment-in-if-condition",
    "readability-misleading-indentation",
    "bugprone-narrowing-conversions",
)
#: compiler warnings asked of clang's front end too (they also come from the build)
WARNINGS: tuple[str, ...] = ("-Wimplicit-fallthrough", "-Wparentheses")
TIMEOUT_S = 20.0
_INCLUDE = re.compile(r"^[ \t]*#[ \t]*(include|include_next|import|embed)\b[ \t]*(.*)$",
                      re.MULTILINE)
_DIAGNOSTIC = re.compile(r"^(?P<file>[^:\n]+):(?P<line>\d+):(?P<col>\d+): (?P<kind>warning|error):"
                         r" (?P<msg>.*?) \[(?P<rule>[\w.,-]+)\]$")
_MACRO = re.compile(r"^[^:\n]+:\d+:\d+: note: expanded from macro '(\w+)'$")


@dataclass(frozen=True)
class TidyResult:
    """clang-tidy's diagnostics on the submission, or why there are none."""

    ran: bool
    notes: tuple[SourceNote, ...] = ()
    #: why it did not run (for the report), "" when it ran
    reason: str = ""


@cache
def executable() -> Path | None:
    """clang-tidy from its wheel (or ``$SALAMANDER_GRADER_CLANG_TIDY``), None when absent."""
    env = os.environ.get("SALAMANDER_GRADER_CLANG_TIDY")
    if env is not None:
        return Path(env) if env and Path(env).is_file() else None
    try:
        import clang_tidy  # type: ignore[import-not-found]
    except ImportError:
        return None
    try:
        path = Path(clang_tidy.get_executable("clang-tidy"))
    except (OSError, AttributeError):
        return None
    return path if path.is_file() else None


def unsafe_include(sources: dict[str, bytes]) -> str | None:
    """Why the sources may not be analysed (an include reaching outside the submission),
    or None. Backslash-newlines are joined first, as the preprocessor does."""
    for name, data in sources.items():
        text = data.decode("utf-8", "replace").replace("\\\r\n", "").replace("\\\n", "")
        for m in _INCLUDE.finditer(text):
            directive, arg = m.group(1), m.group(2).strip()
            line = text.count("\n", 0, m.start()) + 1
            if directive == "embed":
                return f"{name}:{line}: #embed reads a file"
            quoted = re.match(r'^(?:"([^"]*)"|<([^>]*)>)', arg)
            if not quoted:
                return f"{name}:{line}: #{directive} of a computed name"
            target = quoted.group(1) or quoted.group(2) or ""
            parts = Path(target).parts
            if target.startswith(("/", "\\")) or ".." in parts or ":" in target:
                return f"{name}:{line}: #{directive} of {target!r}, outside the submission"
    return None


def _key(tool: Path, sources: dict[str, bytes]) -> str:
    h = hashlib.sha256()
    stat = tool.stat()
    for part in (str(tool).encode(), str(stat.st_size).encode(), str(stat.st_mtime_ns).encode(),
                 " ".join((*CHECKS, *WARNINGS)).encode(),
                 *(p.read_bytes() for p in c_build.HEADERS),
                 *(x for name, data in sources.items() for x in (name.encode(), data))):
        h.update(len(part).to_bytes(8, "little"))
        h.update(part)
    return h.hexdigest()[:32]


def _command(tool: Path, sources: dict[str, bytes]) -> Callable[[Path], list[str]]:
    config = json.dumps({"Checks": "-*," + ",".join(CHECKS), "WarningsAsErrors": "",
                         "HeaderFilterRegex": "", "SystemHeaders": False})
    files = [name for name in sources if name.endswith(".c")]
    return lambda _work: [str(tool), f"--config={config}", "--quiet", *files, "--", "-xc",
                          "-std=gnu11", *WARNINGS, "-isystem", str(c_build.INCLUDE_DIR)]


def parse(output: str, sources: dict[str, bytes]) -> tuple[SourceNote, ...]:
    """clang-tidy's warnings on the student's files, each with its line and macros."""
    texts = {name: data.decode("utf-8", "replace").splitlines() for name, data in sources.items()}
    notes: list[SourceNote] = []
    pending: dict[str, object] | None = None

    def flush() -> None:
        if pending is not None:
            notes.append(SourceNote(**pending))  # type: ignore[arg-type]

    for raw in output.splitlines():
        m = _DIAGNOSTIC.match(raw)
        if m:
            flush()
            pending = None
            file = m.group("file").removeprefix("./")
            if file not in texts or m.group("kind") != "warning":
                continue
            line = int(m.group("line"))
            lines = texts[file]
            pending = {"file": file, "line": line, "column": int(m.group("col")),
                       "tool": "clang-tidy", "rule": m.group("rule").split(",")[0],
                       "message": m.group("msg"),
                       "text": lines[line - 1].strip() if 0 < line <= len(lines) else "",
                       "macros": ()}
            continue
        macro = _MACRO.match(raw)
        if macro and pending is not None:
            pending["macros"] = (*pending["macros"], macro.group(1))  # type: ignore[misc]
    flush()
    return tuple(dict.fromkeys(notes))


def tidy(sources: dict[str, bytes]) -> TidyResult:
    """clang-tidy's checks on ``sources`` (relative name -> bytes), cached by content."""
    tool = executable()
    if tool is None:
        return TidyResult(False, reason="clang-tidy is not installed (pip install clang-tidy)")
    refused = unsafe_include(sources)
    if refused:
        return TidyResult(False, reason=f"clang-tidy was not run: {refused}")
    key = _key(tool, sources)
    entry = c_build.cache_root() / "tidy" / f"{key}.json"
    with contextlib.suppress(OSError, ValueError, KeyError):
        record = json.loads(entry.read_text())
        return TidyResult(True, parse(record["output"], sources))
    try:
        run = run_on_copy(_command(tool, sources), sources, TIMEOUT_S, tool)
    except OSError as exc:
        return TidyResult(False, reason=f"clang-tidy could not run: {exc.strerror or exc}")
    if run.failure:
        return TidyResult(False, reason=f"clang-tidy {run.failure}")
    output = run.output
    if run.returncode not in (0, 1) and not _DIAGNOSTIC.search(output):
        return TidyResult(False, reason=f"clang-tidy stopped ({ending(run.returncode)})")
    entry.parent.mkdir(parents=True, exist_ok=True)
    with contextlib.suppress(OSError):
        os.chmod(c_build.cache_root(), 0o700)
    staged = entry.with_suffix(f".{os.getpid()}.tmp")
    staged.write_text(json.dumps({"output": output}))
    os.replace(staged, entry)
    return TidyResult(True, parse(output, sources))
