"""clang-tidy on a C submission: from its wheel, bounded, confined to the submission,
cached by content; and C grades on when it cannot run."""

from __future__ import annotations

import time

import pytest

from grader.sandbox import clang_tidy, tool_run
from grader.sandbox.host import landlock_abi
from tests.controllers import slip_variants

GAIN = b"#define GAIN 2 / 3\nint main(void) { double x = GAIN * 1.5; return (int)x; }\n"


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("SALAMANDER_GRADER_C_CACHE", str(tmp_path / "cache"))
    return tmp_path / "cache"


def test_the_wheel_brings_clang_tidy_and_its_checks_name_the_line(cache):
    assert clang_tidy.executable() is not None, "the clang-tidy wheel is a dependency"
    result = clang_tidy.tidy({"a.c": GAIN})
    assert result.ran, result.reason
    rules = {(n.rule, n.line) for n in result.notes}
    assert ("bugprone-integer-division", 2) in rules
    assert ("bugprone-macro-parentheses", 1) in rules
    division = next(n for n in result.notes if n.rule == "bugprone-integer-division")
    assert division.macros == ("GAIN",) and division.text.startswith("int main")


def test_the_result_is_cached_by_content(cache):
    first = clang_tidy.tidy({"a.c": GAIN})
    entries = list((cache / "tidy").iterdir())
    assert len(entries) == 1
    assert clang_tidy.tidy({"a.c": GAIN}) == first
    clang_tidy.tidy({"a.c": GAIN + b"\n"})
    assert len(list((cache / "tidy").iterdir())) == 2


@pytest.mark.parametrize("line", [
    '#include "/etc/passwd"', "#include <../../etc/shadow>", '#include "sub/../../x.h"',
    "#define F </etc/hostname>\n#include F", "# include \\\n  \"/etc/passwd\"",
    '#embed "/etc/passwd"', '#include_next "/x.h"',
])
def test_an_include_outside_the_submission_is_never_followed(line, cache):
    result = clang_tidy.tidy({"a.c": f"{line}\nint main(void) {{ return 0; }}\n".encode()})
    assert not result.ran and "not run" in result.reason
    assert not (cache / "tidy").exists()


def test_includes_inside_the_submission_and_the_system_headers_are_analysed(cache):
    sources = {"a.c": b'#include <math.h>\n#include "h.h"\nint main(void) { return K; }\n',
               "h.h": b"#define K 0\n"}
    assert clang_tidy.unsafe_include(sources) is None
    assert clang_tidy.tidy(sources).ran


def test_a_tool_that_hangs_is_stopped_with_its_whole_process_group(tmp_path):
    script = tmp_path / "hang.sh"
    script.write_text("#!/bin/sh\nsleep 60 &\necho child=$!\nsleep 60\n")
    script.chmod(0o755)
    t0 = time.monotonic()
    run = tool_run.run_on_copy(lambda _work: [str(script)], {"a.c": b""}, 1.0, script)
    assert time.monotonic() - t0 < 10
    assert "did not finish" in run.failure
    child = int(run.output.split("child=", 1)[1].split()[0])
    time.sleep(0.2)
    assert not _running(child)  # nothing it started outlives it


@pytest.mark.skipif(landlock_abi() < 1, reason="the kernel has no Landlock")
def test_a_tool_reads_its_copy_and_nothing_else_of_ours(tmp_path):
    """A tool reading a student's file is confined as the compile is: the copy it is
    given, yes; a file of the grader's beside it (a reference, a hidden set), no."""
    secret = tmp_path / "secret" / "assignment.yaml"
    secret.parent.mkdir()
    secret.write_text("hidden: yes\n")
    script = tmp_path / "tool" / "peek.sh"
    script.parent.mkdir()
    script.write_text(f"#!/bin/sh\ncat a.c\ncat {secret} || echo refused\n")
    script.chmod(0o755)
    run = tool_run.run_on_copy(lambda _work: [str(script)], {"a.c": b"int own;\n"}, 5.0,
                               script)
    assert "int own;" in run.output
    assert "hidden: yes" not in run.output and "refused" in run.output


def _running(pid: int) -> bool:
    """Alive and not a zombie (an orphan waits for a reaper that may be slow to come)."""
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except FileNotFoundError:
        return False


def test_output_is_capped_and_stdin_is_closed(tmp_path):
    script = tmp_path / "loud.sh"
    script.write_text("#!/bin/sh\nread line && echo read-something\n"
                      "yes 0123456789012345678901234567890123456789\n")
    script.chmod(0o755)
    run = tool_run.run_on_copy(lambda _work: [str(script)], {"a.c": b""}, 5.0, script)
    assert "read-something" not in run.output
    assert len(run.output.encode()) <= tool_run.OUTPUT_CAP_BYTES


def test_c_grades_on_when_clang_tidy_cannot_run_and_the_report_says_so(tmp_path,
                                                                      monkeypatch):
    import shutil

    from grader.config import default_scenarios_dir, load_config

    d = tmp_path / "set"
    d.mkdir()
    for f in default_scenarios_dir().glob("*.yaml"):
        if f.name == "assignment.yaml" or "world: bench" in f.read_text():
            shutil.copy(f, d)
    config = load_config(d)
    from grader.grading import grade

    _, c_path = slip_variants.write("envelope_integer_division", tmp_path / "v")
    monkeypatch.setenv("SALAMANDER_GRADER_CLANG_TIDY", "")
    clang_tidy.executable.cache_clear()
    try:
        report = grade(c_path, task_ids=["swim_body_wave"], config=config, jobs=1)
    finally:
        clang_tidy.executable.cache_clear()
    assert report.gradable
    task = report.tasks[0]
    assert task.score <= 0.5 * task.max_score
    assert any("clang-tidy is not installed" in n
               for n in report.build["source_checks_unavailable"])
    # the numbers still name the slip
    assert any(d.cause is not None and d.cause.kind == "slip" for d in task.diagnostics)
