"""The sandbox where the kernel or the container lacks a part (tests/sandbox/degraded.py):
no namespaces, no Landlock, Docker's capability set. What must hold in each: the child
starts without a capability it may not have, the bootstrap's own failure is the
grader's, no controller's signal reaches another process, the disk stays bounded, and
the run says what did not hold. Python and C controllers, in a fake world."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import degraded
import pytest
from conftest import CONTROLLERS

from grader.sandbox import host

#: short limits, as a dict for the grader's subprocess
FAST = {"wall_s": 8.0, "step_s": 2.0, "startup_s": 6.0, "cpu_s": 8, "memory_mb": 512,
        "file_size_mb": 1.0, "log_bytes": 4000, "exit_grace_s": 0.3, "disk_mb": 8.0}
NO_NS = {"no_namespaces": True}
NO_NS_NO_LANDLOCK = {"no_namespaces": True, "no_landlock": True}
DOCKER = {"docker_caps": True}
root_only = pytest.mark.skipif(os.geteuid() != 0, reason="switching users needs root")


def needs(**degrade: bool) -> pytest.MarkDecorator:
    why = degraded.simulation_works(**degrade)
    return pytest.mark.skipif(bool(why), reason=why or "-")


@pytest.fixture(scope="module")
def python() -> str:
    """An interpreter any user can read (a controller that is another user without a
    capability to read more must be able to start)."""
    found = degraded.reachable_python()
    if not found:
        pytest.skip("no system Python of this version to make a venv open to all users")
    yield found
    degraded.remove_reachable_python()


@pytest.fixture(scope="module")
def free_uid() -> int:
    """A user id no one uses: a test's controller (or grader) that kills everything of
    its user must not reach anyone else's processes if the defence failed."""
    return host.free_uids(1)[0]


def as_user(uid: int) -> dict[str, object]:
    return {**FAST, "run_as": str(uid)}


def probed(result: dict[str, object], key: str) -> dict[str, object]:
    line = next(x for x in str(result["log"]).splitlines() if x.startswith(f'{{"{key}"'))
    return json.loads(line)[key]


# -- Docker's capabilities, with Landlock (Gradescope's own container) --------------------

@root_only
@needs(**DOCKER)
@pytest.mark.parametrize("name", ["endings/still.py", "c/still.c"])
def test_docker_capabilities_with_landlock_grade_without_read_search(python, free_uid, name,
                                                                     tmp_path):
    """Docker grants no CAP_DAC_READ_SEARCH: the child goes on without it (the
    installation is open to all) instead of exiting 70, still confined by Landlock."""
    env = {**os.environ, "SALAMANDER_GRADER_C_CACHE": str(tmp_path / "cache")}
    result = degraded.run_grader(CONTROLLERS / name, as_user(free_uid), python=python,
                                 env=env, **DOCKER)
    assert result.get("status") == "ok", result
    assert result["rows"] == 15
    notes = " ".join(result["confinement"])
    assert "no PID namespace" in notes  # no CAP_SYS_ADMIN: no namespaces either
    assert "no file confinement" not in notes


@root_only
@needs(**DOCKER)
def test_docker_capabilities_keep_landlock_reading_rules(python, free_uid, tmp_path):
    """Without the capability the permissions let it read the repository (open to all),
    and Landlock still refuses it."""
    readme = degraded.REPO / "README.md"
    student = tmp_path / "reader.py"
    student.write_text(
        "import json, os\nfrom controller import Robot\nrobot = Robot()\n"
        "def attempt(f):\n    try:\n        f()\n    except OSError as exc:\n"
        "        return type(exc).__name__\n    return 'allowed'\n"
        f"seen = {{'uid': os.getuid(), 'read': attempt(lambda: open({str(readme)!r}).read()),"
        " 'write': attempt(lambda: open('/tmp/grader-test-forged', 'w'))}\n"
        "print(json.dumps({'probe': seen}))\nwhile robot.step(32) != -1:\n    pass\n")
    assert readme.stat().st_mode & 0o004
    result = degraded.run_grader(student, as_user(free_uid), python=python, **DOCKER)
    assert result.get("status") == "ok", result
    seen = probed(result, "probe")
    assert seen == {"uid": free_uid, "read": "PermissionError", "write": "PermissionError"}


@root_only
@needs(**DOCKER)
@pytest.mark.skipif(not degraded.installation_closed_to_others(),
                    reason="this machine's Python is open to other users")
def test_an_installation_the_child_cannot_reach_is_one_clear_grader_error(free_uid):
    """This machine's Python lives in /root: without the capability the child could not
    even start. Said before any child runs, as the grader's problem."""
    result = degraded.run_grader(CONTROLLERS / "endings" / "still.py", as_user(free_uid),
                                 **DOCKER)
    error = result.get("sandbox_error", "")
    assert "cannot run controllers as" in error, result
    assert "CAP_DAC_READ_SEARCH" in error and "other users cannot enter" in error


@root_only
@needs(**DOCKER)
@pytest.mark.parametrize("name", ["endings/still.py", "c/still.c"])
def test_the_bootstraps_own_failure_is_a_grader_error_never_exited_early(python, free_uid,
                                                                         name, tmp_path):
    """No CAP_SETUID: the user switch fails in the bootstrap, before any student code.
    That is the grader's failure (SandboxError), not the student's `exited_early`."""
    env = {**os.environ, "SALAMANDER_GRADER_C_CACHE": str(tmp_path / "cache")}
    result = degraded.run_grader(CONTROLLERS / name, as_user(free_uid), python=python,
                                 env=env, docker_caps=True,
                                 drop=frozenset({degraded.CAP_SETUID}))
    assert "status" not in result, result
    assert "could not start the controller's sandbox" in result["sandbox_error"]
    assert "cannot confine the controller" in result["sandbox_error"]
    assert "not the student's doing" in result["sandbox_error"]


