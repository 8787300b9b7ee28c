"""Errors said as a user needs them, the same in check, batch and on Gradescope: a folder
is not a missing file, Salamander.C is C, C++ gets one sentence everywhere, a compile
error keeps the compiler's columns and whole message, a Python error is said once and
keeps "Did you mean", an output that cannot be written fails before grading, and the
exit codes and help texts of every command."""

from __future__ import annotations

import csv
import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from grader import __version__, cli
from grader.commands import exit_codes
from grader.distribution.autograder_run import main as run_autograder
from grader.reports.gradescope import gradescope_results
from grader.reports.model import GradeReport

ROOT = Path(__file__).resolve().parents[2]
C_TEMPLATE = ROOT / "student_template" / "salamander.c"
TEMPLATE = ROOT / "student_template" / "salamander.py"
QUICK = ["--task", "swim_legs"]
#: a C file whose error gcc marks with a caret under column 3 of line 5
BAD_C = ("#include <webots/robot.h>\nint main() {\n  wb_robot_init();\n  int x = 3\n"
         "  while (wb_robot_step(32) != -1) {}\n  return 0;\n}\n")
CPP_SENTENCE = "C++ controllers are not supported yet"


def grader_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "grader", *args], capture_output=True,
                          text=True, timeout=300, cwd=cwd)


def in_process(capsys, *args: str) -> tuple[int, str, str]:
    """(exit status, stdout, stderr) of ``salamander-grader ARGS``, run in this process
    (a usage error is said before anything runs: no subprocess needed)."""
    code = cli.main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_a_folder_is_not_a_missing_file(tmp_path: Path, capsys) -> None:
    for command in ("check", "run"):
        extra = ["--scenario", "bench_swim"] if command == "run" else []
        code, _, err = in_process(capsys, command, str(tmp_path), *extra)
        assert code == exit_codes.USAGE
        assert "is a folder, not a controller file" in err
        assert "not found" not in err and len(err.splitlines()) == 1


def test_an_upper_case_c_suffix_is_c(tmp_path: Path) -> None:
    shutil.copy(C_TEMPLATE, tmp_path / "Salamander.C")
    out = grader_cli("check", str(tmp_path / "Salamander.C"), *QUICK, "--quiet",
                     "--json", str(tmp_path / "r.json"))
    data = json.loads((tmp_path / "r.json").read_text())
    assert out.returncode == 0, out.stdout + out.stderr
    assert data["gradable"] is True and data["language"] == "c"


def test_cpp_gets_the_same_sentence_in_check_batch_and_gradescope(tmp_path: Path) -> None:
    cpp = tmp_path / "salamander.cpp"
    cpp.write_text("#include <webots/Robot.hpp>\nint main() { return 0; }\n")
    check = grader_cli("check", str(cpp), *QUICK, "--quiet", "--json", str(tmp_path / "r.json"))
    reason = json.loads((tmp_path / "r.json").read_text())["reason"]
    assert check.returncode == exit_codes.NOT_GRADED and CPP_SENTENCE in reason
    klass = tmp_path / "class"
    (klass / "bob").mkdir(parents=True)
    shutil.copy(cpp, klass / "alice.cpp")
    shutil.copy(cpp, klass / "bob" / "salamander.cpp")
    assert cli.main(["batch", str(klass), "--out", str(tmp_path / "out"), *QUICK,
                     "--no-progress"]) == 0
    with open(tmp_path / "out" / "grades.csv", encoding="utf-8") as fh:
        rows = {r["submission"]: r for r in csv.DictReader(fh)}
    assert rows["bob"]["message"] == reason
    assert rows["alice"]["message"] == reason.replace("salamander.cpp", "alice.cpp")
    root = tmp_path / "autograder"
    (root / "submission").mkdir(parents=True)
    shutil.copy(cpp, root / "submission" / "salamander.cpp")
    run_autograder(["--root", str(root), "--run-as", ""])
    results = json.loads((root / "results" / "results.json").read_text())
    assert reason in results["output"].replace("\\", "")  # Markdown escapes aside


@pytest.fixture(scope="module")
def not_compiled(tmp_path_factory) -> dict:
    """check and batch of a C file that does not compile."""
    tmp = tmp_path_factory.mktemp("bad_c")
    (tmp / "class").mkdir()
    (tmp / "class" / "bad.c").write_text(BAD_C)
    check = grader_cli("check", str(tmp / "class" / "bad.c"), *QUICK, "--quiet",
                       "--json", str(tmp / "r.json"))
    batch = grader_cli("batch", str(tmp / "class"), "--out", str(tmp / "out"), *QUICK,
                       "--no-progress")
    assert batch.returncode == 0, batch.stderr
    with open(tmp / "out" / "grades.csv", encoding="utf-8") as fh:
        row = next(csv.DictReader(fh))
    return {"check": check, "report": json.loads((tmp / "r.json").read_text()), "row": row}


