"""Which files of a class are the submissions, and the controller of each.

SUBMISSIONS may be

* a folder of controller files (``.py`` or ``.c``): one submission per file, named after
  the file;
* a folder of per-student folders: one submission per folder, named after it, holding
  every file in it (a controller may import its own helper modules, or, in C, be compiled
  with its folder's other ``.c`` files); the controller is the only ``.py`` or ``.c``
  file, or, when there are several, the only one that is a controller: a ``.py`` that
  builds a ``Robot`` (``Robot()`` or ``controller.Robot()``) or a ``.c`` that calls
  ``wb_robot_init()``;
* a zip of either (a zip holding one top folder is opened into it);
* an LMS's "download all submissions", as the LMS wrote it (Moodle, Canvas, Gradescope:
  :mod:`grader.lms.registry`): each submission then carries its student's name and id.

A student's folder that holds a zip and no controller is graded from the zip's files.
Both kinds may be mixed in one folder. Hidden files, ``__pycache__`` and ``__MACOSX``
are ignored. A folder where no controller can be chosen is still a submission, with a
``problem`` that says why: it becomes a gradebook row, never a silent omission.
"""

from __future__ import annotations

import ast
import contextlib
import os
import re
import shutil
import stat
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

from grader.lms.base import Student, nfc
from grader.sandbox.runtimes.c import calls_robot_init

#: a submission folder larger than this is not graded (MB)
MAX_SUBMISSION_MB = 20.0
#: limits on an uploaded zip: number of members and total unpacked size (MB)
MAX_ZIP_MEMBERS = 20_000
MAX_ZIP_MB = 2_000.0
_IGNORED = {"__pycache__", "__MACOSX"}
_ROBOT_TEXT = re.compile(r"\bRobot\s*\(")
#: suffixes of controller files, by the runtimes the sandbox has (grader.sandbox.runtimes)
CONTROLLER_SUFFIXES = (".py", ".c")


class DiscoveryError(Exception):
    """SUBMISSIONS cannot be read at all (missing, not a folder or zip, unsafe zip)."""


@dataclass
class Submission:
    """One student's submission."""

    #: unique, file-system-safe name: the gradebook's ``submission`` column
    name: str
    #: the file or folder it came from
    source: Path
    #: the controller, relative to ``source`` for a folder ("" for a single file)
    controller: str = ""
    #: every file of the submission, relative to ``source`` (a folder) or [""] (a file)
    files: list[str] = field(default_factory=list)
    #: why it cannot be graded before running anything ("" when it can)
    problem: str = ""
    #: who it belongs to, when it came from an LMS's export
    student: Student | None = None
    #: the controller as the export holds it (``doejohn_LATE_12_34_salamander-2.py``)
    origin: str = ""
    #: files of the export not graded, and why ("salamander.py: an earlier submission")
    skipped: list[str] = field(default_factory=list)

    @property
    def controller_path(self) -> Path:
        return self.source / self.controller if self.controller else self.source

    @property
    def chosen(self) -> str:
        """The file graded, as the TA finds it in what they gave the batch."""
        return self.origin or self.label

    @property
    def label(self) -> str:
        """How the TA recognises it: the submission name and its controller file."""
        return f"{self.name}/{self.controller}" if self.controller else self.source.name

    def stage(self, dest: Path) -> Path:
        """Copy the submission into ``dest`` (readable by any user); the controller's path.

        The controller then runs from a folder holding its own files only: not the
        class folder, where it could read the others' work.
        """
        dest.mkdir(parents=True, exist_ok=True)
        os.chmod(dest, 0o755)
        if not self.controller:
            target = dest / staged_name(self.source.name)
            shutil.copyfile(self.source, target)
            os.chmod(target, 0o644)
            return target
        for rel in self.files:
            target = dest / staged_name(rel)
            target.parent.mkdir(parents=True, exist_ok=True)
            os.chmod(target.parent, 0o755)
            shutil.copyfile(self.source / rel, target)
            os.chmod(target, 0o644)
        return dest / staged_name(self.controller)


def is_source(name: str) -> bool:
    """A controller file by its suffix, in any case (``Salamander.C`` is C, ``.PY`` Python)."""
    return Path(name).suffix.lower() in CONTROLLER_SUFFIXES


def unsupported_language(name: str) -> str:
    """Why a controller in a language the grader does not run (C++) cannot be graded, in
    the words check uses for it; "" for any other file."""
    from grader.sandbox.runtimes import PrepareError, runtime_for

    if Path(name).suffix.lower() not in (".cpp", ".cc", ".cxx"):
        return ""
    try:
        runtime_for(name)
    except PrepareError as exc:
        return exc.message
    return ""


