"""Compiling a C controller: the system compiler, our Webots headers, a content cache.

One build per submission: the key is a hash of the compiler's identity, the flags, our
library's sources and headers, and every source's name and bytes, so that the same
file staged anywhere (a batch's copy, a Gradescope submission) reuses the build and any
change rebuilds it. The cache (``$SALAMANDER_GRADER_C_CACHE``, else
``~/.cache/salamander-grader/c``, mode 0700) is written only here, by the grader; a
controller never runs from it (the sandbox copies its program into the run's own
folder), and a confined controller cannot read it.

The build, as a course that teaches this handout in C wants it:

* ``-Wall -Wextra``: warnings become notes in the report (``-Wparentheses`` points at
  ``if (a = b)``, ``-Wformat`` at ``printf("%d", x)`` with a double);
* ``-g -O0 -fno-omit-frame-pointer -no-pie``: a crash's return addresses resolve to the
  student's file and line (``addr2line``, in the grader's process);
* ``-fsanitize=undefined,bounds`` without recovery: an index outside ``target_angle``,
  an integer division by zero or a null pointer store stops the run with the file and
  line, as a Python traceback would. (AddressSanitizer is not used: it reserves terabytes
  of address space, which the child's memory limit forbids, and costs 2x.)
* ``-ffp-contract=off``: no fused multiply-adds, so C computes the handout's formulas
  with the same roundings as Python (the references' targets are bit-identical);
* our headers by ``-isystem``: Webots' own declarations (``const double
  wb_gps_get_speed``) warn under ``-Wextra``, and that is not the student's doing.

Compiler messages name the student's files as they are in the submission (sources are
copied to a private build folder and compiled as ``./NAME``, so that no name is read as an
option).

The compile itself is untrusted (:mod:`.c_compile`: confined, bounded, killed whole).
On top of its confinement: every file it includes is listed (``-H``) and a build that
includes anything but the student's own files, our headers and the C library's is
refused without its output (this holds on a kernel without Landlock too); at most
``MAX_ERRORS`` errors and ``OUTPUT_CHARS`` characters of messages are kept; a program
larger than ``MAX_PROGRAM_BYTES`` is refused; a compile stopped by the clock is not
cached, so that a busy machine's failure is not kept for good.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import shlex
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from grader.sandbox.controller_output import bounded
from grader.sandbox.runtimes import c_compile
from grader.sandbox.runtimes.base import PrepareError
from grader.sandbox.scratch import make_scratch

API_DIR = Path(__file__).resolve().parent / "c_api"
INCLUDE_DIR = API_DIR / "include"
LIBRARY_SOURCES = tuple(sorted((API_DIR / "src").glob("*.c")))
HEADERS = tuple(sorted([*INCLUDE_DIR.glob("webots/*.h"), *(API_DIR / "src").glob("*.h")]))
#: the headers a controller may include, for messages
PROVIDED_HEADERS = tuple(sorted(f"webots/{p.name}" for p in INCLUDE_DIR.glob("webots/*.h")))

COMMON_FLAGS = ("-g", "-O0", "-fno-omit-frame-pointer", "-ffp-contract=off")
STUDENT_FLAGS = ("-Wall", "-Wextra", "-fsanitize=undefined", "-fno-sanitize-recover=all")
GCC_ONLY_FLAGS = ("-fsanitize=bounds-strict",)
LINK_FLAGS = ("-no-pie", "-lm")
#: a compile taking longer than this is stopped (an include of /dev/zero, a huge file);
#: such a build is not cached (on a busy machine it may succeed the next time)
COMPILE_TIMEOUT_S = 30.0
#: what one compile of a student's files may use (time, memory, file size, output)
BOUNDS = c_compile.Bounds(wall_s=COMPILE_TIMEOUT_S)
#: errors the compiler reports before it stops (48 kB of stray '@' is 48 000 errors)
MAX_ERRORS = 20
#: characters of compiler output kept in the report and the cache (head and tail)
OUTPUT_CHARS = 16_000
#: the largest program cached and copied into every run
MAX_PROGRAM_BYTES = 32 * 1024 * 1024
PROGRAM_NAME = "controller"
_RECORD = "build.json"


@dataclass(frozen=True)
class Build:
    """A compiled controller, or why it did not compile."""

    ok: bool
    #: the program (in the cache), when ``ok``
    program: Path | None
    #: the compiler's whole output, with the student's file names
    output: str
    #: warnings, one line each ("salamander.c:12:9: warning: ...")
    warnings: tuple[str, ...]
    #: the first error, reworded where we know better ("wb_camera_enable is not ...")
    error: str = ""


def cache_root() -> Path:
    env = os.environ.get("SALAMANDER_GRADER_C_CACHE")
    return Path(env) if env else Path.home() / ".cache" / "salamander-grader" / "c"


@cache
def compiler() -> tuple[str, str]:
    """(path, identity) of the system C compiler; PrepareError when there is none."""
    for name in (os.environ.get("CC", ""), "cc", "gcc", "clang"):
        path = shutil.which(name) if name else None
        if path:
            try:
                version = subprocess.run([path, "--version"], capture_output=True, text=True,
                                         timeout=10).stdout.splitlines()
            except (OSError, subprocess.SubprocessError):
                continue
            return path, version[0] if version else path
    raise PrepareError(
        "no C compiler found: C controllers are compiled with the system's cc (gcc or "
        "clang); install one (Debian/Ubuntu: apt-get install gcc) or set CC")


def _is_gcc(identity: str) -> bool:
    return "clang" not in identity.lower()


#: gold links the sanitizer's runtime 3-4x faster than the default linker (most of a
#: build's time); used when the system has it
@cache
def link_flags() -> tuple[str, ...]:
    return (*LINK_FLAGS, "-fuse-ld=gold") if shutil.which("ld.gold") else LINK_FLAGS


def student_flags(identity: str) -> tuple[str, ...]:
    extra = GCC_ONLY_FLAGS if _is_gcc(identity) else ("-fsanitize=bounds",)
    return (*COMMON_FLAGS, *STUDENT_FLAGS, *extra)


def _digest(parts: list[bytes]) -> str:
    h = hashlib.sha256()
    for part in parts:
        h.update(len(part).to_bytes(8, "little"))
        h.update(part)
    return h.hexdigest()[:32]


def _library(cc: str, identity: str) -> Path:
    """Our Webots library as a static archive, built once per compiler and source."""
    key = _digest([identity.encode(), *(p.read_bytes() for p in (*LIBRARY_SOURCES, *HEADERS)),
                   " ".join(COMMON_FLAGS).encode()])
    archive = cache_root() / "lib" / f"libwebots-grader-{key}.a"
    if archive.is_file():
        return archive
    tmp = make_scratch("clib")
    try:
        objects = []
        for src in LIBRARY_SOURCES:
            obj = Path(tmp) / f"{src.stem}.o"
            proc = subprocess.run([cc, *COMMON_FLAGS, "-O1", "-Wall", "-isystem", str(INCLUDE_DIR),
                                   "-c", str(src), "-o", str(obj)],
                                  capture_output=True, text=True, timeout=COMPILE_TIMEOUT_S)
            if proc.returncode != 0:  # our bug, not the student's
                raise RuntimeError(f"the grader's C library does not compile with {identity}:\n"
                                   f"{proc.stderr}")
            objects.append(str(obj))
        ar = shutil.which("ar") or "ar"
        staged = Path(tmp) / archive.name
        subprocess.run([ar, "rcs", str(staged), *objects], check=True, capture_output=True)
        _publish(staged, archive)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return archive


def _publish(staged: Path, final: Path) -> None:
    """Move ``staged`` to ``final`` atomically (parallel builds of one key race safely)."""
    final.parent.mkdir(parents=True, exist_ok=True)
    with contextlib.suppress(OSError):
        os.chmod(cache_root(), 0o700)
    os.replace(staged, final)


def build(sources: dict[str, bytes], *, run_as: tuple[int, int] | None = None) -> Build:
    """Compile ``sources`` (relative name -> bytes: the ``.c`` files and the headers beside
    them, the controller first) into a program.

    The compile is confined and bounded (:mod:`.c_compile`); ``run_as``: the user it runs
    as, default "nobody" when the grader is root. Only the grader writes the cache, after
    the compile, and only a build whose result does not depend on the machine's load.
    """
    for name in sources:
        check_name(name)
    cc, identity = compiler()
    flags = student_flags(identity)
    library = _library(cc, identity)
    key = _digest([identity.encode(), " ".join((*flags, *link_flags())).encode(),
                   library.name.encode(),
                   *(part for name, data in sources.items() for part in (name.encode(), data))])
    entry = cache_root() / "builds" / key
    found = _load(entry)
    if found is not None:
        return found
    user = compile_user() if run_as is None else run_as
    scratch = make_scratch("cbuild", build_parent(user))
    try:
        built, cacheable, program = _compile(cc, flags, library, sources, scratch, user)
        if cacheable:
            out_dir = scratch / "record"
            out_dir.mkdir()
            record = {"ok": built.ok, "output": built.output, "warnings": list(built.warnings),
                      "error": built.error}
            if built.ok:
                assert program is not None
                # a copy: a file of the grader's, which the compiler's user cannot change
                if not _copy_program(program, out_dir / PROGRAM_NAME):
                    return Build(ok=False, program=None, output=built.output,
                                 warnings=built.warnings, error=_too_large(program))
            (out_dir / _RECORD).write_text(json.dumps(record))
            with contextlib.suppress(OSError):  # another process published the same key
                _publish(out_dir, entry)
            loaded = _load(entry)
            if loaded is not None:
                return loaded
        return built
    finally:
        shutil.rmtree(scratch, ignore_errors=True)


def compile_user() -> tuple[int, int] | None:
    """(uid, gid) of "nobody" when the grader is root (then a compile without Landlock
    still reads only what every user may), else None: the grader's own user."""
    if os.geteuid() != 0:
        return None
    import pwd

    try:
        entry = pwd.getpwnam("nobody")
    except KeyError:
        return 65534, 65534
    return entry.pw_uid, entry.pw_gid


