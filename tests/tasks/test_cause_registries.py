"""Contract tests over every registration of the causes' tables: the slip readers, the
experiments' plans and replacements, and the source rules' hints."""

from __future__ import annotations

import inspect

from grader import experiment
from grader.analysis import source_checks
from grader.sandbox import clang_tidy, ruff_lint
from grader.tasks import slip_causes, source_causes
from grader.tasks.registry import DEFINITIONS, TASK_SPECS


def test_every_slip_reader_reads_a_task_and_names_only_codes_that_task_gives():
    for tid, reader in slip_causes.READERS.items():
        assert tid in TASK_SPECS, tid
        codes = set(DEFINITIONS[tid].codes) | {"no_motion"}
        named = {c for c in inspect.getsource(reader).split('"') if c.islower() and "_" in c}
        targets = named & ({c for d in DEFINITIONS.values() for c in d.codes} | {"no_motion"})
        assert targets, tid
        assert targets <= codes, (tid, targets - codes)


def test_every_experiment_plan_is_a_world_part_of_its_task_with_known_replacements():
    for tid, parts in experiment.PLANS.items():
        spec = TASK_SPECS[tid]
        for part, (tries, codes) in parts.items():
            assert part in spec.world_parts, (tid, part)
            assert tries and all(name in experiment.REPLACEMENTS for name in tries)
            assert set(codes) <= set(DEFINITIONS[tid].codes) | {"no_motion"}, (tid, codes)
    for name, replacement in experiment.REPLACEMENTS.items():
        assert replacement.name == name and replacement.says.startswith("with ")
    assert experiment.MAX_RUNS == 3


def test_every_source_rule_has_its_hint():
    rules = (set(clang_tidy.CHECKS) | set(source_checks.PYTHON_RULES) | set(ruff_lint.RULES)
             | {"-Wparentheses", "-Wimplicit-fallthrough", "-Wabsolute-value"})
    missing = {r for r in rules if r not in source_causes.RULE_HINTS
               and r not in ("F841", "PLW0127", "PLR0124")}
    assert not missing, missing
    assert set(clang_tidy.WARNINGS) <= set(source_checks.COMPILER_RULES)
