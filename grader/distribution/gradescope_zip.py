"""``salamander-grader gradescope build``: the autograder zip Gradescope asks for.

The zip holds, at its root:

* ``setup.sh``: run once by Gradescope, as root, when it builds the image: a virtual
  environment with the pinned dependencies (``requirements.txt``), then the grader from
  its wheel (``wheels/``), with no network needed for the grader itself;
* ``run_autograder``: run for every submission; grades ``/autograder/submission`` (or
  ``$AUTOGRADER_ROOT/submission``) and always leaves a valid
  ``results/results.json``, even when Python or the grader cannot start;
* ``scenarios/``: the scenario set to grade against (``--scenarios DIR``, an
  instructor's hidden set, or the public one). Never the reference solution: the build
  refuses any file that looks like it.
"""

from __future__ import annotations

import os
import tempfile
import zipfile
from pathlib import Path

from grader.config import default_scenarios_dir, load_config, require_every_part_shown
from grader.distribution.wheel import (
    DistributionError,
    build_wheel,
    oldest_python,
    pinned_requirements,
)
from grader.reports.gradescope import could_not_grade_results, results_json

#: a file with one of these names is never put in a distribution
FORBIDDEN_NAMES = ("salamander_reference.py", "salamander_reference.c")

SETUP_SH = r"""#!/usr/bin/env bash
# Gradescope runs this once, as root, when it builds the autograder image (Ubuntu 22.04:
# python3 3.10; Ubuntu 24.04: python3 3.12, for which PyBullet is built from source).
# SALAMANDER_VENV: where the grader is installed (default /opt/salamander-grader)
# SALAMANDER_PYTHON: the Python @MIN_PYTHON@+ to build it with (default python3)
# SALAMANDER_OFFLINE=1: skip the steps that need the network (system packages and the
#   pinned dependencies from PyPI); the venv must then exist and hold them already.
set -euo pipefail
cd "$(dirname "$0")"
VENV="${SALAMANDER_VENV:-/opt/salamander-grader}"
PYTHON="${SALAMANDER_PYTHON:-python3}"
apt_install() {
  echo "setup.sh: apt-get install $*"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "$@"
}
if [ "${SALAMANDER_OFFLINE:-0}" != "1" ]; then
  HAVE_APT=0
  if command -v apt-get >/dev/null 2>&1; then
    HAVE_APT=1
    apt-get update -q
    apt_install python3 python3-venv python3-pip
    # C submissions (salamander.c) are compiled with the system's cc; addr2line (binutils)
    # turns a crash into the student's file and line
    if ! command -v cc >/dev/null 2>&1 || ! command -v addr2line >/dev/null 2>&1; then
      apt_install gcc libc6-dev binutils
    fi
  fi
  # this Python's version and where its C headers are (a source build needs Python.h)
  if ! PY_INFO=$("$PYTHON" -c 'import sys, sysconfig; \
      print("%d.%d" % sys.version_info[:2], sysconfig.get_paths()["include"])'); then
    echo "setup.sh: $PYTHON does not run: set SALAMANDER_PYTHON to a Python @MIN_PYTHON@+" >&2
    exit 1
  fi
  read -r PY_VERSION PY_INCLUDE <<< "$PY_INFO"
  if [ "$(printf '%s\n' "@MIN_PYTHON@" "$PY_VERSION" | sort -V | head -n 1)" != "@MIN_PYTHON@" ]
  then
    echo "setup.sh: the grader needs Python @MIN_PYTHON@+, and $PYTHON is $PY_VERSION:" \
      "pick a newer base image or set SALAMANDER_PYTHON" >&2
    exit 1
  fi
  "$PYTHON" -m venv "$VENV"
  "$VENV/bin/python" -m pip install -q --upgrade pip
  # PyBullet 3.2.7 has wheels up to Python 3.11 only: where a pinned package has no wheel
  # for this Python, pip builds it from source (PyBullet: several minutes), with g++ and
  # this Python's headers
  if ! WHEELS=$("$VENV/bin/python" -m pip install -q --dry-run --only-binary=:all: \
      -r requirements.txt 2>&1); then
    echo "setup.sh: a pinned package has no wheel for Python $PY_VERSION, so pip builds" \
      "it from source ($(printf '%s\n' "$WHEELS" | grep -m 1 'No matching' || true))"
    if [ "$HAVE_APT" = 1 ]; then
      if ! command -v g++ >/dev/null 2>&1; then apt_install g++; fi
      if [ ! -f "$PY_INCLUDE/Python.h" ]; then apt_install "python$PY_VERSION-dev"; fi
    fi
    if ! command -v g++ >/dev/null 2>&1; then
      echo "setup.sh: building PyBullet from source needs g++, and there is none" \
        "(install it, or use a base image with Python 3.10 or 3.11)" >&2
      exit 1
    fi
    if [ ! -f "$PY_INCLUDE/Python.h" ]; then
      echo "setup.sh: building PyBullet from source needs Python $PY_VERSION's headers," \
        "and $PY_INCLUDE/Python.h is missing (install python$PY_VERSION-dev)" >&2
      exit 1
    fi
  fi
  "$VENV/bin/python" -m pip install -q -r requirements.txt
fi
"$VENV/bin/python" -m pip install -q --no-deps --no-index --force-reinstall wheels/*.whl
"$VENV/bin/python" -c "import grader, pybullet, numpy; print('salamander-grader', \
  grader.__version__, 'ready')"
"$VENV/bin/python" -c "from grader.distribution.wheel import runtime_dependencies as r; d = r(); \
  from importlib import metadata as m; import sys; \
  print('with Python', sys.version.split()[0] + ':', \
        ', '.join(n + ' ' + m.version(n) for n in d))"
# compile the grader's C library once now (and check the compiler), if there is one
if command -v cc >/dev/null 2>&1; then
  "$VENV/bin/python" -c "from grader.sandbox.runtimes import c_build as b; \
    b._library(*b.compiler()); print('C controllers: ready,', b.compiler()[1])"
fi
"""