def write_sources(folder: Path, sources: dict[str, bytes]) -> None:
    """The student's files (relative name -> bytes) written into ``folder``."""
    for name, data in sources.items():
        target = folder / name
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(data)


def build_parent(user: tuple[int, int] | None) -> str | None:
    """Where the build folder goes: the temporary directory, unless the compiler's user
    could not reach it (a root grader's private TMPDIR): then /tmp."""
    parent = tempfile.gettempdir()
    if user is None:
        return None
    folders = [Path(parent).resolve(), *Path(parent).resolve().parents]
    if all(folder.stat().st_mode & 0o001 for folder in folders):
        return None
    return "/tmp"


def _too_large(program: Path) -> str:
    size = program.stat().st_size if program.is_file() else 0
    return (f"the compiled program is {size / 2**20:.0f} MB, more than the "
            f"{MAX_PROGRAM_BYTES / 2**20:.0f} MB a controller may be (a huge array with an "
            f"initial value, or .skip / .incbin in assembly?)")


def _copy_program(program: Path, target: Path) -> bool:
    """Copy the program, at most ``MAX_PROGRAM_BYTES`` of it; False if it is larger."""
    with open(program, "rb") as src, open(target, "wb") as dst:
        copied = 0
        while chunk := src.read(1 << 20):
            copied += len(chunk)
            if copied > MAX_PROGRAM_BYTES:
                return False
            dst.write(chunk)
    os.chmod(target, 0o755)
    return True


