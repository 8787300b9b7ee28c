"""Shared helpers: small limits so that every ending is reached quickly."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from grader.sandbox.limits import Limits

sys.path.insert(0, str(Path(__file__).parent))

CONTROLLERS = Path(__file__).resolve().parents[1] / "controllers"

#: small limits for tests: every timeout is reached within a few seconds
FAST = Limits(wall_s=4.0, step_s=1.0, startup_s=2.0, cpu_s=5, memory_mb=512,
              file_size_mb=1.0, log_bytes=4000, exit_grace_s=0.3)


@pytest.fixture
def fast_limits() -> Limits:
    return FAST
