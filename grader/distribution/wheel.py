"""The grader as an installable wheel, and the exact versions of its dependencies.

The wheel is built from the source checkout the grader runs from (``pip wheel .
--no-deps``); the requirements file pins every runtime dependency to the version
installed here, so that Gradescope grades with the numbers the TA checked
(PyBullet's results are reproducible only within one version).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from importlib import metadata
from pathlib import Path

import grader

#: runtime dependencies whose installed versions are pinned (pyproject's list)
RUNTIME_DEPENDENCIES = ("pybullet", "numpy", "pyyaml", "clang-tidy", "ruff", "matplotlib",
                        "pillow", "tqdm", "jsonschema")


class DistributionError(Exception):
    """A distribution cannot be built; the message says what is missing."""


def source_root() -> Path:
    """Where the grader's ``pyproject.toml`` is: the checkout, or the installed package.

    In a checkout (an editable install) it sits next to the ``grader`` package; an
    installed grader carries a copy in ``grader/data/`` (with the README), so that a
    TA who did ``pip install .`` can build the Gradescope zip and the student bundle.
    """
    package = Path(grader.__file__).resolve().parent
    for root in (package.parent, package / "data"):
        if (root / "pyproject.toml").is_file():
            return root
    raise DistributionError(
        f"no pyproject.toml next to {package} nor in its data folder: this grader was "
        f"installed without its build files; reinstall it with `pip install .` from the "
        f"repository")


def build_wheel(dest: Path) -> Path:
    """Build the grader's wheel into ``dest``; its path."""
    root = source_root()
    package = Path(grader.__file__).resolve().parent
    dest.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        # from a clean copy: no stale build/ folder of the checkout gets into the wheel,
        # and the checkout is not written to; links (grader/data/scenarios) are followed
        src = Path(tmp) / "src"
        src.mkdir()
        for name in ("pyproject.toml", "README.md", "LICENSE"):
            if (root / name).is_file():
                shutil.copy(root / name, src / name)
        shutil.copytree(package, src / "grader",
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        built = Path(tmp) / "wheels"
        proc = subprocess.run(
            [sys.executable, "-m", "pip", "wheel", str(src), "--no-deps", "-q", "-w",
             str(built)], capture_output=True, text=True, check=False)
        wheels = sorted(built.glob("salamander_grader-*.whl"))
        if proc.returncode != 0 or not wheels:
            tail = (proc.stderr or proc.stdout).strip().splitlines()[-5:]
            raise DistributionError("pip could not build the grader's wheel: "
                                    + " | ".join(tail))
        target = dest / wheels[0].name
        target.write_bytes(wheels[0].read_bytes())
    return target


def pinned_requirements() -> str:
    """``name==version`` lines for every runtime dependency, as installed here."""
    lines = []
    for name in RUNTIME_DEPENDENCIES:
        try:
            lines.append(f"{name}=={metadata.version(name)}")
        except metadata.PackageNotFoundError:
            raise DistributionError(f"{name} is not installed, so its version cannot be "
                                    f"pinned") from None
    return "\n".join(lines) + "\n"
