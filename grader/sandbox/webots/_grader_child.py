"""Bootstrap of a controller child process: confine it, then run the student's file.

Run by the grader as ``python -I -S -B -c "...; _grader_child.main(sys.argv[1:])" HERE
FD_IN FD_OUT CONTROLLER LIMITS`` (imported from HERE, this folder, so that its bytecode
is used; LIMITS: a dict in ``marshal`` format, as hex) with a clean environment, its own
session, a temporary working folder and stdout/stderr going to a log file. Standard
library only.

Nothing the student wrote, or shipped beside the controller, is importable until the
process is confined: the interpreter runs isolated (``-I``: neither the script's folder
nor the current folder nor the user's site-packages is on ``sys.path``, no ``PYTHON*``
variable is read), and the student's folder is put on ``sys.path`` only once every step
below is done. A ``ctypes.py`` or ``sitecustomize.py`` beside the controller is therefore
either never imported or imported confined, like the controller itself.
The steps:

1. when the grader asks (``namespaces``), enter new PID, network, IPC and mount
   namespaces (``_grader_namespaces.py``: the working folder becomes a size-limited
   tmpfs) and fork: the parent stays outside as the supervisor, the child goes on as
   PID 1 of the new PID namespace (when it ends, every process it started ends);
2. confine this process (``_grader_confine.confine_process``): Landlock, the user
   switch, the resource limits, the seccomp filter, the parent-death signal; then tell
   the grader what holds on the supervisor pipe, which stays open (only the grader reads
   it) until the student's file runs: a failure of this bootstrap until then is said
   there (``bootstrap-error``), so that the grader never takes it for the student's;
3. with ``exec`` in LIMITS (a compiled controller): ``execv`` it, the protocol pipes
   inherited (their numbers are FD_IN and FD_OUT), every confinement step inherited;
4. otherwise import the ``controller`` module (this folder comes first on ``sys.path``,
   so a ``controller.py`` of the student's never replaces it), read the grader's HELLO
   frame, have ``random`` seeded with the run's seed when it is first imported, and
   only then add the student's folder to ``sys.path``, as Webots does for a
   controller's own folder;
5. run the student's file as ``__main__``, as ``runpy.run_path`` would; on an exception,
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


def _suggestion(exc: BaseException) -> str:
    """Python's "Did you mean" for a misspelt name or attribute, which the interpreter
    prints (before 3.12, only at top level) but an exception caught here does not carry."""
    name = getattr(exc, "name", None)
    if not isinstance(name, str) or not isinstance(exc, (NameError, AttributeError)):
        return ""
    try:
        if isinstance(exc, AttributeError):
            # only a dir() that runs none of the student's code (no __dir__ of theirs)
            if type(exc.obj).__dir__ not in (object.__dir__, type.__dir__,
                                             type(sys).__dir__):
                return ""
            candidates = dir(exc.obj)
        else:
            tb = exc.__traceback__
            while tb is not None and tb.tb_next is not None:
                tb = tb.tb_next
            if tb is None:
                return ""
            frame = tb.tb_frame
            candidates = [*frame.f_locals, *frame.f_globals, *frame.f_builtins]
        import difflib

        close = difflib.get_close_matches(name, [c for c in candidates if isinstance(c, str)
                                                 and not c.startswith("__")], n=1)
    except Exception:
        return ""
    return f". Did you mean: '{close[0]}'?" if close else ""


class _SeedingLoader:
    """The standard library's loader of ``random``, which then seeds the module."""

    def __init__(self, loader: object, seed: int) -> None:
        self._loader, self._seed = loader, seed

    def create_module(self, spec: object) -> None:
        return None  # the default module

    def exec_module(self, module: object) -> None:
        self._loader.exec_module(module)  # type: ignore[attr-defined]
        module.seed(self._seed)  # type: ignore[attr-defined]

    def __getattr__(self, name: str) -> object:  # get_source, get_filename, ...
        return getattr(self._loader, name)


class _RandomSeededOnImport:
    """A finder for ``random`` alone: the standard library's, found now (a ``random.py``
    of the student's never replaces it), seeded with the run's seed when it is first
    imported. Most controllers never import it, and its import is a tenth of the
    child's start-up."""

    def __init__(self, spec: object) -> None:
        self._spec = spec

    def find_spec(self, name: str, path: object = None, target: object = None) -> object:
        if name != "random":
            return None
        sys.meta_path.remove(self)
        return self._spec


def _seed_random_on_import(seed: int) -> None:
    """``random`` seeded with the run's seed before the student's code can draw from it,
    as if it had been imported and seeded now."""
    if "random" in sys.modules:
        sys.modules["random"].seed(seed)
        return
    for finder in sys.meta_path:
        find = getattr(finder, "find_spec", None)
        spec = find("random", None) if find is not None else None
        if spec is not None:
            spec.loader = _SeedingLoader(spec.loader, seed)
            sys.meta_path.insert(0, _RandomSeededOnImport(spec))
            return
    raise ImportError("the standard library has no random module")


def _python_builtins() -> None:
    """What ``site`` adds to the builtins and a controller may call (the child runs
    without it, ``-S``): ``exit()`` and ``quit()`` end the script as in any Python."""
    import _sitebuiltins
    import builtins

    builtins.exit = _sitebuiltins.Quitter("exit", "Ctrl-D (i.e. EOF)")  # type: ignore[attr-defined]
    builtins.quit = _sitebuiltins.Quitter("quit", "Ctrl-D (i.e. EOF)")  # type: ignore[attr-defined]
    builtins.help = _sitebuiltins._Helper()  # type: ignore[attr-defined]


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


