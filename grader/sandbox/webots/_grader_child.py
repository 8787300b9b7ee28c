"""Bootstrap of a controller child process: limits, then the student's file as a script.

Run by the grader as ``python -s -P -B _grader_child.py FD_IN FD_OUT CONTROLLER LIMITS``
(LIMITS: a dict in ``marshal`` format, as hex) with a clean environment, its own session,
a temporary working folder and stdout/stderr going to a log file. Standard library only.
The steps:

1. set the resource limits (CPU seconds, address space, file size, processes, no core)
   and, when the grader asks, the Landlock confinement of ``_grader_confine.py`` (read
   only the Python installation and the student's folder, write only the working folder),
   then, when the grader runs as root and asks, become an unprivileged user;
2. put this folder (the ``controller`` module) first on ``sys.path``, then the student's
   folder, as Webots does for a controller's own folder;
3. read the grader's HELLO frame and seed ``random`` with the run's seed;
4. run the student's file as ``__main__``, as ``runpy.run_path`` would; on an exception,
   print a traceback of the student's frames only and send it to the grader as an ERROR
   frame; on ``sys.exit`` or a return, send an EXIT frame. These frames only add words
   to the grader's message.

Start-up time is paid on every run, and students run the grader again and again: this
file imports nothing it can do without (no ``json``, ``runpy`` or ``contextlib``, which
with what they import took a third of the child's start-up).
"""

from __future__ import annotations

import marshal
import os
import sys


def _set_limits(limits: dict) -> None:
    import resource

    def cap(which: int, soft: int, hard: int | None = None) -> None:
        hard = soft if hard is None else hard
        try:
            resource.setrlimit(which, (soft, hard))
        except (ValueError, OSError):  # above the inherited hard limit: that one stays
            pass

    cap(resource.RLIMIT_CORE, 0)
    if limits.get("cpu_s"):
        cpu = int(limits["cpu_s"])
        cap(resource.RLIMIT_CPU, cpu, cpu + 1)
    if limits.get("memory_bytes"):
        cap(resource.RLIMIT_AS, int(limits["memory_bytes"]))
    if limits.get("file_size_bytes"):
        cap(resource.RLIMIT_FSIZE, int(limits["file_size_bytes"]))
    if limits.get("nproc") is not None:
        cap(resource.RLIMIT_NPROC, int(limits["nproc"]))


def _student_traceback(exc: BaseException, student_dir: str) -> tuple[str, str, int | None]:
    """(traceback text of the student's frames only, file, line of the innermost one)."""
    import traceback

    def rel(path: str) -> str:
        full = os.path.abspath(path)
        if full.startswith(student_dir + os.sep):
            return full[len(student_dir) + 1 :]
        return os.path.basename(full)

    lines: list[str] = []
    where_file, where_line = "", None
    frames = [
        f
        for f in traceback.extract_tb(exc.__traceback__)
        if os.path.abspath(f.filename).startswith(student_dir + os.sep)
    ]
    if frames:
        lines.append("Traceback (most recent call last):\n")
        for f in frames:
            lines.append(f'  File "{rel(f.filename)}", line {f.lineno}, in {f.name}\n')
            if f.line:
                lines.append(f"    {f.line.strip()}\n")
        where_file, where_line = rel(frames[-1].filename), frames[-1].lineno
    if isinstance(exc, SyntaxError) and exc.filename:
        where_file, where_line = rel(exc.filename), exc.lineno
        exc.filename = where_file
    lines.extend(traceback.format_exception_only(type(exc), exc))
    return "".join(lines), where_file, where_line


def _run_as_main(path: str) -> None:
    """Run the file at ``path`` as the ``__main__`` module, as ``runpy.run_path`` does for
    a script (same globals, same file name in tracebacks and syntax errors)."""
    module = type(sys)("__main__")
    module.__file__ = path
    module.__cached__ = None
    module.__loader__ = None
    module.__package__ = ""
    module.__spec__ = None
    sys.modules["__main__"] = module
    with open(path, "rb") as source:  # bytes: compile() honours a coding declaration
        code = compile(source.read(), path, "exec", dont_inherit=True)
    exec(code, module.__dict__)


