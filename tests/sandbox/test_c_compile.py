"""The C compile step as a hostile student attacks it (tests/controllers/hostile/compile):
each attack fails, and the student reads a clear reason, never a grader error.

Compile-only where possible (``prepare``: what ``check``, ``batch`` and Gradescope all do
before any run). Degraded kernels are simulated: ``c_compile.LANDLOCK = False`` makes the
compile's bootstrap do what it does where Landlock is missing.
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
from conftest import CONTROLLERS, FAST
from fake_simulation import FakeSimulation

from grader.episode import run_in_simulation
from grader.sandbox import scratch
from grader.sandbox.process import landlock_abi
from grader.sandbox.runtimes import PrepareError, c_build, c_compile, prepare

HOSTILE = CONTROLLERS / "hostile" / "compile"
ROOT = Path(__file__).resolve().parents[2]
REFERENCE = ROOT / "reference" / "salamander_reference.c"
#: a line of the reference that no compiler message of the student's may quote
REFERENCE_MARK = "salamander_reference"
CONFINED = landlock_abi() > 0
pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")


@pytest.fixture(autouse=True)
def private_cache(tmp_path_factory, monkeypatch):
    """A build cache of this module's own (a degraded mode has another: see below)."""
    monkeypatch.setenv("SALAMANDER_GRADER_C_CACHE",
                       str(tmp_path_factory.getbasetemp() / "c-cache-landlock"))


@pytest.fixture
def no_landlock(tmp_path_factory, monkeypatch):
    monkeypatch.setattr(c_compile, "LANDLOCK", False)
    monkeypatch.setenv("SALAMANDER_GRADER_C_CACHE",
                       str(tmp_path_factory.getbasetemp() / "c-cache-none"))


@pytest.fixture
def open_tmp():
    """A folder every user may enter, as /tmp is (pytest's own are private to root)."""
    folder = Path(tempfile.mkdtemp(prefix="compile-test-", dir="/tmp"))
    os.chmod(folder, 0o711)
    yield folder
    shutil.rmtree(folder, ignore_errors=True)


def staged(tmp_path: Path, name: str, secret: Path | None = None) -> Path:
    """The hostile file ``name`` alone in a folder, as ``salamander.c``."""
    folder = tmp_path / "submission"
    folder.mkdir()
    text = (HOSTILE / name).read_text()
    if secret is not None:
        text = text.replace("@SECRET@", str(secret))
    (folder / "salamander.c").write_text(text)
    return folder / "salamander.c"


def refused(path: Path) -> PrepareError:
    with pytest.raises(PrepareError) as caught:
        prepare(path)
    return caught.value


def hidden_file(tmp_path: Path) -> Path:
    """A hidden scenario file of the grader's: not C, readable by the grader alone."""
    secret = tmp_path / "hidden" / "assignment.yaml"
    secret.parent.mkdir()
    secret.write_text("hidden_scenario_token: 4242\nobstacle_x: 1.25\n")
    os.chmod(secret, 0o600)
    return secret


def bounded(**changes: object) -> c_compile.Bounds:
    return dataclasses.replace(c_build.BOUNDS, **changes)


# -- 1. no file name becomes a compiler option; the compile runs confined ---------------

def test_a_response_file_name_is_refused_and_runs_nothing(tmp_path):
    folder = tmp_path / "response_file"
    subprocess.run(["cp", "-r", str(HOSTILE / "response_file"), str(folder)], check=True)
    (folder / "evil.sh").write_text(f"echo ESCAPED > {tmp_path}/escaped\n")
    episode = run_in_simulation(folder / "salamander.c", lambda: FakeSimulation(0.5),
                                world="fake", duration_s=0.5, limits=FAST)
    assert episode.status == "error"
    assert episode.message.startswith("'@opts.c': a C file's name may not start with '@'")
    assert "response file" in episode.message
    assert not (tmp_path / "escaped").exists()


@pytest.mark.parametrize(("name", "said"), [
    ("-wrapper=sh.c", "may not start with '-'"),
    ("@x.h", "may not start with '@'"),
    ("two\nlines.c", "control character"),
    ("tab\there.h", "control character"),
])
def test_a_name_the_compiler_would_misread_is_refused_with_its_reason(tmp_path, name, said):
    folder = tmp_path / "submission"
    folder.mkdir()
    (folder / "salamander.c").write_text((HOSTILE / "response_file" / "salamander.c")
                                         .read_text())
    (folder / name).write_text("int helper(void) { return 1; }\n")
    error = refused(folder / "salamander.c")
    assert said in error.message and repr(name) in error.message


