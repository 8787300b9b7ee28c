"""The Gradescope autograder, for real: build the zip, unpack it into a temporary root,
run setup.sh's offline steps and run_autograder on the reference and on hostile files,
and check results.json against Gradescope's format."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import pytest

from grader.distribution.gradescope_zip import build_autograder_zip
from grader.distribution.wheel import pinned_requirements
from grader.reports.gradescope import validation_errors
from tests.bench_only import bench_only_set

REPO = Path(__file__).resolve().parents[2]
CONTROLLERS = REPO / "tests" / "controllers"
REFERENCE = REPO / "reference" / "salamander_reference.py"


#: a cut-down scenario set (bench only, fast), made as an instructor makes a hidden one
BENCH = ("assignment", "bench_mode_switch", "bench_swim", "bench_walk")


def _bench_only_scenarios(dest: Path) -> Path:
    """Its assignment gives the parts only a world run shows weight 0 (else the build
    refuses the set: test_a_cut_down_set_that_pays_for_what_it_cannot_show_is_refused)."""
    return bench_only_set(dest, BENCH[1:])


def test_a_cut_down_set_that_pays_for_what_it_cannot_show_is_refused(tmp_path, grader_wheel):
    """Refused when the zip is built, with what to write, not on Gradescope."""
    from grader.config import ConfigError

    scenarios = bench_only_set(tmp_path / "hidden", BENCH[1:], assignment=False)
    with pytest.raises(ConfigError, match="swims_forward"):
        build_autograder_zip(tmp_path / "autograder.zip", scenarios, wheel=grader_wheel)
    assert not (tmp_path / "autograder.zip").exists()


@pytest.fixture(scope="module")
def autograder(tmp_path_factory, grader_wheel) -> dict[str, Path]:
    """The zip unpacked as Gradescope does, and a venv made by its setup.sh (offline)."""
    tmp = tmp_path_factory.mktemp("gradescope")
    scenarios = _bench_only_scenarios(tmp / "hidden")
    zip_path = build_autograder_zip(tmp / "autograder.zip", scenarios, wheel=grader_wheel)
    root = tmp / "autograder"
    with zipfile.ZipFile(zip_path) as zf:
        zf.extractall(root / "source")
    for name in ("setup.sh", "run_autograder"):  # zipfile drops the mode bits
        (root / "source" / name).chmod(0o755)
    shutil.copy(root / "source" / "run_autograder", root / "run_autograder")
    # the offline steps need a venv that has the pinned dependencies already: one that
    # sees this environment's packages (Gradescope's setup.sh gets them from PyPI)
    venv = tmp / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True)
    site = Path(subprocess.run([str(venv / "bin" / "python"), "-c",
                                "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                               check=True, capture_output=True, text=True).stdout.strip())
    (site / "deps.pth").write_text(sysconfig.get_paths()["purelib"] + "\n")
    env = {**os.environ, "SALAMANDER_OFFLINE": "1", "SALAMANDER_VENV": str(venv)}
    done = subprocess.run(["bash", str(root / "source" / "setup.sh")], env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert "ready" in done.stdout
    return {"zip": zip_path, "root": root, "venv": venv, "site": site}


def run_autograder(autograder: dict[str, Path], submission: dict[str, str]) -> dict:
    root = autograder["root"]
    shutil.rmtree(root / "submission", ignore_errors=True)
    shutil.rmtree(root / "results", ignore_errors=True)
    (root / "submission").mkdir()
    for name, text in submission.items():
        (root / "submission" / name).write_text(text)
    env = {"PATH": os.environ["PATH"], "AUTOGRADER_ROOT": str(root),
           "SALAMANDER_VENV": str(autograder["venv"])}
    done = subprocess.run([str(root / "run_autograder")], env=env, capture_output=True,
                          text=True, timeout=120)
    assert done.returncode == 0
    results = json.loads((root / "results" / "results.json").read_text())
    assert validation_errors(results) == [], results
    return results


def test_the_zip_has_what_gradescope_needs_and_never_the_reference(autograder):
    with zipfile.ZipFile(autograder["zip"]) as zf:
        names = zf.namelist()
        modes = {i.filename: i.external_attr >> 16 for i in zf.infolist()}
        wheel = next(n for n in names if n.startswith("wheels/") and n.endswith(".whl"))
        requirements = zf.read("requirements.txt").decode()
        zf.extract(wheel, autograder["root"] / "wheel")
    assert {"setup.sh", "run_autograder", "requirements.txt"} <= set(names)
    assert modes["run_autograder"] & 0o111 and modes["setup.sh"] & 0o111
    assert sorted(n for n in names if n.startswith("scenarios/")) == [
        f"scenarios/{name}.yaml" for name in BENCH]
    assert "pybullet==3.2.7" in requirements.splitlines()
    assert requirements == pinned_requirements()  # its lines: test_requirements.py
    with zipfile.ZipFile(autograder["root"] / "wheel" / wheel) as wz:
        inner = wz.namelist()
    for listing in (names, inner):
        assert not [n for n in listing if "salamander_reference" in n
                    or n.startswith("reference/")]
    assert REFERENCE.read_bytes() not in [zipfile.ZipFile(autograder["zip"]).read(n)
                                          for n in names]


def test_run_autograder_grades_the_reference(autograder):
    results = run_autograder(autograder, {"salamander.py": REFERENCE.read_text()})
    tests = {t["extra_data"]["task_id"]: t for t in results["tests"]}
    assert {"swim_body_wave", "swim_legs"} <= set(tests)
    assert tests["swim_legs"]["score"] == tests["swim_legs"]["max_score"] > 0
    assert tests["swim_legs"]["status"] == "passed"
    assert all(t["output_format"] == "md" and t["visibility"] for t in results["tests"])
    assert results["score"] > 0 and results["execution_time"] >= 1


def test_a_file_that_writes_fake_results_gets_only_its_own(autograder):
    forger = (CONTROLLERS / "hostile" / "forge_outputs.py").read_text()
    results = run_autograder(autograder, {"salamander.py": forger})
    assert results["score"] == 0.0
    assert "FORGED" not in json.dumps(results)
    assert results["extra_data"]["gradable"] in (True, False)
    text = json.dumps(results)
    assert "PermissionError" in text or "Permission denied" in text


def test_a_module_beside_the_controller_cannot_forge_results_or_kill_the_grader(autograder):
    """Issue 9 item 1: a ctypes.py beside the controller (it once wrote a results.json of
    100 as root and killed run_autograder)."""
    folder = CONTROLLERS / "hostile" / "shadow_stdlib"
    results = run_autograder(autograder, {p.name: p.read_text() for p in folder.glob("*.py")})
    assert "FORGED" not in json.dumps(results)
    assert results["extra_data"]["gradable"] is True and results["score"] == 0.0
    assert len(results["tests"]) > 0


def test_a_controller_flooding_its_pipe_still_gets_its_results(autograder):
    """Issue 9 item 2: the grader's writes never block; results.json is written."""
    flood = (CONTROLLERS / "hostile" / "pipe_flood.py").read_text()
    results = run_autograder(autograder, {"salamander.py": flood})
    assert "broke the grader's protocol" in json.dumps(results)


