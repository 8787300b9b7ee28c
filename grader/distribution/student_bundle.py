"""``salamander-grader bundle --out student.zip``: what the students get.

``salamander/`` (the controller template and its README), ``wheels/`` (the grader, to
``pip install``), ``requirements.txt`` (the pinned dependencies), ``scenarios/`` (the
public scenario set, the one inside the grader) and a ``README.md`` for students.
Never the reference solution, never a hidden scenario set: the bundle takes no
scenario option at all, and refuses files that look like the reference.
"""

from __future__ import annotations

import os
import tempfile
import zipfile
from pathlib import Path

import grader
from grader.config import default_scenarios_dir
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
* `scenarios/`: the public scenarios it runs (a hidden set may be used for marking).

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
```

It prints a score, a status and the first finding per task, and writes
`report/report.html` (opens offline) with every finding and plots of your commands
against the reference. `--task ID` checks one task, faster. Fix the first failing task
first: later tasks build on earlier ones.

Your controller runs in its own process, with time and memory limits, and may read only
its own folder: keep everything it needs next to it.
"""


def build_student_bundle(out: str | os.PathLike[str], *, wheel: Path | None = None) -> Path:
    """Write the students' zip to ``out``; ``wheel`` reuses a built one."""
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
                zf.write(path, name)
        partial.replace(target)
    return target


def _check_wheel(wheel: Path) -> None:
    with zipfile.ZipFile(wheel) as zf:
        bad = [n for n in zf.namelist() if Path(n).name in FORBIDDEN_NAMES]
    if bad:
        raise DistributionError(f"the wheel holds {', '.join(bad)}: refusing to ship it")