def test_a_name_with_spaces_and_options_in_it_is_only_a_file(tmp_path):
    folder = tmp_path / "submission"
    folder.mkdir()
    (folder / "salamander.c").write_text(
        "#include <webots/robot.h>\nint helper(void);\nint main(void) {\n  wb_robot_init();\n"
        "  while (wb_robot_step(32) != -1) helper();\n  return 0;\n}\n")
    (folder / "x.c -o evil.c").write_text("int helper(void) { return 1; }\n")
    prepared = prepare(folder / "salamander.c")
    assert prepared.program is not None and prepared.program.is_file()
    assert not (folder / "evil.c").exists()


def test_a_link_out_of_the_folder_is_refused_before_anything_reads_it(tmp_path):
    path = staged(tmp_path, "define_webots.c")
    (path.parent / "secret.h").symlink_to(REFERENCE)
    error = refused(path)
    assert error.message == ("secret.h is a symbolic link to a file outside its folder; "
                             "submit the file itself")


def test_a_fifo_among_the_headers_is_refused_without_blocking(tmp_path):
    path = staged(tmp_path, "define_webots.c")
    os.mkfifo(path.parent / "pipe.h")
    error = refused(path)
    assert error.message == "pipe.h is not a regular file; submit the file itself"


def _parent(pid: int) -> int:
    """``pid``'s parent, or 0 once it is gone."""
    try:
        return int(Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[1])
    except (OSError, IndexError, ValueError):
        return 0


def test_the_compiler_runs_in_its_own_session_confined_and_limited(open_tmp):
    build = open_tmp / "b"
    build.mkdir()
    (build / "own.txt").write_text("own file\n")
    marker = f"{open_tmp}/marker"
    script = (f"sleep 3 # {marker}\ncat own.txt; "
              f"cat {REFERENCE} >/dev/null 2>&1 && echo READ-REFERENCE; true")
    user = c_build.compile_user()
    if user is not None:
        os.chown(build, *user)
    bounds = c_compile.Bounds(memory_bytes=300 << 20, cpu_s=7, file_size_bytes=5 << 20)
    with concurrent.futures.ThreadPoolExecutor(1) as pool:
        running = pool.submit(
            c_compile.run_compiler, ["/bin/sh", "-c", script], build, cwd=build,
            read_paths=c_compile.toolchain_read_paths("/bin/sh"), run_as=user,
            bounds=bounds, env={"PATH": "/usr/bin:/bin"})
        deadline = time.monotonic() + 10
        while not (shells := [p for p in processes_mentioning(marker)  # not the bootstrap
                              if Path(f"/proc/{p}/cmdline").read_bytes().startswith(b"/bin/sh")]):
            assert time.monotonic() < deadline, "the compile never started"
            time.sleep(0.02)
        # (the shell forks to run sleep: for a moment its child is a /bin/sh too)
        (pid,) = [p for p in shells if _parent(p) not in shells]
        stat = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
        limits = Path(f"/proc/{pid}/limits").read_text()
        uid = int(Path(f"/proc/{pid}/status").read_text().split("Uid:")[1].split()[0])
        stdin = os.readlink(f"/proc/{pid}/fd/0")
        ran = running.result()
    assert ran.returncode == 0, ran.output
    assert stdin == "/dev/null"  # never the TA's terminal
    pgrp, session, tty = int(stat[2]), int(stat[3]), int(stat[4])
    assert session != os.getsid(0) and pgrp == session  # a session and group of its own
    assert tty == 0  # no controlling terminal
    assert uid == (user[0] if user else os.getuid())
    assert "own file" in ran.output
    if CONFINED:
        assert "READ-REFERENCE" not in ran.output
    for name, value in (("address space", str(300 << 20)), ("file size", str(5 << 20)),
                        ("cpu time", "7")):
        assert re.search(rf"Max {name} +{value} ", limits), limits
    assert not re.search(r"Max processes +unlimited", limits)


# -- 2. the compile reads nothing the run may not ---------------------------------------

@pytest.mark.parametrize("landlock", [True, False], ids=["landlock", "no-landlock"])
@pytest.mark.parametrize("what", ["reference", "hidden"])
def test_an_include_of_the_graders_files_is_refused_and_quotes_nothing(
        tmp_path, request, landlock, what):
    if landlock and not CONFINED:
        pytest.skip("needs Landlock")
    if not landlock:
        request.getfixturevalue("no_landlock")
    secret = REFERENCE if what == "reference" else hidden_file(tmp_path)
    error = refused(staged(tmp_path, "include_secret.c", secret))
    said = error.message + error.details
    assert error.message.startswith("salamander.c does not compile: ")
    assert "Permission denied" in said or "which is not part of your submission" in said
    for leak in (REFERENCE_MARK, "wb_motor_set_position", "hidden_scenario_token", "4242"):
        assert leak not in said.replace(str(secret), "")


