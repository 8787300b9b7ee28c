"""Each typical slip, in C and in Python, named by its cause in the finding it fails.

The variants (tests/controllers/slip_variants.py) are each one realistic slip; graded on
the bench scenarios of their own task, the finding their slip fails must carry the right
cause: the catalogue's slip when the numbers name one (and only then), else the source
diagnostic on the very line; and no finding may advise changing a term the numbers show
right.
"""

from __future__ import annotations

import pytest

from grader.grading import grade
from tests.controllers import slip_variants


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("slip_variants")


def _edited_line(path, variant, language) -> int:
    """The line the variant's (last) edit wrote."""
    edits = variant.c_edits if language == "c" else variant.py_edits
    new = edits[-1][1].strip().splitlines()[0].strip()
    lines = path.read_text().splitlines()
    return next(k for k, line in enumerate(lines, start=1) if new in line)


@pytest.mark.parametrize("language", ["python", "c"])
@pytest.mark.parametrize("name", sorted(slip_variants.SLIPS))
def test_a_slip_is_named_by_its_cause(name, language, bench_config, folder):
    variant = slip_variants.SLIPS[name]
    py_path, c_path = slip_variants.write(name, folder)
    path = c_path if language == "c" else py_path
    report = grade(path, task_ids=[variant.task], config=bench_config, jobs=2)
    assert report.gradable, report.reason
    task = report.tasks[0]
    assert task.score <= 0.5 * task.max_score, (name, task.score)
    found = [d for d in task.diagnostics if d.code == variant.code]
    assert found, (name, [d.code for d in task.diagnostics])
    finding = found[0]
    rule = variant.source[1 if language == "c" else 0]
    if variant.slip is not None:
        assert finding.cause is not None and finding.cause.kind == "slip", finding
        assert finding.cause.evidence["slip"] == variant.slip
        said = finding.cause.summary.split(": ", 1)[1].rstrip(".")
        assert said in " ".join(d.message for d in task.diagnostics)
    else:  # the numbers cannot tell: no slip is guessed
        assert finding.cause is None or finding.cause.kind != "slip", finding.cause
    if rule is not None:  # the source names the very line, in the task's first finding
        first = next(d for d in task.diagnostics if d.severity != "info")
        assert first.cause is not None
        source = (first.cause.evidence if first.cause.kind == "source"
                  else first.cause.evidence["source"][0])
        assert source["rule"] == rule
        assert source["line"] == _edited_line(path, variant, language)
        assert f"{path.name}:{source['line']}" in first.message
    text = " ".join(d.message for d in task.diagnostics)
    for advice in variant.not_advised:
        assert advice not in text, (name, advice)


def test_a_reference_has_no_source_evidence_against_it(bench_config):
    from tests.controllers import c_variants, variants

    for path in (variants.REFERENCE, c_variants.C_REFERENCE):
        report = grade(path, task_ids=["swim_body_wave"], config=bench_config, jobs=2)
        assert report.tasks[0].score == report.tasks[0].max_score
        assert not report.build.get("source_notes"), report.build
        assert not report.build.get("source_checks_unavailable"), report.build