def check_name(name: str) -> None:
    """PrepareError unless ``name`` can be given to the compiler as nothing but a file.

    Every file is passed as ``./NAME``, so no name is read as an option or a response
    file; these names are refused anyway, with the reason, since a student who named a
    file so meant something else, and another tool (make, a shell) would misread it.
    """
    base = name.rsplit("/", 1)[-1]
    if base.startswith(("-", "@")):
        what = "an option" if base[0] == "-" else "a file of options (a response file)"
        raise PrepareError(f"{name!r}: a C file's name may not start with {base[0]!r} (the "
                           f"compiler would read it as {what}); rename it")
    if not name or any(not ch.isprintable() for ch in name) or ".." in name.split("/"):
        raise PrepareError(f"{name!r}: a C file's name may not hold a control character "
                           f"(a newline, a tab) or '..'; rename it")


def _compile(cc: str, flags: tuple[str, ...], library: Path, sources: dict[str, bytes],
             scratch: Path, user: tuple[int, int] | None) -> tuple[Build, bool, Path | None]:
    """(the build, whether it may be cached, the program in ``scratch``) of ``sources``.

    ``scratch`` gets a folder the compile may read and write: the student's files, copies
    of our headers and library, the compiler's temporary files, the program.
    """
    root = scratch / "b"
    work, tmp, out = root / "src", root / "tmp", root / "out"
    for folder in (work, tmp, out):
        folder.mkdir(parents=True)
    write_sources(work, sources)
    # our headers and library where they are, if the compiler's user may read them there
    # (Landlock then allows them alone); else copies (the cache is private to the grader)
    include = INCLUDE_DIR
    if not readable_by(INCLUDE_DIR / "webots" / "robot.h", user):
        include = root / "include"
        (include / "webots").mkdir(parents=True)
        for header in INCLUDE_DIR.glob("webots/*.h"):
            shutil.copyfile(header, include / "webots" / header.name)
    lib_copy = library
    if not readable_by(library, user):
        lib_copy = root / library.name
        shutil.copyfile(library, lib_copy)
    program = out / PROGRAM_NAME
    compiled = [f"./{name}" for name in sources if name.endswith(".c")]
    if len(compiled) == 1:  # one assembly: its list, one file
        listing = [f"-Wa,--MD,{tmp}/as-0.d"]
    else:  # one list per assembly, by an ``as`` of ours on the compiler's search path
        wrapper = _assembler_wrapper(root / "bin")
        listing = [f"-B{wrapper.parent}/"] if wrapper else []
    command = [cc, *flags, "-H", f"-fmax-errors={MAX_ERRORS}", "-isystem", str(include),
               *listing, *compiled, str(lib_copy), *link_flags(), "-o", str(program)]
    os.chmod(root, 0o700)  # the student's files: no other user reads them
    if user is not None:  # the compiler's user enters ``scratch`` and owns its folder
        os.chmod(scratch, 0o711)
        for path in (root, *root.rglob("*")):
            os.chown(path, *user)
    env = {"PATH": os.environ.get("PATH", "/usr/bin:/bin"), "LC_ALL": "C", "LANG": "C",
           "TMPDIR": str(tmp), "HOME": str(tmp)}
    bounds = BOUNDS
    ours = [str(include), str(lib_copy)]
    ran = c_compile.run_compiler(command, root, cwd=work,
                                 read_paths=[*c_compile.toolchain_read_paths(cc), *ours],
                                 run_as=user, bounds=bounds, env=env)
    if ran.confinement_failed:  # ours, never the student's
        from grader.sandbox.host import SandboxError

        raise SandboxError(f"the grader could not start the controller's sandbox (it "
                           f"cannot confine the controller's C compiler on this machine: "
                           f"{ran.confinement_failed}); this is not the student's doing")
    output = _clean_paths(ran.output.replace(str(lib_copy), "(the grader's Webots library)"),
                          root, include)
    included, output = split_includes(output)
    allowed = [str(root), *ours,
               *(p for p in c_compile.toolchain_read_paths(cc) if p != "/dev/null")]
    named = [*included, *_assembled(tmp), *_DIAGNOSTIC_FILE.findall(output)]
    foreign = [p for p in named if not _may_include(p, include, work, allowed)]
    if ran.dropped and not (c_compile.LANDLOCK and _landlock()):  # unlisted: refused
        return Build(ok=False, program=None, output="", warnings=(),
                     error=f"the compiler printed more than {bounds.output_bytes >> 10} kB "
                           f"of messages, too many for the grader to check which files it "
                           f"read; fix the first warnings and errors"), True, None
    if foreign:
        return Build(ok=False, program=None, output="", warnings=(),
                     error=f"your files include {foreign[0]}, which is not part of your "
                           f"submission: a controller may include its own files, the Webots "
                           f"headers and the C library's headers only"), True, None
    output = bounded(output, OUTPUT_CHARS)
    if ran.dropped:
        output += (f"\n[... {ran.dropped} more bytes of compiler output left out; the first "
                   f"errors are the ones to fix ...]")
    warnings = tuple(line for line in output.splitlines() if ": warning: " in line)[:50]
    if ran.returncode is None:
        return Build(ok=False, program=None, output=output, warnings=warnings,
                     error=f"the compiler did not finish within {bounds.wall_s:g} s (a "
                           f"huge file, a macro that expands without end, or a busy "
                           f"machine: try again)"), False, None
    if ran.returncode != 0:
        killed = _KILLED.search(output)
        cacheable = not (killed and killed["signal"] in ("Killed", "CPU time limit exceeded")) \
            and not _BUSY.search(output)
        return Build(ok=False, program=None, output=output, warnings=warnings,
                     error=first_error(output, bounds)), cacheable, None
    size = program.stat().st_size if program.is_file() else 0
    if not 0 < size <= MAX_PROGRAM_BYTES:
        return Build(ok=False, program=None, output=output, warnings=warnings,
                     error=_too_large(program)), True, None
    return Build(ok=True, program=program, output=output, warnings=warnings), True, program


