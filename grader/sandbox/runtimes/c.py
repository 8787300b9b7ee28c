"""The C runtime: a controller written against Webots' C API (``#include <webots/robot.h>``).

``prepare`` compiles it (:mod:`.c_build`, cached by content) with the other ``.c`` files
of its folder that do not call ``wb_robot_init`` (helpers, as Webots' Makefile compiles
every source of a controller's folder) and the headers beside it. The confined child is
the same Python bootstrap as for Python; once the limits, Landlock and the user switch
are in place it replaces itself with the program (``os.execve``: they all survive it).
``read_ending`` turns what a C program leaves into the student's terms: a fatal signal's
stack into file and line, the undefined-behaviour sanitizer's report, ``main`` returning.
"""

from __future__ import annotations

import os
import re
import shutil
import stat
import subprocess
from pathlib import Path

from grader.sandbox.runtimes.base import EndingFacts, Prepared, PrepareError

#: options of the undefined-behaviour sanitizer in the child: stop at the first error,
#: print its stack without symbolizing (no helper process; the grader resolves it)
UBSAN_OPTIONS = "halt_on_error=1:print_stacktrace=1:symbolize=0:exitcode=1"
_INIT_CALL = re.compile(r"\bwb_robot_init\s*\(")
_COMMENT_OR_STRING = re.compile(r"/\*.*?\*/|//[^\n]*|\"(?:\\.|[^\"\\\n])*\"", re.DOTALL)
_SIGNALS = {
    4: ("SIGILL", "an illegal instruction"),
    6: ("SIGABRT", "the program aborted: abort() or a failed assert()"),
    7: ("SIGBUS", "a bad memory access"),
    8: ("SIGFPE", "an arithmetic error: an integer division by zero?"),
    11: ("SIGSEGV", "a segmentation fault: a bad pointer, an index far outside an array, "
                    "or endless recursion"),
}
_UBSAN = re.compile(r"^(?P<file>[^\s:]+):(?P<line>\d+):(?P<col>\d+): runtime error: (?P<what>.*)$",
                    re.MULTILINE)
_UBSAN_FRAME = re.compile(r"^\s*#\d+ 0x[0-9a-f]+\s+\((?P<module>[^+)]+)\+(?P<off>0x[0-9a-f]+)\)",
                          re.MULTILINE)
#: characters of a sanitizer's "runtime error" line kept (as for a Python exception's)
RUNTIME_ERROR_CHARS = 300
_ASSERT = re.compile(r"^.*Assertion `.*' failed\.$", re.MULTILINE)


def calls_robot_init(text: str) -> bool:
    """Whether a C source calls ``wb_robot_init()`` (comments and strings aside): the
    mark of a controller, as opposed to a helper file compiled with one."""
    return bool(_INIT_CALL.search(_COMMENT_OR_STRING.sub(" ", text)))


#: the largest source file read (a controller is a few kB; the compiler reads no more)
MAX_SOURCE_BYTES = 4 * 1024 * 1024


def controller_sources(controller: Path) -> dict[str, bytes]:
    """The files compiled for ``controller``: it, its folder's helper ``.c`` files (those
    that do not call ``wb_robot_init``: another controller is not a helper), and the
    folder's headers, by name relative to the folder.

    Names are checked (:func:`c_build.check_name`), and a file is read only if it is the
    folder's own: a regular file, or a symbolic link to one in the same folder. A link
    that leads out of the folder (to the reference, a hidden scenario, /dev/stdin) is
    refused with its name: the grader, not the confined compiler, reads these files.
    """
    controller = Path(os.path.abspath(controller))
    folder = controller.parent
    sources = {controller.name: _read_own(controller, folder)}
    for path in sorted(folder.iterdir()):
        if path.name == controller.name or path.name.startswith(".") \
                or path.suffix not in (".c", ".h"):
            continue
        if path.is_dir() and not path.is_symlink():
            continue
        data = _read_own(path, folder)
        if path.suffix == ".h" or not calls_robot_init(data.decode("utf-8", "replace")):
            sources[path.name] = data
    return sources


def _read_own(path: Path, folder: Path) -> bytes:
    """The bytes of ``path``, a regular file of ``folder`` (PrepareError otherwise)."""
    from grader.sandbox.runtimes import c_build  # (the compiler's side: only for C)

    c_build.check_name(path.name)
    if path.is_symlink():
        target = Path(os.path.realpath(path))
        if target.parent != Path(os.path.realpath(folder)):
            raise PrepareError(f"{path.name} is a symbolic link to a file outside its folder; "
                               f"submit the file itself")
        path = target
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NOFOLLOW | os.O_NONBLOCK | os.O_CLOEXEC)
    except OSError as exc:
        raise PrepareError(f"cannot read {path.name}: {exc.strerror}") from None
    with os.fdopen(fd, "rb") as f:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise PrepareError(f"{path.name} is not a regular file; submit the file itself")
        data = f.read(MAX_SOURCE_BYTES + 1)
    if len(data) > MAX_SOURCE_BYTES:
        raise PrepareError(f"{path.name} is larger than {MAX_SOURCE_BYTES >> 20} MB: not a "
                           f"controller's source")
    return data


