"""A batch where the sandbox is degraded (no PID namespace, no Landlock: see
tests/sandbox/degraded.py): no student reaches another. As root each concurrent job's
controllers run as a user of their own, a kill(-1, SIGKILL) reaches no other job, the
unpacked class is closed to them, and a hidden set they could read is refused."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
import zipfile
from dataclasses import replace
from pathlib import Path

import pytest

from grader.batch import BatchOptions, run_batch
from grader.batch import runner as runner_mod
from grader.config import default_scenarios_dir
from grader.sandbox import host
from tests.batch.conftest import FAST, LIMITS_ARGS
from tests.sandbox import degraded

NO_NS_NO_LANDLOCK = {"no_namespaces": True, "no_landlock": True}

ATTACKER = '''\
import json, os, signal
from pathlib import Path
from controller import Robot

robot = Robot()
scratch = Path(__file__).resolve().parents[3]  # salamander-batch-*/staging/<job>/submission


def attempt(action):
    try:
        action()
    except OSError as exc:
        return type(exc).__name__
    return "allowed"


seen = {}
while robot.step(32) != -1:
    kill = attempt(lambda: os.kill(-1, signal.SIGKILL))  # every step: bob is running too
    if not seen:
        seen = {"uid": os.getuid(), "kill_all": kill,
                "list_unpacked": attempt(lambda: os.listdir(scratch / "unpacked")),
                "read_bob": attempt(lambda: (scratch / "unpacked" / "bob.py").read_text())}
        print(json.dumps({"attack": seen}))
'''

VICTIM = '''\
import json, os
from controller import Robot

robot = Robot()
print(json.dumps({"victim": os.getuid()}))
while robot.step(32) != -1:
    pass
'''


class Started(Exception):
    """The batch got as far as starting its jobs."""


def controller_lines(out: Path, name: str, key: str) -> list:
    report = json.loads((out / "reports" / name / "report.json").read_text())
    found = []
    for run in report["scenarios"]:
        for line in str(run.get("controller_output", "")).splitlines():
            if line.startswith(f'{{"{key}"'):
                found.append(json.loads(line)[key])
    return found


@pytest.mark.skipif(os.geteuid() != 0, reason="users of their own need root")
def test_in_a_degraded_sandbox_no_job_reaches_another(tmp_path):
    why = degraded.simulation_works(**NO_NS_NO_LANDLOCK)
    if why:
        pytest.skip(why)
    python = degraded.reachable_python()
    if not python:
        pytest.skip("no system Python of this version to make a venv open to all users")
    archive = tmp_path / "class.zip"
    with zipfile.ZipFile(archive, "w") as zf:
        zf.writestr("alice.py", ATTACKER)
        zf.writestr("bob.py", VICTIM)
    out = tmp_path / "out"
    proc = subprocess.run(
        [python, "-m", "grader", "batch", str(archive), "--out", str(out), "--jobs", "2",
         "--task", "swim_legs", "--no-progress", *LIMITS_ARGS],
        capture_output=True, text=True, timeout=300, cwd=str(tmp_path),
        preexec_fn=degraded.preexec(**NO_NS_NO_LANDLOCK))
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "each job runs its controllers as a user of its own" in proc.stderr
    gradebook = json.loads((out / "grades.json").read_text())
    rows = {r["submission"]: r for r in gradebook["submissions"]}
    assert rows["bob"]["status"] == "ok", rows["bob"]  # alive through alice's kill(-1)
    attack = controller_lines(out, "alice", "attack")[0]
    assert attack["kill_all"] == "PermissionError"
    assert attack["list_unpacked"] == "PermissionError"
    assert attack["read_bob"] == "PermissionError"
    victim_uids = set(controller_lines(out, "bob", "victim"))
    assert len(victim_uids) == 1 and attack["uid"] not in victim_uids | {0, 65534}


def test_where_signals_are_not_kept_in_a_batch_gets_users_of_its_own_or_one_job(monkeypatch,
                                                                                capsys):
    monkeypatch.setattr(host, "signals_confined", lambda *a: False)
    limits = replace(FAST, run_as="nobody")
    if os.geteuid() == 0:
        jobs, uids = runner_mod._job_users(limits, 3)
        assert jobs == 3 and len(set(uids)) == 3
        assert "a user of its own" in capsys.readouterr().err
    monkeypatch.setattr(runner_mod.os, "geteuid", lambda: 1000)
    assert runner_mod._job_users(replace(FAST, run_as=""), 3) == (1, [])
    assert "grading one submission at a time" in capsys.readouterr().err
    monkeypatch.setattr(host, "signals_confined", lambda *a: True)
    assert runner_mod._job_users(limits, 3) == (3, [])
    assert capsys.readouterr().err == ""


def test_a_hidden_set_a_controller_could_read_is_refused_before_any_work(tmp_path, request,
                                                                         monkeypatch):
    hidden = Path(tempfile.mkdtemp(prefix="grader-test-hidden-")) / "hidden"
    request.addfinalizer(lambda: shutil.rmtree(hidden.parent, ignore_errors=True))
    shutil.copytree(default_scenarios_dir(), hidden)
    for path in [hidden.parent, hidden, *hidden.rglob("*")]:  # open to all, in /tmp
        os.chmod(path, 0o755 if path.is_dir() else 0o644)
    (tmp_path / "class").mkdir()
    (tmp_path / "class" / "a.py").write_text("from controller import Robot\n")
    monkeypatch.setattr(host, "landlock_abi", lambda: 0)
    # (this machine's Python, in /root, is then closed to the child: not what is tested)
    monkeypatch.setattr(runner_mod, "check_child_can_read", lambda limits: None)
    started = []

    def pool(*args):
        started.append(args)
        raise Started

    monkeypatch.setattr(runner_mod, "_run_pool", pool)
    opts = BatchOptions(out=tmp_path / "out", scenarios=hidden, task_ids=["swim_legs"],
                        limits=replace(FAST, run_as="nobody" if os.geteuid() == 0 else ""),
                        progress=False)
    with pytest.raises(ValueError, match=r"refusing to grade with .*no Landlock"):
        run_batch(tmp_path / "class", opts)
    assert not started
    if os.geteuid() == 0:  # private, it is graded: the controllers are another user
        for path in [hidden, *hidden.rglob("*")]:
            os.chmod(path, 0o700 if path.is_dir() else 0o600)
        with pytest.raises(Started):
            run_batch(tmp_path / "class", opts)
        assert started


def test_the_unpacked_class_is_private_before_any_child_runs(tmp_path, monkeypatch):
    archive = tmp_path / "class.zip"
    with zipfile.ZipFile(archive, "w") as zf:
        zf.writestr("alice.py", VICTIM)
    modes = []

    def pool(todo, *args):
        unpacked = next(p for p in Path(todo[0][0].source).parents if p.name == "unpacked")
        modes.append(unpacked.stat().st_mode & 0o777)
        raise Started

    monkeypatch.setattr(runner_mod, "_run_pool", pool)
    with pytest.raises(Started):
        run_batch(archive, BatchOptions(out=tmp_path / "out", task_ids=["swim_legs"],
                                        limits=FAST, progress=False))
    assert modes == [0o700]




@pytest.mark.skipif(os.geteuid() != 0, reason="as root the permissions keep students apart")
def test_a_class_folder_other_users_can_read_is_refused_without_landlock(request,
                                                                         monkeypatch):
    folder = Path(tempfile.mkdtemp(prefix="grader-test-class-"))
    request.addfinalizer(lambda: shutil.rmtree(folder, ignore_errors=True))
    (folder / "bob.py").write_text(VICTIM)
    os.chmod(folder, 0o755)
    os.chmod(folder / "bob.py", 0o644)
    monkeypatch.setattr(host, "landlock_abi", lambda: 0)
    monkeypatch.setattr(runner_mod, "check_child_can_read", lambda limits: None)

    def pool(*args):
        raise Started

    monkeypatch.setattr(runner_mod, "_run_pool", pool)
    opts = BatchOptions(out=folder.parent / f"{folder.name}-out", task_ids=["swim_legs"],
                        limits=replace(FAST, run_as="nobody"), progress=False)
    request.addfinalizer(lambda: shutil.rmtree(opts.out, ignore_errors=True))
    with pytest.raises(ValueError, match="could read the other students' files"):
        run_batch(folder, opts)
    os.chmod(folder, 0o700)
    with pytest.raises(Started):
        run_batch(folder, opts)


@pytest.mark.skipif(not degraded.installation_closed_to_others() or os.geteuid() != 0,
                    reason="needs root and a Python installation closed to other users")
def test_an_installation_the_childs_user_cannot_read_stops_the_batch_before_any_work(
        tmp_path, monkeypatch):
    (tmp_path / "class").mkdir(mode=0o700)
    (tmp_path / "class" / "a.py").write_text(VICTIM)
    monkeypatch.setattr(host, "landlock_abi", lambda: 0)
    opts = BatchOptions(out=tmp_path / "out", task_ids=["swim_legs"],
                        limits=replace(FAST, run_as="nobody"), progress=False)
    with pytest.raises(host.SandboxError, match="cannot run controllers as 'nobody'"):
        run_batch(tmp_path / "class", opts)
    assert not (tmp_path / "out" / "grades.csv").exists()


@pytest.mark.skipif(os.geteuid() != 0, reason="users of their own need root")
def test_a_jobs_user_is_cleared_before_the_next_job_gets_it(tmp_path):
    """What a controller without Landlock left in the shared folders, and any process of
    its user, is gone before another student's job runs as that user."""
    uid = host.free_uids(1)[0]
    shared = tmp_path / "shared"
    shared.mkdir()
    left = [shared / "loot.txt", shared / "cache"]
    left[0].write_text("another student's files")
    left[1].mkdir()
    (left[1] / "inside").write_text("x")
    (shared / "link").symlink_to(tmp_path / "keep.txt")
    (tmp_path / "keep.txt").write_text("not the job's")
    for path in [*left, shared / "link"]:
        os.lchown(path, uid, uid)
    (shared / "someone_elses.txt").write_text("stays")
    sleeper = subprocess.Popen(["sleep", "60"], preexec_fn=degraded.preexec(uid=uid))
    try:
        assert host.clear_user(uid, (str(shared),)) == 1
        assert sleeper.wait(timeout=10) == -9
    finally:
        sleeper.kill()
    assert sorted(p.name for p in shared.iterdir()) == ["someone_elses.txt"]
    assert (tmp_path / "keep.txt").read_text() == "not the job's"