# -- no namespaces, no Landlock: signals and the disk ----------------------------------

def _victim(uid: int) -> subprocess.Popen[bytes]:
    """A process of ``uid`` that a controller's kill(-1) would reach: another job's."""
    return subprocess.Popen(["sleep", "60"], preexec_fn=degraded.preexec(uid=uid),
                            start_new_session=True)


@pytest.mark.parametrize("name", ["hostile/kill_everyone.py", "c/hostile_kill_all.c"])
@pytest.mark.parametrize("degrade", [NO_NS, NO_NS_NO_LANDLOCK], ids=["no-ns", "no-ns-landlock"])
def test_kill_minus_one_reaches_no_other_process(python, free_uid, name, degrade):
    """Without a PID namespace (and without Landlock's ABI 6 scope), the controller may
    signal only its own process group: another job's process of the same user and the
    grader itself (here: the same user, not root) survive kill(-1, SIGKILL)."""
    why = degraded.simulation_works(**degrade)
    if why:
        pytest.skip(why)
    if os.geteuid() != 0:
        pytest.skip("a user of its own for the grader and its victim needs root")
    victim = _victim(free_uid)
    cache = Path(tempfile.mkdtemp(prefix="grader-test-cache-"))  # the grader's user's
    os.chown(cache, free_uid, free_uid)
    env = {"PATH": os.environ["PATH"], "HOME": "/", "SALAMANDER_GRADER_C_CACHE": str(cache)}
    try:
        result = degraded.run_grader(CONTROLLERS / name, FAST, python=python, env=env,
                                     uid=free_uid, **degrade)  # the grader is that user
        time.sleep(0.1)
        assert victim.poll() is None, "another process of the controller's user was killed"
    finally:
        victim.kill()
        victim.wait()
        shutil.rmtree(cache, ignore_errors=True)
    assert result.get("status") == "ok", result  # the grader lived to tell
    seen = probed(result, "kill")
    refused = ("PermissionError", 1)  # Python's exception, C's errno (EPERM)
    assert seen["kill_parent"] in refused, seen
    if degrade.get("no_landlock"):  # the seccomp filter refuses it
        assert seen["kill_all"] in refused, seen
        assert any("only its own process group" in n for n in result["confinement"])
    else:  # Landlock's scope (ABI 6+): the kill reaches nothing outside its domain
        assert not any("signals" in n for n in result["confinement"])


@needs(**NO_NS)
def test_without_a_tmpfs_the_working_folder_is_still_bounded(python):
    """No mount namespace, so no tmpfs of its own: the grader measures the folder and
    stops the controller that fills it (960 MB in 1 MB files, 8 MB allowed)."""
    result = degraded.run_grader(CONTROLLERS / "hostile" / "disk_fill.py", FAST,
                                 duration_s=2.0, **NO_NS)
    assert result.get("status") == "disk_limit", result
    assert "filled the 8 MB of disk" in result["message"]
    assert any("measured its working folder" in n for n in result["confinement"])


@needs(**NO_NS_NO_LANDLOCK)
def test_a_degraded_run_says_what_did_not_hold(tmp_path):
    result = degraded.run_grader(CONTROLLERS / "endings" / "still.py", FAST,
                                 **NO_NS_NO_LANDLOCK)
    assert result.get("status") == "ok", result
    notes = " ".join(result["confinement"])
    assert "no PID namespace" in notes and "no file confinement" in notes
    assert "only its own process group" in notes


def test_the_signal_rules_let_a_controller_signal_itself():
    """raise(), abort() and os.kill(os.getpid(), ...) still work under the filter."""
    code = ("import os, signal, sys; sys.path.insert(0, sys.argv[1]); "
            "import _grader_seccomp as s; assert s.install(os.getpid()) == ''; "
            "signal.signal(signal.SIGUSR1, lambda *a: print('got it')); "
            "os.kill(os.getpid(), signal.SIGUSR1); signal.raise_signal(signal.SIGUSR1); "
            "os.killpg(0, signal.SIGUSR1)\n"
            "try:\n    os.kill(os.getppid(), 0)\nexcept PermissionError:\n    print('refused')")
    webots = Path(host.__file__).parent / "webots"
    out = subprocess.run([sys.executable, "-c", code, str(webots)], capture_output=True,
                         text=True, timeout=30, start_new_session=True)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split() == ["got", "it"] * 3 + ["refused"]
    assert signal.SIGUSR1  # (the parent was not signalled: this test is still running)


@pytest.mark.parametrize("supervisor, landlock, left_open", [
    (0, 4, True),  # Ubuntu 24.04's kernel in Docker: ABI 4, no PID namespace
    (0, 5, True),
    (0, "Landlock is not available in this kernel", True),
    (0, 6, False),  # Landlock's signal scope
    (1234, 4, False),  # a PID namespace: nothing outside has a number
])
def test_an_old_landlock_abi_without_a_pid_namespace_gets_the_signal_filter(
        supervisor, landlock, left_open):
    from grader.sandbox.webots import _grader_confine

    assert _grader_confine.signals_left_open(supervisor, landlock) is left_open


def test_an_old_landlock_abi_without_namespaces_is_not_signal_confined(monkeypatch):
    monkeypatch.setattr(host, "namespaces_available", lambda: False)
    monkeypatch.setattr(host, "landlock_abi", lambda: 4)
    assert not host.signals_confined()
    monkeypatch.setattr(host, "landlock_abi", lambda: 6)
    assert host.signals_confined()
    assert not host.signals_confined(confine_files=False)
