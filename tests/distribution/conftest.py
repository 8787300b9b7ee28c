"""One wheel of the grader for every distribution test (building it takes seconds)."""

from __future__ import annotations

from pathlib import Path

import pytest

from grader.distribution.wheel import build_wheel


@pytest.fixture(scope="session")
def grader_wheel(tmp_path_factory) -> Path:
    return build_wheel(tmp_path_factory.mktemp("wheel"))