def _assembler_wrapper(folder: Path) -> Path | None:
    """An ``as`` that runs the system's with ``--MD`` to a file of its own: every file an
    assembly reads (``.include``, ``.incbin``) is then listed, as ``-H`` lists the C
    includes (``-Wa,--MD,FILE`` would make every assembly of a build write one file).
    None if there is no ``as`` on the PATH (the compiler's own is used, unlisted)."""
    real = shutil.which("as")
    if real is None:
        return None
    folder.mkdir()
    wrapper = folder / "as"
    wrapper.write_text(f'#!/bin/sh\nexec {shlex.quote(real)} --MD "$TMPDIR/as-$$.d" "$@"\n')
    os.chmod(wrapper, 0o755)
    return wrapper


def _assembled(tmp: Path) -> list[str]:
    """The files the assembler read, from the wrapper's ``--MD`` lists."""
    files: list[str] = []
    for listing in tmp.glob("as-*.d"):
        text = listing.read_text(errors="replace").replace("\\\n", " ")
        for line in text.splitlines():
            _, _, deps = line.partition(": ")
            files.extend(deps.split())
    return files


@cache
def _landlock() -> bool:
    from grader.sandbox.webots import _grader_confine

    return _grader_confine.abi_version() > 0


#: the file a diagnostic is about ("x.c:3:1: error", "x.s: Assembler messages:",
#: "In file included from x.h:2"), as the compiler named it
_DIAGNOSTIC_FILE = re.compile(r"^(?:In file included from |\s+from )?([^\s:(<][^:\n]*?)"
                              r"(?::\d+(?::\d+)?[:,]| Assembler messages:)", re.MULTILINE)
