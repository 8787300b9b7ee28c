"""C's mistakes, named: each C variant (tests/controllers/c_variants.py) is caught by the
same check as its Python twin, on the bench scenarios of its own task.

The C file and its twin send bit-identical commands, so their task results must be equal
(score and finding codes): the C path adds no check of its own and loses none. When the
source is C, the findings say so in C's terms (grader/tasks/c_terms.py).
"""

from __future__ import annotations

import pytest

from grader.grading import grade
from tests.controllers import c_variants
from tests.tasks.test_mistakes import EXPECTED


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("c_variants")


def task_result(path, task, config):
    report = grade(path, task_ids=[task], config=config, jobs=2)
    assert report.gradable, report.reason
    return report, report.tasks[0]


def test_there_are_at_least_six_c_variants_among_them_integer_division():
    assert len(c_variants.ALL) >= 6
    assert any(name.startswith("integer_division") for name in c_variants.PITFALLS)
    for name, variant in c_variants.PORTS.items():  # a port is caught as its twin is
        assert EXPECTED[variant.twin][variant.task] == variant.code, name


@pytest.mark.parametrize("name", sorted(c_variants.ALL))
def test_a_c_mistake_is_caught_by_the_check_that_catches_its_python_twin(
        name, bench_config, folder):
    variant = c_variants.ALL[name]
    c_path, py_path = c_variants.write(name, folder)
    c_report, c_task = task_result(c_path, variant.task, bench_config)
    codes = [d.code for d in c_task.diagnostics]
    assert variant.code in codes, (name, codes)
    assert c_task.score <= 0.5 * c_task.max_score
    assert c_report.language == "c"
    if variant.warning:  # the compiler's warning points at the very line
        assert any(variant.warning in note and f"{name}.c:" in note
                   for note in c_report.build.get("notes", [])), c_report.build
    if name in c_variants.PITFALLS:
        _, py_task = task_result(py_path, variant.task, bench_config)
        assert (c_task.score, codes) == (py_task.score, [d.code for d in py_task.diagnostics])


def test_a_c_finding_speaks_c(bench_config, folder):
    c_path, py_path = c_variants.write("integer_division_phase", folder)
    _, c_task = task_result(c_path, "swim_body_wave", bench_config)
    _, py_task = task_result(py_path, "swim_body_wave", bench_config)
    c_text = " ".join(d.message for d in c_task.diagnostics)
    py_text = " ".join(d.message for d in py_task.diagnostics)
    assert "(double)CONTROL_STEP / 1000.0" in c_text and "integer division" in c_text
    assert "(double)" not in py_text


def test_a_misspelt_device_name_is_tag_0_and_the_report_says_what_that_means(
        bench_config, tmp_path):
    source = c_variants.C_REFERENCE.read_text()
    assert source.count('wb_robot_get_device("ds_right")') == 1
    path = tmp_path / "misspelt.c"
    path.write_text(source.replace('wb_robot_get_device("ds_right")',
                                   'wb_robot_get_device("ds_rigth")'))
    _, task = task_result(path, "obstacle_avoidance", bench_config)
    nan = next(d for d in task.diagnostics if d.code == "ignored_nan")
    assert "misspelt device name gives tag 0" in nan.message
    assert task.score <= 0.5 * task.max_score
