"""End to end through the sandbox, Python and C, on the bench scenarios of one task: the
first finding names the root cause, and no finding advises changing a term the numbers
show right (tests/controllers/judging_variants.py). Each task is checked alone, as
``check --task`` does, so every file is graded in seconds.
"""

from __future__ import annotations

import shutil

import pytest

from grader.config import default_scenarios_dir, load_config
from grader.grading import grade
from grader.reports.formatting import first_diagnostic
from tests.controllers import judging_variants

CASES = [(name, language, e) for name, pair in sorted(judging_variants.PAIRS.items())
         for language in ("py", "c") for e in pair.expect]


@pytest.fixture(scope="module")
def bench_config(tmp_path_factory):
    d = tmp_path_factory.mktemp("bench_set")
    for f in default_scenarios_dir().glob("*.yaml"):
        if f.name == "assignment.yaml" or "world: bench" in f.read_text():
            shutil.copy(f, d)
    return load_config(d)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("root_causes")
    out = {}
    for name in judging_variants.PAIRS:
        py, c = judging_variants.write(name, folder)
        out[name, "py"], out[name, "c"] = py, c
    return out


@pytest.mark.parametrize("name, language, expect", CASES,
                         ids=[f"{n}-{lang}-{e.task}" for n, lang, e in CASES])
def test_the_first_finding_names_the_root_cause(name, language, expect, bench_config, files):
    report = grade(files[name, language], task_ids=[expect.task, *expect.with_tasks],
                   config=bench_config, jobs=2)
    assert report.gradable, report.reason
    task = next(t for t in report.tasks if t.id == expect.task)
    codes = [d.code for d in task.diagnostics]
    first = first_diagnostic(task.diagnostics)
    assert (first.code if first else None) == expect.first, (codes, first)
    assert all(x in first.message for x in expect.says), first.message if first else None
    assert not expect.never & set(codes), codes
    assert expect.also <= set(codes), codes
    text = " ".join(d.message for d in task.diagnostics)
    assert not [s for s in expect.never_says if s in text], text
    # only errors cost points: no error, full marks; points lost, an error says why
    errors = [d for d in task.diagnostics if d.severity == "error"]
    assert (not errors) == (task.score == task.max_score), (task.score, codes)
    if expect.first is None:
        assert task.status == "passed" and task.score == task.max_score, codes
    else:
        assert task.score <= 0.5 * task.max_score, (task.score, codes)