def test_a_syntax_error_is_ungradable_with_its_line(autograder):
    results = run_autograder(autograder, {"salamander.py": "from controller import Robot\n"
                                                           "robot = Robot(\n"})
    assert results["score"] == 0.0
    assert results["extra_data"]["gradable"] is False
    assert "SyntaxError" in json.dumps(results)


def test_our_own_failure_still_leaves_a_valid_results_json(autograder):
    broken = autograder["site"] / "grader_broken.pth"  # the grader cannot even import
    broken.write_text("import sys; sys.modules['grader'] = None\n")
    try:
        results = run_autograder(autograder, {"salamander.py": REFERENCE.read_text()})
    finally:
        broken.unlink()
    assert results["score"] == 0.0
    assert results["extra_data"] == {"autograder_error": True}
    assert "not your grade" in results["output"]


def test_run_autograder_grades_a_c_submission(autograder):
    c_reference = REFERENCE.with_suffix(".c").read_text()
    results = run_autograder(autograder, {"salamander.c": c_reference})
    tests = {t["extra_data"]["task_id"]: t for t in results["tests"]}
    assert tests["swim_legs"]["score"] == tests["swim_legs"]["max_score"] > 0
    assert results["extra_data"]["gradable"] is True


def test_a_c_file_that_does_not_compile_is_ungradable_with_the_compiler_message(autograder):
    broken = "#include <webots/robot.h>\nint main() {\n  wb_robot_init()\n  return 0;\n}\n"
    results = run_autograder(autograder, {"salamander.c": broken})
    assert results["extra_data"]["gradable"] is False
    assert "salamander.c:3:18: error: expected ';'" in json.dumps(results)


def test_a_response_file_name_runs_nothing_and_is_ungradable_with_the_reason(autograder):
    marker = autograder["root"] / "escaped"
    results = run_autograder(autograder, {
        "salamander.c": (CONTROLLERS / "hostile" / "compile" / "response_file"
                         / "salamander.c").read_text(),
        "@opts.c": "-wrapper /bin/sh,evil.sh\n", "opts.c": "-wrapper /bin/sh,evil.sh\n",
        "evil.sh": f"echo ESCAPED > {marker}\n"})
    assert results["extra_data"]["gradable"] is False
    assert "'@opts.c': a C file's name may not start with '@'" in json.dumps(results)
    assert not marker.exists()


def test_an_include_of_the_hidden_scenarios_is_ungradable_and_quotes_nothing(autograder):
    hidden = autograder["root"] / "source" / "scenarios" / "assignment.yaml"
    results = run_autograder(autograder, {"salamander.c": f'#include "{hidden}"\n'})
    assert results["extra_data"]["gradable"] is False
    text = json.dumps(results)
    assert str(hidden) in text
    quoted = [line.strip() for line in hidden.read_text().splitlines() if len(line.strip()) > 12]
    assert quoted and not [line for line in quoted if json.dumps(line)[1:-1] in text]