def staged_name(rel: str) -> str:
    """``rel`` with a controller suffix in lower case: a compiler reads ``.C`` as C++."""
    path = Path(rel)
    if is_source(rel) and path.suffix != path.suffix.lower():
        return str(path.with_suffix(path.suffix.lower()))
    return rel


def discover(source: str | os.PathLike[str],
             unpack_dir: str | os.PathLike[str]) -> list[Submission]:
    """The submissions in ``source`` (a folder or a zip, unpacked into ``unpack_dir``);
    DiscoveryError when there is none."""
    from grader.lms.registry import format_of

    path = Path(source)
    unpack = Path(unpack_dir)
    if not path.exists():
        raise DiscoveryError(f"submissions not found: {path}")
    if path.is_file():
        if not zipfile.is_zipfile(path):
            raise DiscoveryError(f"{path} is neither a folder nor a zip file")
        path = _unzip(path, unpack)
        entries = visible_entries(path)
        if len(entries) == 1 and entries[0].is_dir():  # a zip of the class folder
            path = entries[0]
    elif not path.is_dir():
        raise DiscoveryError(f"{path} is neither a folder nor a zip file")
    lms = format_of(path)
    if lms is not None:
        submissions = lms.submissions(path, unpack / lms.name)
    else:
        submissions = []
        for entry in visible_entries(path):
            if entry.is_file() and is_source(entry.name):
                submissions.append(Submission(nfc(entry.stem), entry, files=[""]))
            elif entry.is_file() and unsupported_language(entry.name):
                submissions.append(Submission(nfc(entry.stem), entry, files=[""],
                                              problem=unsupported_language(entry.name)))
            elif entry.is_dir():
                submissions.append(folder_submission(entry, unpack / "nested" / entry.name))
    if not submissions:
        seen = ", ".join(p.name for p in visible_entries(path)[:5])
        raise DiscoveryError(
            f"no submissions in {source}: no .py or .c file and no student folder"
            + (f" (it holds {seen})" if seen else " (it is empty)"))
    _unique_names(submissions)
    return submissions


def builds_robot(text: str) -> bool:
    """Whether a controller's source builds a ``Robot`` (by its syntax tree, else text)."""
    try:
        tree = ast.parse(text)
    except (SyntaxError, ValueError):
        return bool(_ROBOT_TEXT.search(text))
    for node in ast.walk(tree):
        if isinstance(node, ast.Call):
            func = node.func
            if (isinstance(func, ast.Name) and func.id == "Robot") or (
                    isinstance(func, ast.Attribute) and func.attr == "Robot"):
                return True
    return False


def is_controller(path: Path) -> bool:
    """A ``.py`` that builds a Robot or a ``.c`` that calls wb_robot_init."""
    text = _read_text(path)
    return calls_robot_init(text) if path.suffix.lower() == ".c" else builds_robot(text)


def folder_submission(folder: Path, unpack_dir: Path | None = None) -> Submission:
    """The submission of one student's folder (its controller chosen as described above).

    A folder with no controller file but a zip is graded from the zip, unpacked into
    ``unpack_dir``; without ``unpack_dir`` the problem names the zip.
    """
    files = sorted(str(p.relative_to(folder)) for p in _all_files(folder))
    sub = Submission(nfc(folder.name), folder, files=files)
    size_mb = sum((folder / f).stat().st_size for f in files) / 1e6
    if size_mb > MAX_SUBMISSION_MB:
        sub.problem = f"the folder holds {size_mb:.0f} MB, more than {MAX_SUBMISSION_MB:g} MB"
        return sub
    sources = [f for f in files if is_source(f)]
    zips = [f for f in files if f.lower().endswith(".zip")]
    if not sources and len(zips) == 1 and unpack_dir is not None:
        try:
            # one student's zip: bounded as their folder is, before it is unpacked
            inner = _unzip(folder / zips[0], unpack_dir, max_mb=MAX_SUBMISSION_MB)
        except DiscoveryError as exc:
            sub.problem = f"{zips[0]} cannot be opened: " + \
                str(exc).replace(f"{folder / zips[0]}: ", "")
            return sub
        entries = visible_entries(inner)
        if len(entries) == 1 and entries[0].is_dir():
            inner = entries[0]
        opened = folder_submission(inner)
        opened.name, opened.origin = sub.name, f"{zips[0]}: {opened.controller}"
        if opened.problem:
            opened.problem = f"in {zips[0]}: {opened.problem}"
        return opened
    if not sources:
        other = [unsupported_language(f) for f in files if unsupported_language(f)]
        if other:  # a C++ file: the sentence check says for it
            sub.problem = other[0]
            return sub
        sub.problem = "no .py or .c file in this folder"
        if zips:
            sub.problem += f", only {', '.join(zips)} (a zip in a zip is not opened)" \
                if unpack_dir is not None else f", only {', '.join(zips)}"
        return sub
    if len(sources) == 1:
        sub.controller = sources[0]
        return sub
    robots = [f for f in sources if is_controller(folder / f)]
    if len(robots) == 1:
        sub.controller = robots[0]
    elif not robots:
        sub.problem = (f"{len(sources)} source files and none is a controller (a .py that "
                       f"builds a Robot or a .c that calls wb_robot_init()): "
                       f"{', '.join(sources)}")
    else:
        sub.problem = (f"{len(robots)} files are controllers (a .py that builds a Robot or "
                       f"a .c that calls wb_robot_init()); keep one per submission: "
                       f"{', '.join(robots)}")
    return sub


