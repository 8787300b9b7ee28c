"""Loading an assignment and a folder of scenarios, validated, into :mod:`grader.config.model`.

A scenario folder holds ``*.yaml`` scenario files; when it also holds an
``assignment.yaml`` that assignment is used, otherwise the default one shipped with
the grader. That is what ``--scenarios DIR`` means: an instructor's hidden set can
bring its own constants, points and tolerances, or only its own scenarios.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

from grader.config.errors import ConfigError
from grader.config.model import (
    EYE_RANGE_M,
    Assignment,
    Constants,
    GradingConfig,
    GradingOptions,
    Scenario,
    SensorScriptConfig,
    StartPose,
    TaskConfig,
)
from grader.config.signals import EyesFunction, GpsFunction, signal_from_spec
from grader.config.yaml_source import YamlDocument, read_yaml

# (the schema's validator and the tasks' definitions are imported where they are used:
# :func:`unchecked_scenarios` needs neither)

ASSIGNMENT_FILE = "assignment.yaml"


def default_scenarios_dir() -> Path:
    """The scenario set shipped with the grader.

    In the repository ``grader/data/scenarios`` is a link to ``scenarios/`` at the top;
    an installed package carries a copy of it.
    """
    return Path(__file__).resolve().parents[1] / "data" / "scenarios"


def load_assignment(path: str | Path) -> Assignment:
    from grader.config.schema import ASSIGNMENT_SCHEMA, validate
    from grader.tasks.registry import TASK_SPECS

    doc = read_yaml(path)
    validate(doc, ASSIGNMENT_SCHEMA)
    data = doc.data
    c = data["constants"]
    if "WALK_BODY_PROFILE" in c:
        c = {**c, "WALK_BODY_PROFILE": tuple(float(v) for v in c["WALK_BODY_PROFILE"])}
    constants = Constants(**c)
    grading = GradingOptions(**data.get("grading", {}))
    tasks: dict[str, TaskConfig] = {}
    # rubric order is the handout's order (TASK_SPECS), whatever order the file uses
    for tid, spec in TASK_SPECS.items():
        if tid not in data["tasks"]:
            continue
        raw = data["tasks"][tid] or {}
        weights = {**spec.weights, **raw.get("weights", {})}
        if sum(weights.values()) <= 0:
            raise ConfigError(doc.path, "weights must not all be 0", key=f"tasks.{tid}.weights",
                              line=doc.line_of(["tasks", tid, "weights"]))
        tolerances = {k: v[0] for k, v in spec.tolerances.items()}
        tolerances.update({k: float(v) for k, v in raw.get("tolerances", {}).items()})
        options = {name: option.convert(raw[name]) if name in raw else option.default
                   for name, option in spec.options.items()}
        for name, option in spec.options.items():
            problem = option.check(options[name], options)
            if problem:
                raise ConfigError(doc.path, problem, key=f"tasks.{tid}.{name}",
                                  line=doc.line_of(["tasks", tid, name]))
        tasks[tid] = TaskConfig(
            id=tid,
            title=raw.get("title", spec.title),
            points=float(raw.get("points", spec.points)),
            prerequisites=tuple(raw.get("prerequisites", spec.prerequisites)),
            weights={k: float(v) for k, v in weights.items()},
            tolerances=tolerances,
            options=options,
            visibility=str(raw.get("visibility", "visible")),
        )
    for tid, task in tasks.items():
        for pre in task.prerequisites:
            if pre not in tasks:
                raise ConfigError(
                    doc.path,
                    f"prerequisite '{pre}' is not a task of this assignment "
                    f"(tasks: {', '.join(tasks)})",
                    key=f"tasks.{tid}.prerequisites",
                    line=doc.line_of(["tasks", tid, "prerequisites"]),
                )
            if pre == tid:
                raise ConfigError(doc.path, "a task cannot be its own prerequisite",
                                  key=f"tasks.{tid}.prerequisites")
    return Assignment(path=Path(path), constants=constants, grading=grading, tasks=tasks)


def _known_worlds() -> list[str] | None:
    try:
        from grader.world.worlds import WORLDS
    except ImportError:  # physics layer not installed/importable: checked when run
        return None
    return sorted(WORLDS)


def _sensors(raw: dict[str, Any] | None) -> SensorScriptConfig | None:
    if not raw:
        return None
    eyes = gps = None
    if "eyes" in raw:
        eyes = EyesFunction(signal_from_spec(raw["eyes"]["left"]),
                            signal_from_spec(raw["eyes"]["right"]))
    if "gps" in raw:
        g = raw["gps"]
        gps = GpsFunction(signal_from_spec(g.get("x", 0.0)), signal_from_spec(g.get("y", 0.0)),
                          signal_from_spec(g["z"]))
    return SensorScriptConfig(eyes=eyes, gps=gps)


def load_scenario(path: str | Path, task_ids: list[str] | None = None) -> Scenario:
    """Load one scenario file; ``task_ids`` (the assignment's) bound what it may feed."""
    from grader.config.schema import SCENARIO_SCHEMA, validate

    p = Path(path)
    doc = read_yaml(p)
    validate(doc, SCENARIO_SCHEMA)
    data = doc.data
    worlds = _known_worlds()
    if worlds is not None and data["world"] not in worlds:
        raise ConfigError(p, f"unknown world {data['world']!r}; known worlds: {', '.join(worlds)}",
                          key="world", line=doc.line_of(["world"]))
    if task_ids is not None:
        for tid in data["feeds"]:
            if tid not in task_ids:
                raise ConfigError(p, f"feeds task {tid!r}, which the assignment does not grade",
                                  key="feeds", line=doc.line_of(["feeds"]))
    for eye in ("left", "right"):
        spec = data.get("sensors", {}).get("eyes", {}).get(eye)
        values = [spec] if isinstance(spec, int | float) else [
            v for _, v in (spec or {}).get("steps", (spec or {}).get("linear", []))]
        for v in values:
            if not 0.0 <= v <= EYE_RANGE_M:
                raise ConfigError(p, f"eye readings are distances from 0 to {EYE_RANGE_M:g} m, "
                                  f"got {v}",
                                  key=f"sensors.eyes.{eye}",
                                  line=doc.line_of(["sensors", "eyes", eye]))
    scenario = _scenario_from(doc)
    trace = scenario.reference_trace
    if trace is not None and not trace.is_file():
        raise ConfigError(p, f"reference trace {str(trace)!r} does not exist",
                          key="reference_trace", line=doc.line_of(["reference_trace"]))
    return scenario


def _scenario_from(doc: YamlDocument) -> Scenario:
    """The :class:`Scenario` of a scenario file's data (validated by the caller, or not
    trusted: see :func:`unchecked_scenarios`)."""
    p, data = Path(doc.path), doc.data
    trace = None
    if "reference_trace" in data:
        trace = (p.parent / data["reference_trace"]).resolve()
    start = None
    if "start" in data:
        start = StartPose(tuple(float(v) for v in data["start"]["position"]),  # type: ignore[arg-type]
                          data["start"].get("yaw_deg"), data["start"].get("pitch_deg"))
    return Scenario(
        name=p.stem,
        path=p,
        world=data["world"],
        duration_s=float(data["duration_s"]),
        feeds=tuple(data["feeds"]),
        description=data.get("description", "").strip(),
        seed=int(data.get("seed", 0)),
        start=start,
        sensors=_sensors(data.get("sensors")),
        reference_trace=trace,
        hold_body=str(data.get("hold_body", "never")),
    )


def parts_no_scenario_shows(config: GradingConfig,
                            task_ids: list[str] | None = None) -> dict[str, list[str]]:
    """task id -> its parts that carry points and that no scenario of the set can show:
    the world parts of a task no world scenario feeds (see ``TaskSpec.world_parts``)."""
    from grader.tasks.registry import TASK_SPECS

    unshown: dict[str, list[str]] = {}
    for tid in task_ids or list(config.assignment.tasks):
        task = config.assignment.tasks[tid]
        if any(tid in s.feeds and not s.is_bench for s in config.scenarios.values()):
            continue
        parts = [p for p in TASK_SPECS[tid].world_parts if task.weights.get(p, 0) > 0]
        if parts:
            unshown[tid] = parts
    return unshown


def require_every_part_shown(config: GradingConfig, task_ids: list[str] | None = None) -> None:
    """ConfigError when a part that carries points cannot be shown by the scenario set: it
    would be left out of its task's score (its weight given to the parts shown), so the
    set must say so itself, by giving it weight 0."""
    unshown = parts_no_scenario_shows(config, task_ids)
    if unshown:
        what = "; ".join(f"{tid}: {', '.join(parts)}" for tid, parts in unshown.items())
        fix = " ".join(f"tasks.{tid}.weights: {{{', '.join(f'{p}: 0' for p in parts)}}}"
                       for tid, parts in unshown.items())
        raise ConfigError(config.directory,
                          f"no world scenario feeds these tasks, so these parts cannot be "
                          f"shown ({what}): add a world scenario that feeds them, or grade "
                          f"without them by setting in {ASSIGNMENT_FILE}: {fix}")


def _is_public(path: Path, scenario: Scenario, public_dir: Path) -> bool:
    """Whether the students have the scenario: the public set (the one the grader ships
    and ``bundle`` gives them) holds a file of that name with the same bytes, and the
    same trace if it names one. Anything else is hidden, an edited copy included."""
    try:
        if path.resolve().parent == public_dir.resolve():
            return True
        twin = public_dir / path.name
        if not (twin.is_file() and twin.read_bytes() == path.read_bytes()):
            return False
        if scenario.reference_trace is None:
            return True
        theirs = public_dir / scenario.reference_trace.relative_to(path.parent.resolve())
        return theirs.is_file() and theirs.read_bytes() == scenario.reference_trace.read_bytes()
    except (OSError, ValueError):
        return False


def load_config(directory: str | Path | None = None) -> GradingConfig:
    """The assignment and every scenario of ``directory`` (default: the shipped set)."""
    d = Path(directory) if directory is not None else default_scenarios_dir()
    if not d.is_dir():
        raise ConfigError(d, "no such scenario folder")
    own = d / ASSIGNMENT_FILE
    default = default_scenarios_dir() / ASSIGNMENT_FILE
    assignment = load_assignment(own if own.is_file() else default)
    scenarios: dict[str, Scenario] = {}
    public = default_scenarios_dir()
    for f in sorted(d.glob("*.yaml")) + sorted(d.glob("*.yml")):
        if f.name == ASSIGNMENT_FILE:
            continue
        if f.stem in scenarios:
            raise ConfigError(f, f"a second scenario named {f.stem!r}")
        scenario = load_scenario(f, list(assignment.tasks))
        if not _is_public(f, scenario, public):
            scenario = replace(scenario, hidden=True)
        scenarios[f.stem] = scenario
    if not scenarios:
        raise ConfigError(d, "the folder holds no scenario files (*.yaml)")
    for tid in assignment.tasks:
        if not any(tid in s.feeds for s in scenarios.values()):
            raise ConfigError(d, f"no scenario feeds task {tid!r}; each task needs at least one")
    return GradingConfig(assignment=assignment, scenarios=scenarios, directory=d)


def unchecked_scenarios(directory: str | Path | None = None,
                        task_ids: list[str] | None = None) -> list[Scenario] | None:
    """The scenarios a grading of ``task_ids`` (None: every task) runs, as
    :func:`load_config` and :meth:`GradingConfig.scenarios_for` give them for a valid
    folder, read without the schema or any of the loader's checks (and without loading
    the validator or the tasks' definitions, a third of a check's start-up).

    What a check may start running while it validates the folder, and nothing more: a
    caller keeps the runs only if the validated load gives an equal list. None when the
    files cannot be read this way (the validated load then says why).
    """
    try:
        d = Path(directory) if directory is not None else default_scenarios_dir()
        own = d / ASSIGNMENT_FILE
        assignment = read_yaml(own if own.is_file()
                               else default_scenarios_dir() / ASSIGNMENT_FILE)
        tasks = list(assignment.data["tasks"])
        wanted = set(task_ids) if task_ids else set(tasks)
        if not wanted <= set(tasks):
            return None
        public = default_scenarios_dir()
        found: list[Scenario] = []
        for f in sorted(d.glob("*.yaml")) + sorted(d.glob("*.yml")):
            if f.name == ASSIGNMENT_FILE:
                continue
            scenario = _scenario_from(read_yaml(f))
            if not _is_public(f, scenario, public):
                scenario = replace(scenario, hidden=True)
            if wanted & set(scenario.feeds):
                found.append(scenario)
    except Exception:  # whatever a file holds: the validated load reports it
        return None
    return sorted(found, key=lambda s: s.name)
