"""A command starts with what it needs: ``run`` and ``check`` import no plotting library
(matplotlib costs about a second of CPU to import, more than a whole bench run) until a
report with figures is written."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

#: imported only where a figure is drawn or a batch is run, and (the scenario files'
#: validator, YAML, the tasks) only where scenario files are read
NOT_AT_START = ("matplotlib", "PIL", "grader.reports.plots", "grader.batch.runner",
                "jsonschema", "yaml", "grader.tasks.registry")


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


def test_a_check_without_a_report_never_imports_the_plotting_library(tmp_path) -> None:
    """Through the whole check (the runs, the grading, the console and the JSON), not
    only at start; the same process then writing an HTML report does import it, which
    shows that the probe sees it."""
    reference = Path(__file__).resolve().parents[2] / "reference" / "salamander_reference.py"
    code = (
        "import sys\n"
        "from grader.cli import main\n"
        "controller, out = sys.argv[1:3]\n"
        "def check(*extra):\n"
        "    sys.argv = ['salamander-grader', 'check', controller, '--task', 'swim_legs',\n"
        "                '--quiet', *extra]\n"
        "    try:\n"
        "        main()\n"
        "    except SystemExit:\n"
        "        pass\n"
        f"    print('LOADED', [m for m in {NOT_AT_START[:3]!r} if m in sys.modules])\n"
        "check('--json', out + '/r.json')\n"
        "check('--report', out + '/report')\n"
    )
    done = subprocess.run([sys.executable, "-c", code, str(reference), str(tmp_path)],
                          capture_output=True, text=True, timeout=300, check=True)
    loaded = [line for line in done.stdout.splitlines() if line.startswith("LOADED")]
    assert loaded[0] == "LOADED []", done.stdout
    assert "matplotlib" in loaded[1], done.stdout  # the HTML report's figures
    assert (tmp_path / "r.json").is_file() and (tmp_path / "report" / "report.html").is_file()