def test_a_compile_error_in_batch_is_not_compiled_as_in_check(not_compiled) -> None:
    row, report = not_compiled["row"], not_compiled["report"]
    assert report["tasks"][0]["diagnostics"][0]["code"] == "not_compiled"
    assert row["status"] == "not_compiled" and row["gradable"] == "false"
    assert row["message"] == report["reason"]
    assert "bench_" not in row["message"] and "bad.c:5:3" in row["message"]


def test_the_console_keeps_the_compilers_columns(not_compiled) -> None:
    output = not_compiled["report"]["build"]["output"]
    caret = next(line for line in output.splitlines() if line.strip().startswith("|")
                 and "^" in line)
    printed = not_compiled["check"].stdout.splitlines()
    assert "  " + caret.rstrip() in printed  # the caret under the column gcc put it at
    assert caret.index("^") - caret.index("|") == 4  # column 3 of "  while"


def test_gradescope_shows_the_whole_compiler_message(not_compiled) -> None:
    report = GradeReport.from_dict(not_compiled["report"])
    results = gradescope_results(report)
    output = not_compiled["report"]["build"]["output"]
    for line in output.splitlines():
        assert line.rstrip() in results["output"], line
    assert "unused variable" in results["output"]  # beyond the first error


def test_a_python_error_is_said_once_and_keeps_did_you_mean(tmp_path: Path) -> None:
    bad = tmp_path / "broken.py"
    bad.write_text("from controller import Robot\nrobot = Robot()\nx = [1, 2\n")
    out = grader_cli("check", str(bad), *QUICK, "--quiet")
    assert out.stdout.count("was never closed") == 1, out.stdout
    assert out.stdout.index("was never closed") < out.stdout.index("Task")
    typo = tmp_path / "typo.py"
    typo.write_text("import math\nfrom controller import Robot\nrobot = Robot()\n"
                    "while robot.step(32) != -1:\n    mathh.sin(1.0)\n"
                    "    robot.getDevicee('x')\n")
    grader_cli("check", str(typo), *QUICK, "--quiet", "--json", str(tmp_path / "t.json"))
    message = json.loads((tmp_path / "t.json").read_text())["tasks"][0]["diagnostics"][0]
    assert "Did you mean: 'math'?" in message["message"]


def test_an_output_that_cannot_be_written_fails_before_grading(tmp_path: Path,
                                                               capsys) -> None:
    blocker = tmp_path / "a_file"
    blocker.write_text("")
    for option in ("--report", "--json", "--junit"):
        code, out, err = in_process(capsys, "check", str(TEMPLATE), *QUICK, option,
                                    str(blocker / "x"))
        assert code == exit_codes.USAGE, (option, err)
        assert option in err and "Controller:" not in out
    code, _, err = in_process(capsys, "batch", str(ROOT / "student_template"), "--out",
                              str(blocker / "o"))
    assert code == exit_codes.USAGE and "--out" in err


def test_usage_errors_exit_2_in_every_command(tmp_path: Path, capsys) -> None:
    missing = str(tmp_path / "missing")
    for argv in (["check", missing + ".py"], ["run", missing + ".py", "--scenario", "x"],
                 ["batch", missing, "--out", str(tmp_path / "o")],
                 ["merge", str(tmp_path / "m"), missing]):
        code, _, err = in_process(capsys, *argv)
        assert code == exit_codes.USAGE, (argv, err)
        assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_version_and_help_texts_without_markup(capsys) -> None:
    with pytest.raises(SystemExit) as stop:
        cli.main(["--version"])
    assert stop.value.code == 0 and __version__ in capsys.readouterr().out
    parser = cli.build_parser()
    texts = [parser.format_help()]
    sub = next(a for a in parser._actions if a.dest == "command")
    texts += [p.format_help() for p in sub.choices.values()]
    for text in texts:
        assert "``" not in text and ":mod:" not in text and "`" not in text, text[:200]
    for name in ("check", "run", "batch", "merge"):
        text = sub.choices[name].format_help()
        for code in (0, 1, 2, 3, 130):
            assert f"\n  {code} " in text, (name, code)
