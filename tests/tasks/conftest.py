from __future__ import annotations

import pytest

from grader.config import load_config


@pytest.fixture(scope="session")
def config():
    return load_config()
