"""On Gradescope, a hidden scenario's scripts never reach the student, even when the
student's controller tries to leak them (it prints them and raises them in an error)."""

from __future__ import annotations

import json
import re
from pathlib import Path

from grader.distribution.autograder_run import main as run_autograder
from grader.reports.formatting import format_number
from grader.reports.gradescope import validation_errors
from tests.bench_only import bench_only_assignment, bench_only_set

REFERENCE = Path(__file__).resolve().parents[2] / "reference" / "salamander_reference.py"

#: the hidden scenario's scripted readings and times: distinctive, so that a grep finds
#: any of them in the results, whatever digits they are shown with
SCRIPT_TIMES = (0.8125, 1.6875, 2.5625, 3.4375)
SCRIPT_EYES = (0.4375, 0.3125, 0.1875)
_STEPS = ", ".join(f"[{t}, {v}]" for t, v in zip(SCRIPT_TIMES, (*SCRIPT_EYES, 0.7),
                                                     strict=True))
HIDDEN_EYES = f"""description: the instructor's own eye script
world: bench
duration_s: 6.5
sensors:
  gps: {{z: -0.1}}
  eyes:
    left: {{steps: [[0, 0.7], {_STEPS}]}}
    right: 0.7
feeds: [obstacle_avoidance]
"""
#: the reference, made to leak what its eyes read and when: it prints every reading it
#: does not know from the public scenarios (0.7, 0.5, 0.3, 0.1), and raises the last
LEAK = """    eyeR_val = ds_right.getValue()  # distance seen by the right eye, m
    if min(abs(eyeL_val - v) for v in (0.7, 0.5, 0.3, 0.1)) > 1e-6:
        print("LEAK", eyeL_val, robot.getTime())
    if eyeL_val < 0.2 and abs(eyeL_val - 0.1) > 1e-6:
        raise RuntimeError(f"eyeL_val={eyeL_val} at t={robot.getTime()}")
"""


def _spellings(value: float) -> set[str]:
    """The ways a number is shown (4 and 3 significant digits, 2 and 3 decimals), each
    as a whole number in the text (not inside a longer one)."""
    return {format_number(value), f"{value:.3g}", f"{value:.2f}", f"{value:.3f}", str(value)}


def _shown(spelling: str, text: str) -> bool:
    return re.search(rf"(?<![0-9.]){re.escape(spelling)}(?![0-9])", text) is not None


def _hidden_set(tmp_path: Path) -> Path:
    hidden = bench_only_set(tmp_path / "hidden",
                            ("bench_swim", "bench_walk", "bench_walk_eyes", "bench_mode_switch"))
    (hidden / "secret_eyes.yaml").write_text(HIDDEN_EYES)
    (hidden / "assignment.yaml").write_text(bench_only_assignment().replace(
        "  walk_body: {}", "  walk_body: {visibility: after_published}"))
    return hidden


def _leaking_controller() -> str:
    source = REFERENCE.read_text()
    anchor = "    eyeR_val = ds_right.getValue()  # distance seen by the right eye, m\n"
    assert anchor in source
    return source.replace(anchor, LEAK)


def _leaks(text: str) -> list[str]:
    text = re.sub(r"base64,[A-Za-z0-9+/=]+", "", text)  # the pictures' bytes are not text
    found = sorted(s for v in (*SCRIPT_TIMES, *SCRIPT_EYES) for s in _spellings(v)
                   if _shown(s, text))
    return found + [w for w in ("secret_eyes", "LEAK") if w in text]


def test_a_hidden_sets_feedback_gives_verdicts_and_terms_never_its_scripts(tmp_path) -> None:
    hidden = _hidden_set(tmp_path)
    root = tmp_path / "autograder"
    (root / "submission").mkdir(parents=True)
    (root / "submission" / "salamander.py").write_text(_leaking_controller())
    assert run_autograder(["--root", str(root), "--scenarios", str(hidden)]) == 0
    results = json.loads((root / "results" / "results.json").read_text())
    assert validation_errors(results) == []
    text = json.dumps(results)
    assert _leaks(text) == []
    tests = {t["extra_data"]["task_id"]: t for t in results["tests"]}
    avoid = tests["obstacle_avoidance"]
    # the verdict and the term at fault are there: the run on the hidden set ended in an
    # error the controller raised
    assert avoid["score"] < avoid["max_score"]
    assert "could not be checked" in avoid["output"] or "failed" in avoid["output"]
    assert "controller" in avoid["output"].lower()
    # tasks only public runs feed keep their numbers; visibilities are the assignment's
    assert "Measured values" in tests["swim_legs"]["output"]
    assert tests["walk_body"]["visibility"] == "after_published"
    assert tests["swim_legs"]["visibility"] == "visible"


def test_a_batchs_student_report_keeps_a_hidden_sets_scripts_out(tmp_path) -> None:
    """report.html is what a TA hands back (Moodle's feedback files): held to the same
    rule; the staff keep the whole report beside it."""
    from grader.batch import BatchOptions, run_batch

    hidden = _hidden_set(tmp_path)
    (tmp_path / "class" / "alice").mkdir(parents=True)
    (tmp_path / "class" / "alice" / "salamander.py").write_text(_leaking_controller())
    run_batch(tmp_path / "class", BatchOptions(out=tmp_path / "out", scenarios=hidden,
                                               jobs=1, progress=False))
    (student,) = (tmp_path / "out").rglob("report.html")
    assert _leaks(student.read_text()) == []
    assert "controller error" in student.read_text()
    staff = student.with_name("staff-report.html").read_text()
    assert "0.1875" in staff  # the staff see what the controller raised
