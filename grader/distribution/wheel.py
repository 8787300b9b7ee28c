"""The grader as an installable wheel, and the exact versions of its dependencies.

The wheel is built from the source checkout the grader runs from (``pip wheel .
--no-deps``); the requirements file pins every runtime dependency to the version
installed here, so that Gradescope grades with the numbers the TA checked
(PyBullet's results are reproducible only within one version).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import tempfile
from importlib import metadata
from pathlib import Path

import grader


def runtime_dependencies() -> tuple[str, ...]:
    """The names of the grader's runtime dependencies, as its installed metadata declares
    them (pyproject's ``dependencies``; the optional ``test`` extra left out)."""
    return tuple(declared_requirements())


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


def declared_requirements() -> dict[str, str]:
    """Each runtime dependency's requirement as the package declares it (``numpy>=1.26``),
    by its lower-cased name: pyproject's ``dependencies``, read from the installed metadata."""
    by_name = {}
    for requirement in metadata.requires("salamander-grader") or ():
        if "extra ==" in requirement.replace('"', "").replace("'", ""):
            continue
        spec = requirement.split(";", 1)[0].strip()
        by_name[re.split(r"[\s<>=!~;\[(]", spec, maxsplit=1)[0].lower()] = spec
    return by_name


def _version(text: str) -> tuple[int, ...]:
    return tuple(int(part) for part in text.split(".") if part.isdigit())


def oldest_python() -> tuple[int, ...]:
    """The lower bound of the grader's own ``requires-python`` (``(3, 10)``), from the
    installed metadata, as the dependencies are."""
    found = re.fullmatch(r">=\s*([0-9.]+)",
                         metadata.metadata("salamander-grader").get("Requires-Python") or "")
    if not found:
        raise DistributionError("the grader's metadata has no Requires-Python >=X.Y")
    return _version(found[1])


#: the ``Requires-Python`` operators whose complement a marker can say
_COMPLEMENT = {">=": "<", ">": "<=", "<": ">=", "<=": ">", "==": "!=", "!=": "=="}


def _python_markers(requires_python: str | None, oldest: tuple[int, ...]
                    ) -> tuple[str, str] | None:
    """(where the pinned version installs, where it does not) as environment markers.

    ``>=3.11`` gives ``python_full_version >= "3.11"`` and ``python_full_version <
    "3.11"``; None when the package declares no bound, one that every Python from
    ``oldest`` (the grader's ``requires-python``) meets, or one a marker cannot negate.
    """
    clauses = [c.strip() for c in (requires_python or "").split(",") if c.strip()]
    parsed = [re.fullmatch(r"(>=|<=|==|!=|>|<)\s*([0-9][0-9.*]*)", c) for c in clauses]
    if not clauses or not all(parsed):
        return None
    if all(m and m[1] == ">=" and _version(m[2]) <= oldest for m in parsed):
        return None  # installs on every Python the grader runs on
    inside = " and ".join(f'python_full_version {m[1]} "{m[2]}"' for m in parsed if m)
    outside = " or ".join(f'python_full_version {_COMPLEMENT[m[1]]} "{m[2]}"'
                          for m in parsed if m)
    return inside, outside


def pinned_requirements() -> str:
    """A requirements file: every runtime dependency pinned to the version installed here.

    A pinned version that needs a newer Python than the one installing it (numpy 2.4
    needs 3.11; Ubuntu 22.04's python3 is 3.10) cannot install there at all, so for that
    Python the line falls back to pyproject's own requirement (``numpy>=1.26``), through
    environment markers: the pin holds wherever it can install, and ``setup.sh`` prints
    the versions it installed. PyBullet, whose numbers are the grade, declares no bound and
    is pinned everywhere.
    """
    declared = declared_requirements()
    oldest = oldest_python()
    lines = []
    for name in runtime_dependencies():
        try:
            version = metadata.version(name)
            requires_python = metadata.metadata(name).get("Requires-Python")
        except metadata.PackageNotFoundError:
            raise DistributionError(f"{name} is not installed, so its version cannot be "
                                    f"pinned") from None
        markers = _python_markers(requires_python, oldest)
        if markers is None:
            lines.append(f"{name}=={version}")
        else:
            lines.append(f"{name}=={version} ; {markers[0]}")
            lines.append(f"{declared[name]} ; {markers[1]}")
    return "\n".join(lines) + "\n"
