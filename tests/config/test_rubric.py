"""The rubric command and docs/grading.md's table of keys, both from the task specs."""

from __future__ import annotations

from pathlib import Path

import pytest

from grader.cli import main
from grader.config import default_scenarios_dir, load_assignment
from grader.config.rubric import BEGIN, END, rubric_keys, rubric_markdown, with_table
from grader.tasks.registry import TASK_SPECS
from tests.bench_only import bench_only_assignment, bench_only_set

DOCS = Path(__file__).resolve().parents[2] / "docs" / "grading.md"


def _shipped():
    return load_assignment(default_scenarios_dir() / "assignment.yaml")


def test_the_docs_table_of_keys_is_the_generated_one() -> None:
    text = DOCS.read_text()
    assert text == with_table(text, rubric_markdown(_shipped())), (
        "docs/grading.md's rubric table is stale: run "
        "`python -m grader.config.rubric docs/grading.md`")
    assert text.count(BEGIN) == 1 and text.count(END) == 1


def test_every_part_tolerance_and_option_of_every_spec_is_in_the_rubric() -> None:
    keys = {(k.task, k.key): k for k in rubric_keys(_shipped())}
    for tid, spec in TASK_SPECS.items():
        wanted = ({f"weights.{p}" for p in spec.weights}
                  | {f"tolerances.{t}" for t in spec.tolerances} | set(spec.options)
                  | {"points", "visibility", "prerequisites"})
        assert {k for t, k in keys if t == tid} == wanted, tid
        for name, meaning in spec.part_meanings.items():
            assert keys[(tid, f"weights.{name}")].meaning == meaning
    assert keys[("swim_legs", "weights.angle")].value == "5 (2.5 points)"  # 10 x 0.5 x 5/10
    assert keys[("obstacle_avoidance", "weights.walking_avoids_walls")].value.startswith(
        "0 (advisory")


def test_rubric_prints_a_sets_own_assignment(tmp_path, capsys) -> None:
    d = bench_only_set(tmp_path / "set")
    (d / "assignment.yaml").write_text(bench_only_assignment().replace(
        "  swim_legs: {}", "  swim_legs: {points: 15, tolerances: {park_angle_rad: 0.2}}"))
    assert main(["rubric", "--scenarios", str(d)]) == 0
    out = capsys.readouterr().out
    assert "swim_legs: Swimming: legs, 15 points" in out
    line = next(x for x in out.splitlines() if "tolerances.park_angle_rad" in x)
    assert " 0.2 " in line and "held angle" in line
    assert main(["rubric"]) == 0
    assert "swim_legs: Swimming: legs, 10 points" in capsys.readouterr().out


@pytest.mark.parametrize("scenarios", ["no-such-folder", "bad"])
def test_rubric_names_a_bad_set(tmp_path, capsys, scenarios) -> None:
    d = tmp_path / scenarios
    if scenarios == "bad":
        d.mkdir()
        (d / "assignment.yaml").write_text("constants: {}\ntasks: {swim_legs: {pts: 1}}\n")
    assert main(["rubric", "--scenarios", str(d)]) == 2
    err = capsys.readouterr().err
    assert str(d) in err and "Traceback" not in err