class CRuntime:
    """Compile with the system compiler; run the program in the Python bootstrap's place."""

    name = "c"
    language = "C"
    suffixes = (".c",)

    def prepare(self, source: Path) -> Prepared:
        source = Path(os.path.abspath(source))
        try:
            sources = controller_sources(source)
        except OSError as exc:
            raise PrepareError(f"cannot read {source.name}: {exc.strerror}") from None
        from grader.sandbox.runtimes import c_build

        built = c_build.build(sources)
        if not built.ok:
            raise PrepareError(f"{source.name} does not compile: {built.error}", built.output)
        return Prepared(runtime=self.name, source=source, program=built.program,
                        notes=built.warnings, env=(("UBSAN_OPTIONS", UBSAN_OPTIONS),))

    def read_ending(self, ending: object, facts: EndingFacts, prepared: Prepared) -> object:
        from grader.sandbox.process import Ending

        assert isinstance(ending, Ending)
        code = facts.returncode
        report = facts.report
        if ending.status == "error" and code is not None and code < 0 \
                and report.get("kind") == "signal":
            # the signal the handler reported first (as PID 1 of its namespace, a program
            # whose abort() is ignored dies of a later SIGSEGV), else the exit status's
            sig = report.get("signal")
            return self._crash(ending, facts, prepared, sig if isinstance(sig, int) else -code)
        if code == 1 and ending.status == "exited_early":
            found = list(_UBSAN.finditer(facts.log))
            if found:
                return self._undefined_behaviour(ending, facts, prepared, found[-1])
        if ending.status == "exited_early":
            if report.get("kind") == "c_exit":
                how = "returned from main() or called exit()"
            else:
                how = f"exited with code {code} without a report (_exit()?)"
            return Ending("exited_early", f"the controller {how} at {facts.at}, before the "
                          f"end of the run ({facts.run_duration_s:g} s); a controller must "
                          f"loop while (wb_robot_step(CONTROL_STEP) != -1)",
                          sim_time_s=ending.sim_time_s)
        return ending

    def _crash(self, ending: object, facts: EndingFacts, prepared: Prepared, sig: int) -> object:
        from grader.sandbox.process import Ending

        assert isinstance(ending, Ending)
        name, why = _SIGNALS.get(sig, (f"signal {sig}", "a fatal signal"))
        frames = report_frames(facts.report.get("frames"))
        places = resolve(prepared, frames)
        where = f" in {places[0][2]}() ({places[0][0]}, line {places[0][1]})" if places else ""
        extra = ""
        failed = _ASSERT.findall(facts.log)
        if sig == 6 and failed:
            extra = f": {_clean(failed[-1].strip(), RUNTIME_ERROR_CHARS)}"
        trace = "\n".join(f'  File "{f}", line {line}, in {fn}' for f, line, fn in places)
        msg = f"the controller crashed with {name} ({why}){where}{extra} at {facts.at}"
        traceback = f"{name}{where}\n{trace}" if trace else ""
        return Ending("error", msg, traceback=traceback, sim_time_s=ending.sim_time_s)

    def _undefined_behaviour(self, ending: object, facts: EndingFacts, prepared: Prepared,
                             found: re.Match[str]) -> object:
        from grader.sandbox.process import Ending

        assert isinstance(ending, Ending)
        file, line = Path(found["file"]).name[:100], found["line"][:12]
        what = _clean(found["what"].strip(), RUNTIME_ERROR_CHARS)
        tail = facts.log[found.start():]
        from grader.sandbox.runtimes import c_build

        offsets = [int(m["off"], 16) for m in _UBSAN_FRAME.finditer(tail)
                   if Path(m["module"]).name == c_build.PROGRAM_NAME]
        places = resolve(prepared, offsets)
        trace = "\n".join(f'  File "{f}", line {n}, in {fn}' for f, n, fn in places)
        msg = f"runtime error: {what} ({file}, line {line}) at {facts.at}"
        return Ending("error", msg, traceback=f"{file}:{line}: runtime error: {what}\n{trace}",
                      sim_time_s=ending.sim_time_s)


def _clean(text: str, limit: int) -> str:
    """A line the program printed, made safe for a message: printable, at most ``limit``."""
    cut = text[:limit] + ("..." if len(text) > limit else "")
    return "".join(ch if ch.isprintable() else " " for ch in cut)


def report_frames(value: object) -> list[int]:
    """The return addresses of a crash report (strings "0x..."), at most 48."""
    if not isinstance(value, list):
        return []
    out = []
    for item in value[:48]:
        if isinstance(item, str) and re.fullmatch(r"0x[0-9a-f]{1,16}", item):
            out.append(int(item, 16))
    return out


def resolve(prepared: Prepared, addresses: list[int]) -> list[tuple[str, int, str]]:
    """(file, line, function) of each address inside the student's own files."""
    program = prepared.program
    addr2line = shutil.which("addr2line")
    if not addresses or program is None or addr2line is None:
        return []
    try:
        out = subprocess.run([addr2line, "-f", "-e", str(program),
                              *(hex(max(a - 1, 0)) for a in addresses)],
                             capture_output=True, text=True, timeout=10).stdout.splitlines()
    except (OSError, subprocess.SubprocessError):
        return []
    student = set(c_build_names(prepared))
    places: list[tuple[str, int, str]] = []
    for function, location in zip(out[0::2], out[1::2], strict=False):
        path, _, line = location.partition(":")
        line = line.split()[0] if line else ""
        name = Path(path).name
        if name in student and line.isdigit():
            places.append((name, int(line), function))
    return places


def c_build_names(prepared: Prepared) -> list[str]:
    """Names of the student's files compiled for ``prepared``."""
    try:
        return list(controller_sources(prepared.source))
    except (OSError, PrepareError):  # changed or gone since it was compiled
        return [prepared.source.name]