#: a line of ``-H``: one dot per level of inclusion, then the file's path
_INCLUDE_LINE = re.compile(r"^\.+ (.+)$", re.MULTILINE)


def split_includes(output: str) -> tuple[list[str], str]:
    """(the files the compiler included, by ``-H``; the output without ``-H``'s lines)."""
    included, rest = [], []
    guards = False  # in -H's closing list of "Multiple include guards may be useful for:"
    for line in output.splitlines():
        found = _INCLUDE_LINE.match(line)
        if found:
            included.append(found[1])
        elif line == "Multiple include guards may be useful for:":
            guards = True
        elif not (guards and ": " not in line):
            guards = False
            rest.append(line)
    return included, "".join(f"{line}\n" for line in rest)


def readable_by(path: Path, user: tuple[int, int] | None) -> bool:
    """Whether ``user`` (None: the grader's own) may read ``path`` by its permissions."""
    if user is None:
        return True
    try:
        folders = [path.parent, *path.parent.parents]
        return bool(path.stat().st_mode & 0o004) and all(
            folder.stat().st_mode & 0o001 for folder in folders)
    except OSError:
        return False


def _may_include(path: str, include: Path, work: Path, allowed: list[str]) -> bool:
    """Whether an included file is the student's, ours (the headers in ``include``) or
    the C library's (beneath one of the ``allowed`` folders: the toolchain's)."""
    if path.startswith("webots/"):  # our headers (the path was shortened for the student)
        path = str(include / path)
    real = os.path.realpath(os.path.join(work, path))
    return any(real == folder or real.startswith(folder.rstrip("/") + "/")
               for folder in allowed)


