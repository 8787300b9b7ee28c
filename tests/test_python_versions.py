"""The grader runs on the oldest Python it declares (``requires-python``): Ubuntu 22.04's
``python3``, 3.10, is what Gradescope's 22.04 image has, and ``setup.sh`` builds on it.

Two cheap guards, so that no one needs a 3.10 to notice a 3.11-only line:

* vermin reads every source file (grader, controller child, template, reference, tests,
  benchmarks) and names each feature newer than the oldest declared Python: a module or
  member of the standard library (``datetime.UTC``, ``tomllib``, ``enum.StrEnum``), a
  keyword argument, or a piece of syntax. Byte-compiling alone sees only the syntax, and
  ruff's ``target-version`` only stops it from suggesting newer code;
* where an interpreter of that version is on the machine, every file is also compiled by
  it, which no rule table can get wrong.
"""

from __future__ import annotations

import glob
import os
import re
import shutil
import subprocess
from pathlib import Path

import pytest
import vermin

from grader.distribution.wheel import oldest_python

REPO = Path(__file__).resolve().parents[1]
#: what runs where the grader is installed, and what a developer or CI runs
SOURCE_DIRS = ("grader", "reference", "student_template", "tests", "benchmarks")


def _pyproject() -> str:
    return (REPO / "pyproject.toml").read_text()


def source_files() -> list[Path]:
    files = [p for d in SOURCE_DIRS for p in sorted((REPO / d).rglob("*.py"))
             if "__pycache__" not in p.parts]
    assert len(files) > 100
    return files


def test_the_oldest_python_is_ubuntu_22_04s_and_ruff_targets_it() -> None:
    major, minor = oldest_python()
    assert (major, minor) <= (3, 10)  # Gradescope's Ubuntu 22.04 image
    target = re.search(r'^target-version\s*=\s*"py(\d)(\d+)"', _pyproject(), re.M)
    assert target and (int(target[1]), int(target[2])) == (major, minor)


def test_no_source_file_needs_a_newer_python_than_it_declares() -> None:
    oldest = tuple(oldest_python())
    config = vermin.Config()
    config.set_eval_annotations(True)  # the annotations of a module without __future__
    config.set_verbose(3)  # line numbers in the explanation
    config.add_target(oldest, exact=False)
    config.set_only_show_violations(True)
    newer = []
    for path in source_files():
        visitor = vermin.visit(path.read_text(), config, str(path))
        if not isinstance(visitor, vermin.SourceVisitor):
            newer.append(f"{path}: cannot be parsed below {visitor}")
            continue
        needs = visitor.minimum_versions()[1]
        if needs is None or tuple(needs) > oldest:  # None: no Python 3 at all
            newer.append(f"{path.relative_to(REPO)} needs {needs}: "
                         f"{visitor.output_text().strip()}")
    assert not newer, "\n".join(newer)


def test_vermin_sees_a_3_11_only_member(tmp_path: Path) -> None:
    """The guard above can fail: the line this project once had is caught."""
    config = vermin.Config()
    visitor = vermin.visit("from datetime import UTC, datetime\nprint(datetime.now(UTC))\n",
                           config, "junit.py")
    assert tuple(visitor.minimum_versions()[1]) == (3, 11)


def _interpreter(version: tuple[int, ...]) -> str | None:
    """A ``python3.10`` on PATH (not a pyenv shim that may point elsewhere) or in pyenv."""
    name = f"python{version[0]}.{version[1]}"
    pyenv = os.path.expanduser(f"~/.pyenv/versions/{version[0]}.{version[1]}.*/bin/{name}")
    candidates = [shutil.which(name), *sorted(glob.glob(pyenv))]
    for candidate in candidates:
        if not candidate:
            continue
        done = subprocess.run([candidate, "-c", "import sys; print(sys.version_info[:2])"],
                              capture_output=True, text=True, check=False)
        if done.returncode == 0 and done.stdout.strip() == str(tuple(version)):
            return candidate
    return None


def test_every_source_file_compiles_on_the_oldest_python() -> None:
    oldest = tuple(oldest_python())
    python = _interpreter(oldest)
    if python is None:
        pytest.skip(f"no Python {oldest[0]}.{oldest[1]} on this machine")
    script = ("import sys\nbad = []\nfor p in sys.argv[1:]:\n"
              "    try:\n        compile(open(p, encoding='utf-8').read(), p, 'exec')\n"
              "    except SyntaxError as e:\n        bad.append(f'{p}:{e.lineno}: {e.msg}')\n"
              "print('\\n'.join(bad)); sys.exit(1 if bad else 0)\n")
    done = subprocess.run([python, "-c", script, *map(str, source_files())],
                          capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
