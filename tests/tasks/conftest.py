from __future__ import annotations

import shutil
from collections.abc import Callable
from pathlib import Path

import pytest

from grader.config import default_scenarios_dir, load_config


@pytest.fixture(scope="session")
def config():
    return load_config()


def scenario_subset(folder: Path, keep: Callable[[Path, str], bool]):
    """The shipped assignment with the shipped scenarios that ``keep(file, text)`` keeps,
    copied into ``folder``, loaded."""
    for f in default_scenarios_dir().glob("*.yaml"):
        if f.name == "assignment.yaml" or keep(f, f.read_text()):
            shutil.copy(f, folder)
    return load_config(folder)


@pytest.fixture(scope="session")
def bench_config(tmp_path_factory):
    """The shipped set reduced to its bench scenarios: what the bench parts feed on."""
    return scenario_subset(tmp_path_factory.mktemp("bench_set"),
                           lambda _f, text: "world: bench" in text)