def _load(entry: Path) -> Build | None:
    try:
        record = json.loads((entry / _RECORD).read_text())
    except (OSError, ValueError):
        return None
    program = entry / PROGRAM_NAME
    if record["ok"] and not program.is_file():
        return None
    return Build(ok=record["ok"], program=program if record["ok"] else None,
                 output=record["output"], warnings=tuple(record["warnings"]),
                 error=record["error"])


def _clean_paths(text: str, root: Path, include: Path) -> str:
    """The compiler's output with the build folder taken out of its paths: the student's
    files by their names, our headers as ``webots/robot.h``, objects as "(object)"."""
    work = root / "src"
    text = re.sub(re.escape(f"{work}/") + r"(?:\./)?", "", text).replace(str(work), ".")
    text = re.sub(r"(?<![\w/])\./(?=[^\s/:]+\.[ch]\b)", "", text)  # ./salamander.c
    text = text.replace(f"{include}/", "")
    text = re.sub(re.escape(f"{root}/tmp/") + r"cc\w+\.o", "(object)", text)
    text = re.sub(re.escape(f"{root}/tmp/") + r"cc\w+\.s", "(assembly)", text)
    text = re.sub(re.escape(str(root)) + r"/[^\s:]*", "(build)", text)
    return text


_UNDEFINED = re.compile(r"undefined reference to [`'‘]([A-Za-z_]\w*)['’]")
_MISSING_HEADER = re.compile(r"^(\S+?:\d+:\d+): fatal error: ([^:]+): No such file or directory",
                             re.MULTILINE)
_MULTIPLE = re.compile(r"multiple definition of [`'‘]([A-Za-z_]\w*)['’]")
_OUT_OF_MEMORY = re.compile(r"^(?:(?P<program>[\w.+-]+): out of memory allocating|virtual "
                            r"memory exhausted)", re.MULTILINE)
_KILLED = re.compile(r"(?:fatal|internal compiler) error: (?P<signal>[\w ]+?) signal "
                     r"terminated program "
                     r"(?P<program>[\w.+-]+)")
#: a compiler that could not start cc1, as or ld (the process limit: a busy machine)
_BUSY = re.compile(r"cannot execute '[^']*': (?:vfork|fork|posix_spawn)[^\n]*Resource "
                   r"temporarily unavailable")
