"""The contract every registered task keeps (grader.tasks.registry.DEFINITIONS).

For each: its parts are its spec's components; every finding code it can give is
declared in its definition and documented in docs/grading.md; on exact bench
recordings (and a course run for the course) the reference gets full marks, a
controller that does nothing gets zero, and the same input gives the same result.
The full controllers (reference, template, mistakes) are graded end to end in
tests/tasks/test_mistakes.py.
"""

from __future__ import annotations

import inspect
import re
from pathlib import Path

import pytest

from grader.tasks.context import TaskContext
from grader.tasks.registry import COMMON_CODES, DEFINITIONS, TASK_IDS, TASKS
from tests.tasks.synthetic import Student, bench_run
from tests.tasks.synthetic_world import world_run

DOCS = (Path(__file__).resolve().parents[2] / "docs" / "grading.md").read_text()
STILL = Student(swim_body=lambda i, p, o: 0.0, swim_legs=lambda j, p: 0.0,
                walk_body=lambda i, p, o: 0.0, walk_legs=lambda j, p: 0.0,
                spine=lambda left, r: 0.0)


def _runs(config, task_id: str, student: Student, *, moving: bool) -> dict:
    runs = {s.name: bench_run(student, s) for s in config.scenarios_for([task_id])
            if s.is_bench}
    if task_id == "amphibious_course":
        world = world_run(config.scenarios["webots_world"], config.assignment.constants,
                          speed_m_s=0.1 if moving else 0.0,
                          swim_from_s=7.5 if moving else None)
        runs[world.name] = world
    return runs


def _grade(config, task_id: str, student: Student, *, moving: bool = True):
    ctx = TaskContext(config.assignment, config.assignment.tasks[task_id],
                      _runs(config, task_id, student, moving=moving))
    return TASKS[task_id](ctx)


def test_every_spec_is_registered_once():
    assert tuple(DEFINITIONS) == TASK_IDS


@pytest.mark.parametrize("task_id", TASK_IDS)
def test_its_parts_are_its_specs_components(task_id):
    d = DEFINITIONS[task_id]
    assert d.components == tuple(d.spec.weights)
    assert d.description and d.grade is not None
    assert set(d.spec.world_parts) <= set(d.spec.weights)  # the parts only a world shows
    # every part says what it checks (the rubric prints it), and only parts do
    assert set(d.spec.part_meanings) == set(d.spec.weights)
    assert all(m.strip() for m in d.spec.part_meanings.values())
    assert all(m.strip() for _, m in d.spec.tolerances.values())
    assert all(o.meaning.strip() for o in d.spec.options.values())


@pytest.mark.parametrize("task_id", TASK_IDS)
def test_every_code_it_gives_is_declared_and_documented(task_id):
    d = DEFINITIONS[task_id]
    source = inspect.getsource(inspect.getmodule(d.grade))
    given = set(re.findall(r'Diagnostic\(\s*"([a-z_]+)"', source))
    # codes chosen by a condition: code = "a" if ... else "b"
    chosen = r'(?:Diagnostic\(\s*|code = )"([a-z_]+)" if [^\n]* else "([a-z_]+)"'
    given |= {c for pair in re.findall(chosen, source) for c in pair}
    assert given <= set(d.codes) | set(COMMON_CODES), given - set(d.codes)
    for code in (*d.codes, *COMMON_CODES):
        assert f"`{code}`" in DOCS, f"{code} is not documented in docs/grading.md"


@pytest.mark.parametrize("task_id", TASK_IDS)
def test_the_reference_gets_full_marks(config, task_id):
    r = _grade(config, task_id, Student())
    assert r.status == "passed" and r.score == r.max_score, [d.message for d in r.diagnostics]


@pytest.mark.parametrize("task_id", TASK_IDS)
def test_doing_nothing_gets_zero(config, task_id):
    r = _grade(config, task_id, STILL, moving=False)
    assert r.score == 0 and r.status == "failed", [d.code for d in r.diagnostics]


@pytest.mark.parametrize("task_id", TASK_IDS)
def test_the_same_input_gives_the_same_result(config, task_id):
    runs = _runs(config, task_id, Student(dphase=-0.3), moving=True)
    cfg = config.assignment.tasks[task_id]
    first = TASKS[task_id](TaskContext(config.assignment, cfg, runs)).to_dict()
    second = TASKS[task_id](TaskContext(config.assignment, cfg, runs)).to_dict()
    assert first == second