def _confine(limits: dict) -> int:
    """Steps 1 to 3 of the module's docstring; returns in the confined process only, the
    supervisor pipe still open (-1: none), to be closed before the student's code runs."""
    fd_sup = int(limits.get("supervisor_fd", -1))
    record: dict[str, object] = {}
    supervisor = 0
    if limits.get("namespaces"):
        import _grader_namespaces

        owner = limits.get("run_as") or (os.geteuid(), os.getegid())
        record.update(_grader_namespaces.enter(limits["work"], int(limits.get("disk_bytes", 0)),
                                               (int(owner[0]), int(owner[1]))))
        if record.get("pid_namespace"):
            parent = os.getpid()
            child = os.fork()
            if child:  # the supervisor: holds no pipe of the protocol, runs nothing else
                os.close(int(limits["fd_in"]))
                os.close(int(limits["fd_out"]))
                if fd_sup >= 0:  # the controller's own process, for the grader's pairing
                    os.write(fd_sup, f"pid {child}\n".encode())
                _grader_namespaces.supervise(child, fd_sup, limits["work"],
                                             int(record.get("disk_bytes", 0)))
            import _grader_confine

            _grader_confine.die_with_parent(parent)
            supervisor = parent
    import _grader_confine

    try:
        record.update(_grader_confine.confine_process(limits, supervisor=supervisor))
    except OSError as exc:  # never run the student's file with more rights than asked
        bootstrap_failed(fd_sup, f"cannot confine the controller: {exc}")
    if fd_sup >= 0:
        try:
            os.write(fd_sup, f"confined {record!r}\n".encode())
        except OSError:
            pass
    if limits.get("exec"):
        _exec_program(limits["exec"], int(limits["fd_in"]), int(limits["fd_out"]), fd_sup)
    return fd_sup


def bootstrap_failed(fd_sup: int, why: str) -> None:
    """This bootstrap (not the student's code, which has not run) failed: say so on the
    supervisor pipe, which only the grader reads, and exit. Never returns."""
    sys.stderr.write(f"grader: {why}\n")
    if fd_sup >= 0:
        try:
            os.write(fd_sup, f"bootstrap-error {' '.join(why.split())[:500]}\n".encode())
        except OSError:
            pass
    os._exit(70)


def _exec_program(program: dict, fd_in: int, fd_out: int, fd_sup: int) -> None:
    """Replace this process by a compiled controller (the C runtime), once confined.

    ``program``: ``argv`` and extra ``env``. The resource limits, Landlock's rules, the
    seccomp filter, the namespaces and the user switch all survive ``execve``; the two
    pipes stay open (inherited) and their numbers go in the environment
    (``SALAMANDER_GRADER_FDS``), where the program's Webots library finds them. Never
    returns.
    """
    argv = [str(a) for a in program["argv"]]
    env = dict(os.environ)
    env.update(program.get("env") or {})
    env["SALAMANDER_GRADER_FDS"] = f"{fd_in},{fd_out}"
    if fd_sup >= 0:
        os.set_inheritable(fd_sup, False)  # closed by a successful execve
    try:
        os.execve(argv[0], argv, env)
    except OSError as exc:
        bootstrap_failed(fd_sup, f"cannot start {os.path.basename(argv[0])}: {exc}")


def main(argv: list[str]) -> None:
    fd_in, fd_out = int(argv[1]), int(argv[2])
    controller_path = os.path.abspath(argv[3])
    limits = marshal.loads(bytes.fromhex(argv[4]))
    limits["fd_in"], limits["fd_out"] = fd_in, fd_out
    here = os.path.dirname(os.path.abspath(__file__))
    student_dir = os.path.dirname(controller_path)
    # isolated (-I): nothing of the student's folder is on sys.path; this folder only.
    # No site (-S): the installation's site-packages, as the grader found them, come
    # after the standard library, as site puts them (their .pth files are not run)
    sys.path[:] = [here] + [p for p in [*sys.path, *limits.get("site_dirs", ())]
                            if p not in ("", here, student_dir)]
    fd_sup = _confine(limits)
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.reconfigure(line_buffering=True)
        except (AttributeError, ValueError):
            pass
    try:
        import _grader_link
        import _grader_protocol as proto
        import controller  # noqa: F401  (the grader's, whatever the student's folder holds)

        link = _grader_link.Link(fd_in, fd_out)
        link.read_hello()
        _grader_link.current = link
        _seed_random_on_import(link.seed)
        _python_builtins()
    except BaseException as exc:  # the grader's own modules: our failure, not the student's
        bootstrap_failed(fd_sup, f"cannot start the controller's API: "
                                 f"{type(exc).__name__}: {exc}")
    if fd_sup >= 0:
        os.close(fd_sup)
    sys.path.insert(1, student_dir)  # confined now: the student's modules may load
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
            # Python's own last line, which carries "Did you mean: 'math'?" for a
            # misspelt name or attribute (str(exc) does not)
            import traceback  # loaded already by _student_traceback

            last = traceback.format_exception_only(type(exc), exc)[-1].strip()
            head = f"{type(exc).__name__}: "
            message = exc.msg if isinstance(exc, SyntaxError) else (
                last[len(head):] if last.startswith(head) else str(exc))
            if "Did you mean" not in message:
                message += _suggestion(exc)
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
