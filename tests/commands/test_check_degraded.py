"""`check` where this machine's sandbox is degraded (tests/sandbox/degraded.py): the
console says what did not hold; a hidden set the controller could read is refused in one
line; a sandbox the machine cannot give is one line of the grader's, not a traceback."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from grader.config import default_scenarios_dir
from tests.sandbox import degraded

ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "reference" / "salamander_reference.py"
QUICK = ["--task", "swim_legs", "--quiet"]


def check(*args: str, **degrade: bool) -> subprocess.CompletedProcess[str]:
    why = degraded.simulation_works(**degrade)
    if why:
        pytest.skip(why)
    return subprocess.run([sys.executable, "-m", "grader", "check", *args],
                          capture_output=True, text=True, timeout=300,
                          preexec_fn=degraded.preexec(**degrade))


def test_the_console_says_what_of_the_sandbox_did_not_hold():
    out = check(str(REFERENCE), *QUICK, no_namespaces=True)
    assert out.returncode == 0, out.stderr
    assert "10/10" in out.stdout
    assert "sandbox: degraded on this machine" in out.stdout
    assert "no PID namespace" in out.stdout


@pytest.mark.skipif(os.geteuid() != 0, reason="as another user, permissions decide")
def test_a_hidden_set_the_controller_could_read_is_refused_in_one_line():
    folder = Path(tempfile.mkdtemp(prefix="grader-test-hidden-"))
    try:
        hidden = folder / "hidden"
        shutil.copytree(default_scenarios_dir(), hidden)
        for path in [folder, hidden, *hidden.rglob("*")]:
            os.chmod(path, 0o755 if path.is_dir() else 0o644)
        out = check(str(REFERENCE), *QUICK, "--scenarios", str(hidden), no_landlock=True)
        assert out.returncode == 2
        assert out.stderr.count("\n") == 1 and "refusing to grade with" in out.stderr
        assert "readable by other users" in out.stderr and "chmod -R go-rwx" in out.stderr
    finally:
        shutil.rmtree(folder, ignore_errors=True)


@pytest.mark.skipif(not degraded.installation_closed_to_others(),
                    reason="this machine's Python is open to other users")
def test_a_sandbox_this_machine_cannot_give_is_one_line_not_a_traceback():
    out = check(str(REFERENCE), *QUICK, docker_caps=True)
    assert out.returncode == 3
    assert "Traceback" not in out.stderr
    assert "cannot run controllers as 'nobody'" in out.stderr
    assert "CAP_DAC_READ_SEARCH" in out.stderr
