"""The source's own evidence: Python's AST checks, the compiler's warnings, and which
task each line of a controller feeds."""

from __future__ import annotations

import pytest

from grader.analysis.source_checks import SourceFlow, compiler_notes, python_notes
from tests.controllers import c_variants, variants

PY = variants.REFERENCE.read_text()
C = c_variants.C_REFERENCE.read_text()


def _line(text: str, needle: str) -> int:
    """The first line of code (not a comment) with ``needle``."""
    return next(k for k, line in enumerate(text.splitlines(), start=1)
                if needle in line and not line.lstrip().startswith(("#", "*", "/*")))


@pytest.mark.parametrize(("code", "rule"), [
    ("x = (i // L + b) / (1 + b)", "floor-division-in-factor"),
    ("gain = 2 // 3", "floor-division-in-factor"),
    ("phase -= step * (CONTROL_STEP // 1000)", "floor-division-in-factor"),
    ("y = math.sin(phase / 2 * math.pi)", "missing-parentheses"),
    ("off = abs(eyeR_val - eyeL_val)", "abs-of-difference"),
    ("off = int(abs(r))", "int-truncation"),
    ("if (locomotion := SWIM):\n    pass", "assignment-in-if-condition"),
])
def test_each_python_slip_shows_in_the_ast(code, rule):
    notes = python_notes(code + "\n", "c.py")
    assert rule in {n.rule for n in notes}
    assert all(n.line == 1 and n.text for n in notes)


@pytest.mark.parametrize("code", [
    "x = target_angle[i // 2]", "for i in range(n // 2):\n    pass",
    "y = phase / (2 * math.pi)", "off = abs(x)", "if a == b:\n    pass",
])
def test_what_is_meant_draws_nothing(code):
    assert python_notes(code + "\n", "c.py") == []


def test_the_references_draw_no_note():
    assert python_notes(PY, "ref.py") == []


def test_a_file_that_does_not_parse_draws_no_note():
    assert python_notes("def (:\n", "bad.py") == []


@pytest.mark.parametrize(("text", "language"), [(PY, "python"), (C, "c")])
def test_each_line_feeds_the_tasks_whose_targets_it_computes(text, language):
    flow = SourceFlow.of(text, language)
    sin = "sin(2 * math.pi * i / L + phase)" if language == "python" else "sin(2 * M_PI"
    assert flow.tasks_fed(_line(text, sin)) == {"swim_body_wave"}
    walk = "WALK_AMPL * math.sin(phase)" if language == "python" else "WALK_AMPL * sin(phase)"
    assert flow.tasks_fed(_line(text, walk)) == {"walk_body"}
    assert flow.tasks_fed(_line(text, "target_angle[7] = phase +")) == {"walk_legs"}
    assert flow.tasks_fed(_line(text, "    spine_offset = eyeR_val - eyeL_val")) == {
        "obstacle_avoidance"}
    update = flow.tasks_fed(_line(text, "phase -= FREQUENCY"))
    assert {"swim_body_wave", "walk_body", "swim_legs", "walk_legs"} <= update
    parking = "phase - math.fmod" if language == "python" else "phase - fmod"
    assert flow.tasks_fed(_line(text, parking)) == {"amphibious_course"}  # at the switch


def test_a_macro_feeds_what_its_users_feed():
    text = ("#define GAIN 2 / 3\nint main(void) {\n  double spine_offset;\n"
            "  spine_offset = GAIN * 1.0;\n}\n")
    flow = SourceFlow.of(text, "c")
    assert flow.tasks_fed(1) == {"obstacle_avoidance"}
    assert flow.tasks_fed(4) == {"obstacle_avoidance"}


def test_an_if_feeds_what_it_decides():
    text = c_variants.c_source("assignment_for_comparison")
    flow = SourceFlow.of(text, "c")
    fed = flow.tasks_fed(_line(text, "    if (locomotion = SWIM) {"))
    assert {"swim_body_wave", "walk_body", "walk_legs"} <= fed


def test_compiler_warnings_of_the_declared_kinds_become_notes():
    sources = {"a.c": "int main(void) {\n  if (x = 1) {}\n}\n"}
    notes = compiler_notes(["a.c:2:9: warning: suggest parentheses around assignment used "
                            "as truth value [-Wparentheses]",
                            "a.c:1:5: warning: unused [-Wunused-variable]"], sources)
    assert [(n.rule, n.line, n.text) for n in notes] == [("-Wparentheses", 2, "if (x = 1) {}")]


def test_a_hostile_source_is_graded_without_evidence_not_with_a_traceback(tmp_path):
    from grader.tasks.source_causes import MAX_SOURCE_BYTES, gather

    deep = tmp_path / "deep.py"
    deep.write_text("x = " + "(" * 5000 + "1" + ")" * 5000 + "\n")
    assert gather(deep, "python").notes == []
    big = tmp_path / "big.py"
    big.write_text("x = 1\n" * (MAX_SOURCE_BYTES // 6 + 10))
    evidence = gather(big, "python")
    assert evidence.notes == [] and "KiB" in evidence.unavailable[0]


def test_a_long_chain_of_names_does_not_stop_the_grading():
    from grader.analysis.source_checks import SourceNote
    from grader.tasks.result import TaskResult
    from grader.tasks.source_causes import SourceEvidence, attach_sources

    text = "a0 = 1 // 2\n" + "".join(f"a{k} = a{k - 1}\n" for k in range(1, 5000))
    text += "spine_offset = a4999\n"
    note = SourceNote("c.py", 1, 1, "python-ast", "floor-division-in-factor", "//", "a0")
    evidence = SourceEvidence([note], {"c.py": SourceFlow.of(text, "python")})
    task = TaskResult("obstacle_avoidance", "t", 0.0, 20.0, "failed")
    assert attach_sources([task], evidence) == [note.said()]
