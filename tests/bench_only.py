"""A scenario set of bench runs only, as an instructor cuts one down: its assignment.yaml
gives the parts only a world run can show weight 0, as the loader requires."""

from __future__ import annotations

import shutil
from pathlib import Path

from grader.config import default_scenarios_dir

#: the shipped assignment's task lines, and what a bench-only set writes instead
SHIPPED_TASKS = """  swim_body_wave: {}
  swim_legs: {}
  walk_body: {}
  walk_legs: {}
  obstacle_avoidance: {}
  amphibious_course: {}"""
BENCH_ONLY_TASKS = """  swim_body_wave: {weights: {swims_forward: 0}}
  swim_legs: {}
  walk_body: {}
  walk_legs: {weights: {walks_forward: 0, upright: 0}}
  obstacle_avoidance: {weights: {world_avoids_walls: 0}}
  amphibious_course:
    weights: {reached_water: 0, mode_transition: 0, swims_on: 0, avoids_walls: 0}"""


def bench_only_assignment() -> str:
    shipped = (default_scenarios_dir() / "assignment.yaml").read_text()
    own = shipped.replace(SHIPPED_TASKS, BENCH_ONLY_TASKS)
    if own == shipped:
        raise AssertionError("the shipped assignment.yaml's task lines changed")
    return own


def bench_only_set(dest: Path, names: tuple[str, ...] | None = None, *,
                   assignment: bool = True) -> Path:
    """``dest`` with the bench scenarios (``names``, or every bench_*), and the assignment
    that grades without the world parts when ``assignment``."""
    dest.mkdir()
    files = ([default_scenarios_dir() / f"{n}.yaml" for n in names] if names
             else sorted(default_scenarios_dir().glob("bench_*.yaml")))
    for f in files:
        shutil.copy(f, dest)
    if assignment:
        (dest / "assignment.yaml").write_text(bench_only_assignment())
    return dest