_LINKER = re.compile(r"^\S*\bld(?:\.gold|\.bfd|\.lld)?: (?:error: )?")
_ERROR = re.compile(r"^(\S+?:\d+:\d+): (?:fatal )?error: (.*)$", re.MULTILINE)


def first_error(output: str, bounds: c_compile.Bounds | None = None) -> str:
    """The first error, in the student's terms (the compiler's words where it has them)."""
    bounds = bounds or c_compile.Bounds()
    memory = _OUT_OF_MEMORY.search(output)
    killed = _KILLED.search(output)
    if _BUSY.search(output):
        return ("the compiler could not start one of its programs: the machine is out of "
                "processes (busy), not a fault of these files; try again")
    why = "a macro that expands without end, a huge file, or an #include of a device?"
    if memory:
        return (f"the compiler ({memory['program'] or 'cc1'}) ran out of memory (its limit is "
                f"{bounds.memory_bytes >> 20} MB): {why}")
    if killed and killed["signal"] in ("Killed", "CPU time limit exceeded"):
        return (f"the compiler ({killed['program']}) was stopped after {bounds.cpu_s} s of "
                f"CPU: {why}")
    if (killed and killed["signal"] == "File size limit exceeded") \
            or "'File too large'" in output:
        program = killed["program"] if killed else "as"
        return (f"the compiler ({program}) was stopped: it would write a file "
                f"larger than {bounds.file_size_bytes >> 20} MB (a huge array with an initial "
                f"value, or .skip / .incbin in assembly?)")
    missing = _MISSING_HEADER.search(output)
    if missing:
        where, header = missing.groups()
        hint = ""
        if header.startswith("webots/"):
            hint = (f"; the grader provides the salamander's devices only: "
                    f"{', '.join(PROVIDED_HEADERS)}")
        return f"{where}: {header}: no such header{hint}"
    error = _ERROR.search(output)
    if error:
        return f"{error.group(1)}: error: {error.group(2)}"
    twice = list(dict.fromkeys(_MULTIPLE.findall(output)))
    if twice:
        webots = [n for n in twice if n.startswith("wb_")]
        own = [n for n in twice if not n.startswith("wb_")]
        parts = [f"multiple definition of `{n}`" for n in twice]
        if webots:
            parts.append(f"{', '.join(webots)} {'is' if len(webots) == 1 else 'are'} Webots' "
                         f"own (the grader's library defines {'it' if len(webots) == 1 else 'them'}"
                         f"): call {'it' if len(webots) == 1 else 'them'}, do not define "
                         f"{'it' if len(webots) == 1 else 'them'} in your files")
        if own:
            parts.append(f"{', '.join(own)} {'is' if len(own) == 1 else 'are'} defined in "
                         f"two of your files (or twice): define each function once; in a "
                         f"header, declare it or make it static inline")
        return "; ".join(parts)
    names = list(dict.fromkeys(_UNDEFINED.findall(output)))
    if names:
        webots = [n for n in names if n.startswith("wb_")]
        own = [n for n in names if not n.startswith("wb_") and n != "main"]
        parts = []
        if webots:
            parts.append(", ".join(webots) + (" is" if len(webots) == 1 else " are")
                         + " not available in the grader (the salamander has no such device, "
                           "or the grader does not simulate it)")
        if "main" in names:
            parts.append("there is no main() function")
        if own:
            parts.append(", ".join(own) + (" is" if len(own) == 1 else " are")
                         + " used but not defined in your files")
        return "; ".join(parts)
    lines = [line for line in output.splitlines() if line.strip()]
    linker = [line for line in lines if _LINKER.match(line) and "returned 1" not in line]
    if linker:
        return _LINKER.sub("the linker: ", linker[0], count=1)
    return lines[-1] if lines else "the compiler failed without a message"