RUN_AUTOGRADER = r"""#!/usr/bin/env bash
# Gradescope runs this for every submission. It always leaves results/results.json.
ROOT="${AUTOGRADER_ROOT:-/autograder}"
VENV="${SALAMANDER_VENV:-/opt/salamander-grader}"
mkdir -p "$ROOT/results"
"$VENV/bin/python" -m grader.distribution.autograder_run --root "$ROOT" \
  --scenarios "$ROOT/source/scenarios"
if [ ! -s "$ROOT/results/results.json" ]; then
  echo "run_autograder: the grader did not start; writing a placeholder results.json"
  cat > "$ROOT/results/results.json" <<'JSON'
@FALLBACK@
JSON
fi
exit 0
"""


def setup_script() -> str:
    """``setup.sh``, refusing a Python older than the grader's ``requires-python``."""
    return SETUP_SH.replace("@MIN_PYTHON@", ".".join(map(str, oldest_python())))


def run_autograder_script() -> str:
    """``run_autograder``, its fallback results.json made by the grader's own writer."""
    fallback = could_not_grade_results("the grader did not start on the grading machine")
    return RUN_AUTOGRADER.replace("@FALLBACK@", results_json(fallback).strip())


def _executable(zf: zipfile.ZipFile, name: str, text: str) -> None:
    info = zipfile.ZipInfo(name, date_time=(2024, 1, 1, 0, 0, 0))
    info.external_attr = (0o100755 << 16)
    info.compress_type = zipfile.ZIP_DEFLATED
    zf.writestr(info, text)


def scenario_files(scenarios: Path) -> list[tuple[Path, str]]:
    """(file, name in the zip) for every file of a scenario set, links followed."""
    root = scenarios.resolve()
    files = []
    for path in sorted(root.rglob("*")):
        if path.is_file() and "__pycache__" not in path.parts:
            if path.name in FORBIDDEN_NAMES:
                raise DistributionError(f"{path} looks like the reference solution: "
                                        f"refusing to ship it")
            files.append((path, "scenarios/" + str(path.relative_to(root))))
    return files


def build_autograder_zip(out: str | os.PathLike[str], scenarios: str | os.PathLike[str] | None
                         = None, *, wheel: Path | None = None) -> Path:
    """Write the Gradescope autograder zip to ``out``; ``wheel`` reuses a built one."""
    scen = Path(scenarios) if scenarios else default_scenarios_dir()
    # a broken scenario set is refused here, not on Gradescope
    require_every_part_shown(load_config(scen))
    target = Path(out)
    target.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        wheel = wheel or build_wheel(Path(tmp))
        partial = target.with_name(f".{target.name}.partial")
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as zf:
            _executable(zf, "setup.sh", setup_script())
            _executable(zf, "run_autograder", run_autograder_script())
            zf.writestr("requirements.txt", pinned_requirements())
            zf.write(wheel, f"wheels/{wheel.name}")
            for path, name in scenario_files(scen):
                zf.write(path, name)
        partial.replace(target)
    return target
