"""Two small test classes graded once per session with short limits: the reference and one
mistake per task on every task, and every hostile case on one task."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from grader.sandbox.limits import Limits
from tests.controllers import variants

REPO = Path(__file__).resolve().parents[2]
CONTROLLERS = REPO / "tests" / "controllers"
REFERENCE = REPO / "reference" / "salamander_reference.py"

#: every task of the rubric: the reference must be at full marks on all of them
TASKS = ["swim_body_wave", "swim_legs", "walk_body", "walk_legs", "obstacle_avoidance",
         "amphibious_course"]
#: two mistakes, each must lose its own task's points through the batch too (every mistake
#: of every task is graded on its own in tests/tasks/test_mistakes.py)
MISTAKES = {"phase_increasing": "swim_body_wave", "walk_legs_backward": "walk_legs"}
#: short limits: every timeout is reached within seconds
LIMITS_ARGS = ["--wall-s", "6", "--step-s", "1", "--startup-s", "2", "--cpu-s", "8",
               "--memory-mb", "512", "--file-size-mb", "1", "--disk-mb", "8",
               "--log-bytes", "4000"]
FAST = Limits(wall_s=6, step_s=1, startup_s=2, cpu_s=8, memory_mb=512, file_size_mb=1,
              disk_mb=8, log_bytes=4000)


#: the task the hostile cases are graded on: one bench scenario (6.5 s, long enough for
#: every case's attack, the latest of which comes at 5 s), so that what is tested is how
#: the batch survives each attack, not each attack in all eleven scenarios
HOSTILE_TASKS = ["swim_legs"]


def make_class(dest: Path) -> Path:
    """The reference, two mistakes and a file with a syntax error: the class graded on
    every task."""
    from tests.batch.hostile_cases import write_case

    dest.mkdir(parents=True)
    shutil.copy(REFERENCE, dest / "reference_solution.py")
    for name in MISTAKES:
        variants.write(name, dest)
    write_case("syntax_error", dest)
    return dest


def make_hostile_class(dest: Path) -> Path:
    """Every hostile case, and the controller that holds still to compare them with."""
    from tests.batch.hostile_cases import CASES, write_case

    dest.mkdir(parents=True)
    shutil.copy(CONTROLLERS / "endings" / "still.py", dest / "still.py")
    for name in CASES:
        write_case(name, dest)
    return dest


@pytest.fixture(scope="session")
def test_class(tmp_path_factory) -> Path:
    return make_class(tmp_path_factory.mktemp("class") / "submissions")


@pytest.fixture(scope="session")
def hostile_class(tmp_path_factory) -> Path:
    return make_hostile_class(tmp_path_factory.mktemp("hostile") / "submissions")
