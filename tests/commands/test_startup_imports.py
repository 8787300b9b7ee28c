"""A command starts with what it needs: ``run`` and ``check`` import no plotting library
(matplotlib costs about a second of CPU to import, more than a whole bench run) until a
report with figures is written."""

from __future__ import annotations

import subprocess
import sys

#: imported only where a figure is drawn or a batch is run
NOT_AT_START = ("matplotlib", "PIL", "grader.reports.plots", "grader.batch.runner")


def test_the_command_line_starts_without_the_plotting_library() -> None:
    code = ("import sys, grader.cli\n"
            f"print([m for m in {NOT_AT_START!r} if m in sys.modules])\n")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60, check=True)
    assert done.stdout.strip() == "[]"


def test_the_batch_package_still_gives_its_runner() -> None:
    import grader.batch
    from grader.batch import BatchOptions, run_batch
    from grader.batch.runner import run_batch as direct

    assert run_batch is direct and BatchOptions.__name__ == "BatchOptions"
    assert set(grader.batch.__all__) == {"BatchOptions", "BatchResult", "run_batch"}
