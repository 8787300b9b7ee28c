"""``salamander-grader bundle --out student.zip``: what the students get.

``salamander/`` (the controller template and its README), ``wheels/`` (the grader, to
``pip install``), ``requirements.txt`` (the pinned dependencies), ``scenarios/`` (the
public scenario set, the one inside the grader) and a ``README.md`` for students. Given
the course's ``assignment.yaml`` (its points, tolerances and options), the bundle ships
it in ``scenarios/`` and inside the wheel, as the assignment the installed grader grades
with by default: a student's plain ``check`` scores out of what the course grades.
Never the reference solution, never a hidden scenario: the bundle takes an assignment
file, never a scenario, and refuses files that look like the reference.
"""

from __future__ import annotations

import base64
import hashlib
import os
import shutil
import tempfile
import zipfile
from pathlib import Path

import grader
from grader.config import (
    ConfigError,
    default_scenarios_dir,
    load_config,
    require_every_part_shown,
)
from grader.config.loader import ASSIGNMENT_FILE
from grader.distribution.gradescope_zip import FORBIDDEN_NAMES, scenario_files
from grader.distribution.wheel import (
    DistributionError,
    build_wheel,
    pinned_requirements,
)

STUDENT_README = """# Salamander coursework: your files

* `salamander/salamander.py`: the controller template. Fill in its TODO blocks; it runs
  unchanged in Webots. `salamander/README.md` explains each block.
* `salamander/salamander.c`: the same template in C, the handout's own language (the
  same six TODO blocks and names). Write one of the two; the grader compiles a `.c` file
  with the system's C compiler (gcc or clang: `cc --version` must work).
* `wheels/`: the grader, the same one that marks your work.
* `scenarios/`: the public scenarios it runs and the course's rubric
  (`scenarios/assignment.yaml`: points, tolerances, options); a hidden set may be used
  for marking, with the same rubric.

## Install the grader (Python 3.10 or newer)

```sh
python3 -m venv .venv && . .venv/bin/activate
pip install -r requirements.txt
pip install wheels/salamander_grader-*.whl
```

On Python 3.10 and 3.11 PyBullet installs from its wheel. For 3.12 and newer it has
no wheel, and pip builds it from its source: that needs g++ and your Python's headers
(`sudo apt install g++ python3-dev` on Ubuntu) and takes several minutes, once.

## Check your controller

```sh
salamander-grader check salamander/salamander.py --report report
salamander-grader check salamander/salamander.c --report report   # or the C one
salamander-grader rubric   # what is graded, for how many points
```

The grader in `wheels/` grades with the course's rubric (`scenarios/assignment.yaml`),
out of the points the course marks out of.

It prints a score, a status and the first finding per task, and writes
`report/report.html` (opens offline) with every finding and plots of your commands
against the reference. `--task ID` checks one task, faster. Fix the first failing task
first: later tasks build on earlier ones.

Your controller runs in its own process, with time and memory limits, and may read only
its own folder: keep everything it needs next to it.
"""


def build_student_bundle(out: str | os.PathLike[str], *, wheel: Path | None = None,
                         assignment: str | os.PathLike[str] | None = None) -> Path:
    """Write the students' zip to ``out``; ``wheel`` reuses a built one.

    ``assignment``: the course's ``assignment.yaml`` (or a folder holding one, such as
    the hidden set's), shipped in place of the public set's; ConfigError when it does
    not load or cannot grade the public scenarios.
    """
    course = _course_assignment(assignment)
    # grader/data/student_template: a link to the repository's student_template/ in a
    # checkout, a copy in an installed grader
    template = Path(grader.__file__).resolve().parent / "data" / "student_template"
    if not (template / "salamander.py").is_file():
        raise DistributionError(f"no student template at {template}")
    target = Path(out)
    target.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        wheel = wheel or build_wheel(Path(tmp))
        _check_wheel(wheel)
        if course is not None:  # the grader the students install grades by it by default
            wheel = _with_file(wheel, WHEEL_ASSIGNMENT, course.encode(), Path(tmp) / "course")
        partial = target.with_name(f".{target.name}.partial")
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as zf:
            zf.writestr("README.md", STUDENT_README)
            zf.writestr("requirements.txt", pinned_requirements())
            zf.write(wheel, f"wheels/{wheel.name}")
            for path in sorted(template.rglob("*")):
                if path.is_file() and "__pycache__" not in path.parts:
                    if path.name in FORBIDDEN_NAMES:
                        raise DistributionError(f"{path} looks like the reference solution")
                    zf.write(path, "salamander/" + str(path.relative_to(template)))
            for path, name in scenario_files(default_scenarios_dir()):
                if course is not None and path.name == ASSIGNMENT_FILE:
                    zf.writestr(name, course)
                else:
                    zf.write(path, name)
        partial.replace(target)
    return target


def _course_assignment(assignment: str | os.PathLike[str] | None) -> str | None:
    """The course's assignment.yaml text, checked to grade the public scenarios as the
    students will run them (every task fed, every part it pays for shown)."""
    if assignment is None:
        return None
    path = Path(assignment)
    if path.is_dir():
        path = path / ASSIGNMENT_FILE
    if not path.is_file():
        raise ConfigError(path, "no such assignment file")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp) / "scenarios"
        shutil.copytree(default_scenarios_dir(), folder)
        shutil.copyfile(path, folder / ASSIGNMENT_FILE)
        try:
            require_every_part_shown(load_config(folder))
        except ConfigError as exc:  # name the course's file, not our copy of it
            raise ConfigError(path, str(exc).replace(str(folder / ASSIGNMENT_FILE), "")
                              .replace(str(folder), "the public scenarios")) from None
    return path.read_text()


#: where the grader's wheel carries the assignment it grades with by default
WHEEL_ASSIGNMENT = "grader/data/scenarios/assignment.yaml"


def _with_file(wheel: Path, member: str, data: bytes, folder: Path) -> Path:
    """A copy of ``wheel`` in ``folder`` with ``member`` replaced by ``data``, and its
    RECORD line (hash and size) to match, so that pip installs it as any other."""
    folder.mkdir(parents=True, exist_ok=True)
    out = folder / wheel.name
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    with zipfile.ZipFile(wheel) as src, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as dst:
        names = src.namelist()
        records = [n for n in names if n.endswith(".dist-info/RECORD")]
        if member not in names or len(records) != 1:
            raise DistributionError(f"the wheel {wheel.name} has no {member} to replace")
        for info in src.infolist():
            if info.filename not in (member, records[0]):
                dst.writestr(info, src.read(info.filename))
        dst.writestr(src.getinfo(member), data)
        lines = [f"{member},sha256={digest},{len(data)}"
                 if line.rsplit(",", 2)[0] == member else line
                 for line in src.read(records[0]).decode().splitlines()]
        dst.writestr(src.getinfo(records[0]), "\n".join(lines) + "\n")
    return out


def _check_wheel(wheel: Path) -> None:
    with zipfile.ZipFile(wheel) as zf:
        bad = [n for n in zf.namelist() if Path(n).name in FORBIDDEN_NAMES]
    if bad:
        raise DistributionError(f"the wheel holds {', '.join(bad)}: refusing to ship it")
