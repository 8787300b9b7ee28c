"""The pinned requirements install on every Python the grader supports: a pin that needs a
newer Python (numpy 2.4 needs 3.11) gives way, on an older one (Ubuntu 22.04's 3.10), to
pyproject's own requirement, and PyBullet is pinned everywhere."""

from __future__ import annotations

import platform
import re
from importlib import metadata

import pytest
from pip._vendor.packaging.requirements import Requirement

from grader.distribution.wheel import (
    _python_markers,
    declared_requirements,
    oldest_python,
    pinned_requirements,
    runtime_dependencies,
)


def _applying(text: str, python: str) -> dict[str, list[Requirement]]:
    """The requirement lines pip applies on ``python`` (a full version), by package."""
    env = {"python_full_version": python, "python_version": ".".join(python.split(".")[:2])}
    found: dict[str, list[Requirement]] = {}
    for line in text.splitlines():
        req = Requirement(line)
        if req.marker is None or req.marker.evaluate(env):
            found.setdefault(req.name.lower(), []).append(req)
    return found


@pytest.mark.parametrize("python", ["3.10.12", "3.11.0", "3.12.3", "3.13.1"])
def test_each_dependency_has_exactly_one_line_on_every_supported_python(python):
    applying = _applying(pinned_requirements(), python)
    assert sorted(applying) == sorted(runtime_dependencies())
    assert all(len(lines) == 1 for lines in applying.values()), applying


def test_on_this_python_every_dependency_is_pinned_to_what_is_installed():
    applying = _applying(pinned_requirements(), platform.python_version())
    for name in runtime_dependencies():
        (req,) = applying[name]
        assert str(req.specifier) == f"=={metadata.version(name)}", req


def test_pybullet_is_pinned_on_every_python():
    for python in ("3.10.0", "3.12.0"):
        (req,) = _applying(pinned_requirements(), python)["pybullet"]
        assert str(req.specifier) == f"=={metadata.version('pybullet')}"


def test_a_pin_that_needs_a_newer_python_falls_back_to_pyproject_there():
    """Whatever the installed versions need: each pin's own Requires-Python decides."""
    declared = declared_requirements()
    oldest = ".".join(map(str, oldest_python())) + ".0"
    applying = _applying(pinned_requirements(), oldest)
    for name in runtime_dependencies():
        needs = metadata.metadata(name).get("Requires-Python") or ""
        lower = re.search(r">=\s*([0-9.]+)", needs)
        newer = bool(lower) and tuple(map(int, lower[1].split("."))) > oldest_python()
        (req,) = applying[name]
        if newer:
            assert req.specifier == Requirement(declared[name]).specifier, req
        else:
            assert str(req.specifier) == f"=={metadata.version(name)}", req


@pytest.mark.parametrize(("requires", "expected"), [
    (">=3.11", ('python_full_version >= "3.11"', 'python_full_version < "3.11"')),
    (">=3.9", None),  # every supported Python meets it
    (">=3.10", None),
    (None, None),
    ("", None),
    ("~=3.11", None),  # no marker negates it: pinned as is
    (">=3.11,<3.15", ('python_full_version >= "3.11" and python_full_version < "3.15"',
                      'python_full_version < "3.11" or python_full_version >= "3.15"')),
    ("!=3.11.*", ('python_full_version != "3.11.*"', 'python_full_version == "3.11.*"')),
])
def test_requires_python_becomes_a_pair_of_markers(requires, expected):
    assert _python_markers(requires, (3, 10)) == expected
