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
copied to a temporary folder and compiled by their relative names).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from functools import cache
from pathlib import Path

from grader.sandbox.runtimes.base import PrepareError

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
#: gold links the sanitizer's runtime 3-4x faster than the default linker (most of a
#: build's time); used when the system has it
#: a compile taking longer than this is stopped (an include of /dev/zero, a huge file)
COMPILE_TIMEOUT_S = 30.0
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
    with tempfile.TemporaryDirectory(prefix="salamander-clib-") as tmp:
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
    return archive


def _publish(staged: Path, final: Path) -> None:
    """Move ``staged`` to ``final`` atomically (parallel builds of one key race safely)."""
    final.parent.mkdir(parents=True, exist_ok=True)
    with contextlib.suppress(OSError):
        os.chmod(cache_root(), 0o700)
    os.replace(staged, final)


def build(sources: dict[str, bytes]) -> Build:
    """Compile ``sources`` (relative name -> bytes: the ``.c`` files and the headers beside
    them, the controller first) into a program."""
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
    with tempfile.TemporaryDirectory(prefix="salamander-cbuild-") as tmp:
        work = Path(tmp) / "src"
        for name, data in sources.items():
            target = work / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        out_dir = Path(tmp) / key
        out_dir.mkdir()
        program = out_dir / PROGRAM_NAME
        compiled = [name for name in sources if name.endswith(".c")]
        command = [cc, *flags, "-isystem", str(INCLUDE_DIR), *compiled, str(library),
                   *link_flags(), "-o", str(program)]
        try:
            proc = subprocess.run(command, cwd=work, capture_output=True, text=True,
                                  errors="replace", timeout=COMPILE_TIMEOUT_S,
                                  env={**os.environ, "LC_ALL": "C", "LANG": "C"})
            output, ok = _clean_paths(proc.stdout + proc.stderr, work, tmp), proc.returncode == 0
        except subprocess.TimeoutExpired:
            output, ok = f"the compiler did not finish within {COMPILE_TIMEOUT_S:g} s", False
        warnings = tuple(line for line in output.splitlines() if ": warning: " in line)
        error = "" if ok else first_error(output)
        record = {"ok": ok, "output": output, "warnings": list(warnings), "error": error}
        (out_dir / _RECORD).write_text(json.dumps(record))
        if ok:
            os.chmod(program, 0o755)
        with contextlib.suppress(OSError):  # another process published the same key first
            _publish(out_dir, entry)
    loaded = _load(entry)
    assert loaded is not None
    return loaded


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


def _clean_paths(text: str, work: Path, tmp: str) -> str:
    """The compiler's output with our temporary folders and headers' folder taken out."""
    text = text.replace(f"{work}/", "").replace(str(work), ".")
    text = text.replace(f"{INCLUDE_DIR}/", "")
    text = re.sub(re.escape(tmp) + r"/[^\s:]*", "(build)", text)
    text = re.sub(r"/tmp/cc\w+\.o", "(object)", text)
    return text


_UNDEFINED = re.compile(r"undefined reference to [`'‘]([A-Za-z_]\w*)['’]")
_MISSING_HEADER = re.compile(r"^(\S+?:\d+:\d+): fatal error: ([^:]+): No such file or directory",
                             re.MULTILINE)
_ERROR = re.compile(r"^(\S+?:\d+:\d+): (?:fatal )?error: (.*)$", re.MULTILINE)


def first_error(output: str) -> str:
    """The first error, in the student's terms."""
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
    return lines[-1] if lines else "the compiler failed without a message"