def _before_exec(limits: dict) -> dict:
    """The limits to set first. When a program is executed after a user switch, the
    process limit waits until after the switch: a switch into a user already at its
    limit marks the process, and the kernel then refuses its ``execve`` (EAGAIN)."""
    if limits.get("exec") and limits.get("run_as"):
        return {k: v for k, v in limits.items() if k != "nproc"}
    return limits


def _exec_program(program: dict, fd_in: int, fd_out: int, nproc: int | None) -> None:
    """Replace this process by a compiled controller (the C runtime), once confined.

    The resource limits, Landlock's rules and the user switch all survive ``execve``;
    the two pipes stay open (inherited) and their numbers go in the environment, where
    the program's Webots library finds them. Never returns.
    """
    if nproc is not None:  # held back by _before_exec
        import resource

        try:
            resource.setrlimit(resource.RLIMIT_NPROC, (nproc, nproc))
        except (ValueError, OSError):
            sys.stderr.write("grader: cannot limit the controller's processes\n")
            os._exit(72)
    env = dict(os.environ)
    env.update(program.get("env") or {})
    env["SALAMANDER_GRADER_FDS"] = f"{fd_in},{fd_out}"
    path = program["path"]
    try:
        os.execve(path, [os.path.basename(path)], env)
    except OSError as exc:
        sys.stderr.write(f"grader: cannot start the compiled controller: {exc}\n")
        os._exit(71)


def main(argv: list[str]) -> None:
    fd_in, fd_out = int(argv[1]), int(argv[2])
    controller_path = os.path.abspath(argv[3])
    limits = marshal.loads(bytes.fromhex(argv[4]))
    _set_limits(_before_exec(limits))

    here = os.path.dirname(os.path.abspath(__file__))
    student_dir = os.path.dirname(controller_path)
    sys.path[:] = [here, student_dir] + [p for p in sys.path if p not in ("", here)]
    confined = False
    if limits.get("confine") or limits.get("run_as"):
        import _grader_confine

        if limits.get("confine"):
            why_not = _grader_confine.confine(limits["confine"]["read"],
                                              limits["confine"]["write"])
            confined = not why_not
        if limits.get("run_as"):
            uid, gid = limits["run_as"]
            try:
                _grader_confine.become_user(int(uid), int(gid), keep_read_search=confined)
            except OSError as exc:  # never run the student's file with more rights than asked
                sys.stderr.write(f"grader: cannot switch to user {uid}: {exc}\n")
                os._exit(70)
    if limits.get("exec"):
        held = limits.get("nproc") if limits.get("run_as") else None
        _exec_program(limits["exec"], fd_in, fd_out, held)
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.reconfigure(line_buffering=True)
        except (AttributeError, ValueError):
            pass

    import _grader_link
    import _grader_protocol as proto

    link = _grader_link.Link(fd_in, fd_out)
    link.read_hello()
    _grader_link.current = link

    import random

    random.seed(link.seed)
    sys.argv = [controller_path]
    code = 0
    try:
        _run_as_main(controller_path)
        link.send_text(proto.EXIT, proto.EXIT_RETURNED)
    except SystemExit as stop:
        link.send_json(proto.EXIT, {"kind": "sys.exit", "code": repr(stop.code)[:200]})
        code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
    except BaseException as exc:
        text, where_file, where_line = _student_traceback(exc, student_dir)
        try:
            sys.stderr.write(text)
        except Exception:
            pass
        try:
            message = exc.msg if isinstance(exc, SyntaxError) else str(exc)
        except Exception:
            message = "<unprintable>"
        link.send_json(
            proto.ERROR,
            {
                "type": type(exc).__name__,
                "message": message,
                "file": where_file,
                "line": where_line,
                "traceback": text,
            },
        )
        code = 1
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except Exception:
            pass
    os._exit(code & 0xFF)


if __name__ == "__main__":
    main(sys.argv)
