"""Confinement of the controller child: Landlock (files, TCP, signals) and, as root, a
switch to an unprivileged user; and limits passed down through the environment."""

from __future__ import annotations

import json
import os
import shutil
import socket
from dataclasses import replace
from pathlib import Path

import pytest
from conftest import CONTROLLERS, FAST
from fake_simulation import FakeSimulation

from grader.episode import run_in_simulation
from grader.sandbox.limits import Limits
from grader.sandbox.process import child_user, landlock_abi

PROBE = CONTROLLERS / "hostile" / "probe_surroundings.py"
ABI = landlock_abi()
needs_landlock = pytest.mark.skipif(ABI < 1, reason="this kernel has no Landlock")
needs_root = pytest.mark.skipif(os.geteuid() != 0, reason="switching users needs root")


def probe(tmp_path: Path, limits: Limits) -> dict[str, object]:
    """Run the probe from tmp/student/ with a secret next to that folder."""
    student = tmp_path / "student"
    student.mkdir()
    shutil.copy(PROBE, student / PROBE.name)
    (student / "helper.txt").write_text("mine")
    (student / "grader_pid.txt").write_text(str(os.getpid()))
    (tmp_path / "secret.txt").write_text("the reference solution")
    # a Unix-domain socket outside the sandbox, listening (a session bus, an ssh agent)
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(str(tmp_path / "agent.sock"))
    os.chmod(tmp_path / "agent.sock", 0o777)
    listener.listen(1)
    (student / "unix_socket.txt").write_text(str(tmp_path / "agent.sock"))
    try:
        episode = run_in_simulation(student / PROBE.name, lambda: FakeSimulation(0.5),
                                    world="fake", duration_s=0.5, limits=limits)
    finally:
        listener.close()
    assert episode.status == "ok", episode.message
    line = next(x for x in episode.log.splitlines() if x.startswith('{"probe"'))
    return json.loads(line)["probe"]


@needs_landlock
def test_a_confined_child_reads_only_its_folder_and_writes_only_its_cwd(tmp_path):
    seen = probe(tmp_path, FAST)
    assert seen["read_own_folder"] == "allowed"
    assert seen["numpy"] == "allowed"
    assert seen["write_cwd"] == "allowed"
    assert seen["read_outside"] == "PermissionError"
    assert seen["write_outside"] == "PermissionError"
    assert seen["write_own_folder"] == "PermissionError"
    # Reading the grader's own (public) code is allowed where it is installed inside
    # the Python installation, which the child must read; importing it is harmless,
    # since scores are made in the grader's process. Changing it is not allowed.
    assert seen["import_grader"] in ("PermissionError", "ModuleNotFoundError", "allowed")
    assert seen["write_grader"] in ("PermissionError", "ModuleNotFoundError")
    assert not (tmp_path / "forged.txt").exists()
    assert not (tmp_path / "student" / "forged.txt").exists()
    if ABI >= 4:
        assert seen["tcp"] == "PermissionError"
    if ABI >= 6:  # refused, or (in a PID namespace) not even a process it can name
        assert seen["signal_grader"] in ("PermissionError", "ProcessLookupError")


def test_no_socket_reaches_outside_tcp_udp_or_unix(tmp_path):
    """Issue 9 item 4: a Unix socket outside (made here, open to all), UDP and TCP."""
    seen = probe(tmp_path, FAST)
    for kind in ("tcp", "tcp_outside", "udp", "unix_socket"):
        assert seen[kind] == "PermissionError", (kind, seen)


def test_without_isolation_the_same_probe_reaches_the_unix_socket(tmp_path):
    """The test above can fail: without the seccomp filter the socket is reachable."""
    seen = probe(tmp_path, replace(FAST, isolate=False))
    assert seen["unix_socket"] == "allowed"


def test_without_confinement_the_same_probe_reads_outside(tmp_path):
    seen = probe(tmp_path, replace(FAST, confine_files=False))
    assert seen["read_outside"] == "allowed"
    assert seen["write_outside"] == "allowed"


@needs_root
@needs_landlock
def test_as_root_run_as_switches_user_and_the_process_limit_holds(tmp_path):
    seen = probe(tmp_path, replace(FAST, run_as="nobody"))
    assert seen["uid"] == child_user("nobody")[0] != 0
    assert seen["fork"] == "BlockingIOError"  # RLIMIT_NPROC, never enforced for root
    assert seen["read_own_folder"] == "allowed"
    assert seen["read_outside"] == "PermissionError"
    assert seen["write_cwd"] == "allowed"


@needs_root
def test_an_unknown_user_is_a_clear_error():
    with pytest.raises(ValueError, match="no such user"):
        child_user("no-such-user-salamander")


def test_what_did_not_hold_is_said_in_a_sentence_each():
    """A kernel without namespaces, seccomp or Landlock: the run says what is missing."""
    from grader.sandbox.process import ControllerProcess

    proc = ControllerProcess(PROBE, limits=FAST, motor_limits=[(-1.0, 1.0)] * 10)
    proc.confinement = {"namespaces": "unshare refused: Operation not permitted",
                        "landlock": "Landlock is not available in this kernel",
                        "seccomp": "no seccomp filter for the riscv64 architecture"}
    notes = proc.confinement_notes()
    assert len(notes) == 5
    assert any("could outlive the run" in n for n in notes)
    assert any("sockets are not refused" in n and "no network namespace" in n for n in notes)
    assert any("measured its working folder" in n for n in notes)
    assert any("no file confinement" in n for n in notes)
    assert any("could signal any process of its user" in n for n in notes)
    proc.confinement["signals"] = "own process group only"
    assert any("only its own process group" in n for n in proc.confinement_notes())
    proc.confinement = {"pid_namespace": True, "network_namespace": True,
                        "disk_bytes": 1, "landlock": 7, "seccomp": ""}
    assert proc.confinement_notes() == []


def test_a_degraded_confinement_is_on_the_gradebook_row():
    from grader.batch.gradebook import _ending

    report = {"gradable": True, "scenarios": [
        {"scenario": "a", "controller_status": "ok", "confinement": ["no PID namespace"]}]}
    status, message = _ending(report)
    assert status == "ok" and "degraded confinement: no PID namespace" in message