@pytest.mark.parametrize("landlock", [True, False], ids=["landlock", "no-landlock"])
@pytest.mark.parametrize("name", ["incbin_secret.c", "include_asm_secret.c"])
@pytest.mark.parametrize("readable", [True, False], ids=["world-readable", "private"])
def test_an_assembly_of_a_hidden_file_is_refused(tmp_path, open_tmp, request, landlock, name,
                                                  readable):
    if landlock and not CONFINED:
        pytest.skip("needs Landlock")
    if not landlock:
        request.getfixturevalue("no_landlock")
    secret = hidden_file(open_tmp if readable else tmp_path)
    if readable:  # as a Gradescope zip's source/scenarios is: nobody may read it
        os.chmod(secret, 0o644)
        os.chmod(secret.parent, 0o755)
    error = refused(staged(tmp_path, name, secret))
    said = error.message + error.details
    assert error.message.startswith("salamander.c does not compile: ")
    assert "hidden_scenario_token" not in said and "4242" not in said
    assert str(secret) in error.message  # the student is told which file


def test_a_runtime_error_line_is_cut_to_300_characters():
    episode = run_in_simulation(CONTROLLERS / "c" / "long_runtime_error.c",
                                lambda: FakeSimulation(0.5), world="fake", duration_s=0.5,
                                limits=FAST)
    assert episode.status == "error"
    assert episode.message.startswith("runtime error: SSSS")
    assert "S" * 300 in episode.message and "S" * 301 not in episode.message
    assert "S" * 301 not in episode.traceback


# -- 3. no compiler process outlives the compile, or the grader -------------------------

def processes_mentioning(text: str) -> list[int]:
    found = []
    for entry in os.listdir("/proc"):
        if entry.isdigit() and int(entry) != os.getpid():
            try:
                with open(f"/proc/{entry}/cmdline", "rb") as fh:
                    if text.encode() in fh.read():
                        found.append(int(entry))
            except OSError:
                pass
    return found


def test_an_include_of_dev_stdin_ends_at_once(tmp_path):
    started = time.monotonic()
    error = refused(staged(tmp_path, "stdin_include.c"))
    assert time.monotonic() - started < 10
    assert "/dev/stdin" in error.message


def test_a_compile_stopped_by_the_clock_leaves_no_process_and_no_cache(
        open_tmp, monkeypatch):
    tmp_path = open_tmp
    monkeypatch.setattr(c_build, "BOUNDS", bounded(wall_s=1.5))
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))
    builds = Path(os.environ["SALAMANDER_GRADER_C_CACHE"]) / "builds"
    c_build.build({"salamander.c": b"int main(void) { return 0; }\n"})  # the cache exists
    cached = sorted(builds.iterdir())
    error = refused(staged(tmp_path, "assembler_loop.c"))
    assert "did not finish within 1.5 s" in error.message
    assert "busy machine: try again" in error.message
    assert processes_mentioning(str(tmp_path)) == []
    assert sorted(builds.iterdir()) == cached
    assert not list(tmp_path.glob("salamander-cbuild-*"))