def _read_text(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8", errors="replace")
    except OSError:
        return ""


def _visible(path: Path) -> bool:
    return not path.name.startswith(".") and path.name not in _IGNORED


def visible_entries(folder: Path) -> list[Path]:
    """The entries of ``folder`` a submission may be made of (no hidden file, no link)."""
    return sorted((p for p in folder.iterdir() if _visible(p) and not p.is_symlink()),
                  key=lambda p: p.name)


def _all_files(folder: Path) -> list[Path]:
    found: list[Path] = []
    for root, dirs, files in os.walk(folder):
        dirs[:] = sorted(d for d in dirs if _visible(Path(d)))
        for name in sorted(files):
            p = Path(root) / name
            if _visible(p) and p.is_file() and not p.is_symlink():
                found.append(p)
    return found


def _unique_names(submissions: list[Submission]) -> None:
    seen: set[str] = set()
    for sub in submissions:
        # letters of every script are kept ("Łukasz_Żółw"); what a path or a shell would
        # read otherwise (separators, spaces, quotes, control characters) becomes "_"
        base = re.sub(r"[^\w.-]+", "_", nfc(sub.name)).strip("._") or "submission"
        name, n = base, 2
        while name.lower() in seen:
            name, n = f"{base}-{n}", n + 1
        seen.add(name.lower())
        sub.name = name


def _unzip(archive: Path, dest: Path, max_mb: float = MAX_ZIP_MB) -> Path:
    """Unpack ``archive`` safely: no absolute or ``..`` paths, no links, bounded size."""
    target = dest / "unzipped"
    target.mkdir(parents=True, exist_ok=True)
    try:
        with zipfile.ZipFile(archive) as zf:
            members = zf.infolist()
            if len(members) > MAX_ZIP_MEMBERS:
                raise DiscoveryError(f"{archive}: {len(members)} files, more than "
                                     f"{MAX_ZIP_MEMBERS}")
            total = sum(m.file_size for m in members) / 1e6
            if total > max_mb:
                raise DiscoveryError(f"{archive}: {total:.0f} MB unpacked, more than "
                                     f"{max_mb:g} MB")
            for m in members:
                name = _member_name(m).replace("\\", "/")
                parts = [p for p in name.split("/") if p not in ("", ".")]
                if name.startswith("/") or ".." in parts:
                    raise DiscoveryError(f"{archive}: unsafe path in the zip: {m.filename!r}")
                if stat.S_ISLNK(m.external_attr >> 16) or not parts:
                    continue
                out = target.joinpath(*parts)
                if m.is_dir():
                    out.mkdir(parents=True, exist_ok=True)
                    continue
                out.parent.mkdir(parents=True, exist_ok=True)
                with zf.open(m) as src, open(out, "wb") as dst:
                    shutil.copyfileobj(src, dst)
    except (zipfile.BadZipFile, OSError) as exc:
        raise DiscoveryError(f"cannot unpack {archive}: {exc}") from None
    return target


def _member_name(member: zipfile.ZipInfo) -> str:
    """A zip member's name as its maker meant it: a name not flagged UTF-8 is read by
    Python as cp437, but LMSs and most zip tools write UTF-8 there without the flag."""
    name = member.filename
    if not member.flag_bits & 0x800:
        with contextlib.suppress(UnicodeEncodeError, UnicodeDecodeError):
            name = name.encode("cp437").decode("utf-8")
    return nfc(name)
