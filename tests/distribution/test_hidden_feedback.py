"""On Gradescope, a hidden scenario's scripts never reach the student, even when the
student's controller tries to leak them (it prints them and raises them in an error)."""

from __future__ import annotations

import json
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
#: the reference, made to leak what its eyes read and when
LEAK = """    eyeR_val = ds_right.getValue()  # distance seen by the right eye, m
    print("LEAK", eyeL_val, robot.getTime())
    if eyeL_val < 0.2:
        raise RuntimeError(f"eyeL_val={eyeL_val} at t={robot.getTime()}")
"""


def _spellings(value: float) -> set[str]:
    return {format_number(value), f"{value:.3g}", f"{value:.2f}", f"{value:.3f}", str(value)}


def test_a_hidden_sets_feedback_gives_verdicts_and_terms_never_its_scripts(tmp_path) -> None:
    hidden = bench_only_set(tmp_path / "hidden",
                            ("bench_swim", "bench_walk", "bench_walk_eyes", "bench_mode_switch"))
    (hidden / "secret_eyes.yaml").write_text(HIDDEN_EYES)
    (hidden / "assignment.yaml").write_text(bench_only_assignment().replace(
        "  walk_body: {}", "  walk_body: {visibility: after_published}"))
    root = tmp_path / "autograder"
    (root / "submission").mkdir(parents=True)
    source = REFERENCE.read_text()
    anchor = "    eyeR_val = ds_right.getValue()  # distance seen by the right eye, m\n"
    assert anchor in source
    (root / "submission" / "salamander.py").write_text(source.replace(anchor, LEAK))
    assert run_autograder(["--root", str(root), "--scenarios", str(hidden)]) == 0
    results = json.loads((root / "results" / "results.json").read_text())
    assert validation_errors(results) == []
    text = json.dumps(results)
    leaks = sorted(s for v in (*SCRIPT_TIMES, *SCRIPT_EYES) for s in _spellings(v)
                   if s in text)
    assert leaks == [], leaks
    assert "secret_eyes" not in text and "LEAK" not in text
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