def test_a_killed_grader_leaves_no_compiler_running_and_its_folder_is_removed(open_tmp):
    tmp_path = open_tmp
    source = staged(tmp_path, "assembler_loop.c")
    c_build._library(*c_build.compiler())  # built already: what runs below is the compile
    env = {**os.environ, "TMPDIR": str(tmp_path)}
    grader = subprocess.Popen(
        [sys.executable, "-c", "import sys; from grader.sandbox.runtimes import prepare; "
         "prepare(sys.argv[1])", str(source)], env=env, stdin=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 20
        while not processes_mentioning(f"{tmp_path}/salamander-cbuild-"):
            assert time.monotonic() < deadline, "the compile never started"
            time.sleep(0.05)
        time.sleep(0.3)
    finally:
        grader.send_signal(signal.SIGKILL)
        grader.wait()
    deadline = time.monotonic() + 5
    while processes_mentioning(str(tmp_path)):
        assert time.monotonic() < deadline, "a compiler process outlived the grader"
        time.sleep(0.05)
    assert list(tmp_path.glob("salamander-cbuild-*"))  # left behind by the kill ...
    scratch.remove_stale(tmp_path)
    assert not list(tmp_path.glob("salamander-cbuild-*"))  # ... and removed after


# -- 4. bounds: memory, output, program size; link errors named -------------------------

def test_a_macro_bomb_is_stopped_by_the_memory_limit(tmp_path, monkeypatch):
    monkeypatch.setattr(c_build, "BOUNDS", bounded(memory_bytes=100 << 20))
    error = refused(staged(tmp_path, "macro_bomb.c"))
    assert "ran out of memory (its limit is 100 MB)" in error.message
    assert "a macro that expands without end" in error.message


def test_an_include_of_dev_zero_is_refused_or_stopped_by_the_memory_limit(
        tmp_path, monkeypatch, no_landlock):
    monkeypatch.setattr(c_build, "BOUNDS", bounded(memory_bytes=100 << 20))
    error = refused(staged(tmp_path, "zero_include.c"))
    assert error.message.startswith("salamander.c does not compile: ")
    assert "/dev/zero" in error.message or "ran out of memory" in error.message


def test_an_error_flood_keeps_a_bounded_output_and_the_first_error(tmp_path):
    error = refused(staged(tmp_path, "error_flood.c"))
    assert error.message == "salamander.c does not compile: salamander.c:3:1: error: stray " \
                            "'@' in program"
    assert len(error.details) <= c_build.OUTPUT_CHARS + 200
    assert error.details.count(": error: ") <= c_build.MAX_ERRORS
    assert "-fmax-errors" in error.details


def test_output_past_the_bound_is_read_and_dropped(open_tmp):
    build = open_tmp
    bounds = c_compile.Bounds(output_bytes=1000)
    ran = c_compile.run_compiler(["/bin/sh", "-c", "yes 0123456789 | head -c 3000000"],
                                 build, cwd=build, read_paths=list(c_compile.TOOLCHAIN_READ_PATHS),
                                 run_as=c_build.compile_user(), bounds=bounds,
                                 env={"PATH": "/usr/bin:/bin"})
    assert ran.returncode == 0 and len(ran.output) == 1000
    assert ran.dropped == 3_000_000 - 1000


def test_a_huge_program_is_stopped_by_the_file_size_limit(tmp_path):
    error = refused(staged(tmp_path, "huge_program.c"))
    assert "it would write a file larger than 64 MB" in error.message


def test_a_program_past_the_size_check_is_refused_not_cached(tmp_path, monkeypatch):
    monkeypatch.setattr(c_build, "MAX_PROGRAM_BYTES", 8 << 20)
    path = tmp_path / "big.c"
    path.write_text('__asm__(".pushsection .data\\n.skip 0xc00000\\n.popsection\\n");\n'
                    "int main(void) { return 0; }\n")
    built = c_build.build({"salamander.c": path.read_bytes()})
    assert not built.ok and built.program is None
    assert built.error.startswith("the compiled program is 12 MB, more than the 8 MB")


def test_a_definition_of_a_webots_function_names_it(tmp_path):
    error = refused(staged(tmp_path, "define_webots.c"))
    assert error.message.startswith(
        "salamander.c does not compile: multiple definition of `wb_robot_step`")
    assert "call it, do not define it in your files" in error.message


def test_a_function_defined_in_two_files_names_it(tmp_path):
    path = staged(tmp_path, "define_webots.c")
    path.write_text(path.read_text().replace("int wb_robot_step(int duration) "
                                             "{ return duration; }", "int helper(void) "
                                             "{ return 1; }"))
    (path.parent / "helpers.c").write_text("int helper(void) { return 2; }\n")
    error = refused(path)
    assert "multiple definition of `helper`" in error.message
    assert "helper is defined in two of your files" in error.message


def test_a_build_leaves_no_folder_behind(open_tmp, monkeypatch):
    tmp_path = open_tmp
    monkeypatch.setattr("tempfile.tempdir", str(tmp_path))
    refused(staged(tmp_path, "define_webots.c"))
    assert not list(tmp_path.glob("salamander-cbuild-*"))


def test_a_compile_out_of_processes_blames_the_machine_and_is_not_cached(tmp_path,
                                                                         monkeypatch):
    # (gcc retries a refused fork for 15 s: the compiler's words are played here)
    said = ("gcc: fatal error: cannot execute '/usr/lib/gcc/x86_64-linux-gnu/12/cc1': vfork: "
            "Resource temporarily unavailable\ncompilation terminated.\n")
    monkeypatch.setattr(c_compile, "run_compiler",
                        lambda *a, **k: c_compile.CompilerRun(1, said))
    builds = Path(os.environ["SALAMANDER_GRADER_C_CACHE"]) / "builds"
    before = sorted(builds.iterdir()) if builds.is_dir() else []
    path = staged(tmp_path, "define_webots.c")
    path.write_text(path.read_text() + "/* a source of its own: not in the cache */\n")
    error = refused(path)
    assert "the machine is out of processes (busy), not a fault of these files" in error.message
    assert (sorted(builds.iterdir()) if builds.is_dir() else []) == before
